"""Solvers of the clamping-force problem, chosen by name as in ``scipy.optimize``.

=============== =============================================================
``newton``       exact: Newton's method on the block structure (default)
``safe-flow``    the paper's flow direction, step kept inside the cones
``paper-flow``   Eqs. 15 to 17 as written (heuristic step, tolerance 0.001)
=============== =============================================================

:func:`solve` runs one, from a start chosen by ``init`` (an initial-value
algorithm's name, a :class:`~twin.initial.Start`, or a previous
:class:`ForceResult` to warm-start from), and returns one :class:`ForceResult`.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable
from typing import TYPE_CHECKING, Any

import numpy as np

from ..errors import SolverError
from ..initial import Start, default_start, initial_force, project_to_equilibrium
from ..initial.cone import WEAK_CLOSURE
from ..objective import gradient, is_interior, phi
from ..problem import ForceProblem
from . import native
from .backend import STATUSES, Method, MethodOutcome
from .newton import newton_method, newton_outcome
from .result import ForceResult, History, Iterate

if TYPE_CHECKING:
    from ..scenario import Scenario


def _flow(name: str) -> Callable[..., MethodOutcome]:
    """The flow method ``name`` of :mod:`.flow`, imported on first use (it needs scipy.linalg)."""

    def run(problem: ForceProblem, x0: np.ndarray, **options: Any) -> MethodOutcome:
        from . import flow

        outcome: MethodOutcome = getattr(flow, name)(problem, x0, **options)
        return outcome

    return run


METHODS: dict[str, Method] = {
    m.name: m
    for m in (
        Method("newton", newton_method, 1e-11, 100,
               "exact: Newton's method on the block structure (default)"),
        Method("safe-flow", _flow("safe_flow"), 1e-9, 100000,
               "the paper's flow direction, step kept inside the cones"),
        Method("paper-flow", _flow("paper_flow"), 1e-3, 20000,
               "Eqs. 15 to 17 as written (heuristic step, tolerance 0.001)"),
    )
}
"""Registered methods by name; :func:`solve` picks one with ``method=``."""


def _kkt(problem: ForceProblem, x: np.ndarray) -> tuple[float, np.ndarray]:
    g = gradient(x, problem.mu, problem.wp, problem.wi).ravel()
    Q = problem.range_basis
    g_floor = np.sqrt(problem.count) * problem.wp * problem.size * problem.mu  # |grad W_p tr(P)|
    dual = np.linalg.norm(g - Q @ (Q.T @ g)) / max(np.linalg.norm(g), g_floor)
    r = problem.wrench - problem.wrench_of(x)
    primal = np.linalg.norm(r) / max(np.linalg.norm(problem.wrench), np.abs(problem.G).max())
    nu = np.linalg.lstsq(problem.G.T, g, rcond=None)[0]
    return float(max(dual, primal)), nu


def _start(problem: ForceProblem, init: Any, method: str) -> tuple[np.ndarray, str]:
    if init is None:
        init = default_start(problem)
    if isinstance(init, str):
        start = initial_force(problem, init)
        return start.x, start.method
    if isinstance(init, Start):
        return np.asarray(init.x, dtype=float), init.method
    if isinstance(init, ForceResult):
        # A previous optimum, generally for another load.
        if init.x.shape != (problem.count, problem.size):
            raise SolverError(
                f"warm start has shape {init.x.shape}, "
                f"the problem needs {(problem.count, problem.size)}"
            )
        if method == "newton":
            return init.x.copy(), "warm"
        x = project_to_equilibrium(problem, init.x)
        if not is_interior(x, problem.mu):
            name = default_start(problem)
            return initial_force(problem, name).x, name
        return x, "warm"
    raise SolverError(f"init must be a name, a Start or a ForceResult, not {type(init).__name__}")


def solve(
    problem: ForceProblem | Scenario,
    method: str = "newton",
    init: Any = None,
    *,
    tol: float | None = None,
    max_iter: int | None = None,
    callback: Callable[[Iterate], None] | None = None,
) -> ForceResult:
    """Solve the clamping-force problem.

    Args:
        problem: A :class:`~twin.problem.ForceProblem` or a :class:`~twin.scenario.Scenario`.
        method: ``"newton"``, ``"safe-flow"`` or ``"paper-flow"``.
        init: Initial-value algorithm name (``"closure"``, ``"cone"``, ...), a Start, or
            a previous ForceResult to warm-start from; None (default): the closure start
            for a fixture with force closure, else the cone start.
        tol: Stopping tolerance (method's default if None).
        max_iter: Iteration limit (method's default if None).
        callback: Called with an :class:`Iterate` after every iteration; raising
            StopIteration ends the solve (status ``"stopped"``).

    Returns:
        The result; ``converged`` is False unless the method's test was met
        strictly inside every cone.

    Raises:
        InfeasibleLoad: no strictly feasible force balances the load.
        SolverError: unknown method or init.
    """
    if not isinstance(problem, ForceProblem):
        problem = problem.problem()
    try:
        entry = METHODS[method]
    except KeyError:
        known = ", ".join(repr(m) for m in METHODS)
        raise SolverError(f"unknown method {method!r}; known: {known}") from None
    tol = entry.tol if tol is None else tol
    max_iter = entry.max_iter if max_iter is None else max_iter
    t0 = time.perf_counter()
    cold = (native.solve_cold(problem, tol, max_iter, WEAK_CLOSURE)
            if method == "newton" and init is None else None)
    if cold is not None:  # squeeze, start and iterations in one call of the core
        x0, init_name, phi0 = cold.x0, "closure", cold.phi0
    else:
        x0, init_name = _start(problem, init, method)
        if not is_interior(x0, problem.mu):
            raise SolverError(
                f"the start from {init_name!r} is not strictly inside every friction cone")
        phi0 = float(phi(x0, problem.mu, problem.wp, problem.wi))

    history = History()
    history.append(x0, phi0, 0.0)
    last = {"x": x0}

    def on_iterate(it: int, x: np.ndarray, f: float, alpha: float) -> None:
        history.append(x, f, alpha)
        last["x"] = x
        if callback is not None:
            callback(Iterate(it, np.array(x, copy=True), float(f)))

    try:
        if method == "newton":  # the core's traced run: the history in one piece, no replay
            run = cold.run if cold is not None else native.newton(
                problem, problem.wrench[None], x0[None], tol=tol, max_iter=max_iter, trace=True)
            out = newton_outcome(run, tol, on_iterate if callback is not None else None)
            if callback is None:
                history.extend(run.trace_x, run.trace_phi, run.trace_step)
        else:
            out = entry.run(problem, x0, tol=tol, max_iter=max_iter, on_iterate=on_iterate)
    except StopIteration:
        x = np.array(last["x"], copy=True)
        iterations = len(history.objective) - 1
        out = MethodOutcome(x, float(phi(x, problem.mu, problem.wp, problem.wi)), iterations,
                            "stopped", f"{method} stopped by the callback after {iterations} "
                            "iterations")
    if method == "newton" and out.status != "converged" and init_name == "warm":
        # A warm start far from the new optimum: start over from the fixture's own start.
        return solve(problem, method, None, tol=tol, max_iter=max_iter, callback=callback)
    if out.kkt_residual is None or out.multipliers is None:
        kkt, nu = _kkt(problem, out.x)
    else:
        kkt, nu = out.kkt_residual, out.multipliers
    x = np.asarray(out.x)
    # the core's phi is finite exactly when every contact is strictly inside its cone
    interior = (math.isfinite(out.objective) if method == "newton"
                else bool(is_interior(x, problem.mu)))
    return ForceResult(
        problem=problem,
        x=x,
        objective=float(out.objective),
        converged=out.status == "converged" and interior,
        status=out.status,
        message=out.message,
        iterations=int(out.iterations),
        method=method,
        init=init_name,
        history=history,
        kkt_residual=kkt,
        multipliers=nu,
        start_x=x0,
        wall_time_s=time.perf_counter() - t0,
    )


def result_from_forces(problem: ForceProblem, forces_N: np.ndarray, *, method: str,
                       message: str, iterations: int = 0, converged: bool = True) -> ForceResult:
    """A ForceResult for forces computed elsewhere (an FMU, a file): phi and KKT evaluated here.

    Args:
        problem: The fixture and load the forces balance.
        forces_N: Force each clamp exerts on the part, object frame, (N, 3) [N].
        method: Where the forces come from, e.g. ``"fmu"``.
        message: What to say about them.
    """
    x = problem.from_object_frame(forces_N)
    f = float(phi(x, problem.mu, problem.wp, problem.wi))
    history = History()
    history.append(x, f, 0.0)
    kkt, nu = _kkt(problem, x) if np.isfinite(f) else (np.inf, np.zeros(6))
    return ForceResult(
        problem=problem, x=x, objective=f, converged=converged and bool(np.isfinite(f)),
        status="converged" if converged else "given", message=message, iterations=iterations,
        method=method, init="given", history=history, kkt_residual=kkt, multipliers=nu,
        start_x=x,
    )


__all__ = [
    "METHODS",
    "STATUSES",
    "ForceResult",
    "History",
    "Iterate",
    "Method",
    "MethodOutcome",
    "result_from_forces",
    "solve",
]
