r"""Every objective with the skin's and the wall's upper bounds (:mod:`.bounds`).

Each objective is first solved as it is without bounds (Eq. 14 by Newton in the compiled
core, ``paper-limited`` and ``min-pressure`` by the core's chain). When that optimum meets
every bound it is the answer, unchanged. When a bound is violated the same objective is solved
in its exact cone form with the bounds (:func:`.socp.cone_program`, Clarabel): Eq. 14 for
``paper``; Eq. 14 within the arms' capacity for ``paper-limited``; the least peak pressure,
then Eq. 14 among the forces within :data:`twin.objectives.PEAK_RTOL` of it, for
``min-pressure``. The hardware-aware ones re-take the arms' rod-force map at the pose of each
answer until it settles (:func:`twin.objectives.pose.settle`), as the core does.

When no force meets the bounds, :func:`diagnose` finds the least common use t* of every
bound (min t with every bound row <= t times its limit) and names the bound, the clamp and
the relief, with by how much the load needs more (t* - 1): :class:`BoundExceeded`, exit 3.
"""

from __future__ import annotations

import time
from typing import Any

import numpy as np

from ..errors import InfeasibleLoad, SolverError
from ..objective import is_interior, phi
from ..problem import ForceProblem
from ..solvers import solve
from ..solvers.result import ForceResult, History
from .bounds import FIELDS, RELIEF, PartBounds
from .socp import ConeAnswer, ConeRows, cone_program

ACCEPT_RESIDUAL = 1e-7
"""Largest Clarabel residual max(r_prim, r_dual) of a converged answer (its tolerances are
1e-10; "AlmostSolved" answers within this are kept)."""


class BoundExceeded(InfeasibleLoad):
    """The friction cones (and the arms) hold the load, but not within the skin's or the
    wall's bounds.

    Attributes:
        family: ``"contact"``, ``"deflection"`` or ``"stress"``.
        clamp: The clamp's name where it binds.
        ratio: t*, the least use of the binding bound any holding force needs (> 1).
        needed, limit: What holding needs there and the bound, in ``unit``.
        unit: ``"N"``, ``"m"`` or ``"Pa"``.
        field: The scenario field of the bound.
        relief: What would relieve it.
        report: The part the JSON report adds (``json_fields()``, ``text_lines()``).
    """

    def __init__(self, message: str, *, wrench_N: Any, mu: float, family: str, clamp: str,
                 ratio: float, needed: float, limit: float, unit: str) -> None:
        super().__init__(message, wrench_N=wrench_N, unbalanced_wrench_N=[0.0] * 6,
                         min_mu=float("nan"), mu=mu)
        self.family, self.clamp, self.ratio = family, clamp, float(ratio)
        self.needed, self.limit, self.unit = float(needed), float(limit), unit
        self.field = FIELDS[family]
        self.relief = RELIEF[family]
        self.report = _ExceededReport(self)


class _ExceededReport:
    def __init__(self, error: BoundExceeded):
        self.error = error

    def json_fields(self) -> tuple[dict[str, Any], None]:
        e = self.error
        return {"part": {"binding_bound": f"{e.family} at {e.clamp}", "bound_field": e.field,
                         "needed_over_bound": e.ratio, "needed": e.needed, "bound": e.limit,
                         "unit": e.unit, "relief": e.relief}}, None

    def text_lines(self) -> list[str]:
        return []


def bound_rows(bounds: PartBounds, scaled_by_t: bool = False) -> ConeRows:
    """The bounds as cone-program rows: each row over its limit <= 1 (or <= t)."""
    N, size = bounds.count, bounds.size
    n = N * size
    rows = ConeRows.empty(n)
    one, e = (0.0, 1.0) if scaled_by_t else (1.0, 0.0)
    if bounds.normal_max is not None:
        A = np.zeros((N, n))
        A[np.arange(N), np.arange(N) * size] = 1.0 / bounds.normal_max
        rows = rows.add(A, one, e)
    if "deflection" in bounds.active:
        assert bounds.deflection_rows is not None and bounds.max_deflection_m is not None
        D = bounds.deflection_rows / bounds.max_deflection_m
        rows = rows.add(np.vstack([D, -D]), one, e)
    if "stress" in bounds.active:
        assert bounds.stress_rows is not None and bounds.max_stress_Pa is not None
        F = bounds.von_mises_factor
        cones = [F @ bounds.stress_rows[p, s] / bounds.max_stress_Pa
                 for p in range(N) for s in range(2)]
        rows = rows.add_cones(cones, scaled_by_t=scaled_by_t)
    return rows


