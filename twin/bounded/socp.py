r"""Eq. 14 with upper bounds, as an exact second-order cone program (Clarabel).

The eigenvalues of :math:`P_i` (Eq. 6) are :math:`a_i = \mu f_{iz}` (k - 1 times) and
:math:`a_i \pm \|t_i\|`, so with :math:`\rho_i \ge \|t_i\|` (exact at the optimum: phi grows
with :math:`\rho_i`)

.. math::

    \phi_i = W_p (k + 1)\, a_i + W_i \Big(\frac{k - 1}{a_i} + \frac{1}{a_i - \rho_i}
    + \frac{1}{a_i + \rho_i}\Big),

and each reciprocal :math:`1/y \le s` is the cone :math:`\|(2, s - y)\| \le s + y` (which also
keeps y > 0: every contact strictly inside its cone). Frictionless contact (k = 0) is
:math:`W_p a_i + W_i / a_i`. The bounds enter as they are:

- linear rows :math:`c_r \cdot x_{i(r)} \le d_r + e_r t` (:class:`twin.arm.capacity.Rows`:
  the arms' capacity or pressure rows) and dense rows :math:`A x \le b` (contact pressure,
  deflection);
- second-order cones :math:`\|A_j x\| \le 1` (the wall's von Mises stress, normalised).

With ``minimise="t"`` the program is :math:`\min t` over the same constraints and the
friction cones :math:`\|t_i\| \le \mu f_{iz}` (closed: the least peak may put a clamp on its
apex); its t* is the least peak of ``min-pressure`` or the least common use of the bounds.

Units: x in the objective unit (the problem's ``scale`` N each), rows normalised by their
limits (about one on the right).
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from ..problem import ForceProblem

TOLERANCE = 1e-10
"""Clarabel's gap and feasibility tolerances."""


@dataclass
class ConeRows:
    """Constraints of the program beyond G x = w and the cones of Eq. 14.

    Attributes:
        A: Dense rows on x.ravel(), (R, N (k + 1)); b: (R,); e: coefficients of t, (R,).
        socs: Cones ||A_j x|| <= 1, each A_j (m_j, N (k + 1)).
        socs_t: The cones read ||A_j x|| <= t instead (minimise="t" only).
    """

    A: np.ndarray
    b: np.ndarray
    e: np.ndarray
    socs: list[np.ndarray] = field(default_factory=list)
    socs_t: bool = False

    @classmethod
    def empty(cls, n: int) -> ConeRows:
        return cls(np.zeros((0, n)), np.zeros(0), np.zeros(0))

    def add(self, A: Any, b: Any, e: Any = None) -> ConeRows:
        A = np.atleast_2d(np.asarray(A, float))
        b = np.broadcast_to(np.asarray(b, float), (len(A),))
        e = np.zeros(len(A)) if e is None else np.broadcast_to(np.asarray(e, float), (len(A),))
        return ConeRows(np.vstack([self.A, A]), np.concatenate([self.b, b]),
                        np.concatenate([self.e, e]), list(self.socs), self.socs_t)

    def add_rows(self, rows: Any, size: int, count: int) -> ConeRows:
        """Append :class:`twin.arm.capacity.Rows` (c_r . x_i(r) <= d_r + e_r t)."""
        A = np.zeros((rows.count, count * size))
        for r in range(rows.count):
            i = int(rows.contact[r])
            A[r, i * size:(i + 1) * size] = rows.c[r]
        return self.add(A, rows.d, rows.e)

    def add_cones(self, cones: Any, scaled_by_t: bool = False) -> ConeRows:
        return ConeRows(self.A, self.b, self.e,
                        list(self.socs) + [np.asarray(c, float) for c in cones],
                        self.socs_t or scaled_by_t)


@dataclass(frozen=True)
class ConeAnswer:
    """What the cone program found.

    Attributes:
        x: Contact components, (N, k + 1) [objective unit] (None when not solved).
        t: The t of the program (minimised, or the fixed value given), or None.
        phi: Eq. 14 at x (minimise="phi"), q . x (a vector q), else nan.
        status: Clarabel's status (``"Solved"``, ``"PrimalInfeasible"``, ...).
        iterations: Its interior-point iterations.
        solve_time_s: Its time [s].
        residual: max(r_prim, r_dual) of Clarabel.
        nu: The multipliers of G x = w, (6,) (Clarabel's duals of the equality rows).
    """

    x: np.ndarray | None
    t: float | None
    phi: float
    status: str
    iterations: int
    solve_time_s: float
    residual: float
    nu: np.ndarray = field(default_factory=lambda: np.zeros(6))

    @property
    def solved(self) -> bool:
        return self.status in ("Solved", "AlmostSolved")

    @property
    def infeasible(self) -> bool:
        return "Infeasible" in self.status


