r"""The one chain every caller runs: scenario -> force targets -> arm statics -> consumers.

A scenario gives the contact frames and the clamping matrix (:class:`~twin.problem.ForceProblem`);
the optimizer gives the force targets (:func:`twin.solve`, or a hardware-aware objective of
:mod:`twin.objectives`); the arm statics turn them into pressures
(:class:`~twin.arm.FixtureArms`). :func:`run` does that for one load, :func:`run_many` for a
sequence of loads on one fixture (a roll, a study's recorded cases), :func:`evaluate` for forces
computed elsewhere (an FMU, a file). Each returns an :class:`Outcome`, which the recorders, the
JSON and text reports and the exporters consume; none of them solves anything.

An infeasible load is an outcome too (``outcome.infeasible``), never an exception here: callers
decide what it means for them (the CLI exits 3, a recording logs why).
"""

from __future__ import annotations

from collections.abc import Callable, Iterable
from dataclasses import dataclass, replace
from typing import TYPE_CHECKING, Any

import numpy as np

from .errors import InfeasibleLoad, ScenarioError, SolverError
from .frames import roll_gravity
from .problem import ForceProblem
from .scenario import Scenario, check_load_range
from .solvers import ForceResult, Iterate, result_from_forces, solve

if TYPE_CHECKING:  # the arms (Pinocchio) and the objectives load only when a chain needs them
    from .arm import FixtureArms, FixtureStatics
    from .objectives import CapacityReport, Margin

Load = tuple[Any, Any]
"""One load case: (wrench w (6,) [N, N m], gravity (3,) [m/s^2] or None)."""


@dataclass(frozen=True)
class StepFailure:
    """An auxiliary step (the capacity report, the disturbance margin) that did not give an
    answer: the main answer (the force targets, the arms' statics) stands, and this says why
    the step has none beside it.

    Attributes:
        step: ``"capacity"`` or ``"margin"``.
        reason: What went wrong, in words (the solver's own message).
    """

    step: str
    reason: str

    def json_fields(self) -> tuple[dict[str, Any], None]:
        """``{"<step>": null, "<step>_error": reason}`` for the JSON report."""
        return {self.step: None, f"{self.step}_error": self.reason}, None

    def text_lines(self) -> list[str]:
        what = {"capacity": "no least supply pressure",
                "margin": "no disturbance margin"}.get(self.step, f"no {self.step}")
        return [f"{self.step}: {what} (the force targets above stand): {self.reason}"]


@dataclass(frozen=True)
class Outcome:
    """One load case through the chain.

    Attributes:
        scenario: The scenario.
        problem: The fixture and the load solved (``problem.wrench_N``, w [N, N m]).
        result: The force targets, or None when the load cannot be held.
        infeasible: Why the load cannot be held, or None.
        arms: The arm model, or None when the arms were not run.
        statics: The arms' equilibrium for ``result.forces_N`` (pressures, poses,
            :class:`~twin.arm.FixtureStatics`), or None.
        gravity_mps2: Gravity the arms felt, object frame, (3,) [m/s^2], or None.
        capacity: What the arms can deliver for this load (:mod:`twin.objectives`: each
            clamp's pressure against the supply, the least supply pressure that holds the
            load), when asked for.
        margin: The disturbance margin (:mod:`twin.objectives`), when asked for.
        objective_kind: The objective asked for (``"paper"``, ``"paper-limited"``,
            ``"min-pressure"``), also when the load could not be held.
        failures: The auxiliary steps asked for that gave no answer
            (:class:`StepFailure`: capacity, margin), each with its reason; the result and
            the statics stand.
        part: What the pad and the part do (:class:`twin.bounded.PartReport`: the wall's
            deflection and stress, the felt patch, the binding bound), when the scenario has
            a wall, a bound or the patch model; else None.
    """

    scenario: Scenario
    problem: ForceProblem
    result: ForceResult | None = None
    infeasible: InfeasibleLoad | None = None
    arms: FixtureArms | None = None
    statics: FixtureStatics | None = None
    gravity_mps2: np.ndarray | None = None
    capacity: CapacityReport | None = None
    margin: Margin | None = None
    objective_kind: str = "paper"
    failures: tuple[StepFailure, ...] = ()
    part: Any = None

    @property
    def feasible(self) -> bool:
        """True when the load is held (a result exists)."""
        return self.result is not None


