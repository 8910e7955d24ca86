r"""Solving the forward statics: the touch state, then Newton on the loaded fixture.

**Touch.** Each clamp closes on the supported part at its set pressure with no tangential
force: q and :math:`f = n z` solve closure, the spring balances, the force source and
:math:`T^T f = 0` (7 equations per clamp, batched). n is the normal force the arm delivers at
that pressure; the pad point there is :math:`P^0`.

**Load** (the support lets go; monotone loading, so the final state is the holonomic one).
An outer Newton iteration linearises the arms exactly (:func:`.system.linearise`, one
complex-step evaluation of all arms) and solves the linearised problem exactly: Coulomb at
every pad by its return map (:mod:`.coulomb`), the part's displacement step by a 6 x 6 Newton
iteration on equilibrium with the consistent tangent and a backtracking line search on
:math:`\lVert \sum_i B_i^T f_i - w \rVert`. Stick/slip is decided inside, so the outer
iteration converges like Newton's (3 to 5 steps). A swing that passes an end of its travel
stops there (:mod:`.system`); at the equilibrium a stop that pulls lets go again, and a pad at
its stop that would pull the part lifts off. When the pads cannot balance the load, the swing
the unbalance would first bring to a stop is tried at that stop (a force source pushing the
part until its own stop holds it). A part that cannot be held shows as an inner iteration
that cannot reduce the unbalanced wrench, or a displacement growing without bound.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, replace

import numpy as np

from ..arm.compliance import ArmTangent, arm_tangent, balance_jacobian, closure_gradient
from .coulomb import PadLaw, return_map
from .system import (
    LIFTED,
    OFF,
    ArmLaw,
    Array,
    BoolArray,
    ForwardFixture,
    ForwardState,
    IntArray,
    linearise,
    wrench_scaled,
)

MAX_OUTER = 30
MAX_INNER = 12
MIN_ALPHA = 1.0 / 8  # a Newton step cut more than this: the slip set is off, shorten the load step
MIN_STEP = 1.0 / 256
CAREFUL_MIN_STEP = 1.0 / 8192
TOUCH_ITER = 30
ARMIJO = 1e-4
MAX_SWITCHES = 16  # changes of the swings' stop set within one load step
STOP_SLACK = 1e-9  # [rad] past a bound before a swing stops there


@dataclass(frozen=True)
class NewtonOutcome:
    """How the solve ended.

    Attributes:
        state: The last iterate (the equilibrium when converged).
        residual_N: Its largest scaled residual [N].
        iterations: Outer Newton steps.
        inner_iterations: Steps of the part's displacement over all outer steps.
        converged: An equilibrium was found.
        slipping: Pads on their friction cone, (M,).
        swing_path: v at the last iterate, (M, 3) [m/rad].
        message: What happened.
        law: The arms linearised at the last iterate (None if none was).
        stops_at_failure: The swings' stop set (M,) of the load step that failed last (None
            when none failed).
        stops_seen: Swings that reached a stop on the way (M,), whether they stayed or not.
        reached: Share of the loading path (the support's release, or the way to the new
            load) the equilibrium reached [-] (1 when converged).
    """

    state: ForwardState
    residual_N: float
    iterations: int
    inner_iterations: int
    converged: bool
    slipping: BoolArray
    swing_path: Array
    message: str
    law: ArmLaw | None = None
    stops_at_failure: IntArray | None = None
    reached: float = 1.0
    stops_seen: BoolArray | None = None


Touch = tuple[Array, Array, Array, Array, bool]
_StepResult = tuple[ForwardState, ArmLaw, int, int, BoolArray, str]
_PadForces = tuple[Array, Array, BoolArray, Array, bool]
_Newton6 = tuple[Array, Array, Array, BoolArray, int, bool]


def touch_jacobian(fx: ForwardFixture, t: ArmTangent) -> Array:
    """The touch equations' Jacobian in (q, f), (M, 7, 7), at the arms' tangent ``t``: rows
    closure (scaled by the stiffness scale), the three spring balances (over the lengths), the
    force source (over the lever L_1) and T^T f = 0."""
    rows, k, lengths, L1 = fx.rows, fx.stiffness_scale, fx.lengths, fx.rows.lever_m
    jac = np.zeros((fx.count, 7, 7))
    balance, jt = balance_jacobian(rows, t), np.swapaxes(t.jac, 1, 2)
    jac[:, 0, :4] = k[:, None] * closure_gradient(rows, t)
    jac[:, 1:4, :4] = balance[:, 1:] / lengths[:, :, None]
    jac[:, 1:4, 4:] = jt[:, 1:] / lengths[:, :, None]
    jac[:, 4, :4] = balance[:, 0] / L1[:, None]
    jac[:, 4, 4:] = jt[:, 0] / L1[:, None]
    jac[:, 5:7, 4:] = np.swapaxes(fx.tangents, 1, 2)
    return jac


def touch(fx: ForwardFixture, tol_N: float) -> Touch:
    """Touch state: pose (M, 4), force (M, 3) [N] = n z, normal force n (M,) [N], the pad point
    (M, 3) [m], converged."""
    rows, m = fx.rows, fx.count
    k, lengths, L1 = fx.stiffness_scale, fx.lengths, rows.lever_m
    q = np.zeros((m, 4))
    n = fx.torque_Nm / L1
    f = n[:, None] * fx.normals
    done = False
    pad = np.zeros((m, 3))
    for _ in range(TOUCH_ITER):
        t = arm_tangent(rows, q, f, fx.gravity_mps2)
        pad = t.pad
        res = np.empty((m, 7))
        res[:, 0] = k * (np.linalg.norm(t.pad[:, 1:], axis=1) - rows.contact_radius_m)
        res[:, 1:4] = (rows.stiffness * q[:, 1:] - rows.preload + t.tau[:, 1:]) / lengths
        res[:, 4] = (t.tau[:, 0] - fx.torque_Nm) / L1
        res[:, 5:7] = np.einsum("mkj,mk->mj", fx.tangents, f)
        if np.abs(res).max() < tol_N:
            done = True
            break
        step = np.linalg.solve(touch_jacobian(fx, t), -res[:, :, None])[..., 0]
        q, f = q + step[:, :4], f + step[:, 4:]
    return q, f, np.einsum("mk,mk->m", fx.normals, f), pad, done


@dataclass(frozen=True)
class _Step:
    """One linearisation as the part's step sees it: f_b = base + NB dd."""

    base: Array  # s.f + Delta f_0, (M, 3) [N]
    NB: Array  # N B, (M, 3, 6)
    pads: PadLaw
    sigma: Array  # slip at the iterate, (M, 2)
    sigma_r: Array  # slip at the end of the last load step, (M, 2)

    @classmethod
    def build(cls, fx: ForwardFixture, s: ForwardState, law: ArmLaw, sigma_r: Array) -> _Step:
        gain = -law.force_gain @ fx.tangents  # L = -N T, (M, 3, 2)
        return cls(s.f + law.force_step, law.force_gain @ fx.B,
                   PadLaw.build(gain, fx.tangents, fx.normals), s.sigma, sigma_r)


