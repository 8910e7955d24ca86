r"""The pressure window per clamp: the least pressure that holds, the greatest the skin, the
wall and the arm allow (``twin window``).

Over the load cases of the scenario (its own load; with a ``[hold]`` table, the cases of
:func:`twin.setpoints.cases.hold_cases` too, at the friction coefficient ``[hold]`` designs
for), per clamp i:

- **low**: clamp i's cylinder pressure (full arm statics) at the ``min-pressure`` answer with
  the part's bounds: the forces that hold the load with the least peak pressure (a common
  regulator at that peak holds it), the largest over the cases. Cause: ``holding`` (the case
  named).
- **high**: the largest pressure of clamp i over every force that holds the case and meets
  every bound: the skin (``part.allowable_contact_pressure_Pa``, and the felt's allowed
  compression always), the wall (``part.max_radial_deflection_m``, ``part.allowable_stress_Pa``
  over its safety factor) and every arm's rod-force rating (``rated_pressure_Pa``,
  ``rated_force_N``), the smallest over the cases:

  .. math::

      \max_x\ p_i(x) = \frac{\alpha_i \cdot f_i(x) + \gamma_i}{\eta A_{c,i}}
      \quad\text{s.t.}\quad G x = w,\ \|t_j\| \le \mu f_{jz},\ \text{bounds},\
      -F_{\text{ret},j}^\text{rated} \le F_{\text{cyl},j} \le F_{\text{clamp},j}^\text{rated},

  a second-order cone program (:func:`twin.bounded.socp.cone_program`), solved at the arms'
  pose of its own answer (:func:`twin.objectives.pose.settle`). Its cause is the bound met at
  the answer: clamp i's own first (its skin, felt, rating), else the wall's at the pad where it
  binds.

The window is non-empty exactly when low <= high: the ``min-pressure`` answer is one of the
forces the high end maximises over, so a window is empty only when no holding force meets
the bounds (then :class:`twin.bounded.BoundExceeded` names the bound) or its peak is above a rating.
A regulator group's window is its clamps' intersection: the largest low, the smallest high.

Pressures in Pa (gauge), the reports beside them in bar.
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from typing import Any

import numpy as np

from .bounded.bounds import PartBounds
from .bounded.case import solve_case
from .bounded.socp import ConeRows, cone_program
from .bounded.solve import BoundExceeded, bound_rows, merge_rows
from .progress import bar
from .scenario import Scenario

BAR = 1e5
BINDING_RTOL = 1e-6
"""A bound is the cause at the high end when met within this share of its limit."""


@dataclass(frozen=True)
class WindowEnd:
    """One end of a clamp's window over the cases."""

    pressure_Pa: float
    cause: str
    case: str


@dataclass(frozen=True)
class PressureWindow:
    """The pressure window of every clamp (and regulator group).

    Attributes:
        names: Clamp names, (N,).
        low, high: Per clamp, the window's ends (:class:`WindowEnd`).
        cases: The load cases' names.
        supply_Pa: Each arm's supply, (N,) [Pa].
        groups: Regulator group name -> (clamp indices, low end, high end), when the scenario
            has groups.
    """

    names: tuple[str, ...]
    low: tuple[WindowEnd, ...]
    high: tuple[WindowEnd, ...]
    cases: tuple[str, ...]
    supply_Pa: np.ndarray
    groups: dict[str, tuple[tuple[int, ...], WindowEnd, WindowEnd]]

    @property
    def empty(self) -> list[str]:
        """Names of the clamps (and groups) whose window is empty."""
        out = [n for n, lo, hi in zip(self.names, self.low, self.high)
               if lo.pressure_Pa > hi.pressure_Pa]
        out += [g for g, (_, lo, hi) in self.groups.items() if lo.pressure_Pa > hi.pressure_Pa]
        return out

    def json(self) -> dict[str, Any]:
        def end(e: WindowEnd) -> dict[str, Any]:
            return {"Pa": e.pressure_Pa, "bar": e.pressure_Pa / BAR, "cause": e.cause,
                    "case": e.case}

        window = []
        for i, name in enumerate(self.names):
            lo, hi = self.low[i], self.high[i]
            window.append({"name": name, "low_Pa": lo.pressure_Pa, "high_Pa": hi.pressure_Pa,
                           "low_bar": lo.pressure_Pa / BAR, "high_bar": hi.pressure_Pa / BAR,
                           "low_cause": lo.cause, "high_cause": hi.cause, "low_case": lo.case,
                           "high_case": hi.case, "supply_Pa": float(self.supply_Pa[i]),
                           "empty": lo.pressure_Pa > hi.pressure_Pa,
                           "low": end(lo), "high": end(hi)})
        groups = [{"name": g, "clamps": [self.names[i] for i in idx],
                   "low_Pa": lo.pressure_Pa, "high_Pa": hi.pressure_Pa, "low_cause": lo.cause,
                   "high_cause": hi.cause, "empty": lo.pressure_Pa > hi.pressure_Pa}
                  for g, (idx, lo, hi) in self.groups.items()]
        return {"window": window, "groups": groups, "cases": list(self.cases),
                "empty": self.empty}

    def lines(self) -> list[str]:
        from .report import format_table

        rows = []
        for i, name in enumerate(self.names):
            lo, hi = self.low[i], self.high[i]
            rows.append([name, f"{lo.pressure_Pa / BAR:.4f}", f"{lo.pressure_Pa:.0f}",
                         f"{hi.pressure_Pa / BAR:.4f}", f"{hi.pressure_Pa:.0f}",
                         f"{(hi.pressure_Pa - lo.pressure_Pa) / BAR:.4f}", lo.case, hi.cause
                         + ("" if hi.pressure_Pa <= self.supply_Pa[i] else
                            f" (above the {self.supply_Pa[i] / BAR:g} bar supply)")])
        out = [format_table(["clamp", "low [bar]", "low [Pa]", "high [bar]", "high [Pa]",
                             "width [bar]", "low from case", "high set by"], rows)]
        for g, (idx, lo, hi) in self.groups.items():
            out.append(f"group {g} ({', '.join(self.names[i] for i in idx)}): "
                       f"{lo.pressure_Pa / BAR:.4f} to {hi.pressure_Pa / BAR:.4f} bar "
                       f"({lo.pressure_Pa:.0f} to {hi.pressure_Pa:.0f} Pa), high set by "
                       f"{hi.cause}")
        return out


