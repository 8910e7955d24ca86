r"""Whether a load can be held, and by how much not: verdicts on the cone programs.

The solvers need a start with :math:`G f = w` and every :math:`P_i \succ 0`.

**Force closure.** A fixture that can squeeze the part, i.e. has an internal force
:math:`x_c` (:math:`G x_c = 0`) strictly inside every cone, holds *every* load:
:math:`G^+ w + \beta x_c` is strictly inside for large enough beta (the margin grows
like beta times x_c's). :func:`squeeze_force` (:mod:`twin.closure`, below the problem,
which caches it as ``problem.squeeze``) finds x_c, in closed form where it can, else by
the max-margin cone program at w = 0. With force closure the verdict is "feasible"
whatever the load's size; the real limit is then the arms' pressure.

**Without force closure** (clamps within a half circle, a cradle) the load decides.
:func:`max_margin` (:mod:`twin.closure`) maximises the smallest cone margin
:math:`\mu f_{iz} - \|t_i\|` per unit of total clamp force, in the homogeneous form
(variables f, tau, s):

.. math::

    \max s \quad \text{s.t.} \quad G f = \tau \hat w,\quad
    \sum_i f_{iz} / \sigma + \tau = 1,\quad 0 \le s \le \sigma \tau,\quad
    \|t_i\| \le \mu f_{iz} - s,

on the normalised load :math:`\hat w = w / \|w\|` (moments over the reference
length), so the verdict does not depend on the load's scale; f / tau, scaled back,
has margin s / tau. A strictly feasible force exists exactly when s > 0; sigma is a
reference force (5 % of the load per clamp), so the start asks for a margin of about
sigma, with the least total squeeze. The verdict is the start itself: it counts as
feasible when the start, corrected onto G f = w, is strictly inside every cone.

When no strictly feasible force exists, :func:`infeasibility` says by how much:
the part of the load that the clamps in their cones cannot balance, and the
smallest friction coefficient that would hold it.
"""

from __future__ import annotations

import numpy as np

from .closure import (
    _cone_triplets,
    _coo,
    _csc,
    _dense_block,
    closed_form_squeeze,
    internal_force,
    load_level,
    max_margin,
    solve_cone_program,
    squeeze_force,
)
from .errors import InfeasibleLoad
from .problem import ForceProblem

__all__ = [
    "closed_form_squeeze",
    "closest_wrench",
    "has_force_closure",
    "infeasibility",
    "internal_force",
    "load_level",
    "max_margin",
    "smallest_mu",
    "solve_cone_program",
    "squeeze_force",
]

_MU_MAX = 1e3
_MU_RTOL = 1e-7  # relative resolution of the smallest friction coefficient


def has_force_closure(problem: ForceProblem) -> bool:
    """True if an internal force (G f = 0) strictly inside every cone exists."""
    return problem.squeeze is not None


def closest_wrench(problem: ForceProblem, mu: float | None = None) -> np.ndarray:
    """G f for the f in the (closed) cones closest to w, moments weighted by 1/R [obj. unit]."""
    level = load_level(problem, problem.wrench)
    if level > 0:
        return level * _closest_wrench(problem.with_load(problem.wrench_N / level), mu)
    return _closest_wrench(problem, mu)


def _closest_wrench(problem: ForceProblem, mu: float | None) -> np.ndarray:
    import clarabel
    import scipy.sparse as sp

    mu = problem.mu if mu is None else mu
    m = problem.count * problem.size
    n_vars = m + 7  # x, r (6), t
    weight = np.concatenate([np.ones(3), np.full(3, 1.0 / problem.reference_length_m)])
    small = np.zeros((13, 7))  # columns r (6), t of the 13 first rows
    small[:6, :6] = -np.eye(6)
    small[6, 6] = -1.0
    small[7:, :6] = -np.eye(6)
    (rows, cols, vals), cones = _cone_triplets(problem, mu, 13, None)
    for block in (_dense_block(weight[:, None] * problem.G, 0, 0), _dense_block(small, 0, m)):
        rows.append(block[0]), cols.append(block[1]), vals.append(block[2])
    A = _csc(problem, "_closest_csc", _coo(rows, cols, vals), (13 + m, n_vars))
    b = np.zeros(A.shape[0])
    b[:6] = weight * problem.wrench
    q = np.zeros(n_vars)
    q[-1] = 1.0
    cones = [clarabel.ZeroConeT(6), clarabel.SecondOrderConeT(7), *cones]
    solution = solve_cone_program(sp.csc_matrix((n_vars, n_vars)), q, A, b, cones)
    x = np.asarray(solution.x)[:m].reshape(problem.count, problem.size)
    return problem.wrench_of(x)


def up(value: float, digits: int = 6) -> str:
    """``value`` rounded *up* to ``digits`` significant digits, as text: a least value printed
    so that setting the printed value is on the side it names (``:.6g`` rounds to nearest)."""
    import math

    if not math.isfinite(value) or value <= 0:
        return f"{value:.{digits}g}"
    exponent = math.floor(math.log10(value)) - digits + 1
    step = 10.0 ** exponent
    rounded = math.ceil(value / step * (1 - 1e-12)) * step
    return f"{rounded:.{digits}g}"


def smallest_mu(problem: ForceProblem, rtol: float = _MU_RTOL) -> float:
    """Smallest mu at which the load is strictly feasible (bisection), ``inf`` if none <= 1000."""
    def feasible(mu: float) -> bool:
        return max_margin(problem, mu=mu)[0] is not None

    hi = max(2.0 * problem.mu, 1.0)
    while not feasible(hi):
        hi *= 4.0
        if hi > _MU_MAX:
            return np.inf
    lo = 0.0
    while hi - lo > rtol * hi:
        mid = 0.5 * (lo + hi)
        lo, hi = (lo, mid) if feasible(mid) else (mid, hi)
    return hi


def infeasibility(problem: ForceProblem) -> InfeasibleLoad:
    """Diagnose a load that no strictly feasible force balances."""
    unbalanced = (problem.wrench - closest_wrench(problem)) * problem.scale
    min_mu = smallest_mu(problem)
    force = np.linalg.norm(unbalanced[:3])
    moment = np.linalg.norm(unbalanced[3:])
    unit = problem.force_unit
    s = problem.scale
    parts = [
        f"no clamp forces inside the friction cones (mu = {problem.mu:g}) balance the load",
        (
            f"the closest the clamps come leaves {force / s:.4g} {unit} and "
            f"{moment / s:.4g} {unit}*m unbalanced"
        ),
    ]
    if np.isfinite(min_mu):
        parts.append(f"the smallest friction coefficient that would hold it is mu = "
                     f"{up(min_mu)} (rounded up: that mu holds)")
    else:
        parts.append("no friction coefficient up to 1000 would hold it")
    size = problem.load_norm_N(floor_N=0.0)  # the load's own size, however small
    if (force <= 1e-6 * size and moment / problem.reference_length_m <= 1e-6 * size
            and min_mu <= problem.mu * (1 + 10 * _MU_RTOL)):
        parts.append("(the load is held only on the cone boundary, with zero margin)")
    return InfeasibleLoad(
        "; ".join(parts),
        wrench_N=problem.wrench_N,
        unbalanced_wrench_N=unbalanced,
        min_mu=min_mu,
        mu=problem.mu,
    )