def _forces(fx: ForwardFixture, step: _Step, dd: Array) -> _PadForces:
    """Pad forces after the part moves by dd, slips from the return map; tangent d f / d dd."""
    f_b = step.base + np.einsum("mkj,j->mk", step.NB, dd)
    sigma, f, slip, d_sigma, ok = return_map(f_b, step.pads, fx.mu, step.sigma, step.sigma_r)
    tangent = step.NB + np.einsum("mka,mal->mkl", step.pads.gain @ d_sigma, step.NB)
    return sigma, f, slip, tangent, bool(ok.all())


def _unbalance(fx: ForwardFixture, f: Array) -> Array:
    out: Array = np.einsum("mjk,mk->j", fx.B_scaled_T, f) - wrench_scaled(fx)
    return out


def _newton_6(fx: ForwardFixture, step_law: _Step, dd: Array, offset: Array,
              tol_N: float) -> _Newton6:
    """Newton on sum B^T f(dd) - w - offset = 0 from dd: (dd, sigma, f, slip, steps, ok)."""
    sigma, f, slip, tangent, ok = _forces(fx, step_law, dd)
    r = _unbalance(fx, f) - offset
    merit = float(r @ r)
    for it in range(MAX_INNER):
        if np.abs(r).max() < tol_N and ok:
            return dd, sigma, f, slip, it, True
        jac = np.einsum("mjk,mkl->jl", fx.B_scaled_T, tangent)
        if not np.isfinite(jac).all():
            return dd, sigma, f, slip, it, False
        # least squares: a neutral mode (a slipping pad free along its slip, e.g. a rotation
        # about the line through the only two sticking pads) leaves a family of equilibria;
        # the minimum-norm step picks the one nearest the iterate
        step = -np.linalg.lstsq(jac, r, rcond=1e-12)[0]
        alpha = 1.0
        while alpha >= MIN_ALPHA:
            trial = dd + alpha * step
            t_sigma, t_f, t_slip, t_tangent, t_ok = _forces(fx, step_law, trial)
            t_r = _unbalance(fx, t_f) - offset
            t_merit = float(t_r @ t_r)
            if np.isfinite(t_merit) and t_merit <= (1 - 2 * ARMIJO * alpha) * merit:
                break
            alpha *= 0.5
        else:
            return dd, sigma, f, slip, it, False
        dd, sigma, f, slip, tangent, ok, r, merit = (trial, t_sigma, t_f, t_slip, t_tangent,
                                                     t_ok, t_r, t_merit)
    return dd, sigma, f, slip, MAX_INNER, False


