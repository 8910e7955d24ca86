r"""The forward twin with every pad sticking, for many loads at once (the nonlinear model).

The forward statics of :mod:`twin.forward` at set pressures: the clamps close on the supported
part (the touch state, :func:`twin.forward.newton.touch`: pad point :math:`P^0`), then the load
comes on. While every pad sticks (no slip, :math:`\sigma = 0`) the state is the solution of
the smooth system of :mod:`twin.forward.system` (closure, springs, force source,
compatibility per arm; :math:`\sum_i B_i^T f_i = w` for the part), whatever the loading path:
the one-step (holonomic) state the forward solve finds, when it finds every pad inside its
cone. Here it is solved for C cases (loads, gravities, pressures, geometries) of N clamps at
once: the arms are stacked case by case, M = C N rows of one
:class:`~twin.forward.system.ForwardFixture`, and Newton runs on each case's 6 x 6 part
system. A case stops as soon as it has converged, so its iterates do not depend on the
others (the same answer in any batch).

The part's displacement :math:`d_c` of case c enters each arm's compatibility rows only as
:math:`P^0_i + B_i d_c`, so the arms are linearised (:func:`twin.forward.system.linearise`)
with that touch point and d = 0.

:func:`touch_sensitivity` adds what the touch does when a pressure changes:
:math:`\partial P^0_i / \partial \tau_i` from the touch equations' own Jacobian.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from ..arm.compliance import arm_tangent
from ..forward.newton import touch, touch_jacobian
from ..forward.system import ForwardFixture, ForwardState, linearise
from .states import StickStates

MAX_NEWTON = 30


@dataclass(frozen=True)
class Stacked:
    """C cases of N clamps as one fixture of M = C N arms (case-major: arm c N + i).

    Attributes:
        fixture: The loaded fixture (gravity and torques now; the touch point once known),
            M arms.
        touch_fixture: The T distinct touches (gravity and torques when the clamps closed),
            T N arms.
        touch_of_case: Each case's touch, (C,) int.
        wrench_N: Each case's load w, (C, 6) [N, N m].
        count: N, clamps per case.
    """

    fixture: ForwardFixture
    touch_fixture: ForwardFixture
    touch_of_case: np.ndarray
    wrench_N: np.ndarray
    count: int

    @property
    def cases(self) -> int:
        return len(self.wrench_N)

    def touch_arms(self) -> np.ndarray:
        """Each arm's row in the touch fixture, (M,)."""
        N = self.count
        return (self.touch_of_case[:, None] * N + np.arange(N)).ravel()


def take(fx: ForwardFixture, rows: np.ndarray, **changes) -> ForwardFixture:
    """The fixture of the arms ``rows`` (index array), with fields replaced by ``changes``."""
    wall = fx.part_compliance_m_per_N
    fields = {
        "rows": fx.rows.take(rows), "gravity_mps2": fx.gravity_mps2[rows],
        "torque_Nm": fx.torque_Nm[rows], "points_m": fx.points_m[rows],
        "normals": fx.normals[rows], "tangents": fx.tangents[rows], "mu": fx.mu,
        "wrench_N": fx.wrench_N, "length_m": fx.length_m,
        "touch_m": None if fx.touch_m is None else fx.touch_m[rows],
        "part_compliance_m_per_N": wall[rows] if np.ndim(wall) else wall}
    fields.update(changes)
    return ForwardFixture(**fields)


def scaled_wrench(w: np.ndarray, length_m: float) -> np.ndarray:
    """w (..., 6) with the moments over the reference length [N]."""
    out = np.array(w, dtype=float)
    out[..., 3:] /= length_m
    return out


def _case_sum(x: np.ndarray, cases: int, count: int) -> np.ndarray:
    """Sum over each case's clamps: (M, ...) -> (C, ...)."""
    return x.reshape((cases, count) + x.shape[1:]).sum(axis=1)


def touch_states(fx_touch: ForwardFixture, tol_N: float):
    """The touch state of every arm: (q (M, 4), f (M, 3) [N], P^0 (M, 3) [m], converged)."""
    q, f, _, pad, ok = touch(fx_touch, tol_N)
    return q, f, pad, np.broadcast_to(ok, (fx_touch.count,))


