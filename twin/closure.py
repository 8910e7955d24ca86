r"""Force closure: the fixture's squeeze and the max-margin cone program that decides it.

The solvers need a start with :math:`G f = w` and every :math:`P_i \succ 0`. A fixture
that can squeeze the part, i.e. has an internal force :math:`x_c` (:math:`G x_c = 0`)
strictly inside every cone, holds *every* load: :math:`G^+ w + \beta x_c` is strictly
inside for large enough beta. :func:`squeeze_force` finds x_c, in closed form where it can
(the compiled core's ``twin_squeeze``: the unit normal squeeze projected onto the null space
of G, first within the normal columns, then with the tangential ones), else by the
max-margin cone program at w = 0 (:func:`internal_force`), which decides.

:func:`max_margin` maximises the smallest cone margin :math:`\mu f_{iz} - \|t_i\|` per
unit of total clamp force, in the homogeneous form (variables f, tau, s):

.. math::

    \max s \quad \text{s.t.} \quad G f = \tau \hat w,\quad
    \sum_i f_{iz} / \sigma + \tau = 1,\quad 0 \le s \le \sigma \tau,\quad
    \|t_i\| \le \mu f_{iz} - s,

on the normalised load :math:`\hat w = w / \|w\|` (moments over the reference length), so
the verdict does not depend on the load's scale; f / tau, scaled back, has margin s / tau.
A strictly feasible force exists exactly when s > 0; sigma is a reference force (5 % of the
load per clamp). :mod:`twin.feasibility` builds the verdicts on it.

This module sits below :mod:`twin.problem` (whose ``squeeze`` it computes) and
:mod:`twin.feasibility`: it takes a problem as an argument and never imports either.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from . import core
from .errors import SolverError

if TYPE_CHECKING:  # clarabel and scipy.sparse load only when a cone program runs
    import clarabel
    import scipy.sparse as sp

    from .problem import ForceProblem

_MARGIN_RTOL = 1e-9  # normalised margins s / sigma below this count as "on the boundary"
_PROGRAM_TOL = 1e-10  # clarabel's feasibility and gap tolerances for the verdict


def _settings(max_iter: int = 200) -> clarabel.DefaultSettings:
    import clarabel

    settings = clarabel.DefaultSettings()
    settings.verbose = False
    settings.max_iter = max_iter
    settings.tol_feas = settings.tol_gap_abs = settings.tol_gap_rel = _PROGRAM_TOL
    return settings


_DECIDED = ("Solved", "AlmostSolved", "PrimalInfeasible", "AlmostPrimalInfeasible")


def solve_cone_program(P, q, A, b, cones):
    """Run clarabel on min q^T z s.t. b - A z in cones; retry once with more iterations,
    then give up with a clear error. Infeasible programs return their certificate status."""
    import clarabel

    solution = clarabel.DefaultSolver(P, q, A, b, cones, _settings()).solve()
    if str(solution.status) not in _DECIDED:
        solution = clarabel.DefaultSolver(P, q, A, b, cones, _settings(2000)).solve()
    if str(solution.status) not in _DECIDED:
        raise SolverError(
            f"the cone program could not decide whether the load can be held "
            f"(clarabel: {solution.status}); the clamp layout may be nearly degenerate"
        )
    return solution


def _coo(rows, cols, vals):
    return np.concatenate(rows), np.concatenate(cols), np.concatenate(vals)


def _csc(problem: ForceProblem, key: str, triplets, shape) -> sp.csc_matrix:
    """CSC matrix of COO triplets whose pattern is the same for every call on this fixture.

    The pattern (and where each triplet lands) is computed once and kept on the problem:
    scipy's COO to CSC conversion costs more than the rest of building the program.
    """
    import scipy.sparse as sp

    rows, cols, vals = triplets
    template = problem.__dict__.get(key)
    if template is None or len(template[2]) != len(vals):
        slots = sp.csc_matrix((np.arange(1.0, len(vals) + 1.0), (rows, cols)), shape=shape)
        template = (slots.indices, slots.indptr, slots.data.astype(int) - 1)
        problem.__dict__[key] = template
    indices, indptr, order = template
    return sp.csc_matrix((vals[order], indices, indptr), shape=shape)


def _dense_block(block: np.ndarray, row0: int, col0: int):
    """COO triplets of a dense block placed at (row0, col0)."""
    r, c = np.indices(block.shape)
    return (r.ravel() + row0, c.ravel() + col0, block.ravel())


def _cone_triplets(problem: ForceProblem, mu: float, row0: int, s_col: int | None):
    """Rows -[mu e_n - e_s; e_t] per contact from row0, and their cones (SOC, or R+ for k = 0)."""
    import clarabel

    size = problem.size
    m = problem.count * size
    diagonal = -np.ones(m)
    diagonal[0::size] = -mu
    rows, cols, vals = [np.arange(m) + row0], [np.arange(m)], [diagonal]
    if s_col is not None:
        rows.append(np.arange(0, m, size) + row0)
        cols.append(np.full(problem.count, s_col))
        vals.append(np.ones(problem.count))
    if size == 1:
        cones = [clarabel.NonnegativeConeT(problem.count)]
    else:
        cones = [clarabel.SecondOrderConeT(size)] * problem.count
    return (rows, cols, vals), cones


def load_level(problem: ForceProblem, w: np.ndarray) -> float:
    """||w|| with moments over the reference length [objective unit]; 0 for no load."""
    return float(np.linalg.norm(w[:3]) + np.linalg.norm(w[3:]) / problem.reference_length_m)


def _reference_force(problem: ForceProblem, w_hat: np.ndarray) -> float:
    level = load_level(problem, w_hat)
    return 0.05 * level / problem.count if level > 0 else 1.0


def max_margin(problem: ForceProblem, w: np.ndarray | None = None, mu: float | None = None):
    """Solve the max-margin program of the module doc.

    Args:
        problem: The fixture.
        w: Load in objective units (default: the problem's).
        mu: Friction coefficient (default: the problem's).

    Returns:
        (x, margin, sigma): the start x/tau (N, k + 1), its margin s/tau and the
        reference force sigma, all in objective units; x is None when the
        program says no strictly feasible force exists (margin <= 0).
    """
    w = problem.wrench if w is None else np.asarray(w, dtype=float)
    mu = problem.mu if mu is None else mu
    level = load_level(problem, w)
    if level > 0:
        x, margin, sigma = _max_margin(problem, w / level, mu)
        return (None if x is None else x * level), margin * level, sigma * level
    return _max_margin(problem, w, mu)


def _max_margin(problem: ForceProblem, w: np.ndarray, mu: float):
    import clarabel
    import scipy.sparse as sp

    m = problem.count * problem.size
    tau, s = m, m + 1
    n_vars = m + 2
    sigma = _reference_force(problem, w)
    small = np.zeros((9, 2))  # columns tau, s of the 9 first rows
    small[:6, 0] = -w
    small[6, 0] = 1.0
    small[7] = (-sigma, 1.0)  # s <= sigma tau
    small[8, 0] = -1.0  # tau >= 0
    (rows, cols, vals), cones = _cone_triplets(problem, mu, 9, s)
    for block in (
        _dense_block(problem.G, 0, 0),
        (np.full(problem.count, 6), np.arange(0, m, problem.size),
         np.full(problem.count, 1.0 / sigma)),
        _dense_block(small, 0, m),
    ):
        rows.append(block[0]), cols.append(block[1]), vals.append(block[2])
    A = _csc(problem, "_margin_csc", _coo(rows, cols, vals), (9 + m, n_vars))
    b = np.zeros(A.shape[0])
    b[6] = 1.0
    q = np.zeros(n_vars)
    q[s] = -1.0
    cones = [clarabel.ZeroConeT(7), clarabel.NonnegativeConeT(2), *cones]
    solution = solve_cone_program(sp.csc_matrix((n_vars, n_vars)), q, A, b, cones)
    status = str(solution.status)
    if status in ("PrimalInfeasible", "AlmostPrimalInfeasible"):
        return None, -np.inf, sigma
    z = np.asarray(solution.x)
    if z[s] <= _MARGIN_RTOL * sigma or z[tau] <= 0:
        return None, float(z[s] / z[tau]) if z[tau] > 0 else 0.0, sigma
    x = (z[:m] / z[tau]).reshape(problem.count, problem.size)
    return x, float(z[s] / z[tau]), sigma


def internal_force(problem: ForceProblem) -> np.ndarray | None:
    """A squeeze G f = 0 strictly inside every cone, max margin per total force, or None."""
    x, _, _ = max_margin(problem, w=np.zeros(6))
    return x


def closed_form_squeeze(problem: ForceProblem) -> np.ndarray | None:
    """The squeeze in closed form (``twin_squeeze``), (N, k + 1) scaled to max |x_c| = 1, or
    None when neither closed form is strictly inside every cone."""
    squeeze = np.empty((problem.count, problem.size))
    status = core.lib.twin_squeeze(core.fixture(problem), core.writable(squeeze),
                                   core.workspace(problem.count, problem.size))
    return squeeze if status == core.lib.TWIN_CONVERGED else None


def closure_start(problem: ForceProblem, wrenches: np.ndarray, squeeze: np.ndarray) -> np.ndarray:
    r"""Strictly feasible starts :math:`G^+ w + \beta x_c` for B loads (``twin_closure_start``).

    Args:
        problem: The fixture.
        wrenches: Loads w, (B, 6) [unit].
        squeeze: Internal force x_c, G x_c = 0 strictly inside every cone, (N, k + 1) [unit].

    Returns:
        Starts, (B, N, k + 1) [unit]: beta is twice the smallest value putting every contact
        inside, plus 1e-6 max |G^+ w|.

    Raises:
        ValueError: the squeeze is not strictly inside every cone.
    """
    W = np.ascontiguousarray(wrenches, dtype=np.float64).reshape(-1, 6)
    count, size = problem.count, problem.size
    m = count * size
    X = np.empty((len(W), count, size))
    fx, ws = core.fixture(problem), core.workspace(count, size)
    pc = core.doubles(np.ascontiguousarray(squeeze, dtype=np.float64), m, "squeeze")
    pw, px = core.doubles(W), core.writable(X)
    for b in range(len(W)):
        if core.lib.twin_closure_start(fx, pc, pw + 6 * b, px + m * b, ws) != 0:
            raise ValueError("squeeze: not strictly inside every friction cone (or not G x = 0)")
    return X


def squeeze_force(problem: ForceProblem) -> np.ndarray | None:
    r"""An internal force x_c (G x_c = 0) strictly inside every cone, or None (no force closure).

    Closed forms first, both O(N) (:func:`closed_form_squeeze`): the unit normal squeeze
    :math:`e` (every normal force 1, no tangential force) projected onto the null space of
    G, first within the normal columns alone (a pure normal squeeze, inside the cones at any
    mu), then with the tangential columns too; the first that is strictly inside every cone
    is returned, scaled to a largest component of 1. Otherwise the max-margin program at
    w = 0 (:func:`internal_force`), which decides.

    Returns:
        x_c, (N, k + 1) [objective unit, arbitrary scale], or None.
    """
    squeeze = closed_form_squeeze(problem)
    return squeeze if squeeze is not None else internal_force(problem)