def arm_model(scenario: Scenario, arms: FixtureArms | bool | None = True) -> FixtureArms | None:
    """The scenario's arms: ``True`` builds them, ``False``/None skips them, a model is reused.

    Raises:
        ScenarioError: a bad ``[arm]`` field (built before any solve, so it is bad input).
    """
    if arms is True:
        from .arm import FixtureArms

        return FixtureArms.from_scenario(scenario)
    return arms or None  # False and None both mean no arms


def run(
    scenario: Scenario,
    *,
    method: str = "newton",
    init: Any = None,
    objective: str | None = None,
    capacity: bool = False,
    margin: bool = False,
    wrench_N: Any = None,
    gravity_mps2: Any = None,
    arms: FixtureArms | bool | None = True,
    tol: float | None = None,
    max_iter: int | None = None,
    callback: Callable[[Iterate], None] | None = None,
) -> Outcome:
    """Solve one load case and run the arm statics on its force targets.

    Args:
        scenario: The scenario.
        method, init, tol, max_iter, callback: As for :func:`twin.solve` (Eq. 14 solves).
        objective: ``"paper"``, ``"paper-limited"`` or ``"min-pressure"``; default the
            scenario's ``[objective] kind``.
        capacity: Also report the arms' capacity (pressure against supply per clamp, the
            least supply pressure that holds the load; needs the arms).
        margin: Also compute the disturbance margin (needs the arms).
        wrench_N: Another load w, (6,) [N, N m] (default the scenario's).
        gravity_mps2: Gravity the arms feel, (3,) [m/s^2] (default the arms' own: the
            scenario's ``load.gravity_mps2`` or -Z0).
        arms: True (build the arms), False (no arm statics) or a FixtureArms to reuse.

    Returns:
        The outcome; ``outcome.infeasible`` is set when no force holds the load.
    """
    model = arm_model(scenario, arms)
    problem = scenario.problem(wrench_N=wrench_N)
    if wrench_N is not None:  # a load from elsewhere (a roll, a study): the scenario's range
        check_load_range(scenario, problem.wrench_N)
    gravity = _gravity(model, gravity_mps2)
    kind = objective or scenario.objective.kind
    part = None
    try:
        if _needs_bounded(scenario):  # the pad and the part (issue 23)
            from .bounded import solve_case

            problem, result, part = solve_case(
                scenario, wrench_N=wrench_N, kind=kind, model=model, gravity=gravity,
                method=method, init=init, tol=tol, max_iter=max_iter, callback=callback)
        elif kind == "paper":
            result = solve(problem, method=method, init=init, tol=tol, max_iter=max_iter,
                           callback=callback)
        else:
            result = _hardware_aware(problem, kind, model, gravity, method, init)
    except InfeasibleLoad as exc:
        return Outcome(scenario, problem, infeasible=exc, arms=model, gravity_mps2=gravity,
                       objective_kind=kind)
    outcome = _finish(scenario, problem, result, model, gravity, capacity, margin)
    if part is None:
        return outcome
    from .bounded import with_bounded_capacity

    return with_bounded_capacity(replace(outcome, part=part))


def _needs_bounded(scenario: Scenario) -> bool:
    from .bounded import needs_bounded

    return needs_bounded(scenario)