def stick_equilibria(st: Stacked, tol_N, start, max_iter: int = MAX_NEWTON) -> StickStates:
    """Newton on every case's sticking equilibrium from ``start``.

    Args:
        st: The stacked cases; ``st.fixture.touch_m`` must be set (:func:`touch_states`).
        tol_N: Residual tolerance [N], scalar or per case (C,).
        start: (q (M, 4), f (M, 3), d (C, 6)) to start from: the touch state and d = 0, or
            a nearby answer.
    """
    fx, C, N = st.fixture, st.cases, st.count
    tol = np.broadcast_to(np.asarray(tol_N, dtype=float), (C,))
    P0 = fx.touch_m
    q, f, d = (np.array(a, dtype=float) for a in start)
    ws = scaled_wrench(st.wrench_N, fx.length_m)
    converged = np.zeros(C, dtype=bool)
    residual = np.full(C, np.inf)
    iterations = np.zeros(C, dtype=int)
    active = np.arange(C)
    sub, shifted, arms = None, None, None
    for it in range(max_iter + 1):
        if sub is None or len(arms) != N * len(active):  # the active cases' fixture, once per set
            arms = (active[:, None] * N + np.arange(N)).ravel()
            B = fx.B[arms]
            shifted = np.empty((len(arms), 3))
            sub = take(fx, arms, touch_m=shifted)
        # P0 + B_i d_c in place: the fixture holds the array (d enters only through it)
        shifted[:] = P0[arms] + np.einsum("mkj,mj->mk", B, np.repeat(d[active], N, axis=0))
        state = ForwardState(q[arms], f[arms], np.zeros((len(arms), 2)), np.zeros(6))
        law = linearise(sub, state)
        na = len(active)
        arm_error = np.abs(law.residual).reshape(na, -1).max(axis=1)
        Bs_T = sub.B_scaled_T
        part = _case_sum(np.einsum("mjk,mk->mj", Bs_T, f[arms]), na, N) - ws[active]
        error = np.maximum(arm_error, np.abs(part).max(axis=1))
        error[~np.isfinite(error)] = np.inf
        done = error < tol[active]
        residual[active] = error
        iterations[active] = it
        converged[active[done]] = True
        keep = ~done & np.isfinite(error)
        if not keep.any() or it == max_iter:
            break
        # the remaining cases: one Newton step each (the arms' affine law, the part's 6 x 6)
        sel = np.repeat(keep, N)
        arms_k, act = arms[sel], active[keep]
        base = f[arms_k] + law.force_step[sel]
        NB = law.force_gain[sel] @ B[sel]
        S = _case_sum(np.einsum("mjk,mkl->mjl", Bs_T[sel], NB), len(act), N)
        r = _case_sum(np.einsum("mjk,mk->mj", Bs_T[sel], base), len(act), N) - ws[act]
        dd = -np.linalg.solve(S, r[..., None])[..., 0]
        e = np.einsum("mkj,mj->mk", B[sel], np.repeat(dd, N, axis=0))
        f[arms_k] = base + np.einsum("mkj,mj->mk", law.force_gain[sel], e)
        q[arms_k] = (q[arms_k] + law.pose_step[sel]
                     + np.einsum("mkj,mj->mk", law.pose_gain[sel], e))
        d[act] += dd
        active = act
    return StickStates(q, f, d, None, None, P0, converged, residual, iterations)


def solve_stacked(st: Stacked, tol_N, start=None, native: bool | None = None) -> StickStates:
    """Touch, then every case's sticking equilibrium.

    ``start``: (q, f, d) as for :func:`stick_equilibria` (default: each case's touch state and
    d = 0); the touch is solved afresh either way. A case whose touch did not converge is not
    converged. ``native``: in the compiled core (:mod:`.native`; it starts every case from its
    touch); None: when the core has it.
    """
    from . import native as core

    if not (native or (native is None and core.available())):
        return _solve_numpy(st, tol_N, start)
    out = core.solve(st, tol_N)
    if native or out.converged.all():
        return out
    # the compiled solve stalls near 1e-10 of the forces: the cases it left unconverged are
    # the numpy solve's (which reaches a tighter tolerance), rather than a false "not
    # converged"; the rest keep the compiled answer
    bad = np.flatnonzero(~out.converged)
    rows = (bad[:, None] * st.count + np.arange(st.count)).ravel()
    sub = Stacked(take(st.fixture, rows), st.touch_fixture, st.touch_of_case[bad],
                  st.wrench_N[bad], st.count)
    first = None if start is None else (start[0][rows], start[1][rows], start[2][bad])
    redo = _solve_numpy(sub, tol_N[bad] if np.ndim(tol_N) else tol_N, first)
    merged = {}
    for name, arm_wise in (("q", True), ("f", True), ("d", False), ("touch_q", True),
                           ("touch_f", True), ("touch_m", True), ("converged", False),
                           ("residual_N", False), ("iterations", False)):
        value = np.array(getattr(out, name))
        value[rows if arm_wise else bad] = getattr(redo, name)
        merged[name] = value
    return StickStates(**merged, gains=None)  # gains come from the model when not all are C's


def _solve_numpy(st: Stacked, tol_N, start=None) -> StickStates:
    """:func:`solve_stacked` in numpy: the touch, then :func:`stick_equilibria`."""
    tq, tf, pad, ok = touch_states(st.touch_fixture, float(np.min(tol_N)))
    arms = st.touch_arms()
    stacked = replace(st, fixture=st.fixture.with_touch(pad[arms]))
    first = (tq[arms], tf[arms], np.zeros((st.cases, 6))) if start is None else start
    out = stick_equilibria(stacked, tol_N, first)
    touched = _case_all(ok[arms], st.cases, st.count)
    return replace(out, touch_q=tq[arms], touch_f=tf[arms], converged=out.converged & touched)


def _case_all(x, cases, count):
    return np.asarray(x, dtype=bool).reshape(cases, count).all(axis=1)


def touch_sensitivity(fx_touch: ForwardFixture, q: np.ndarray, f: np.ndarray) -> np.ndarray:
    r"""d P^0 / d tau_act of each arm at its touch state (q, f), (M, 3) [m / (N m)].

    The touch equations (:func:`twin.forward.newton.touch`: closure, springs, force source,
    :math:`T^T f = 0`) differentiated at their solution: :math:`J\,[dq; df] =
    [0, 0, 0, 0, d\tau / L_1, 0, 0]^T`, :math:`dP^0 = (\partial P / \partial q)\, dq`.
    """
    rows, m, L1 = fx_touch.rows, fx_touch.count, fx_touch.rows.lever_m
    t = arm_tangent(rows, q, f, fx_touch.gravity_mps2)
    jac = touch_jacobian(fx_touch, t)
    rhs = np.zeros((m, 7))
    rhs[:, 4] = 1.0 / L1
    dx = np.linalg.solve(jac, rhs[..., None])[..., 0]
    return np.einsum("mkj,mj->mk", t.jac, dx[:, :4])
