r"""The compiled solver core from Python: ``twin_core.h``'s functions through :mod:`twin.core`.

The core is portable C99 (libm only; ``twin/native/twin_core.h`` states the math, layouts
and status codes), compiled at ``pip install`` by cffi from that header (no run-time
compilation). This module allocates the numpy outputs, hands the core pointers to their data
(no copies) and reads the core's result structs (``twin_info``) by field name.

Shapes and units: a fixture has N contacts of k + 1 components (``problem.size``); forces x
are (N, k + 1) contact-frame components and loads w (6,) wrenches (force, moment about the
object origin), both in the objective's force unit (``problem.force_unit``, the paper's kN;
moments in unit * m); phi is in that unit too.

===================================== ==========================================================
:func:`phi_case`                      phi of Eq. 14 at x (inf outside a cone)
:func:`gradient_hessian_case`         its gradient (N, k+1) and Hessian blocks (N, k+1, k+1)
:func:`hessian_factor_case`           F with H_i^-1 = F_i F_i^T, accurate next to a cone boundary
:func:`max_step_case`                 largest alpha with x + alpha dx inside every cone
:func:`newton`                        Newton's method on B loads (:class:`NewtonRun`)
:func:`closure_start`                 x_p + beta x_c, strictly feasible starts for B loads
:func:`limited`                       the Eq. 14 optimum within linear rows (:class:`Rows`)
:func:`min_peak`                      the least largest row value t, then Eq. 14 within it
:func:`polish`                        the limited optimum by Newton's method on an active set
===================================== ==========================================================

Rows (:class:`Rows`) are linear inequalities on single contacts, c_r . x_i(r) <= d_r + e_r t,
in any unit of their own (a cylinder pressure in Pa, a force in N): c_r converts the contact's
components (objective units) into it. Both drivers return a :class:`BarrierSolution`. With
clamp i's linearised cylinder pressure p_i = alpha_i . x_i + gamma_i (alpha_i (k+1,) per
objective unit):

.. code-block:: python

    x0 = closure_start(problem, problem.wrench[None], problem.squeeze)[0]
    index = np.arange(problem.count)
    peak = min_peak(problem, Rows(index, alpha, -gamma, np.ones(problem.count)), x0)
    peak.t                  # the least largest pressure (times 1 + 1e-9), peak.x its forces
    capped = limited(problem, Rows(index, alpha, p_supply - gamma, 0.0), peak.x)
    capped.x, capped.slack  # Eq. 14's optimum with every p_i <= p_supply; pressure margins
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from .. import core
from ..closure import closure_start
from ..core import ffi, lib
from ..problem import ForceProblem

__all__ = ["STATUS", "BarrierSolution", "NewtonRun", "Rows", "closure_start", "fixture",
           "limited", "min_peak", "newton", "polish", "solve_cold"]

Array = NDArray[np.float64]

STATUS = core.STATUS
"""Names of the core's status codes (``twin_status`` in twin_core.h)."""


def _doubles(a: Any) -> Array:
    return np.ascontiguousarray(a, dtype=np.float64)


def fixture(problem: ForceProblem) -> Any:
    """The core's ``twin_fixture`` of the problem (:func:`twin.core.fixture`, cached on it)."""
    return core.fixture(problem)


# --- per-contact kernels -------------------------------------------------------------------

def _kernel(x: Any, mu: float, wp: float, wi: float) -> tuple[Array, Any, Any]:
    """x as (N, k + 1) float64 and the ``twin_fixture`` of its N contacts (no G_i needed)."""
    x = _doubles(x)
    size = x.shape[-1] if x.ndim else 0
    if size not in (1, 3, 4):
        raise ValueError(f"size {size} must be 1, 3 or 4 (components per contact)")
    fx = ffi.new("twin_fixture *", {"count": x.size // size, "size": size, "mu": float(mu),
                                    "wp": float(wp), "wi": float(wi)})
    return x, fx, core.doubles(x)