def cone_program(problem: ForceProblem, rows: ConeRows | None = None, *,
                 minimise: str | np.ndarray = "phi", t: float | None = None,
                 tolerance: float = TOLERANCE) -> ConeAnswer:
    """Solve Eq. 14 (``minimise="phi"``, rows' t fixed at ``t``) or min t
    (``minimise="t"``) subject to G x = w, the friction cones and ``rows``.

    Args:
        problem: The force problem (G, mu, weights, w).
        rows: Extra constraints; their t coefficients need ``t`` (phi) or become the variable.
        minimise: ``"phi"``, ``"t"``, or a vector q (N (k + 1),): min q . x over the closed
            cones with t pinned at ``t`` (default 0).
        t: The rows' t when minimising phi (default 0: rows with e != 0 read A x <= b).
        tolerance: Clarabel's tolerances.
    """
    import clarabel
    import scipy.sparse as sp

    N, size = problem.count, problem.size
    mu, wp, wi = problem.mu, problem.wp, problem.wi
    nx = N * size
    rows = ConeRows.empty(nx) if rows is None else rows
    linear = None if isinstance(minimise, str) else np.asarray(minimise, float).ravel()
    if linear is None and minimise not in ("phi", "t"):
        raise ValueError(f"minimise must be 'phi', 't' or a vector, not {minimise!r}")
    phi_vars = isinstance(minimise, str) and minimise == "phi"
    # variables: x, then (phi) rho, s_a, s_u, s_v per contact, or (t, linear) t
    if phi_vars:
        rho, sa, su, sv = (nx + j * N for j in range(4))
        n_vars = nx + 4 * N
        t_col = None
    else:
        t_col = nx
        n_vars = nx + 1
    A_rows: list[np.ndarray] = []
    b: list[float] = []
    cones: list[Any] = []

    def row(entries: list[tuple[int, float]], rhs: float = 0.0) -> None:
        r = np.zeros(n_vars)
        for col, val in entries:
            r[col] += val
        A_rows.append(r)
        b.append(rhs)

    for w_row, rhs in zip(problem.G, problem.wrench):
        A_rows.append(np.concatenate([w_row, np.zeros(n_vars - nx)]))
        b.append(float(rhs))
    zeros = 6
    if linear is not None and t_col is not None:  # t pinned (0: rows read A x <= b)
        row([(t_col, 1.0)], 0.0 if t is None else float(t))
        zeros += 1
    cones.append(clarabel.ZeroConeT(zeros))
    # linear rows A x <= b + e t
    if len(rows.b):
        for a_r, b_r, e_r in zip(rows.A, rows.b, rows.e):
            r = np.zeros(n_vars)
            r[:nx] = a_r
            rhs = float(b_r)
            if t_col is not None:
                r[t_col] = -float(e_r)
            else:
                rhs += float(e_r) * (0.0 if t is None else float(t))
            A_rows.append(r)
            b.append(rhs)
        cones.append(clarabel.NonnegativeConeT(len(rows.b)))
    for cone in rows.socs:  # ||C x|| <= 1: s = (1, C x); or <= t: s = (t, C x)
        head = np.zeros(n_vars)
        if rows.socs_t and t_col is not None:
            head[t_col] = -1.0
            b.append(0.0)
        else:
            b.append(1.0 if not rows.socs_t else (1.0 if t is None else float(t)))
        A_rows.append(head)
        for c_row in cone:
            r = np.zeros(n_vars)
            r[:nx] = -c_row
            A_rows.append(r)
            b.append(0.0)
        cones.append(clarabel.SecondOrderConeT(1 + len(cone)))
    for i in range(N):
        n = i * size
        tangential = [i * size + j for j in range(1, size)]
        if phi_vars:
            reciprocals: list[tuple[int, list[tuple[int, float]]]]
            if size > 1:
                row([(rho + i, -1.0)])  # (rho, t_i) in SOC
                for col in tangential:
                    row([(col, -1.0)])
                cones.append(clarabel.SecondOrderConeT(size))
                reciprocals = [(sa + i, [(n, mu)]), (su + i, [(n, mu), (rho + i, -1.0)]),
                               (sv + i, [(n, mu), (rho + i, 1.0)])]
            else:
                reciprocals = [(sa + i, [(n, mu)])]
            for s_col, y in reciprocals:
                row([(s_col, -1.0)] + [(c, -v) for c, v in y])  # s + y
                row([(s_col, -1.0)] + [(c, v) for c, v in y])  # s - y
                row([], 2.0)
                cones.append(clarabel.SecondOrderConeT(3))
        else:
            row([(n, -mu)])  # (mu a, t_i) in SOC, closed
            for col in tangential:
                row([(col, -1.0)])
            if size > 1:
                cones.append(clarabel.SecondOrderConeT(size))
            else:
                cones.append(clarabel.NonnegativeConeT(1))
    q = np.zeros(n_vars)
    if phi_vars:
        q[0:nx:size] = wp * size * mu
        q[sa:sa + N] = wi * max(size - 2, 0) if size > 1 else wi
        if size > 1:
            q[su:su + N] = wi
            q[sv:sv + N] = wi
    elif linear is not None:
        q[:nx] = linear
    else:
        q[t_col] = 1.0
    settings = clarabel.DefaultSettings()
    settings.verbose = False
    settings.tol_gap_abs = settings.tol_gap_rel = settings.tol_feas = tolerance
    settings.tol_infeas_abs = settings.tol_infeas_rel = 1e-9
    settings.max_iter = 400
    t0 = time.perf_counter()
    solver = clarabel.DefaultSolver(sp.csc_matrix((n_vars, n_vars)), q,
                                    sp.csc_matrix(np.array(A_rows)), np.array(b), cones, settings)
    solution = solver.solve()
    elapsed = time.perf_counter() - t0
    status = str(solution.status).split(".")[-1]
    residual = float(max(solution.r_prim, solution.r_dual))
    if status not in ("Solved", "AlmostSolved"):
        return ConeAnswer(None, None, float("nan"), status, int(solution.iterations), elapsed,
                          residual)
    z = np.asarray(solution.x)
    x = z[:nx].reshape(N, size)
    if phi_vars:
        from ..objective import phi as eq14

        value = float(eq14(x, mu, wp, wi))
        t_out = t
    else:
        value = float("nan") if linear is None else float(linear @ z[:nx])
        t_out = float(z[t_col])
    return ConeAnswer(x, t_out, value, status, int(solution.iterations), elapsed, residual,
                      np.asarray(solution.z)[:6].copy())
