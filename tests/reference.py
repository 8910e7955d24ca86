"""An independent solver for tests: the same objective as a semidefinite program in cvxpy.

phi = sum_i tr(W_p P_i + W_i P_i^-1) with P_i affine in f (Eq. 6) and P_i >> 0,
solved by an interior-point SDP solver through cvxpy's ``tr_inv`` atom. It shares
nothing with twin's solvers but the problem data (G blocks, mu, weights).
"""

from __future__ import annotations

import warnings

import cvxpy as cp
import numpy as np


def reference_solve(problem, with_status: bool = False, extra=None):
    """(phi*, x*) from cvxpy, or (None, None) if the SDP reports infeasible.

    With ``with_status``, also cvxpy's status (``"optimal"`` or ``"optimal_inaccurate"``).
    ``extra``: a function of the cvxpy variable x (N, k + 1) returning more constraints (the
    part's bounds of issue 23, written by the test in its own terms).
    """
    count, size = problem.count, problem.size
    x = cp.Variable((count, size))
    cost = 0
    constraints = []
    for i in range(count):
        a = problem.mu * x[i, 0]
        if size == 1:
            P = cp.reshape(a, (1, 1), order="F")
        else:
            rows = []
            for r in range(size):
                row = []
                for c in range(size):
                    if r == c:
                        row.append(cp.reshape(a, (1, 1), order="F"))
                    elif c == size - 1:
                        row.append(cp.reshape(x[i, r + 1], (1, 1), order="F"))
                    elif r == size - 1:
                        row.append(cp.reshape(x[i, c + 1], (1, 1), order="F"))
                    else:
                        row.append(np.zeros((1, 1), order="F"))
                rows.append(row)
            P = cp.bmat(rows)
        cost = cost + problem.wp * cp.trace(P) + problem.wi * cp.tr_inv(P)
    wrench = sum(problem.blocks[i] @ x[i] for i in range(count))
    constraints.append(wrench == problem.wrench)
    if extra is not None:
        constraints += list(extra(x))
    prob = cp.Problem(cp.Minimize(cost), constraints)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # "solution may be inaccurate": reported in the status
        prob.solve(solver=cp.CLARABEL, tol_gap_abs=1e-11, tol_gap_rel=1e-11, tol_feas=1e-11)
    if prob.status not in ("optimal", "optimal_inaccurate"):
        return (None, None, prob.status) if with_status else (None, None)
    if with_status:
        return float(prob.value), np.asarray(x.value), prob.status
    return float(prob.value), np.asarray(x.value)


def reference_margin(problem) -> float:
    """Largest common cone margin s (objective units, capped at 1) with G f = w, by cvxpy.

    s > 0 exactly when a strictly feasible force exists; an independent check of
    twin's infeasibility verdicts.
    """
    count, size = problem.count, problem.size
    x = cp.Variable((count, size))
    s = cp.Variable()
    constraints = [sum(problem.blocks[i] @ x[i] for i in range(count)) == problem.wrench, s <= 1]
    for i in range(count):
        if size > 1:
            constraints.append(cp.SOC(problem.mu * x[i, 0] - s, x[i, 1:]))
        else:
            constraints.append(problem.mu * x[i, 0] - s >= 0)
    prob = cp.Problem(cp.Maximize(s), constraints)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # "solution may be inaccurate": the caller judges
        prob.solve(solver=cp.CLARABEL)
    if prob.status in ("infeasible", "infeasible_inaccurate"):
        return -np.inf
    return float(s.value)


def socp_solve(problem):
    r"""phi* by Clarabel directly, on an exact second-order-cone form of the same objective.

    With :math:`u = a - \rho`, :math:`v = a + \rho`, :math:`\rho \ge \|t\|` (exact, since
    phi grows with rho), phi_i = W_p (k+1) a + W_i ((k-1)/a + 1/u + 1/v), and each
    reciprocal 1/y <= s is the cone ||(2, s - y)|| <= s + y. Point contact (k = 2) only.
    Returns (phi*, x*, solve_time_s).
    """
    import clarabel
    import scipy.sparse as sp

    N, size = problem.count, problem.size
    assert size == 3, "point contact only"
    mu, wp, wi = problem.mu, problem.wp, problem.wi
    nx = N * size
    rho, sa, su, sv = (nx + j * N for j in range(4))
    n_vars = nx + 4 * N
    rows, b, cones = [], [], []

    def row(entries, rhs=0.0):
        r = np.zeros(n_vars)
        for col, val in entries:
            r[col] += val
        rows.append(r)
        b.append(rhs)

    for w_row, rhs in zip(problem.G, problem.wrench):
        rows.append(np.concatenate([w_row, np.zeros(4 * N)]))
        b.append(rhs)
    cones.append(clarabel.ZeroConeT(6))
    for i in range(N):
        n, t1, t2 = i * size, i * size + 1, i * size + 2
        row([(rho + i, -1.0)])  # (rho, t) in SOC
        row([(t1, -1.0)])
        row([(t2, -1.0)])
        cones.append(clarabel.SecondOrderConeT(3))
        for s_col, y in ((sa + i, [(n, mu)]), (su + i, [(n, mu), (rho + i, -1.0)]),
                         (sv + i, [(n, mu), (rho + i, 1.0)])):
            row([(s_col, -1.0)] + [(c, -v) for c, v in y])  # s + y
            row([(s_col, -1.0)] + [(c, v) for c, v in y])  # s - y
            row([], 2.0)
            cones.append(clarabel.SecondOrderConeT(3))
    q = np.zeros(n_vars)
    q[0:nx:size] = wp * size * mu
    q[sa:sa + N] = wi * (size - 2)
    q[su:su + N] = wi
    q[sv:sv + N] = wi
    settings = clarabel.DefaultSettings()
    settings.verbose = False
    settings.tol_gap_abs = settings.tol_gap_rel = settings.tol_feas = 1e-10
    solver = clarabel.DefaultSolver(sp.csc_matrix((n_vars, n_vars)), q,
                                    sp.csc_matrix(np.array(rows)), np.array(b), cones, settings)
    solution = solver.solve()
    z = np.asarray(solution.x)
    return float(q @ z), z[:nx].reshape(N, size), solution.solve_time
