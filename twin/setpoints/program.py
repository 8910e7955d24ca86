r"""The setpoint program: a second-order cone program in the pressures (clarabel).

Variables: x (V,), the set pressures in bar: one per regulator group (G groups), or one per
group and roll angle for a schedule. Case c sets :math:`p^\text{now}_c = E^\text{now}_c x` and
clamped at :math:`p^\text{touch}_c = E^\text{touch}_c x` (the same for constant setpoints; a
schedule's first angle for the touch). With the linear stick model (:mod:`.model`) each pad's
force and the part's displacement are affine in x:

.. math:: f_{ci}(x) = a_{ci} + M_{ci} x, \qquad d_c(x) = a'_c + M'_c x.

Constraints, for every case c and pad i:

- **friction**: :math:`\lVert T_i^T f_{ci} \rVert \le \kappa_c\, z_i^T f_{ci} - r_{ci}`,
  :math:`\kappa_c = (\mu_c / s)(1 - \epsilon_b)`: cone use at most 1/s (the friction safety)
  at the least mu, :math:`\epsilon_b` = :data:`BACKOFF` for the linearisation's error;
- **position**: :math:`\lVert B_i d_c \rVert \le \delta - r'_{ci}` (the position tolerance);
- **pressures**: :math:`p_\text{min} \le x \le p_\text{supply}`, and within a trust region
  about the linearisation point.

**Regulator error.** Every pressure of group g may be off by :math:`e_g \in [-e, e]` (the same
at the touch and now, one regulator). The force then moves by :math:`R_{ci} e` and each
constraint must hold for every e in the box. By the triangle inequality
:math:`\lVert t + A e \rVert - \kappa (n + b^T e) \le \lVert t \rVert - \kappa n
+ e \sum_g (\lVert A_g \rVert + \kappa |b_g|)`, so the robust counterpart is the nominal cone
with its bound lowered by :math:`r_{ci} = e \sum_g (\lVert T_i^T R_{ci,g}\rVert
+ \kappa |z_i^T R_{ci,g}|)` (likewise :math:`r'_{ci} = e \sum_g \lVert B_i R'_{c,g} \rVert`):
sufficient, a little conservative, still one cone per pad.

**Objective**: the least peak pressure :math:`\tau^* = \min \max_v x_v` (stage 1), then the
least total :math:`\sum_i p_i` among the x with :math:`\max x \le \tau^* (1 + \epsilon_t)`
(stage 2, :data:`PEAK_RTOL`). Stage 1 runs without the supply bound, so :math:`\tau^*` is also
the least supply that would hold every case.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp

from ..errors import SolverError

BAR = 1e5
BACKOFF = 1e-4
"""eps_b: the cone bound the program uses is (1 - eps_b) / s, so the nonlinear forward twin,
which agrees with the linear model to about 1e-6 of the force scale at the answer, stays
within 1 / s."""
PEAK_RTOL = 1e-6
"""eps_t: stage 2 keeps the peak within tau* (1 + eps_t)."""
DENSE_ENTRIES = 2_000_000
"""Constraint rows are kept dense up to this many entries (rows x variables), else sparse."""


@dataclass(frozen=True)
class Layout:
    """Which variables set each case's pressures.

    Attributes:
        group_of_clamp: Each clamp's regulator group, (N,) int in [0, G).
        now_cols, touch_cols: The variable of each group now and at the touch, (C, G) int.
        variables: V.
        weights: Each variable's weight in the total (the clamps of its group), (V,).
    """

    group_of_clamp: np.ndarray
    now_cols: np.ndarray
    touch_cols: np.ndarray
    variables: int
    weights: np.ndarray

    @property
    def groups(self) -> int:
        return int(self.group_of_clamp.max()) + 1

    def incidence(self) -> np.ndarray:
        """E: clamp i is in group g, (N, G)."""
        E = np.zeros((len(self.group_of_clamp), self.groups))
        E[np.arange(len(self.group_of_clamp)), self.group_of_clamp] = 1.0
        return E

    def pressures(self, x_bar: np.ndarray):
        """(now, touch) pressures of every case, (C, N) [Pa], for x (V,) [bar]."""
        g = self.group_of_clamp
        x = np.asarray(x_bar, dtype=float) * BAR
        return x[self.now_cols[:, g]], x[self.touch_cols[:, g]]


def constant_layout(group_of_clamp, cases: int) -> Layout:
    """One pressure per group for every case."""
    g = np.asarray(group_of_clamp, dtype=int)
    G = int(g.max()) + 1
    cols = np.broadcast_to(np.arange(G), (cases, G)).copy()
    return Layout(g, cols, cols.copy(), G, np.bincount(g, minlength=G).astype(float))


def schedule_layout(group_of_clamp, angle_index, first: int, angles: int) -> Layout:
    """One pressure per group and roll angle: case c at angle ``angle_index[c]``, the touch at
    angle ``first``."""
    g = np.asarray(group_of_clamp, dtype=int)
    G = int(g.max()) + 1
    k = np.asarray(angle_index, dtype=int)
    now = k[:, None] * G + np.arange(G)
    touch = np.broadcast_to(first * G + np.arange(G), now.shape).copy()
    weights = np.tile(np.bincount(g, minlength=G).astype(float), angles)
    return Layout(g, now, touch, angles * G, weights)


@dataclass(frozen=True)
class Bounds:
    """Pressure bounds [bar]: lower (V,), upper (V,) or None (stage 1 without the supply);
    ``steps`` (R, V) and ``step_limit`` [bar]: |steps x| <= step_limit (a schedule's change
    from one angle to the next), or None."""

    lower: np.ndarray
    upper: np.ndarray | None
    steps: np.ndarray | None = None
    step_limit: float | None = None


def schedule_steps(layout: Layout, angles: int, closed: bool) -> np.ndarray:
    """The differences x_(k+1, g) - x_(k, g) of a schedule layout, (R, V); ``closed``: the last
    angle wraps to the first (a full turn)."""
    G = layout.groups
    pairs = [(k, k + 1) for k in range(angles - 1)] + ([(angles - 1, 0)] if closed else [])
    D = np.zeros((len(pairs) * G, layout.variables))
    for r, (a, b) in enumerate(pairs):
        for g in range(G):
            D[r * G + g, b * G + g] = 1.0
            D[r * G + g, a * G + g] = -1.0
    return D


@dataclass(frozen=True)
class Rows:
    """The affine constraints of one linearisation, in clarabel's form s = b - A x.

    Attributes:
        A, b: Stacked rows ((R, V) dense, or sparse when large; (R,)).
        cones: clarabel cones, in order.
        blocks: (case, pad, kind) of each cone ("friction" or "position").
        offsets: Row offset of each cone.
    """

    A: np.ndarray | sp.csr_matrix
    b: np.ndarray
    cones: list
    blocks: list
    offsets: np.ndarray

    @property
    def dims(self) -> np.ndarray:
        """Each cone's dimension (3: friction, 4: position)."""
        return np.diff(np.append(self.offsets, self.A.shape[0]))

    def slack(self, x: np.ndarray) -> np.ndarray:
        """s0 - |s_1..| of every cone at x (>= 0: satisfied), in the rows' units."""
        v = self.b - self.A @ x
        out = np.empty(len(self.offsets))
        for dim in (3, 4):
            at = self.dims == dim
            if at.any():
                idx = self.offsets[at][:, None] + np.arange(dim)
                block = v[idx]
                out[at] = block[:, 0] - np.linalg.norm(block[:, 1:], axis=1)
        return out

    def subset(self, keep: np.ndarray) -> Rows:
        """The cones ``keep`` (a boolean mask or index array), rows renumbered."""
        keep = np.flatnonzero(keep) if np.asarray(keep).dtype == bool else np.asarray(keep)
        dims = self.dims[keep]
        rows = (self.offsets[keep][:, None] + np.arange(4))
        rows = rows[np.arange(4)[None, :] < dims[:, None]]
        offsets = np.concatenate([[0], np.cumsum(dims)[:-1]]).astype(int)
        return Rows(self.A[rows], self.b[rows], [self.cones[k] for k in keep],
                    [self.blocks[k] for k in keep], offsets)