def _part_step(fx: ForwardFixture, s: ForwardState, law: ArmLaw, sigma_r: Array, tol_N: float,
               min_step: float = MIN_STEP) -> _Newton6:
    """Solve the linearised problem for the part's displacement step dd (6,).

    A homotopy on the unbalance: lambda from 0 (dd = 0 solves it) to 1 in steps that halve
    when Newton fails and double when it succeeds, so the stick/slip set changes gradually.

    Returns (dd, sigma, f, slip, steps, ok).
    """
    return _homotopy(fx, _Step.build(fx, s, law, sigma_r), tol_N, min_step)


def _homotopy(fx: ForwardFixture, step_law: _Step, tol_N: float, min_step: float) -> _Newton6:
    """Newton on sum B^T f(dd) = w through a homotopy on the unbalance at dd = 0."""
    dd: Array = np.zeros(6)
    sigma, f, slip, _, _ = _forces(fx, step_law, dd)
    start = _unbalance(fx, f)
    lam, step, total = 0.0, 1.0, 0
    while lam < 1.0:
        step = min(step, 1.0 - lam)
        out = _newton_6(fx, step_law, dd, (1.0 - lam - step) * start, tol_N)
        total += out[4]
        if out[5]:
            dd, sigma, f, slip = out[:4]
            lam += step
            step *= 2.0
        elif step > min_step:
            step *= 0.5
        else:
            return dd, sigma, f, slip, total, False
    return dd, sigma, f, slip, total, True


def _stop_changes(fx: ForwardFixture, s: ForwardState, law: ArmLaw, converged: bool,
                  tol_Nm: Array, tol_N: float) -> IntArray | None:
    """The swings' new stop set, or None when it stays: a free swing past a bound of its travel
    stops there; at an equilibrium (``converged``), a stop that would pull the swing (its
    torque of the wrong sign, beyond ``tol_Nm`` (M,) [N m]) lets go, a pad at its closing stop
    that would pull the part (normal force below -``tol_N``) lifts off, and a lifted pad whose
    free swing could follow the part within its travel again touches as a force source; a free
    pad that would pull lets go of the part (``OFF``) until its cylinder presses it back."""
    rows, stop = fx.rows, s.stops()
    swing = law.pose[:, 0]
    new = stop.copy()
    free = stop == 0
    new[free & (swing > rows.upper[:, 0] + STOP_SLACK)] = 1
    new[free & (swing < rows.lower[:, 0] - STOP_SLACK)] = -1
    if converged:
        taken = fx.torque_Nm - law.swing_torque_Nm  # what the stop takes [N m]
        normal = np.einsum("mk,mk->m", fx.normals, s.f)
        new[(stop == 1) & (taken < -tol_Nm)] = 0
        new[(stop == -1) & (taken > tol_Nm)] = 0
        new[(stop == 1) & (normal < -tol_N)] = LIFTED
        new[(stop == LIFTED) & (swing < rows.upper[:, 0] - STOP_SLACK)] = 0
        new[(stop == 0) & (normal < -tol_N)] = OFF
        new[(stop == OFF) & (taken > tol_Nm)] = 0  # the cylinder presses the pad back
    return None if np.array_equal(new, stop) else new


def _stop_ahead(fx: ForwardFixture, s: ForwardState, law: ArmLaw,
                max_displacement_m: float, skip: BoolArray | None = None) -> IntArray | None:
    """When the pads cannot balance the load: the stop set with the first swing the part's
    motion would bring to a bound, or None. The part is taken to move along the unbalanced
    wrench r (translation r_f, rotation r_m / length); each free swing turns by
    z^T B_i dd / z^T v_i per unit of that motion; the one with the least travel left to its
    bound, within ``max_displacement_m`` of motion, stops there (``skip`` (M,): swings whose
    stop did not help before)."""
    r = law.part
    direction = np.concatenate([r[:3], r[3:] / fx.length_m])
    size = float(np.linalg.norm(direction[:3]) + fx.length_m * np.linalg.norm(direction[3:]))
    if size == 0 or not np.isfinite(size):
        return None
    direction = direction / size  # per metre of the part's motion
    z, rows, stop = fx.normals, fx.rows, s.stops()
    zv = np.einsum("mk,mk->m", z, law.swing_path)
    rate = np.einsum("mk,mkj,j->m", z, fx.B, direction) / zv  # [rad per m of motion]
    swing = law.pose[:, 0]
    left = np.where(rate > 0, rows.upper[:, 0] - swing, rows.lower[:, 0] - swing)
    with np.errstate(divide="ignore", invalid="ignore"):
        distance = np.where((stop == 0) & (rate != 0), left / rate, np.inf)
    if skip is not None:
        distance[skip] = np.inf
    distance[distance < 0] = np.inf
    first = int(np.argmin(distance))
    if not distance[first] <= max_displacement_m:
        return None
    new = stop.copy()
    new[first] = 1 if rate[first] > 0 else -1
    return new