def phi_case(x: Any, mu: float, wp: float, wi: float) -> float:
    """phi of Eq. 14 at x (N, k + 1) [unit]; inf if a contact is not strictly inside its cone."""
    _, fx, px = _kernel(x, mu, wp, wi)
    return float(lib.twin_phi(fx, px))


def gradient_hessian_case(x: Any, mu: float, wp: float, wi: float) -> tuple[Array, Array]:
    """Gradient (N, k + 1) and Hessian blocks (N, k + 1, k + 1) of phi at an interior x."""
    x, fx, px = _kernel(x, mu, wp, wi)
    g = np.empty_like(x)
    H = np.empty(x.shape + (x.shape[-1],))
    lib.twin_gradient_hessian(fx, px, core.writable(g), core.writable(H))
    return g, H


def hessian_factor_case(x: Any, mu: float, wi: float) -> Array:
    """F (N, k + 1, k + 1) with H_i^-1 = F_i F_i^T, from the cone eigen-coordinates of P_i."""
    x, fx, px = _kernel(x, mu, 0.0, wi)
    F = np.empty(x.shape + (x.shape[-1],))
    lib.twin_hessian_factor(fx, px, core.writable(F))
    return F


def max_step_case(x: Any, dx: Any, mu: float) -> float:
    """Largest alpha with x + alpha dx inside every cone; inf if the step never leaves one."""
    x, fx, px = _kernel(x, mu, 0.0, 0.0)
    return float(lib.twin_max_step(fx, px, core.doubles(_doubles(dx), x.size, "dx")))


# --- Newton's method and the start ---------------------------------------------------------

@dataclass(frozen=True)
class NewtonRun:
    """Newton's method on B loads of one fixture.

    Attributes:
        x: Last iterates, (B, N, k + 1) [unit].
        phi: phi of Eq. 14 there, (B,) [unit].
        kkt: Relative KKT residuals there, (B,).
        iterations: Iterations taken, (B,).
        nu: Multipliers, grad phi = G^T nu (so d phi* / d w = nu), (B, 6).
        status: Core status codes, (B,); :data:`STATUS` names them.
        decrement: lambda^2 / 2 of the last step computed (estimate of phi - phi*), (B,) [unit].
        trace_x: With ``trace``: iterates 1..K, (K, N, k + 1); else None.
        trace_step: With ``trace``: the step length alpha of each, (K,); else None.
        trace_phi: With ``trace``: phi at each, (K,) [unit]; else None.
    """

    x: Array
    phi: Array
    kkt: Array
    iterations: NDArray[np.intc]
    nu: Array
    status: NDArray[np.intc]
    decrement: Array
    trace_x: Array | None = None
    trace_step: Array | None = None
    trace_phi: Array | None = None

    @property
    def converged(self) -> NDArray[np.bool_]:
        """True where the stopping test held, (B,)."""
        converged: NDArray[np.bool_] = self.status == lib.TWIN_CONVERGED
        return converged

    @classmethod
    def from_infos(cls, X: Array, infos: Any, trace: tuple[Array, Array, Array] | None = None
                   ) -> NewtonRun:
        """The run of B cases from their ``twin_info`` structs (read by field name)."""
        info = core.records(infos, "twin_info")
        if len(info) != len(X):
            info = info[:len(X)]
        iterations = info["iterations"]
        if trace is not None:
            k = int(iterations[0])
            trace = (trace[0][:k], trace[1][:k], trace[2][:k])
        return cls(X, info["phi"], info["kkt"], iterations, info["nu"], info["status"],
                   info["decrement"], *(trace or (None, None, None)))


_OPTIONS: dict[tuple[float, int], Any] = {}