def affine_maps(model, layout: Layout):
    """f = a + M x and d = a' + M' x of every case on the layout's columns.

    Returns (a (C, N, 3) [N], M_now, M_touch (C, N, 3, G) [N/bar], a' (C, 6), M'_now,
    M'_touch (C, 6, G)), x in bar.
    """
    E = layout.incidence() * BAR
    M_now = model.J_now @ E
    M_touch = model.J_touch @ E
    D_now = model.D_now @ E
    D_touch = model.D_touch @ E
    a = (model.forces_N - np.einsum("cmkj,cj->cmk", model.J_now, model.pressure_now_Pa)
         - np.einsum("cmkj,cj->cmk", model.J_touch, model.pressure_touch_Pa))
    a_d = (model.displacement - np.einsum("cij,cj->ci", model.D_now, model.pressure_now_Pa)
           - np.einsum("cij,cj->ci", model.D_touch, model.pressure_touch_Pa))
    return a, M_now, M_touch, a_d, D_now, D_touch


def constraint_rows(model, layout: Layout, kappa: np.ndarray, tolerance_m: float | None,
                    error_Pa: float, cases=None) -> Rows:
    """The friction and position cones of the cases ``cases`` (default all).

    Args:
        model: The linear stick model (:class:`.model.LinearStick`).
        layout: The variables.
        kappa: mu_c / s (1 - eps_b) per case, (C,).
        tolerance_m: The position tolerance [m], or None (no position rows).
        error_Pa: The regulator error e [Pa].
    """
    import clarabel

    C, N = model.cases, model.forces_N.shape[1]
    cases = np.arange(C) if cases is None else np.asarray(cases, dtype=int)
    a, M_now, M_touch, a_d, D_now, D_touch = affine_maps(model, layout)
    z, T, B = model.normals, model.tangents, model.B
    G = layout.groups
    # regulator error: the force per Pa of each group's error (now and touch together)
    E = layout.incidence()
    R = (model.J_now + model.J_touch) @ E  # (C, N, 3, G) [N/Pa]
    R_d = (model.D_now + model.D_touch) @ E  # (C, 6, G)
    scale = np.maximum(np.abs(model.forces_N).max(axis=(1, 2)), 1.0)  # per case [N]

    nc = len(cases)
    now_c = layout.now_cols[cases][:, None, None, :]  # (c, 1, 1, G)
    touch_c = layout.touch_cols[cases][:, None, None, :]
    zc, Tc = z[cases], T[cases]
    kap = kappa[cases][:, None]
    s = 1.0 / scale[cases][:, None]  # each case's rows in units of its force scale
    # friction: s0 = kappa z^T f - r, (s1, s2) = T^T f, rows of -A
    coeff_now = np.concatenate([
        (kap * s)[..., None, None] * np.einsum("cmk,cmkg->cmg", zc, M_now[cases])[:, :, None],
        s[..., None, None] * np.einsum("cmka,cmkg->cmag", Tc, M_now[cases])], axis=2)
    coeff_touch = np.concatenate([
        (kap * s)[..., None, None] * np.einsum("cmk,cmkg->cmg", zc, M_touch[cases])[:, :, None],
        s[..., None, None] * np.einsum("cmka,cmkg->cmag", Tc, M_touch[cases])], axis=2)
    Rn = np.einsum("cmk,cmkg->cmg", zc, R[cases])
    Rt = np.linalg.norm(np.einsum("cmka,cmkg->cmag", Tc, R[cases]), axis=2)
    r = error_Pa * (Rt + kap[..., None] * np.abs(Rn)).sum(axis=2)  # (c, N) [N]
    b_f = np.concatenate([((kap * np.einsum("cmk,cmk->cm", zc, a[cases]) - r) * s)[..., None],
                          np.einsum("cmka,cmk->cma", Tc, a[cases]) * s[..., None]], axis=2)
    first = 3 * np.arange(nc * N).reshape(nc, N)
    rows_f = first[..., None, None] + np.arange(3)[:, None]  # (c, N, 3, 1)
    shape = (nc, N, 3, G)
    rows_i = [np.broadcast_to(rows_f, shape).ravel()] * 2
    cols_i = [np.broadcast_to(now_c, shape).ravel(), np.broadcast_to(touch_c, shape).ravel()]
    vals = [-coeff_now.ravel(), -coeff_touch.ravel()]
    b_parts = [b_f.ravel()]
    cones = [clarabel.SecondOrderConeT(3)] * (nc * N)
    blocks = [(int(c), i, "friction") for c in cases for i in range(N)]
    offsets = [first.ravel()]
    row = 3 * nc * N
    if tolerance_m is not None:
        Bc = B[cases]
        pn = np.einsum("cmkj,cjg->cmkg", Bc, D_now[cases]) / tolerance_m
        pt = np.einsum("cmkj,cjg->cmkg", Bc, D_touch[cases]) / tolerance_m
        pa = np.einsum("cmkj,cj->cmk", Bc, a_d[cases]) / tolerance_m
        rd = error_Pa * np.linalg.norm(np.einsum("cmkj,cjg->cmkg", Bc, R_d[cases]),
                                       axis=2).sum(axis=2) / tolerance_m
        first = row + 4 * np.arange(nc * N).reshape(nc, N)
        rows_p = first[..., None, None] + 1 + np.arange(3)[:, None]
        rows_i += [np.broadcast_to(rows_p, shape).ravel()] * 2
        cols_i += [np.broadcast_to(now_c, shape).ravel(), np.broadcast_to(touch_c, shape).ravel()]
        vals += [-pn.ravel(), -pt.ravel()]
        b_parts.append(np.concatenate([(1.0 - rd)[..., None], pa], axis=2).ravel())
        cones = cones + [clarabel.SecondOrderConeT(4)] * (nc * N)
        blocks += [(int(c), i, "position") for c in cases for i in range(N)]
        offsets.append(first.ravel())
        row += 4 * nc * N
    r, c, v = np.concatenate(rows_i), np.concatenate(cols_i), np.concatenate(vals)
    if row * layout.variables <= DENSE_ENTRIES:  # small: dense rows, no sparse overhead
        A = np.zeros((row, layout.variables))
        np.add.at(A, (r, c), v)
    else:
        A = sp.csr_matrix((v, (r, c)), shape=(row, layout.variables))
    return Rows(A, np.concatenate(b_parts), cones, blocks, np.concatenate(offsets))


