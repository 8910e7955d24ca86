r"""What the set pressures can hold: limit analysis as cone programs (clarabel).

Compliance aside, a force state is *statically admissible* for a share :math:`\lambda` of the
load when it balances :math:`\lambda w`, keeps every force in its friction cone and gives
every swing the torque its pressure sets. The swing torque is linearised at the current
forces :math:`f^c` (the inverse twin's pose, :mod:`twin.arm.compliance`):
:math:`\tau_1(f) \approx \tau_1(f^c) + a^T (f - f^c)`. With :math:`\tau_i` the torque of
pressure :math:`p_i`, the shares the pressures can hold form an interval (a convex set's
projection):

- :math:`\lambda_\max = \max \lambda` s.t. :math:`\sum_i B_i^T f_i = \lambda w`,
  :math:`\tau_1(f_i) = \tau_i`, :math:`\lVert T_i^T f_i \rVert \le \mu z_i^T f_i`: above it
  the load wins (**under-pressure**);
- :math:`\lambda_\min = \min \lambda`, the same constraints: below it the pressures push the
  part out (**over-pressure**; the swings' circumferential push grows with the pressure).

The load itself (share 1) is balanced by some admissible state exactly when
:math:`\lambda_\min \le 1 \le \lambda_\max`. The dual of the side that fails is its
**collapse mode**: the equilibrium multiplier is the part's virtual velocity (along the load
under pressure, along the clamps' net push over pressure), the cone multipliers the pads'
slip rates (non-zero: the pad slides).

**Normalisation.** Forces are in units of a force scale F (the load or the swings' pressing
force, at least 1 N) and the share's unknown is :math:`\xi = \lambda \lVert w \rVert / F`,
boxed to :math:`|\xi| \le` ``BOX``: every program is bounded and its numbers are near one at
any load magnitude. A bound reached means unbounded on that side (an infinite share); a load
below ``ZERO_LOAD`` x F is no load: the question is then whether a self-equilibrated
admissible state exists (any share, or none).

Also: the **pressure scale** range (the factors s on every pressure for which share
:math:`\lambda_0` is admissible, :math:`\tau_1(f_i) = s \tau_i`) and the least **common
pressure** p (every clamp at the same p). Each program is re-linearised at its own solution
(twice), so the torques hold to the arms' nonlinearity. These are static statements; with
Coulomb's non-associated friction the forward solve (:mod:`.newton`) decides what is reached.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Literal

import numpy as np
import scipy.sparse as sp

from ..arm.compliance import pad_compliance
from .system import Array, ForwardFixture, wrench_scaled

RELINEARISE = 2
BOX = 1e4
"""Bound on the normalised unknown (share, scale): reaching it means unbounded."""
ZERO_LOAD = 1e-12
"""A load below this x the force scale is no load."""
TOLERANCE = 1e-10
"""clarabel's feasibility and gap tolerances."""
SOLVED = ("Solved", "AlmostSolved")
INFEASIBLE = ("PrimalInfeasible", "AlmostPrimalInfeasible")

Kind = Literal["max-share", "min-share", "at-share", "min-scale", "max-scale", "common"]


@dataclass(frozen=True)
class LimitState:
    """A solved limit program.

    Attributes:
        value: lambda, s or p [-, -, Pa] at the optimum; +-inf when unbounded on that side;
            None when the program is infeasible or undecided.
        forces_N: The force state at the limit, (N, 3) [N], or None.
        velocity: The part's collapse velocity (translation [m], rotation [rad]), (6,), or None.
        slip_rates: Each pad's slip rate (tangential, contact axes), (N, 2), or None.
        status: clarabel's status ("Solved", "PrimalInfeasible", ...).
    """

    value: float | None
    forces_N: Array | None
    velocity: Array | None
    slip_rates: Array | None
    status: str

    @property
    def feasible(self) -> bool:
        return self.status in SOLVED


@dataclass(frozen=True)
class Interval:
    """The load shares the pressures can hold: [lambda_min, lambda_max].

    Attributes:
        low, high: The two limit programs (``value`` lambda_min, lambda_max; -inf / +inf when
            unbounded; None when no share is admissible).
        zero_load: The load was below ZERO_LOAD x the force scale (the interval is everything
            or nothing).
    """

    low: LimitState
    high: LimitState
    zero_load: bool = False

    @property
    def lambda_min(self) -> float | None:
        return self.low.value

    @property
    def lambda_max(self) -> float | None:
        return self.high.value

    @property
    def empty(self) -> bool:
        """No share of the load is statically admissible at these pressures."""
        return self.lambda_min is None or self.lambda_max is None


def force_scale(fx: ForwardFixture, f: Array | None = None) -> float:
    """F: the load, the swings' pressing force or the forces ``f``, at least 1 N."""
    pressing = float(np.abs(fx.torque_Nm / fx.rows.lever_m).sum())
    forces = 0.0 if f is None else float(np.abs(f).max(initial=0.0))
    return max(float(np.linalg.norm(wrench_scaled(fx))), pressing, forces, 1.0)