def options(tol: float = 1e-11, max_iter: int = 100) -> Any:
    """``twin_options`` with the core's defaults, ``tol`` and ``max_iter`` set (one struct per
    pair, kept: the core only reads it)."""
    key = (tol, max_iter)
    out = _OPTIONS.get(key)
    if out is None:
        out = ffi.new("twin_options *")
        lib.twin_default_options(out)
        out.tol = float(tol)
        out.max_iter = int(max_iter)
        if len(_OPTIONS) < 64:
            _OPTIONS[key] = out
    return out


def newton(problem: ForceProblem, wrenches: Any, X0: Any, tol: float = 1e-11,
           max_iter: int = 100, trace: bool = False) -> NewtonRun:
    """Newton's method on Eq. 13 for B loads (``twin_newton``; see :mod:`twin.solvers.newton`).

    Args:
        problem: The fixture (its own load is ignored).
        wrenches: Loads w, (B, 6) [unit].
        X0: Starts strictly inside every cone, (B, N, k + 1) [unit]; G x = w is not needed.
        tol: Stop a case when its relative KKT residual is below ``tol`` (or right after a
            step predicting less decrease than phi's rounding, next to a cone boundary).
        max_iter: Iteration limit.
        trace: Record every iterate (B = 1 only).
    """
    W = _doubles(wrenches).reshape(-1, 6)
    B, count, size = len(W), problem.count, problem.size
    m = count * size
    X = np.array(X0, dtype=np.float64, order="C", copy=True).reshape(B, count, size)
    infos = ffi.new("twin_info[]", max(B, 1))
    record, c_trace = None, ffi.NULL
    if trace:
        if B != 1:
            raise ValueError("a trace needs a single case (B = 1)")
        record = (np.empty((max_iter,) + X.shape[1:]), np.empty(max_iter), np.empty(max_iter))
        c_trace = ffi.new("twin_trace *", {"capacity": max_iter, "x": core.writable(record[0]),
                                           "step": core.writable(record[1]),
                                           "phi": core.writable(record[2])})
    fx, opts, ws = fixture(problem), options(tol, max_iter), core.workspace(count, size)
    pw, px = core.doubles(W), core.writable(X)
    for b in range(B):
        lib.twin_newton(fx, pw + 6 * b, px + m * b, opts, infos + b, ws, c_trace)
    return NewtonRun.from_infos(X, infos, record)


@dataclass(frozen=True)
class ColdRun:
    """:func:`solve_cold`'s answer: Newton's run (B = 1, traced) from the closure start x0."""

    run: NewtonRun
    x0: Array
    phi0: float


_UNKNOWN = object()


def solve_cold(problem: ForceProblem, tol: float = 1e-11, max_iter: int = 100,
               weak: float = 1e-3) -> ColdRun | None:
    """The default cold solve in one call of the core (``twin_solve_cold``): the squeeze, the
    closure start from it and Newton's iterations (traced), for the problem's own load.

    The squeeze is computed once per fixture and kept as ``problem.squeeze``. None when the
    fixture needs a cone program instead: no closed-form squeeze (the program decides
    whether the fixture closes), a squeeze closing weakly (smallest cone margin below
    ``weak`` times its largest force: :data:`twin.initial.cone.WEAK_CLOSURE`), or a problem
    already known to have no squeeze.
    """
    cached = problem.__dict__.get("squeeze", _UNKNOWN)
    if cached is None:
        return None
    count, size = problem.count, problem.size
    known = cached is not _UNKNOWN
    squeeze = (np.ascontiguousarray(cached, dtype=np.float64) if known
               else np.empty((count, size)))
    x0, X = np.empty((count, size)), np.empty((1, count, size))
    record = (np.empty((max_iter, count, size)), np.empty(max_iter), np.empty(max_iter))
    views = [core.writable(a) for a in record]
    c_trace = ffi.new("twin_trace *", {"capacity": max_iter, "x": views[0], "step": views[1],
                                       "phi": views[2]})
    info = ffi.new("twin_info[]", 1)
    fx, px0 = fixture(problem), core.writable(x0)
    status = lib.twin_solve_cold(
        fx, core.doubles(_doubles(problem.wrench), 6, "w"),
        core.doubles(squeeze) if known else core.writable(squeeze), int(known), float(weak),
        px0, core.writable(X), options(tol, max_iter), info, core.workspace(count, size),
        c_trace)
    if status == lib.TWIN_COLD_NO_SQUEEZE:
        return None
    if not known and status in (lib.TWIN_COLD_SOLVED, lib.TWIN_COLD_WEAK_SQUEEZE):
        problem.__dict__["squeeze"] = squeeze  # the cached_property's own slot
    if status != lib.TWIN_COLD_SOLVED:
        return None
    return ColdRun(NewtonRun.from_infos(X, info, record), x0, float(lib.twin_phi(fx, px0)))