def merge_rows(a: ConeRows, b: ConeRows) -> ConeRows:
    """The rows of a and b together."""
    out = a.add(b.A, b.b, b.e) if len(b.b) else a
    return out.add_cones(b.socs, scaled_by_t=b.socs_t) if b.socs else out


UNITS = {"contact": ("N", 1e-3, "kN"), "deflection": ("m", 1e3, "mm"),
         "stress": ("Pa", 1e-6, "MPa")}


def diagnose(problem: ForceProblem, bounds: PartBounds, fixed: ConeRows | None = None,
             what: str = "the load") -> BoundExceeded | None:
    """Why no holding force meets the bounds: the least common use t* of every bound (with
    ``fixed`` rows, e.g. the arms' capacity, kept), the bound and clamp that bind at t*.
    None when t* <= 1 (the bounds can be met)."""
    rows = bound_rows(bounds, scaled_by_t=True)
    if fixed is not None:
        rows = merge_rows(rows, fixed)
    least = cone_program(problem, rows, minimise="t")
    if not least.solved or least.x is None or least.t is None:
        return None
    if least.t <= 1.0 + 1e-9:
        return None
    ratios = bounds.ratios(least.x)
    family, clamp = max(((f, int(np.argmax(r))) for f, r in ratios.items()),
                        key=lambda fc: ratios[fc[0]][fc[1]])
    t_star = float(least.t)
    unit, factor, shown = UNITS[family]
    if family == "contact":
        assert bounds.normal_max is not None and bounds.contact_pressure_Pa is not None
        limit = float(bounds.normal_max[clamp]) * bounds.scale
        what_bound = (f"the {limit * factor:.3f} {shown} normal force at which its "
                      f"{bounds.normal_cause[clamp]} reaches its bound "
                      f"({FIELDS[family]} = {bounds.contact_pressure_Pa / 1e6:.4g} MPa)")
        quantity = "normal force"
    elif family == "deflection":
        assert bounds.max_deflection_m is not None
        limit = float(bounds.max_deflection_m)
        what_bound = f"{FIELDS[family]} = {limit * factor:.4g} {shown}"
        quantity = "radial deflection"
    else:
        assert bounds.max_stress_Pa is not None
        limit = float(bounds.max_stress_Pa)
        what_bound = (f"{FIELDS[family]} / part.stress_safety_factor = "
                      f"{limit * factor:.4g} {shown}")
        quantity = "von Mises stress"
    needed = t_star * limit
    name = bounds.names[clamp]
    message = (f"the {family} bound binds at {name}: holding {what} needs at least "
               f"{needed * factor:.4g} {shown} of {quantity} there, {100 * (t_star - 1):.3g} % "
               f"above {what_bound}; relief: {RELIEF[family]}")
    return BoundExceeded(message, wrench_N=problem.wrench_N, mu=problem.mu, family=family,
                         clamp=name, ratio=t_star, needed=needed, limit=limit, unit=unit)


def _raise_for(problem: ForceProblem, bounds: PartBounds, answer: ConeAnswer,
               fixed: ConeRows | None, what: str) -> None:
    if answer.solved:
        return
    if answer.infeasible:
        error = diagnose(problem, bounds, fixed)
        if error is not None:
            raise error
    raise SolverError(f"{what}: the cone program with the bounds ended {answer.status} after "
                      f"{answer.iterations} iterations")


def result_of(problem: ForceProblem, answer: ConeAnswer, start: np.ndarray, *, kind: str,
              message: str, wall_time_s: float, capacity: Any = None) -> ForceResult:
    """A ForceResult of a cone-program answer (method ``"clarabel"``)."""
    assert answer.x is not None
    x = answer.x
    history = History()
    history.append(start, float(phi(start, problem.mu, problem.wp, problem.wi)), 0.0)
    history.append(x, float(answer.phi), 1.0)
    # Clarabel's "AlmostSolved" (its reduced tolerances) with residuals still small is an answer
    converged = (answer.solved and answer.residual <= ACCEPT_RESIDUAL
                 and bool(is_interior(x, problem.mu)))
    return ForceResult(
        problem=problem, x=x, objective=float(answer.phi), converged=converged,
        status="converged" if converged else "stalled", message=message,
        iterations=answer.iterations, method="clarabel", init="bounded", history=history,
        kkt_residual=answer.residual, multipliers=np.asarray(answer.nu), start_x=start,
        wall_time_s=wall_time_s, objective_kind=kind, capacity=capacity)