def _load_step(fx: ForwardFixture, start: ForwardState, tol_N: float,
               max_displacement_m: float, min_step: float,
               seen: BoolArray | None = None, futile: BoolArray | None = None) -> _StepResult:
    """Newton on one load step from the equilibrium ``start``: (outcome fields) or a failure.

    The swings' stop set changes inside (:func:`_stop_changes`), at most ``MAX_SWITCHES`` times;
    ``seen`` (M,) gains every swing that reached a stop on the way, ``futile`` (M,) every
    swing whose stop ahead (:func:`_stop_ahead`) did not help (both updated in place).
    """
    s, inner, sigma_r = start, 0, start.sigma
    law = linearise(fx, s)
    slip = np.zeros(fx.count, dtype=bool)
    tol_Nm = tol_N * fx.rows.lever_m
    switches = 0
    before: tuple[ForwardState, ArmLaw] | None = None  # the iterate before a stop ahead
    for it in range(MAX_OUTER):
        if law.error_N < tol_N:
            change = (_stop_changes(fx, s, law, True, tol_Nm, tol_N)
                      if switches < MAX_SWITCHES else None)
            if change is None:
                return s, law, it, inner, slip, ""
            s, switches = replace(s, stop=change), switches + 1
            law = linearise(fx, s)
            continue
        dd, sigma, f, slip, steps, ok = _part_step(fx, s, law, sigma_r, tol_N, min_step)
        inner += steps
        if not ok:
            if before is not None:  # the stop ahead did not help: it is not what is missing
                if futile is not None:
                    futile |= (s.stops() != 0) & (before[0].stops() == 0)
                s, law = before
            else:
                ahead = (_stop_ahead(fx, s, law, max_displacement_m, futile)
                         if switches < MAX_SWITCHES else None)
                if ahead is not None:  # the unbalance drives the part until a swing stops it
                    before = (s, law)
                    s, switches = replace(s, stop=ahead), switches + 1
                    law = linearise(fx, s)
                    continue
            return s, law, it, inner, slip, ("no equilibrium: the pads cannot balance the load "
                                             "(the part slides)")
        move = np.einsum("mkj,j->mk", fx.B, dd) - np.einsum("mka,ma->mk", fx.tangents,
                                                             sigma - s.sigma)
        q = s.q + law.pose_step + np.einsum("mkj,mj->mk", law.pose_gain, move)
        s = ForwardState(q, f, sigma, s.d + dd, s.stop)
        law = linearise(fx, s)
        change = (_stop_changes(fx, s, law, False, tol_Nm, tol_N)
                  if switches < MAX_SWITCHES else None)
        if change is not None:  # a swing passed its stop: it stops there, Newton goes on
            if seen is not None:
                seen |= change != 0
            s, switches = replace(s, stop=change), switches + 1
            law = linearise(fx, s)
            continue
        moved = max(np.abs(s.d[:3]).max(), fx.length_m * np.abs(s.d[3:]).max())
        if moved > max_displacement_m:
            return s, law, it + 1, inner, slip, (f"no equilibrium near the clamped pose: the "
                                                 f"part moved {1e3 * moved:.1f} mm")
    return s, law, MAX_OUTER, inner, slip, (f"no convergence in {MAX_OUTER} Newton steps "
                                            f"(residual {law.error_N:.3g} N)")