# --- rows and the barrier drivers ----------------------------------------------------------

@dataclass(frozen=True)
class Rows:
    r"""Linear inequality rows :math:`c_r \cdot x_{i(r)} \le d_r + e_r t`, one contact each.

    Attributes:
        contact: Contact index i(r) of each row, 0-based, (R,).
        c: Coefficients on that contact's components x_i, (R, k + 1) [row unit / objective unit].
        d: Bounds, (R,) [row unit].
        e: Coefficients of the scalar t, (R,) [row unit / t unit]; zero for a fixed bound.
            :func:`min_peak` needs every e_r >= 0 and one > 0 (t bounds the rows from above).
    """

    contact: NDArray[np.intc]
    c: Array
    d: Array
    e: Array

    def __post_init__(self) -> None:
        R = len(self.d)
        object.__setattr__(self, "contact", np.ascontiguousarray(self.contact, dtype=np.intc))
        object.__setattr__(self, "c", np.atleast_2d(_doubles(self.c)))
        object.__setattr__(self, "d", _doubles(self.d).reshape(R))
        object.__setattr__(self, "e", _doubles(np.broadcast_to(self.e, (R,))))
        if self.contact.shape != (R,) or self.c.shape[0] != R:
            raise ValueError(f"rows: {self.contact.shape[0]} contact indices and "
                             f"{self.c.shape[0]} rows of c for {R} bounds d")

    def values(self, x: Any) -> Array:
        """c_r . x_i(r) for contact components x (N, k + 1), (R,) [row unit]."""
        values: Array = np.einsum("rj,rj->r", self.c, np.asarray(x)[self.contact])
        return values

    def struct(self, size: int, t: float) -> tuple[Any, list[Any]]:
        """The core's ``twin_rows`` at t, and the views it points into (keep them alive)."""
        if self.c.shape[1] != size:
            raise ValueError(f"rows: c has {self.c.shape[1]} columns, the contacts {size}")
        R = len(self.d)
        views = [core.ints(self.contact, R, "rows.contact"), core.doubles(self.c, R * size,
                 "rows.c"), core.doubles(self.d, R, "rows.d"), core.doubles(self.e, R, "rows.e")]
        rows = ffi.new("twin_rows *", {"count": R, "contact": views[0], "c": views[1],
                                       "d": views[2], "e": views[3], "t": float(t)})
        return rows, views