@dataclass(frozen=True)
class Answer:
    """One stage's answer.

    Attributes:
        x: Pressures [bar], (V,), or None when infeasible.
        peak: max x [bar] (stage 1: tau*).
        status: clarabel's status.
        duals: The cones' dual variables' first entries, one per cone (>= 0; > 0: active).
    """

    x: np.ndarray | None
    peak: float | None
    status: str
    duals: np.ndarray | None


def _solve(q, A, b, cones):
    from ..feasibility import solve_cone_program

    n = A.shape[1]
    return solve_cone_program(sp.csc_matrix((n, n)), q, A, b, cones)


def solve_stage(rows: Rows, layout: Layout, bounds: Bounds, trust=None, peak_bound=None
                ) -> Answer:
    """Stage 1 (``peak_bound`` None: the least peak) or stage 2 (the least total with every
    pressure at most ``peak_bound`` [bar]).

    ``trust``: (centre (V,), half-width (V,) or scalar) [bar], a box about the linearisation
    point, or None.
    """
    import clarabel

    V = layout.variables
    stage1 = peak_bound is None
    nv = V + 1 if stage1 else V
    eye = np.eye(V, nv)
    # nonnegative rows (s = b - A x >= 0): lower bound, upper bound, peak, trust region
    blocks_A, blocks_b = [-eye], [-bounds.lower]
    if bounds.upper is not None:
        blocks_A.append(eye)
        blocks_b.append(bounds.upper)
    if stage1:
        blocks_A.append(np.hstack([np.eye(V), -np.ones((V, 1))]))
        blocks_b.append(np.zeros(V))
    else:
        blocks_A.append(eye)
        blocks_b.append(np.full(V, peak_bound))
    if trust is not None:
        centre, half = trust
        half = np.broadcast_to(half, (V,))
        blocks_A += [eye, -eye]
        blocks_b += [centre + half, -(centre - half)]
    if bounds.steps is not None:
        D = np.hstack([bounds.steps, np.zeros((len(bounds.steps), nv - V))])
        blocks_A += [D, -D]
        blocks_b += [np.full(len(D), bounds.step_limit)] * 2
    nonneg = sum(blk.shape[0] for blk in blocks_A)
    if sp.issparse(rows.A):
        A_cone = rows.A if not stage1 else sp.hstack([rows.A,
                                                      sp.csr_matrix((rows.A.shape[0], 1))])
        A = sp.vstack([sp.csr_matrix(np.vstack(blocks_A)), A_cone], format="csc")
    else:
        A_cone = rows.A if not stage1 else np.hstack([rows.A, np.zeros((rows.A.shape[0], 1))])
        A = sp.csc_matrix(np.vstack(blocks_A + [A_cone]))
    b = np.concatenate(blocks_b + [rows.b])
    cones = [clarabel.NonnegativeConeT(nonneg)] + rows.cones
    q = np.zeros(nv)
    if stage1:
        q[-1] = 1.0
    else:
        q[:] = layout.weights
    out = _solve(q, A, b, cones)
    status = str(out.status)
    if status not in ("Solved", "AlmostSolved"):
        return Answer(None, None, status, None)
    x = np.asarray(out.x)[:V].copy()
    z = np.asarray(out.z)[nonneg:]
    duals = z[rows.offsets]
    if not np.isfinite(x).all():
        raise SolverError("the setpoint program returned a non-finite answer")
    return Answer(x, float(out.x[-1]) if stage1 else float(x.max()), status, duals)