def _clarabel(P: Any, q: Array, A: Any, b: Array, cones: list[Any]) -> Any:
    """clarabel on min q^T x s.t. b - A x in cones; a retry with more iterations."""
    import clarabel

    out = None
    for iterations in (200, 2000):
        settings = clarabel.DefaultSettings()
        settings.verbose = False
        settings.max_iter = iterations
        settings.tol_feas = settings.tol_gap_abs = settings.tol_gap_rel = TOLERANCE
        out = clarabel.DefaultSolver(P, q, A, b, cones, settings).solve()
        if str(out.status) in SOLVED + INFEASIBLE:
            break
    return out


def _program(fx: ForwardFixture, a: Array, offset: Array, torque: Array, kind: Kind,
             scale_N: float, share: float) -> tuple[Any, Array, Any, Array, list[Any]]:
    """The cone program's data; variables [f / F (3N), xi] (module doc), built sparse.

    ``torque`` (N,) [N m]: the set torques (share programs) or those of scale 1 (scale and
    common programs); ``share``: the load share held by the scale, common and ``at-share``
    programs (``at-share``: is that share admissible at the set torques; xi unused).
    """
    import clarabel

    n = fx.count
    nv = 3 * n + 1
    w = wrench_scaled(fx)
    size = float(np.linalg.norm(w))
    L1 = fx.rows.lever_m
    rows, cols, vals = [], [], []
    # equilibrium (6 rows): sum_i B_i^T phi_i - c xi = b
    blocks = np.arange(3 * n).reshape(n, 3)
    rows.append(np.repeat(np.arange(6), 3 * n))
    cols.append(np.tile(blocks.ravel(), 6))
    vals.append(np.transpose(fx.B_scaled_T, (1, 0, 2)).reshape(6, 3 * n).ravel())
    b_eq = np.zeros(6)
    if kind in ("max-share", "min-share"):
        rows.append(np.arange(6))
        cols.append(np.full(6, nv - 1))
        vals.append(-w / size)
    else:
        b_eq = share * w / scale_N
    # torque (N rows): a_i . phi_i / L1 - c_i xi = b_i (every swing a force source)
    fixed_torque = kind in ("max-share", "min-share", "at-share")
    rows.append(np.repeat(6 + np.arange(n), 3))
    cols.append(blocks.ravel())
    vals.append((a / L1[:, None]).ravel())
    if fixed_torque:
        b_src = (torque - offset) / (scale_N * L1)
    else:
        rows.append(6 + np.arange(n))
        cols.append(np.full(n, nv - 1))
        vals.append(-torque / (scale_N * L1))
        b_src = -offset / (scale_N * L1)
    # box on xi (2 rows): xi <= high, -xi <= -low
    low = -BOX if fixed_torque else 0.0
    rows.append(6 + n + np.arange(2))
    cols.append(np.full(2, nv - 1))
    vals.append(np.array([1.0, -1.0]))
    # cones (3 rows each): s = (mu z . phi, T^T phi)
    base = 6 + n + 2
    cone = np.concatenate([-fx.mu * fx.normals[:, None, :],
                           -np.swapaxes(fx.tangents, 1, 2)], axis=1)  # (N, 3, 3)
    rows.append(np.repeat(base + np.arange(3 * n), 3))
    cols.append(np.repeat(blocks, 3, axis=0).ravel())
    vals.append(cone.ravel())
    A = sp.csc_matrix((np.concatenate(vals), (np.concatenate(rows), np.concatenate(cols))),
                      shape=(base + 3 * n, nv))
    b = np.concatenate([b_eq, b_src, [BOX, -low], np.zeros(3 * n)])
    q = np.zeros(nv)
    q[-1] = {"max-share": -1.0, "max-scale": -1.0, "at-share": 0.0}.get(kind, 1.0)
    cones = ([clarabel.ZeroConeT(6 + n), clarabel.NonnegativeConeT(2)]
             + [clarabel.SecondOrderConeT(3)] * n)
    return sp.csc_matrix((nv, nv)), q, A, b, cones