def load_cases(scenario: Scenario, arms: Any
               ) -> list[tuple[str, np.ndarray, np.ndarray, float]]:
    """(name, w (6,) [N, N m], gravity on the arms (3,) [m/s^2], mu) of every load case: the
    scenario's load at its mu, and its ``[hold]`` cases when it has that table, at the friction
    coefficient they are designed for over ``[hold]``'s friction safety (a cone use of at most
    1 / friction_safety)."""
    cases = [("load", scenario.wrench_N, np.asarray(arms.default_gravity_mps2, float),
              float(scenario.fixture.mu))]
    if scenario.hold:
        from .setpoints.cases import hold_cases
        from .setpoints.options import hold_spec

        spec = hold_spec(scenario, arms)
        held = hold_cases(scenario, spec, arm_gravity_mps2=arms.default_gravity_mps2)
        # the cone use at most 1 / friction_safety: the cones of mu / friction_safety
        mu = float(held.mu) / float(spec.friction_safety)
        cases += [(n, w, g, mu) for n, w, g in zip(held.names, held.wrench_N, held.gravity_mps2)]
    return cases


def _felt_caps(scenario: Scenario, bounds: PartBounds) -> tuple[np.ndarray, tuple[str, ...]]:
    """Each clamp's largest normal force [objective unit] and its cause: the skin's bound, or
    the felt's allowed compression (always a limit of the pad)."""
    from .contact.patch import max_normal_force_N

    felt = scenario.felt()
    allowed = felt.pressure(np.asarray(felt.allowed_compression_m))
    felt_cap: np.ndarray = np.asarray(max_normal_force_N(
        allowed, scenario.contact_radii_m, scenario.pad(), felt), dtype=float) / bounds.scale
    if bounds.normal_max is None:
        return felt_cap, tuple("felt compression" for _ in felt_cap)
    cap = np.minimum(felt_cap, bounds.normal_max)
    cause = tuple("felt compression" if f <= b else c
                  for f, b, c in zip(felt_cap, bounds.normal_max, bounds.normal_cause))
    return cap, cause


