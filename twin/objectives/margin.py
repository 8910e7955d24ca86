r"""The disturbance margin: how much more load the fixture holds at its supply pressure.

With H the wrenches the clamps deliver within their friction cones and their arms'
capacity at the supply pressure (:mod:`.holdable`), and w the load:

- along each of the 12 signed axes e (force along +-X0, +-Y0, +-Z0 and moment about them),
  the largest extra wrench :math:`s^* = \max\{s : w + s e \in H\}` [N or N m];
- the worst direction over all wrenches, moments counted as the force at the part radius R
  (W = diag(1, 1, 1, 1/R, 1/R, 1/R)): :math:`\delta = \min_{|W d| = 1} s^*(d)`, the distance
  from w to the boundary of H [N of equivalent force], and its direction;
- the safety factor on the load, :math:`\lambda^* = \max\{\lambda : \lambda w \in H\}`
  (1 + s* along w itself): below 1 the load is not held at the supply pressure.

The clamp that limits a margin is the one whose capacity carries the largest multiplier
there (the margin grows fastest with its capacity). Each margin is solved with the capacity
taken at the arm poses of its own limiting forces (:func:`.pose.settle`), so the full
statics at those forces put the limiting clamp at its capacity.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np

from .. import core
from ..arm.capacity import capacity_slabs, cylinder_map
from ..core import ffi, lib
from .holdable import HoldableSet, Ray, margin_options
from .pose import Settled, settle_many
from .solve import hardware

if TYPE_CHECKING:
    from ..arm.capacity import CylinderMap
    from ..pipeline import Outcome
    from ..problem import ForceProblem

AXES: tuple[tuple[str, int, float], ...] = tuple(
    (f"{sign}{axis}0 {kind}", 3 * k + j, 1.0 if sign == "+" else -1.0)
    for k, kind in enumerate(("force", "moment"))
    for j, axis in enumerate("XYZ")
    for sign in "+-"
)
"""The 12 signed axes: (name, wrench component, sign), forces first."""


@dataclass(frozen=True)
class DirectionMargin:
    """The margin along one direction.

    Attributes:
        direction: ``"+Z0 force"``, ``"-X0 moment"``, or the worst direction in words.
        value: The largest extra load along it [N for forces and the worst, N m for moments],
            or None when the load itself is not held.
        unit: ``"N"`` or ``"N m"``.
        limiting_clamp: Name of the clamp that limits it, or None.
        wrench_N: The extra wrench at the limit, (6,) [N, N m].
        forces_N: Clamp forces that hold load plus extra, object frame, (N, 3) [N].
        slabs: The capacity (a, lo, hi) the margin was solved with (:mod:`.holdable`).
        settle_error_Pa: Largest pressure difference between that capacity and the full
            statics at ``forces_N`` [Pa].
    """

    direction: str
    value: float | None
    unit: str
    limiting_clamp: str | None
    wrench_N: np.ndarray
    forces_N: np.ndarray | None = None
    slabs: tuple[np.ndarray, np.ndarray, np.ndarray] | None = None
    settle_error_Pa: float = 0.0

    def json(self) -> dict[str, Any]:
        return {
            "direction": self.direction,
            "value": self.value,
            "unit": self.unit,
            "limiting_clamp": self.limiting_clamp,
            "wrench_N": self.wrench_N.tolist(),
        }


@dataclass(frozen=True)
class Margin:
    """The disturbance margin of one outcome (``twin solve --margin``).

    Attributes:
        held: The load is held at the supply pressure (safety factor above 1).
        supply_pressure_Pa: The supply the capacity is taken at [Pa] (the largest).
        radius_m: R, the part radius that weights moments [m].
        axes: The 12 signed axes (:data:`AXES`' order).
        worst: The worst direction, or None when the load is not held.
        safety_factor: lambda*: the arms hold lambda* times the load.
        force_unit: The scenario's unit for printing (``"kN"``).
    """

    held: bool
    supply_pressure_Pa: float
    radius_m: float
    axes: tuple[DirectionMargin, ...]
    worst: DirectionMargin | None
    safety_factor: float
    force_unit: str = "kN"

    def json_fields(self) -> tuple[dict[str, Any], None]:
        """``{"margin": {...}}`` for the JSON report (SI units); nothing per clamp."""
        return {
            "margin": {
                "held": self.held,
                "supply_pressure_Pa": self.supply_pressure_Pa,
                "radius_m": self.radius_m,
                "axes": [a.json() for a in self.axes],
                "worst": None if self.worst is None else {
                    **self.worst.json(),
                    "direction_vector": (None if not self.worst.value else
                                         (self.worst.wrench_N / self.worst.value).tolist()),
                },
                "safety_factor": self.safety_factor,
            }
        }, None

    def text_lines(self) -> list[str]:
        """What ``twin solve --margin`` prints (kN and kN m for the shipped scenarios)."""
        from ..units import force_scale

        unit, s = self.force_unit, force_scale(self.force_unit)
        head = (f"disturbance margin at the {self.supply_pressure_Pa / 1e5:.3f} bar supply "
                f"(extra load the fixture holds on top of the load):")
        if not self.held:
            return [head, (f"  the load itself is not held at this supply: the arms hold "
                           f"{self.safety_factor:.4f} x the load (safety factor < 1)")]
        lines = [head]
        for a in self.axes:
            if a.value is None:  # this axis's ray did not solve: say so, not 0
                lines.append(f"  {a.direction:<11} {'not found':>13}   (its ray did not solve)")
                continue
            value = a.value
            text = (f"{value / s:10.3f} {unit}" if a.unit == "N"
                    else f"{value / s:10.3f} {unit} m")
            lines.append(f"  {a.direction:<11} {text}   limited by {a.limiting_clamp}")
        worst = self.worst
        if worst is None or worst.value is None:  # the worst-direction search gave no ray
            lines.append("  worst direction: not found (the ray-normal search ended without a "
                         "ray leaving the holdable set; the axes above stand)")
        else:
            lines.append(
                f"  worst direction: {worst.value / s:.3f} {unit} (moments as force at R = "
                f"{self.radius_m:g} m) along {worst.direction}; limited by "
                f"{worst.limiting_clamp}")
        if np.isfinite(self.safety_factor):
            lines.append(f"  safety factor on the load: {self.safety_factor:.4f}")
        else:  # no load (or one that rounds to none next to the margins): nothing to scale
            lines.append("  safety factor on the load: unbounded (the load is nil next to the "
                         "margins above; JSON null)")
        return lines


def _words(unit_direction: np.ndarray) -> str:
    """A weighted unit wrench direction in words: ``0.394 X0 - 0.629 Z0 force, ...``."""
    def part(v: np.ndarray, kind: str) -> str:
        terms = [(c, axis) for c, axis in zip(v, "XYZ") if abs(c) >= 5e-4]
        if not terms:
            return f"0 {kind}"
        text = f"{terms[0][0]:.3f} {terms[0][1]}0"
        for c, axis in terms[1:]:
            text += f" {'-' if c < 0 else '+'} {abs(c):.3f} {axis}0"
        return f"{text} {kind}"
    return f"{part(unit_direction[:3], 'force')}, {part(unit_direction[3:], 'moment/R')}"


def disturbance_margin(outcome: Outcome, tol: float = 1e-10) -> Margin:
    """The margin of a feasible outcome with arms (its forces give the first arm poses).

    Args:
        outcome: A :class:`~twin.pipeline.Outcome` with ``result``, ``arms``, ``gravity``.
        tol: The core's relative tolerance on each margin.
    """
    problem, arms, w = outcome.problem, outcome.arms, outcome.problem.wrench
    if arms is None or outcome.result is None:
        raise ValueError("the disturbance margin needs a feasible outcome with the arms")
    radius = float(outcome.scenario.part.radius_m)
    weight = np.array([1.0, 1.0, 1.0, 1.0 / radius, 1.0 / radius, 1.0 / radius])
    supply = float(arms.arrays.supply_Pa.max())
    directions = [_axis(j, sign) for _, j, sign in AXES]
    if np.linalg.norm(w) > 0:
        directions.append(w)

    def ray_along(d: np.ndarray) -> Callable[[HoldableSet], Ray]:
        return lambda hold: hold.ray(w, d, tol)

    settled = _settle(outcome, [ray_along(d) for d in directions], supply)
    if np.linalg.norm(w) > 0:
        along = settled.pop().answer.ray
        factor = 1.0 + float(along.value[0]) if along.solved[0] else 0.0
    else:
        factor = np.inf
    held = factor > 1.0
    axes: list[DirectionMargin] = []
    worst = None
    for (name, j, _), d, one in zip(AXES, directions, settled):
        unit = "N" if j < 3 else "N m"
        axes.append(_margin(problem, name, unit, d, one) if held
                    else DirectionMargin(name, None, unit, None, np.zeros(6)))
    if held:
        one = worst_settled(outcome, weight, tol)
        d = one.answer.ray.direction[0]
        worst = _margin(problem, _words(weight * d), "N", d, one)
    return Margin(held, supply, radius, tuple(axes), worst, float(factor), problem.force_unit)


def _axis(j: int, sign: float) -> np.ndarray:
    d = np.zeros(6)
    d[j] = sign
    return d


@dataclass(frozen=True)
class _Answer:
    ray: Ray
    x: np.ndarray
    hold: HoldableSet


def _settle(outcome: Outcome, runs: Sequence[Callable[[HoldableSet], Ray]],
            supply_Pa: float) -> list[Settled[_Answer]]:
    """settle_many() of margins: run(holdable set) -> Ray; an answer's x is its hit point."""
    problem, arms, result = outcome.problem, outcome.arms, outcome.result
    assert arms is not None and result is not None  # disturbance_margin checked

    def solver(run: Callable[[HoldableSet], Ray]) -> Callable[[CylinderMap], _Answer]:
        def solve(cmap: CylinderMap) -> _Answer:
            hold = HoldableSet(problem, *capacity_slabs(problem, cmap))
            ray = run(hold)
            return _Answer(ray, ray.x[0], hold)

        return solve

    return settle_many(arms, problem, outcome.gravity_mps2, [solver(r) for r in runs],
                       result.x, reference_Pa=supply_Pa)


def worst_settled(outcome: Outcome, weight: Any, tol: float = 1e-10,
                  start: Any = None) -> Settled[_Answer]:
    """The worst-direction margin settled at the pose of its own limiting forces, in one call
    of the compiled core (``twin_margin_settled``, twin/native/objectives.c, as the native FMU
    computes it): rounds of the ray-normal search (the first from ``start``, default the
    candidate search; the next from the previous round's direction) with the capacity re-taken
    at the pose of the forces where the ray leaves H, from the outcome's forces' pose."""
    problem, arms, result = outcome.problem, outcome.arms, outcome.result
    if arms is None or result is None:
        raise ValueError("the worst-direction margin needs a feasible outcome with the arms")
    gravity = np.ascontiguousarray(outcome.gravity_mps2, dtype=float)
    count, size = problem.count, problem.size
    x, q_map, q = np.empty((count, size)), np.empty((count, 4)), np.empty((count, 4))
    views = [core.writable(a) for a in (x, q_map, q)]
    out = ffi.new("twin_settled *", dict(zip(("x", "q_map", "q"), views)))
    info = ffi.new("twin_margin_info[]", 1)
    hw, keep = hardware(problem, arms, gravity)
    forces = np.ascontiguousarray(result.x, dtype=float)
    lib.twin_margin_settled(
        core.fixture(problem), hw, core.doubles(np.ascontiguousarray(problem.wrench), 6, "w"),
        core.doubles(np.ascontiguousarray(weight, dtype=float), 6, "weight"),
        core.doubles(forces, count * size, "x_start"), ffi.NULL,
        ffi.NULL if start is None else core.doubles(np.ascontiguousarray(start, dtype=float), 6,
                                                    "start"),
        margin_options(tol), info, out, core.objective_work(count, size))
    del keep
    cmap = cylinder_map(arms.arrays, q_map, gravity)
    hold = HoldableSet(problem, *capacity_slabs(problem, cmap))
    ray = Ray.from_infos(info, x[None])
    return Settled(_Answer(ray, x, hold), cmap, q, float(out.error_Pa), int(out.rounds),
                   bool(out.settled))


def _margin(problem: ForceProblem, name: str, unit: str, direction: Any,
            settled: Settled[_Answer]) -> DirectionMargin:
    ray, hold = settled.answer.ray, settled.answer.hold
    ok = bool(ray.status[0] in (0, 1))
    value = float(ray.value[0]) * problem.scale if ok else None
    clamp = problem.names[ray.limiting[0]] if ok and ray.limiting[0] >= 0 else None
    return DirectionMargin(
        name, value, unit, clamp, (value or 0.0) * np.asarray(direction, dtype=float),
        problem.to_object_frame(ray.x[0]), (hold.a, hold.lo, hold.hi), settled.error_Pa)