def evaluate(
    scenario: Scenario,
    forces_N: Any,
    *,
    wrench_N: Any,
    gravity_mps2: Any = None,
    method: str = "given",
    message: str = "forces given",
    iterations: int = 0,
    arms: FixtureArms | bool | None = True,
) -> Outcome:
    """The chain for clamp forces computed elsewhere: phi and KKT evaluated, arm statics run.

    Args:
        forces_N: Force each clamp exerts on the part, object frame, (N, 3) [N].
        wrench_N: The load w those forces balance, (6,) [N, N m].
        gravity_mps2, arms: As for :func:`run`.
        method, message, iterations: Where the forces come from, for the reports.
    """
    model = arm_model(scenario, arms)
    problem = scenario.problem(wrench_N=wrench_N)
    result = result_from_forces(problem, forces_N, method=method, message=message,
                                iterations=iterations)
    return _finish(scenario, problem, result, model, _gravity(model, gravity_mps2), False, False)


def run_many(scenario: Scenario, loads: Iterable[Load], *,
             arms: FixtureArms | bool | None = True, **options: Any) -> list[Outcome]:
    """:func:`run` over loads ``(wrench_N, gravity_mps2)`` on one fixture, the arms built once."""
    model = arm_model(scenario, arms)
    return [
        run(scenario, wrench_N=w, gravity_mps2=g, arms=model or False, **options)
        for w, g in loads
    ]


def rolling_loads(scenario: Scenario, angles_deg: Any) -> list[tuple[np.ndarray, np.ndarray]]:
    r"""(w, g) per roll angle: the ring turns the part by theta about X0.

    Gravity, fixed in the world and the scenario's g0 at theta = 0, reads
    :math:`g(\theta) = R_x(-\theta) g_0` in the object frame, and the clamps hold
    w = wrench - (m g, c x m g).

    Raises:
        ScenarioError: the scenario has no ``load.gravity_mps2``.
    """
    if scenario.load.gravity_mps2 is None:
        raise ScenarioError("load.gravity_mps2", f"{scenario.name}: rolling needs gravity")
    wrench = np.asarray(scenario.load.wrench, dtype=float)
    return [
        (wrench - scenario.weight_wrench_N(g), g)
        for g in roll_gravity(scenario.load.gravity_mps2, angles_deg)
    ]


def _gravity(model: FixtureArms | None, gravity_mps2: Any) -> np.ndarray | None:
    if gravity_mps2 is not None:
        return np.asarray(gravity_mps2, dtype=float)
    return None if model is None else np.asarray(model.default_gravity_mps2, dtype=float)


def _hardware_aware(problem: ForceProblem, kind: str, model: FixtureArms | None,
                    gravity: np.ndarray | None, method: str, init: Any) -> ForceResult:
    if model is None:
        raise ScenarioError("objective.kind", f"{kind!r} needs the arm model (arms=False given)")
    if method != "newton":
        raise ScenarioError("method",
                            f"objective {kind!r} is solved by newton only, not {method!r}")
    from .objectives import solve_objective

    return solve_objective(problem, kind, model, gravity_mps2=gravity, init=init)


def _finish(scenario: Scenario, problem: ForceProblem, result: ForceResult,
            model: FixtureArms | None, gravity: np.ndarray | None, capacity: bool,
            margin: bool) -> Outcome:
    statics = None if model is None else model.statics(result.forces_N, gravity_mps2=gravity)
    outcome = Outcome(scenario, problem, result, None, model, statics, gravity,
                      objective_kind=result.objective_kind)
    if not (capacity or margin):
        return outcome
    if model is None:
        raise ScenarioError("arms", "capacity and margin need the arm model (arms=False given)")
    from . import objectives

    failures: list[StepFailure] = []
    if capacity:
        try:
            outcome = replace(outcome, capacity=objectives.capacity_report(outcome))
        except SolverError as exc:  # the main answer stands; say why this one has none
            failures.append(StepFailure("capacity", str(exc)))
    if margin:
        try:
            outcome = replace(outcome, margin=objectives.disturbance_margin(outcome))
        except SolverError as exc:
            failures.append(StepFailure("margin", str(exc)))
    return replace(outcome, failures=tuple(failures)) if failures else outcome