def solve(fx: ForwardFixture, start: ForwardState, tol_N: float,
          max_displacement_m: float = 0.05, careful: bool = False) -> NewtonOutcome:
    r"""The support lets go: the clamps' load goes from the touch wrench to w, in load steps.

    The wrench the clamps exert follows :math:`w(\lambda) = W^0 + \lambda (w - W^0)`,
    :math:`W^0 = \sum_i B_i^T f^0_i` (what the support held at the touch), from lambda = 0
    (``start``, the touch state, solves it) to 1. The first try is one step (monotone loading:
    the holonomic state); a step that fails is halved, so a pad may stop slipping part way
    (friction acts on each step's slip increment). ``careful`` allows steps down to 1/8192
    (a load at the edge of what the pads hold), else 1/256. A step that fails at the
    smallest size means the part slides: not held.
    """
    target = np.asarray(fx.wrench_N, dtype=float)
    start_wrench = np.einsum("mkj,mk->j", fx.B, start.f)
    min_step = CAREFUL_MIN_STEP if careful else MIN_STEP
    law = linearise(fx, start)

    def at(lam: float) -> ForwardFixture:
        return replace(fx, wrench_N=start_wrench + lam * (target - start_wrench))

    s, last, slip, lam, outer, inner, why, failed, seen = _steps(
        at, start, law, fx.count, tol_N, max_displacement_m, min_step)
    law = last if last is not None else law
    if why:
        return NewtonOutcome(s, law.error_N, outer, inner, False, slip, law.swing_path,
                             f"{why}, beyond {100 * lam:.1f} % of the support's release", law,
                             failed, lam, seen)
    slipping = np.linalg.norm(s.sigma, axis=1) > 0
    return NewtonOutcome(s, law.error_N, outer, inner, True, slipping, law.swing_path,
                         f"equilibrium after {outer} Newton steps", law, None, 1.0, seen)


_Continuation = tuple[ForwardState, ArmLaw | None, BoolArray, float, int, int, str,
                      IntArray | None, BoolArray]


def _steps(fixture_at: Callable[[float], ForwardFixture], start: ForwardState,
           law: ArmLaw | None, count: int, tol_N: float, max_displacement_m: float,
           min_step: float) -> _Continuation:
    """Continuation in lambda from 0 (``start``, linearised as ``law``, None if not yet) to 1
    on the fixtures ``fixture_at(lambda)``: a step that succeeds doubles the next, one that
    fails is halved, down to ``min_step``. Returns (state, law, slipping, lambda reached,
    outer, inner Newton steps, why it stopped short or "", the stop set of the last failed
    step or None)."""
    s, lam, step, outer, inner = start, 0.0, 1.0, 0, 0
    slip: BoolArray = np.zeros(count, dtype=bool)
    why = ""
    failed: IntArray | None = None
    seen, futile = np.zeros(count, dtype=bool), np.zeros(count, dtype=bool)
    while lam < 1.0:
        step = min(step, 1.0 - lam)
        new, new_law, its, ins, new_slip, why = _load_step(
            fixture_at(lam + step), s, tol_N, max_displacement_m, min_step, seen, futile)
        outer, inner = outer + its, inner + ins
        if not why:
            s, law, slip, lam = new, new_law, new_slip, lam + step
            step *= 2.0
            continue
        failed = new.stops()
        if step > min_step:
            step *= 0.5
        else:
            break
    return s, law, slip, lam, outer, inner, (why if lam < 1.0 else ""), failed, seen


def _blend(fx_from: ForwardFixture, fx_to: ForwardFixture, lam: float) -> ForwardFixture:
    return replace(fx_to, torque_Nm=(1 - lam) * fx_from.torque_Nm + lam * fx_to.torque_Nm,
                   gravity_mps2=(1 - lam) * fx_from.gravity_mps2 + lam * fx_to.gravity_mps2,
                   wrench_N=(1 - lam) * fx_from.wrench_N + lam * fx_to.wrench_N)


def follow(fx_from: ForwardFixture, fx_to: ForwardFixture, start: ForwardState, tol_N: float,
           max_displacement_m: float = 0.05, min_step: float = MIN_STEP) -> NewtonOutcome:
    """From the equilibrium ``start`` of ``fx_from`` to that of ``fx_to`` (same fixture, other
    swing torques, arm gravity and load): one load step, halved on failure like :func:`solve`,
    Coulomb acting on each step's slip increment."""

    def at(lam: float) -> ForwardFixture:
        return _blend(fx_from, fx_to, lam)

    s, law, slip, lam, outer, inner, why, failed, seen = _steps(
        at, start, None, fx_to.count, tol_N, max_displacement_m, min_step)
    if why or law is None:
        v = law.swing_path if law is not None else np.zeros((fx_to.count, 3))
        return NewtonOutcome(s, np.inf, outer, inner, False, slip, v,
                             f"{why}, {100 * lam:.1f} % of the way to the new load", law,
                             failed, lam, seen)
    return NewtonOutcome(s, law.error_N, outer, inner, True, slip, law.swing_path,
                         f"equilibrium after {outer} Newton steps", law, None, 1.0, seen)