def _solve(fx: ForwardFixture, arms: Any, gravity: Array, torque: Array, f_start: Array,
           kind: Kind, share: float = 1.0) -> LimitState:
    f = np.asarray(f_start, dtype=float)
    scale_N = force_scale(fx, f)
    x_ref = 1e5 if kind == "common" else 1.0  # the unknown's size: a pressure [Pa], or ~1
    size = float(np.linalg.norm(wrench_scaled(fx)))
    out = None
    for _ in range(RELINEARISE + 1):
        pc = pad_compliance(arms, f, gravity)
        a = pc.torque_gradient_m
        offset = pc.actuator_torque_Nm - np.einsum("mk,mk->m", a, f)
        P, q, A, b, cones = _program(fx, a, offset, torque * x_ref, kind, scale_N, share)
        out = _clarabel(P, q, A, b, cones)
        if str(out.status) not in SOLVED:
            status = str(out.status)
            return LimitState(None, None, None, None,
                              status if status in INFEASIBLE else f"undecided ({status})")
        f = scale_N * np.asarray(out.x[:-1]).reshape(fx.count, 3)
        if abs(float(out.x[-1])) >= BOX * (1 - 1e-6):
            break  # unbounded on this side: no pose to re-linearise at
    assert out is not None
    y = np.asarray(out.z)
    n = fx.count
    velocity = y[:6].copy()
    velocity[3:] /= fx.length_m
    rates = y[6 + n + 2:].reshape(n, 3)[:, 1:].copy()
    xi = float(out.x[-1])
    value: float
    if kind == "at-share":
        value = share
    elif abs(xi) >= BOX * (1 - 1e-6):
        value = float(np.sign(xi)) * np.inf
    elif kind in ("max-share", "min-share"):
        value = xi * scale_N / size
    else:
        value = xi * x_ref
    if kind in ("max-share", "min-share") and size > 0:
        # the load does positive work on the under-pressure mode (the part goes along -w), the
        # clamps' push on the over-pressure one (along +w)
        work = float(velocity[:3] @ fx.wrench_N[:3] + velocity[3:] @ fx.wrench_N[3:])
        if (work > 0) == (kind == "max-share"):
            velocity, rates = -velocity, -rates
    return LimitState(value, f, velocity, rates, str(out.status))


def admissible_interval(fx: ForwardFixture, arms: Any, gravity: Array, torque: Array,
                        f_start: Array) -> Interval:
    """[lambda_min, lambda_max] of the torques (N,) [N m], linearised first at ``f_start``,
    every swing a force source (its end stop aside)."""
    size = float(np.linalg.norm(wrench_scaled(fx)))
    if size <= ZERO_LOAD * force_scale(fx, f_start):
        state = _solve(fx, arms, gravity, torque, f_start, "at-share", 0.0)
        if not state.feasible:
            return Interval(state, state, zero_load=True)
        low = LimitState(-np.inf, state.forces_N, None, None, state.status)
        high = LimitState(np.inf, state.forces_N, None, None, state.status)
        return Interval(low, high, zero_load=True)
    return Interval(_solve(fx, arms, gravity, torque, f_start, "min-share"),
                    _solve(fx, arms, gravity, torque, f_start, "max-share"))


def load_factor(fx: ForwardFixture, arms: Any, gravity: Array, torque: Array,
                f_start: Array) -> LimitState:
    """lambda_max: the largest share of the load the pressures (torques (N,) [N m]) hold."""
    return _solve(fx, arms, gravity, torque, f_start, "max-share")


def least_share(fx: ForwardFixture, arms: Any, gravity: Array, torque: Array,
                f_start: Array) -> LimitState:
    """lambda_min: the least share of the load the pressures balance."""
    return _solve(fx, arms, gravity, torque, f_start, "min-share")


def at_share(fx: ForwardFixture, arms: Any, gravity: Array, torque: Array, f_start: Array,
             share: float = 1.0) -> LimitState:
    """A statically admissible state holding ``share`` of the load at the set torques (an
    interior point: clarabel's central path), or value None when there is none."""
    return _solve(fx, arms, gravity, torque, f_start, "at-share", share)


def pressure_scale(fx: ForwardFixture, arms: Any, gravity: Array, torque: Array,
                   f_start: Array, share: float = 1.0, largest: bool = False) -> LimitState:
    """The least (``largest``: the largest) factor s on every pressure with which ``share``
    of the load is statically admissible; value None when no factor is."""
    return _solve(fx, arms, gravity, torque, f_start, "max-scale" if largest else "min-scale",
                  share)


def scale_range(fx: ForwardFixture, arms: Any, gravity: Array, torque: Array, f_start: Array,
                margin: float) -> tuple[float, float] | None:
    """The factors s on every pressure that put the load inside its admissible interval with
    ``margin`` to spare on both sides (shares 1 + margin and 1 - margin admissible at s):
    (least, largest), or None when no factor does."""
    bounds = []
    for share in (1.0 + margin, 1.0 - margin):
        lo = pressure_scale(fx, arms, gravity, torque, f_start, share)
        hi = pressure_scale(fx, arms, gravity, torque, f_start, share, largest=True)
        if lo.value is None or hi.value is None:
            return None
        bounds.append((lo.value, hi.value))
    least, largest = max(b[0] for b in bounds), min(b[1] for b in bounds)
    return (least, largest) if least <= largest else None


def common_pressure(fx: ForwardFixture, arms: Any, gravity: Array, torque_per_Pa: Array,
                    f_start: Array) -> LimitState:
    """p* [Pa]: the least pressure, the same at every clamp, that holds the full load.

    ``torque_per_Pa`` (N,) [N m/Pa] is each swing's torque per pascal (eta A r_c).
    """
    return _solve(fx, arms, gravity, torque_per_Pa, f_start, "common")