def solve_paper(problem: ForceProblem, bounds: PartBounds, *, method: str = "newton",
                init: Any = None, tol: float | None = None, max_iter: int | None = None,
                callback: Any = None) -> ForceResult:
    """Eq. 14 with the bounds: Newton's optimum when it meets them, else the cone program's.

    Raises:
        BoundExceeded: no holding force meets the bounds (the bound, clamp and relief named).
        InfeasibleLoad: the friction cones do not hold the load at all.
    """
    t0 = time.perf_counter()
    result = solve(problem, method=method, init=init, tol=tol, max_iter=max_iter,
                   callback=callback)
    if not bounds.any or bounds.satisfied(result.x):
        return result
    answer = cone_program(problem, bound_rows(bounds))
    _raise_for(problem, bounds, answer, None, "paper")
    return result_of(problem, answer, result.x, kind="paper", wall_time_s=time.perf_counter()
                     - t0, message=f"Eq. 14 with the part's bounds (Clarabel, {answer.iterations}"
                     f" iterations): the unbounded optimum broke {_broken(bounds, result.x)}")


def _broken(bounds: PartBounds, x: np.ndarray) -> str:
    worst = bounds.worst(x)
    assert worst is not None
    family, clamp, ratio = worst
    return f"the {family} bound at {bounds.names[clamp]} by {100 * (ratio - 1):.3g} %"


def solve_hardware(problem: ForceProblem, kind: str, arms: Any, gravity_mps2: Any, init: Any,
                   bounds: PartBounds) -> ForceResult:
    """``paper-limited`` or ``min-pressure`` with the bounds (see the module doc).

    Raises:
        BoundExceeded, CapacityExceeded, InfeasibleLoad.
    """
    from ..arm.capacity import capacity_rows, cylinder_map, pressure_rows
    from ..objectives import PEAK_RTOL, CapacityReport, solve_objective
    from ..objectives.pose import settle
    from ..objectives.report import rating_pressure_Pa
    from ..objectives.solve import CAPACITY_RESERVE

    t0 = time.perf_counter()
    result = solve_objective(problem, kind, arms, gravity_mps2=gravity_mps2, init=init)
    if not bounds.any or bounds.satisfied(result.x):
        return result
    gravity = np.asarray(arms.default_gravity_mps2 if gravity_mps2 is None else gravity_mps2,
                         dtype=float)
    reference = float(arms.arrays.supply_Pa.max())
    limits = bound_rows(bounds)
    N, size = problem.count, problem.size

    def step(cmap: Any) -> Any:  # a ConeAnswer (x is set: the program solved)
        with_pressure = limits.add_rows(pressure_rows(problem, cmap), size, N)
        least = cone_program(problem, with_pressure, minimise="t")
        _raise_for(problem, bounds, least, None, kind)
        assert least.t is not None
        if kind == "min-pressure":
            answer = cone_program(problem, with_pressure, t=least.t * (1.0 + PEAK_RTOL))
        else:
            capacity = capacity_rows(problem, cmap, scale=1.0 - CAPACITY_RESERVE)
            fixed = ConeRows.empty(N * size).add_rows(capacity, size, N)
            answer = cone_program(problem, merge_rows(limits, fixed))
            _raise_for(problem, bounds, answer, fixed, kind)
        _raise_for(problem, bounds, answer, None, kind)
        object.__setattr__(answer, "t", float(least.t))  # the least peak, for the report
        return answer

    settled = settle(arms, problem, gravity, step, result.x, reference_Pa=reference)
    answer = settled.answer
    assert answer.x is not None and answer.t is not None
    forces = problem.to_object_frame(answer.x)
    own = cylinder_map(arms.arrays, settled.q, gravity)
    least_Pa = answer.t * reference
    capacity = CapacityReport(problem.names, kind, own.pressure_Pa(forces),
                              arms.arrays.supply_Pa.copy(), least_Pa, settled.cmap,
                              answer.t * (1.0 + PEAK_RTOL) if kind == "min-pressure" else None,
                              rating_pressure_Pa(arms.arrays), settled.converged)
    message = (f"{kind} with the part's bounds (Clarabel, {settled.rounds} pose rounds, the "
               f"capacity at the answer's own pose to {settled.error_Pa:.1e} Pa): the unbounded "
               f"optimum broke {_broken(bounds, result.x)}; least peak pressure "
               f"{least_Pa / 1e5:.4f} bar")
    out = result_of(problem, answer, result.x, kind=kind, message=message,
                    wall_time_s=time.perf_counter() - t0, capacity=capacity)
    if not settled.converged:
        out.converged = False
        out.status = "stalled"
    return out