@dataclass(frozen=True)
class BarrierSolution:
    """What :func:`limited` and :func:`min_peak` return.

    Attributes:
        x: Forces, (N, k + 1) [objective unit], inside every cone and every row.
        t: The rows' t: the given one (:func:`limited`) or t_final, the least t
            times (1 + t_rtol) (:func:`min_peak`) [t unit].
        phi: phi of Eq. 14 at x [objective unit].
        status: ``"converged"``, ``"max-iterations"``, ``"stalled"``, ``"not-interior"``
            (the start is outside a cone or a fixed row) or ``"invalid"``.
        iterations: Newton iterations over every stage of the barrier path.
        kkt: Relative KKT residual of the final problem (barrier-free: the complementarity
            mu_b R / |phi| included).
        nu: Multipliers of G x = w, (6,): grad phi + sum_r lambda_r c_r = G^T nu.
        slack: d_r + e_r t - c_r . x_i(r) per row, (R,) [row unit], >= 0.
        active: :func:`polish` only: the rows held as equalities at the answer, (R,) bool.
        multipliers: :func:`polish` only: lambda_r >= 0 of grad phi + sum_r lambda_r c_r =
            G^T nu (0 on free rows), (R,) [objective unit per row unit].
    """

    x: Array
    t: float
    phi: float
    status: str
    iterations: int
    kkt: float
    nu: Array
    slack: Array
    active: NDArray[np.bool_] | None = None
    multipliers: Array | None = None

    @property
    def converged(self) -> bool:
        return self.status == "converged"

    @classmethod
    def from_info(cls, info: Any, x: Array, slack: Array, active: NDArray[np.bool_] | None = None,
                  multipliers: Array | None = None) -> BarrierSolution:
        """The solution from the core's ``twin_info`` (read by field name)."""
        return cls(x, float(info.t), float(info.phi), STATUS.get(info.status, "invalid"),
                   int(info.iterations), float(info.kkt), core.array(info.nu), slack, active,
                   multipliers)


def barrier_options(tol: float = 1e-11, gap_rtol: float = 1e-10, t_rtol: float = 1e-9,
                    tie_break: bool = True, finish: bool = True) -> Any:
    """``twin_barrier_options`` with the core's defaults and the given fields set."""
    out = ffi.new("twin_barrier_options *")
    lib.twin_default_barrier_options(out)
    out.newton.tol = float(tol)
    out.gap_rtol = float(gap_rtol)
    out.t_rtol = float(t_rtol)
    out.tie_break = int(bool(tie_break))
    out.finish = int(bool(finish))
    return out


def _run_driver(solve: Any, problem: ForceProblem, rows: Rows, x0: Any, t: float,
                **settings: Any) -> BarrierSolution:
    count, size = problem.count, problem.size
    x = np.array(x0, dtype=np.float64, order="C", copy=True).reshape(count, size)
    slack = np.empty(len(rows.d))
    c_rows, views = rows.struct(size, t)
    info = ffi.new("twin_info *")
    solve(fixture(problem), core.doubles(_doubles(problem.wrench), 6, "w"), c_rows,
          core.writable(x), barrier_options(**settings), info, core.writable(slack),
          core.workspace(count, size, len(rows.d)))
    del views
    return BarrierSolution.from_info(info, x, slack)


def limited(problem: ForceProblem, rows: Rows, x0: Any, t: float = 0.0,
            gap_rtol: float = 1e-10, tol: float = 1e-11, finish: bool = True) -> BarrierSolution:
    r"""The Eq. 14 optimum within the rows: min phi s.t. G x = w, cones, c_r . x <= d_r + e_r t.

    A barrier path (``twin_solve_limited``): phi + mu_b sum -log s_r with mu_b -> 0, stopped
    when the barrier's bound on phi - phi*, mu_b R, is ``gap_rtol`` |phi|; then (``finish``)
    Newton's method on the rows the path found active (:func:`polish`), which ends on the
    optimum to rounding (its KKT residual, multipliers included, is about 1e-13). A start on
    the boundary of some rows (a previous answer) is finished directly.

    Args:
        problem: Fixture and load w (objective units).
        rows: The rows, t fixed at ``t``.
        x0: Start strictly inside every cone and row, (N, k + 1) [objective unit]; G x = w is
            not needed (e.g. :func:`closure_start`, or :func:`min_peak`'s answer).
        t: The rows' t.
        gap_rtol: Relative effect of the barrier on phi left at the end of the path.
        tol: Relative KKT tolerance of the last stage.
        finish: Run the active-set finish after the path.
    """
    return _run_driver(lib.twin_solve_limited, problem, rows, x0, t, gap_rtol=gap_rtol,
                       tol=tol, finish=finish)