def _high(scenario: Scenario, problem: Any, bounds: PartBounds, arms: Any, gravity: Any,
          x_start: Any, i: int,
          caps: np.ndarray, cap_causes: tuple[str, ...]) -> tuple[float, str]:
    """The largest pressure of clamp i that holds the case within every bound and rating."""
    from .arm.capacity import capacity_rows, contact_coefficients, cylinder_map
    from .objectives.pose import settle

    N, size = problem.count, problem.size
    arrays = arms.arrays
    limits = replace(bounds, normal_max=caps, normal_cause=cap_causes)
    rows = bound_rows(limits)

    def step(cmap: Any) -> Any:
        rated = replace(cmap, clamp_capacity_N=np.asarray(arrays.rated_clamp_N, float),
                        return_capacity_N=np.asarray(arrays.rated_return_N, float))
        fixed = ConeRows.empty(N * size).add_rows(capacity_rows(problem, rated), size, N)
        q = np.zeros((N, size))
        q[i] = -contact_coefficients(problem, cmap.alpha)[i] / cmap.clamp_force_per_Pa[i]
        answer = cone_program(problem, merge_rows(rows, fixed), minimise=q.ravel())
        if not answer.solved:
            raise BoundExceeded(
                f"no force that holds the load meets the bounds at {problem.names[i]}'s "
                f"largest pressure ({answer.status})", wrench_N=problem.wrench_N,
                mu=problem.mu, family="deflection", clamp=problem.names[i], ratio=np.nan,
                needed=np.nan, limit=np.nan, unit="m")
        return answer

    settled = settle(arms, problem, gravity, step, x_start,
                     reference_Pa=float(arrays.supply_Pa.max()))
    x = settled.answer.x
    own = cylinder_map(arrays, settled.q, gravity)
    pressure = float(own.pressure_Pa(problem.to_object_frame(x))[i])
    # the cause: what is met at the answer, clamp i's own limits first
    causes: list[tuple[int, str]] = []
    use = limits.ratios(x)
    for family, r in use.items():
        for j in np.flatnonzero(r >= 1.0 - BINDING_RTOL):
            what = cap_causes[j] if family == "contact" else f"wall {family}"
            causes.append((int(j), f"{what} at {problem.names[j]}"))
    rod = own.rod_force_N(problem.to_object_frame(x))
    rating = np.where(rod >= 0, rod / arrays.rated_clamp_N, -rod / arrays.rated_return_N)
    for j in np.flatnonzero(rating >= 1.0 - 1e-4):
        rating_text = (f"arm rating at {problem.names[j]} "
                       f"({arrays.rated_clamp_N[j] / 1e3:.3g} kN rod force)")
        causes.append((int(j), rating_text))
    causes.sort(key=lambda c: c[0] != i)
    return pressure, causes[0][1] if causes else "friction cones"


def pressure_window(scenario: Scenario, arms: Any = None) -> PressureWindow:
    """The pressure window of every clamp over the scenario's load cases (see the module doc).

    Raises:
        BoundExceeded: a case that no force within the bounds holds (the bound named).
        InfeasibleLoad, CapacityExceeded: a case the cones or the arms do not hold.
    """
    from .arm import FixtureArms

    arms = FixtureArms.from_scenario(scenario) if arms is None else arms
    names = scenario.clamp_names
    N = len(names)
    low = [WindowEnd(-np.inf, "holding", "")] * N
    high = [WindowEnd(np.inf, "", "")] * N
    influence = None
    caps = causes = None
    case_names = []
    at_mu: dict[float, Scenario] = {float(scenario.fixture.mu): scenario}
    cases = load_cases(scenario, arms)
    progress = bar(total=len(cases), desc="twin window", unit="case") if len(cases) > 1 else None
    for case, w, g, mu in cases:
        case_names.append(case)
        if mu not in at_mu:
            at_mu[mu] = scenario.updated({"fixture.mu": mu})
        problem, result, report = solve_case(at_mu[mu], wrench_N=w, kind="min-pressure",
                                             model=arms, gravity=g, influence=influence)
        influence = report.bounds.influence
        if progress is not None:
            progress.update(1)
        bounds = report.bounds
        if caps is None or causes is None:
            caps, causes = _felt_caps(scenario, bounds)
        statics = arms.statics(result.forces_N, gravity_mps2=g)
        pressures = np.asarray(statics.pressure_Pa, float)
        peak = float(pressures.max())
        for i in range(N):
            if pressures[i] > low[i].pressure_Pa:
                low[i] = WindowEnd(float(pressures[i]),
                                   f"holding (least peak {peak / BAR:.4f} bar)", case)
            value, why = _high(scenario, problem, bounds, arms, g, result.x, i, caps, causes)
            if value < high[i].pressure_Pa:
                high[i] = WindowEnd(value, why, case)
    if progress is not None:
        progress.close()
    groups: dict[str, tuple[tuple[int, ...], WindowEnd, WindowEnd]] = {}
    if any(c.group for c in scenario.fixture.clamps):
        from .setpoints.groups import clamp_groups

        index, group_names = clamp_groups(scenario)
        for k, g_name in enumerate(group_names):
            members = tuple(int(i) for i in np.flatnonzero(index == k))
            lo = max((low[i] for i in members), key=lambda e: e.pressure_Pa)
            hi = min((high[i] for i in members), key=lambda e: e.pressure_Pa)
            groups[g_name] = (members, lo, hi)
    return PressureWindow(names, tuple(low), tuple(high), tuple(case_names),
                          np.asarray(arms.arrays.supply_Pa, float).copy(), groups)

