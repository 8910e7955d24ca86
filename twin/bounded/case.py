r"""One load case with the pad and the part: the patch model's rounds and the bounds.

``contact_model = "patch"`` is soft contact whose torsion length e comes from the felt patch
at each clamp's normal force (:class:`twin.contact.table.PatchTable`): e depends on f_n and
f_n on e, so the case is solved in rounds, as the arm statics' pose rounds are: solve with e,
look e(f_n) up, solve again (warm started), until e moves by less than
:data:`E_RTOL` of itself (2 to 4 rounds: e grows about as f_n^(1/3)).

:func:`solve_case` runs the objective (with the part's bounds, :mod:`.solve`) inside those
rounds and returns the problem solved, the result and a :class:`PartReport`: the JSON's
``part`` and per clamp ``contact_patch`` and ``radial_deflection_m``.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, TypeVar

import numpy as np

from ..errors import InfeasibleLoad
from ..problem import ForceProblem
from ..scenario import Scenario
from ..solvers import solve
from ..solvers.result import ForceResult
from .bounds import PartBounds, part_bounds
from .solve import solve_hardware, solve_paper

OutcomeT = TypeVar("OutcomeT")
"""A :class:`twin.pipeline.Outcome` (the pipeline is the layer above)."""

E_RTOL = 1e-9
"""The patch rounds stop when max |e_new - e| <= E_RTOL max e."""

MAX_ROUNDS = 30


def needs_bounded(scenario: Scenario) -> bool:
    """True when the case needs this module: a wall, a bound, or the patch model."""
    part = scenario.part
    return (scenario.has_wall or part.allowable_contact_pressure_Pa is not None
            or scenario.fixture.contact_model == "patch")


@dataclass(frozen=True)
class PartReport:
    """What the pad and the part do at a result's forces.

    Attributes:
        names: Clamp names.
        bounds: The bounds (:class:`.bounds.PartBounds`).
        x: The forces, (N, k + 1) [objective unit].
        patch: The felt patch at each pad's normal force (:class:`twin.contact.patch.
            PatchResult`), when ``contact_model = "patch"``; else None.
        patch_rounds: Rounds the patch model took (0 without it).
    """

    names: tuple[str, ...]
    bounds: PartBounds
    x: np.ndarray
    patch: Any = None
    patch_rounds: int = 0

    @property
    def deflection_m(self) -> np.ndarray | None:
        return self.bounds.deflection_m(self.x)

    @property
    def max_radial_deflection_m(self) -> float | None:
        w = self.deflection_m
        return None if w is None else float(np.abs(w).max())

    @property
    def max_stress_Pa(self) -> float | None:
        vm = self.bounds.von_mises_Pa(self.x)
        return None if vm is None else float(vm.max())

    @property
    def binding_bound(self) -> str | None:
        """``deflection at clamp_3`` for the first bound met within 1e-6, or None."""
        binding = self.bounds.binding(self.x, rtol=1e-6)
        if not binding:
            return None
        return ", ".join(self.bounds.describe(f, i) for f, i in binding)

    def json_fields(self) -> tuple[dict[str, Any], list[dict[str, Any]]]:
        top = {"part": {"max_radial_deflection_m": self.max_radial_deflection_m,
                        "max_stress_Pa": self.max_stress_Pa,
                        "binding_bound": self.binding_bound,
                        "bounds": {
                            "max_radial_deflection_m": self.bounds.max_deflection_m,
                            "max_stress_Pa": self.bounds.max_stress_Pa,
                            "allowable_contact_pressure_Pa": self.bounds.contact_pressure_Pa},
                        "patch_rounds": self.patch_rounds}}
        clamps: list[dict[str, Any]] = [{} for _ in self.names]
        w = self.deflection_m
        if w is not None:
            for c, value in zip(clamps, w.tolist()):
                c["radial_deflection_m"] = value
        if self.patch is not None:
            p = self.patch
            for i, c in enumerate(clamps):
                c["contact_patch"] = {
                    "width_m": float(p.width_m[i]), "length_m": float(p.length_m[i]),
                    "area_m2": float(p.area_m2[i]),
                    "peak_pressure_Pa": float(p.peak_pressure_Pa[i]),
                    "centre_of_pressure_m": p.centre_of_pressure_m[i].tolist(),
                    "torsion_length_m": float(p.torsion_length_m[i])}
        return top, clamps

    def text_lines(self) -> list[str]:
        lines = []
        if self.max_radial_deflection_m is not None and self.max_stress_Pa is not None:
            bound = self.bounds.max_deflection_m
            lines.append(f"wall: largest radial deflection at a pad "
                         f"{1e3 * self.max_radial_deflection_m:.4f} mm"
                         + ("" if bound is None else f" (bound {1e3 * bound:.4g} mm)")
                         + f"; largest von Mises stress {self.max_stress_Pa / 1e6:.3f} MPa"
                         + ("" if self.bounds.max_stress_Pa is None else
                            f" (bound {self.bounds.max_stress_Pa / 1e6:.4g} MPa)"))
        if self.patch is not None:
            p = self.patch
            i = int(np.argmax(p.peak_pressure_Pa))
            lines.append(f"felt patch ({self.patch_rounds} rounds): peak skin pressure "
                         f"{p.peak_pressure_Pa[i] / 1e6:.3f} MPa at {self.names[i]}, strip "
                         f"{1e3 * p.width_m[i]:.1f} mm wide; e {1e3 * p.torsion_length_m.min():.1f}"
                         f" to {1e3 * p.torsion_length_m.max():.1f} mm")
        if self.bounds.contact_pressure_Pa is not None and self.patch is None:
            use = self.bounds.ratios(self.x)["contact"]
            lines.append(f"skin: normal force up to {100 * use.max():.1f} % of the pressure "
                         f"bound's ({self.bounds.contact_pressure_Pa / 1e6:.4g} MPa)")
        binding = self.binding_bound
        if binding:
            lines.append(f"binding bound: {binding}")
        return lines


def _inner(problem: ForceProblem, bounds: PartBounds, kind: str, model: Any, gravity: Any,
           method: str, init: Any, tol: float | None, max_iter: int | None, callback: Any
           ) -> ForceResult:
    if kind == "paper":
        if not bounds.any:
            return solve(problem, method=method, init=init, tol=tol, max_iter=max_iter,
                         callback=callback)
        return solve_paper(problem, bounds, method=method, init=init, tol=tol,
                           max_iter=max_iter, callback=callback)
    from ..errors import ScenarioError

    if model is None:
        raise ScenarioError("objective.kind", f"{kind!r} needs the arm model (arms=False given)")
    if method != "newton":
        raise ScenarioError("method",
                            f"objective {kind!r} is solved by newton only, not {method!r}")
    if not bounds.any:
        from ..objectives import solve_objective

        return solve_objective(problem, kind, model, gravity_mps2=gravity, init=init)
    return solve_hardware(problem, kind, model, gravity, init, bounds)


_TABLES: dict[tuple[Any, ...], Any] = {}
"""PatchTables by (local radii, pad, felt): built once per pad type and process."""


def patch_table(scenario: Scenario) -> Any:
    """The scenario's pads on a grid of normal forces (:class:`twin.contact.table.PatchTable`),
    untilted (the wrist adapts the pad to the part's tangent plane). Pads of one local radius
    share one row (built once, kept in memory per radii, pad and felt)."""
    from ..contact.table import PatchTable

    radii = np.round(scenario.contact_radii_m, 12)
    pad, felt = scenario.pad(), scenario.felt()
    key = (tuple(radii), pad, felt)
    if key not in _TABLES:
        unique, index = np.unique(radii, return_inverse=True)
        one = PatchTable.build(unique, pad, felt)
        _TABLES[key] = PatchTable(
            normal_force_N=one.normal_force_N[index], torsion_length_m=one.torsion_length_m[index],
            centre_of_pressure_m=one.centre_of_pressure_m[index],
            peak_pressure_Pa=one.peak_pressure_Pa[index], width_m=one.width_m[index],
            torsional_stiffness_Nm_per_rad=one.torsional_stiffness_Nm_per_rad[index],
            top_compression_m=one.top_compression_m, felt=one.felt, grid=one.grid[index])
    return _TABLES[key]


def with_torsion(problem: ForceProblem, torsion_length_m: np.ndarray) -> ForceProblem:
    """The same fixture and load with another e per contact: the frames, names and rank check
    kept, the matrices that depend on e (G_i, G, its range, the core's struct, the squeeze)
    built again on first use."""
    new = object.__new__(ForceProblem)
    new.__dict__.update({k: v for k, v in problem.__dict__.items()
                         if k not in ("blocks", "G", "range_basis", "rank", "squeeze")
                         and not k.startswith("_core_")})
    new.__dict__["torsion_length_m"] = np.asarray(torsion_length_m, dtype=float)
    return new


def solve_case(scenario: Scenario, *, wrench_N: Any = None, kind: str = "paper",
               model: Any = None, gravity: Any = None, method: str = "newton", init: Any = None,
               tol: float | None = None, max_iter: int | None = None, callback: Any = None,
               influence: Any = None) -> tuple[ForceProblem, ForceResult, PartReport]:
    """Solve one load case with the patch model's rounds and the part's bounds.

    Returns:
        (problem solved, its result, the :class:`PartReport` at its forces).

    Raises:
        BoundExceeded: no holding force meets the bounds; InfeasibleLoad, CapacityExceeded as
            the objectives.
    """
    problem = scenario.problem(wrench_N=wrench_N)
    bounds = part_bounds(scenario, problem, influence)
    if scenario.fixture.contact_model != "patch":
        result = _inner(problem, bounds, kind, model, gravity, method, init, tol, max_iter,
                        callback)
        return problem, result, PartReport(problem.names, bounds, result.x)
    table = patch_table(scenario)
    e = np.full(problem.count, scenario.fixture.soft_contact_length_m)
    start = init
    first = scenario.problem(wrench_N=wrench_N, torsion_length_m=e)
    for rounds in range(1, MAX_ROUNDS + 1):
        problem = first if rounds == 1 else with_torsion(first, e)
        result = _inner(problem, bounds, kind, model, gravity, method, start, tol, max_iter,
                        callback)
        normal = np.maximum(result.normal_forces_N, 0.0)
        try:
            e_new = table.torsion_length(normal)
        except ValueError as exc:  # beyond the table's top: the felt is crushed
            raise InfeasibleLoad(
                f"felt patch: {exc}; relief: more clamps, a larger pad or a thicker felt",
                wrench_N=problem.wrench_N, unbalanced_wrench_N=[0.0] * 6,
                min_mu=float("nan"), mu=problem.mu) from None
        moved = float(np.abs(e_new - e).max())
        if moved <= E_RTOL * float(e_new.max()):
            break
        e = e_new
        start = result if method == "newton" else init
    result.message += f"; patch model: e settled in {rounds} rounds (to {moved:.1e} m)"
    patch = _LazyPatch(normal, scenario.contact_radii_m, scenario.pad(), scenario.felt())
    return problem, result, PartReport(problem.names, bounds, result.x, patch, rounds)


class _LazyPatch:
    """The felt patch at the answer's normal forces, solved when first read (a report's, not
    the solve's cost: 1.5 ms for 8 pads)."""

    def __init__(self, normal_N: Any, radii_m: Any, pad: Any, felt: Any) -> None:
        self._args = (normal_N, radii_m, pad, felt)
        self._result: Any = None

    def __getattr__(self, name: str) -> Any:
        if name.startswith("_"):
            raise AttributeError(name)
        if self._result is None:
            from ..contact.patch import felt_patch

            self._result = felt_patch(*self._args)
        return getattr(self._result, name)


def with_bounded_capacity(outcome: OutcomeT) -> OutcomeT:
    """The outcome with its capacity report's least supply pressure taken within the part's
    bounds (the bounded ``min-pressure`` answer's peak): without them the least-pressure forces
    may break a bound that the objective's own answer meets. Unchanged without bounds, arms or
    a capacity report, or when the report came from a bounded ``min-pressure`` solve itself."""
    from dataclasses import replace

    o: Any = outcome
    part, capacity, arms = o.part, o.capacity, o.arms
    if part is None or capacity is None or arms is None or not part.bounds.any:
        return outcome
    if o.result is None or o.result.method == "clarabel" and (
            o.objective_kind == "min-pressure"):
        return outcome
    least = solve_hardware(o.problem, "min-pressure", arms, o.gravity_mps2, o.result,
                           part.bounds)
    if least.capacity is None:
        return outcome
    bounded = least.capacity.min_supply_pressure_Pa
    out: OutcomeT = replace(o, capacity=replace(capacity, min_supply_pressure_Pa=bounded))
    return out