def min_peak(problem: ForceProblem, rows: Rows, x0: Any, t_rtol: float = 1e-9,
             gap_rtol: float = 1e-10, tol: float = 1e-11,
             tie_break: bool = True) -> BarrierSolution:
    r"""The least t with c_r . x <= d_r + e_r t for every row, then Eq. 14 within it.

    With rows c_r . x = the linearised cylinder pressure of clamp i(r), e_r = 1, d_r = 0, t* is
    the least possible largest pressure. ``twin_solve_min_peak``: a barrier path on
    t / mu_b - sum log det P_i - sum log s_r (the gap t - t* <= mu_b (N (k + 1) + R)) to
    t* within t_rtol / 2, then :func:`limited` with the rows at t_final = t (1 + t_rtol / 2):
    among the forces whose rows stay within t_final (<= t* (1 + t_rtol)), the Eq. 14 optimum.

    Args:
        problem: Fixture and load w (objective units).
        rows: The rows; every e_r >= 0 and one > 0. Rows with e_r = 0 are fixed bounds and
            must hold strictly at x0.
        x0: Start strictly inside every cone, (N, k + 1) [objective unit].
        t_rtol: eps_t of t_final.
        gap_rtol, tol: As in :func:`limited`, for the tie-breaker.
        tie_break: Run the Eq. 14 tie-breaker; False: x is the t-path's last point (strictly
            inside the rows at t_final), for a caller that breaks the ties at another t.

    Returns:
        The solution; ``t`` is t_final (t* = t / (1 + t_rtol / 2)).
    """
    return _run_driver(lib.twin_solve_min_peak, problem, rows, x0, 0.0, t_rtol=t_rtol,
                       gap_rtol=gap_rtol, tol=tol, tie_break=tie_break)


def polish(problem: ForceProblem, rows: Rows, x0: Any, active: Any, t: float = 0.0
           ) -> BarrierSolution:
    r"""The limited optimum by Newton's method with the ``active`` rows as equalities.

    ``twin_polish_limited``: the rows marked active are held a few roundings inside their bound
    (c_r . x = d_r + e_r t - 16 eps |row|), the step is twin_newton's least-squares KKT step with
    those rows projected out of each contact's inverse-Hessian factor, and the active set is
    updated as the iterates and multipliers ask (a free row the step would cross is held, a
    held row with a negative multiplier freed). Its answer satisfies the KKT conditions of
    :func:`limited`'s problem. From the answer for nearby rows (the capacity at a nearby pose)
    and its active set it converges in 2 to 4 steps.

    Args:
        problem: Fixture and load w (objective units).
        rows: The rows, t fixed at ``t``.
        x0: Start strictly inside every cone, (N, k + 1) [objective unit]; G x = w and the
            active rows need not hold.
        active: Rows to hold first, (R,) bool.
        t: The rows' t.

    Returns:
        The solution with ``active`` and ``multipliers``; status ``"stalled"`` (x = x0) when the
        active set did not settle or the active rows leave no force that holds the load.
    """
    count, size = problem.count, problem.size
    R = len(rows.d)
    x = np.array(x0, dtype=np.float64, order="C", copy=True).reshape(count, size)
    slack = np.empty(R)
    held = np.ascontiguousarray(np.broadcast_to(np.asarray(active, dtype=bool), slack.shape),
                                dtype=np.intc)
    multipliers = np.empty(R)
    c_rows, views = rows.struct(size, t)
    info = ffi.new("twin_info *")
    lib.twin_polish_limited(fixture(problem), core.doubles(_doubles(problem.wrench), 6, "w"),
                            c_rows, core.writable(x), options(), info, core.writable(slack),
                            core.ints(held, R, "active", out=True), core.writable(multipliers),
                            core.workspace(count, size, R))
    del views
    return BarrierSolution.from_info(info, x, slack, held.astype(bool), multipliers)