WORKING_SLACK = 0.5
"""Cones whose slack at the linearisation point is below this (rows' units: a share of the
cone bound or of the tolerance) start in the working set."""


def solve_working(rows: Rows, layout: Layout, bounds: Bounds, x0: np.ndarray,
                  peak_bound=None, keep=None, trust=None) -> tuple[Answer, np.ndarray]:
    """:func:`solve_stage` by a working set: the cones near their bound at x0 (and ``keep``),
    then every cone the answer violates added until none is (the answer of the full program:
    optimal for a relaxation and feasible for all its cones). Returns (answer, the working
    set's mask); the answer's duals are over all cones (0 outside the set)."""
    slack = rows.slack(x0)
    work = slack < WORKING_SLACK
    if keep is not None:
        work |= keep
    if not work.any():
        work[np.argmin(slack)] = True
    while True:
        answer = solve_stage(rows.subset(work), layout, bounds, trust=trust,
                             peak_bound=peak_bound)
        if answer.x is None:
            return answer, work
        violated = (rows.slack(answer.x) < -1e-9) & ~work
        if not violated.any():
            duals = np.zeros(len(rows.offsets))
            duals[np.flatnonzero(work)] = answer.duals
            return Answer(answer.x, answer.peak, answer.status, duals), work
        work |= violated
