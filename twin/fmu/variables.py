"""The variable tables of the FMUs: one list per FMU, shared by both FMI versions.

One :class:`Variable` per FMI variable: name, type, causality, unit, description,
start value, bounds and what an output depends on. The model description
(:mod:`twin.fmu.description`), the generated C table (:mod:`twin.fmu.ctable`) and
``docs/fmu.md`` come from these. Variability follows from type and causality:
parameters are ``tunable`` (changed between steps without rebuilding), real
inputs and outputs ``continuous``, integer and Boolean outputs ``discrete``.

Names are flat identifiers (``clamp_3_force_z``): valid under FMI's structured
naming convention.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Literal

import numpy as np

from ..scenario import MU_MAX, OBJECTIVE_KINDS, Scenario
from ..units import STANDARD_GRAVITY_MPS2

UNITS: dict[str, dict[str, int]] = {
    "N": {"kg": 1, "m": 1, "s": -2},
    "N.m": {"kg": 1, "m": 2, "s": -2},
    "Pa": {"kg": 1, "m": -1, "s": -2},
    "kg": {"kg": 1},
    "m": {"m": 1},
    "s": {"s": 1},
    "Hz": {"s": -1},
    "m/s2": {"m": 1, "s": -2},
    "rad": {"rad": 1},
    "rad/s": {"rad": 1, "s": -1},
    "rad/s2": {"rad": 1, "s": -2},
}
"""SI base-unit exponents of every unit the FMUs declare."""

DISPLAY_UNITS: dict[str, tuple[tuple[str, float], ...]] = {
    "N": (("kN", 1e-3),),
    "N.m": (("kN.m", 1e-3),),
    "Pa": (("bar", 1e-5), ("MPa", 1e-6)),
    "rad": (("deg", 180.0 / math.pi),),
    "rad/s": (("deg/s", 180.0 / math.pi),),
}
"""Display units offered to importers: value_display = factor * value."""

DEFAULT_SUPPLY_PRESSURE_PA = 6.0e5
"""Shop air, 0.6 MPa gauge, when the scenario's ``[arm]`` table names no supply pressure."""

DEFAULT_TOLERANCE = 1e-9
"""Newton's stopping test in the FMU (relative KKT residual).

Looser than the core's 1e-11: the forces agree to about 1e-9 relative, and a
real-time step never waits for the last digits (an earlier Newton, warm-started
at 1e-11, could stall at the rounding floor for tens of iterations).
"""

DEFAULT_MAX_ITERATIONS = 50

OBJECTIVE_CODES = {kind: code for code, kind in enumerate(OBJECTIVE_KINDS)}
"""The ``objective_kind`` parameter's values: 0 paper (Eq. 14), 1 paper-limited, 2 min-pressure
(the scenario's ``[objective] kind`` names in order; ``twin_objective_kind`` in
twin/native/objectives.h), and :data:`HOLD_CODE`."""
HOLD_CODE = len(OBJECTIVE_KINDS)
"""``objective_kind`` 3: the hold setpoints baked at build time (:mod:`twin.setpoints.fmu`)."""

STATUS_OK, STATUS_NOT_CONVERGED, STATUS_BAD_INPUT, STATUS_INFEASIBLE, STATUS_ERROR = range(5)
"""The ``status`` output: the CLI's exit codes (0 to 3), and 4 for an unexpected error."""

STATUS_NAMES = {STATUS_OK: "OK", STATUS_NOT_CONVERGED: "NOT_CONVERGED",
                STATUS_BAD_INPUT: "BAD_INPUT", STATUS_INFEASIBLE: "INFEASIBLE",
                STATUS_ERROR: "ERROR"}
"""The same codes by name (the native FMU's ``TWIN_FMU_STATUS_<NAME>`` macros)."""

MAX_LOAD_N = 1e30
"""Largest |component| of the total wrench [N, N m] the native FMU solves (status 2 above it):
far beyond any fixture, and small enough that every intermediate of Newton's method stays
inside the range of doubles."""

POSITIVE = 2.2250738585072014e-308
"""The ``min`` of a variable that must be > 0 (FMI's ``min`` is inclusive): the least normal
double; the FMU itself refuses 0 (status 2, or a warning for the plant)."""

VarType = Literal["Real", "Integer", "Boolean"]
Causality = Literal["parameter", "input", "output"]


@dataclass(frozen=True)
class Variable:
    """One FMI variable.

    Attributes:
        name: FMI name.
        type: ``"Real"`` (FMI 3: Float64), ``"Integer"`` (Int32) or ``"Boolean"``.
        causality: ``"parameter"``, ``"input"`` or ``"output"``.
        description: What it is, with its convention.
        unit: Unit name from :data:`UNITS`, or None for dimensionless values.
        start: Start value of parameters and inputs (outputs have none).
        min, max: Bounds the FMU accepts (``min`` / ``max`` in the model description), or
            None; outside them it refuses the value (status 2 for the optimizer).
        depends_on: Outputs: the parameters, inputs and independent variable it is computed
            from (the model description's ``dependencies``); None: every one of them.
    """

    name: str
    type: VarType
    causality: Causality
    description: str
    unit: str | None = None
    start: float | int | bool | None = None
    min: float | int | None = None
    max: float | int | None = None
    depends_on: tuple[str, ...] | None = None

    @property
    def variability(self) -> str:
        if self.causality == "parameter":
            return "tunable"
        return "continuous" if self.type == "Real" else "discrete"


AXES = ("x", "y", "z")
WRENCH_NAMES = ("wrench_fx", "wrench_fy", "wrench_fz", "wrench_mx", "wrench_my", "wrench_mz")
ACCEL_NAMES = tuple(f"accel_{a}" for a in AXES)
ALPHA_NAMES = tuple(f"alpha_{a}" for a in AXES)
GRAVITY_NAMES = tuple(f"gravity_dir_{a}" for a in AXES)
TOTAL_NAMES = tuple(f"total_{n}" for n in WRENCH_NAMES)
CLAMP_FIELDS = ("force_x", "force_y", "force_z", "normal_force", "pressure")


def clamp_output_names(count: int) -> tuple[str, ...]:
    """Per-clamp output names, clamp by clamp: ``clamp_1_force_x`` ... ``clamp_N_pressure``."""
    return tuple(f"clamp_{i + 1}_{f}" for i in range(count) for f in CLAMP_FIELDS)


def _wrench_start(scenario: Scenario) -> np.ndarray:
    return np.asarray(scenario.load.wrench, dtype=float)


def _gravity_start(scenario: Scenario) -> tuple[np.ndarray, float]:
    """Start of gravity_dir (unit vector or zero) and gravity_magnitude [m/s^2]."""
    g = scenario.load.gravity_mps2
    norm = 0.0 if g is None else float(np.linalg.norm(g))
    if norm == 0.0:
        return np.zeros(3), STANDARD_GRAVITY_MPS2
    return np.asarray(g, dtype=float) / norm, norm


def _supply_start(scenario: Scenario) -> float:
    value = scenario.arm.get("supply_pressure_Pa", DEFAULT_SUPPLY_PRESSURE_PA)
    try:
        return float(value)
    except (TypeError, ValueError):
        return DEFAULT_SUPPLY_PRESSURE_PA


def total_dependencies(name: str) -> tuple[str, ...]:
    """What ``total_<name>`` is computed from (twin/native/fmu_loads.c, ``fmu_total_wrench``).

    w = wrench + w_motion, w_motion = -[F; c x F - I alpha] with F = m (g - a) and
    g = |g| dir / |dir|: a force component reads its own wrench input, its own acceleration
    and the whole gravity direction (the normalisation); a moment component about axis j its
    own wrench input, the two other accelerations (c x F), the gravity direction and alpha_j;
    both read the mass and |g|, the moments the centre of mass c.
    """
    axis = name[-1]
    others = [a for a in AXES if a != axis]
    if name[7] == "f":
        return (f"wrench_f{axis}", f"accel_{axis}", *GRAVITY_NAMES, "part_mass",
                "gravity_magnitude")
    return (f"wrench_m{axis}", *(f"accel_{a}" for a in others), f"alpha_{axis}", *GRAVITY_NAMES,
            "part_mass", *(f"center_of_mass_{a}" for a in AXES), "gravity_magnitude")


def optimizer_variables(scenario: Scenario) -> tuple[Variable, ...]:
    """Variables of the optimizer FMU for ``scenario``: parameters, inputs, outputs.

    Start values reproduce the scenario: with untouched inputs the FMU solves
    the scenario's own load (``[load] wrench`` as the wrench inputs, ``[load]
    gravity_mps2`` as gravity direction and magnitude).
    """
    fx = scenario.fixture
    unit = scenario.force_unit
    g_dir, g_norm = _gravity_start(scenario)
    com = scenario.part.center_of_mass_m
    P, I, O = "parameter", "input", "output"
    v = [
        Variable("mu", "Real", P,
                 f"Friction coefficient mu at every pad (> 0, at most {MU_MAX:g} as in the "
                 "scenario; outside: status 2)", None, fx.mu, POSITIVE, MU_MAX),
        Variable("wp", "Real", P, "W_p of Eq. 14, weight of tr(P) (> 0)", None,
                 scenario.objective.wp, POSITIVE),
        Variable("wi", "Real", P, "W_i of Eq. 14, weight of tr(P^-1) (> 0)", None,
                 scenario.objective.wi, POSITIVE),
        Variable("part_mass", "Real", P,
                 "Mass m of the part, for the motion load m (g - a) and its inertia (>= 0)",
                 "kg", float(scenario.part.mass_kg or 0.0), 0.0),
        *(Variable(f"center_of_mass_{a}", "Real", P,
                   f"Centre of mass of the part, {a} in the object frame", "m", float(c))
          for a, c in zip(AXES, com)),
        Variable("gravity_magnitude", "Real", P,
                 "|g|; gravity is gravity_magnitude times the unit vector gravity_dir (>= 0)",
                 "m/s2", g_norm, 0.0),
        Variable("supply_pressure", "Real", P,
                 "Supply pressure of every arm (> 0); a value other than the scenario's "
                 "replaces every arm's supply", "Pa", _supply_start(scenario), POSITIVE),
        Variable("compute_pressures", "Boolean", P,
                 "Run the arm statics (cylinder pressures); false: pressure outputs 0 Pa and "
                 "pressures_within_limits false", None, True),
        Variable("objective_kind", "Integer", P,
                 "Objective of the clamp forces: 0 paper (Eq. 14), 1 paper-limited (Eq. 14 "
                 "among the forces the arms deliver at the supply; none: feasible false, "
                 "status 3), 2 min-pressure (the least largest cylinder pressure, Eq. 14 "
                 "among its ties), 3 hold (the hold setpoints of the scenario's [hold] cases, "
                 "solved at build time and tabulated over the roll angle, read off gravity_dir: "
                 "pressure outputs the setpoints, force outputs the forward twin's forces at "
                 "them; twin.setpoints)", None, OBJECTIVE_CODES[scenario.objective.kind], 0,
                 HOLD_CODE),
        Variable("compute_capacity", "Boolean", P,
                 "Also compute min_supply_pressure under objective_kind 0 and "
                 "disturbance_margin under every kind (arm poses and barrier solves: 1 to "
                 "20 ms a step for 8 clamps instead of 20 us); false: those outputs are 0", None,
                 False),
        Variable("tolerance", "Real", P,
                 "Newton's stopping test, relative KKT residual (> 0)", None, DEFAULT_TOLERANCE,
                 POSITIVE),
        Variable("max_iterations", "Integer", P,
                 "Cap on Newton iterations per run (>= 1); a warm start that fails is retried "
                 "once from a cold start", None, DEFAULT_MAX_ITERATIONS, 1),
    ]
    for name, w in zip(WRENCH_NAMES, _wrench_start(scenario)):
        force = name[7] == "f"
        what = "force" if force else "moment"
        v.append(Variable(
            name, "Real", I,
            f"Wrench the clamps must exert on the part, {what} {name[-1]} (object frame, "
            "at its origin; the scenario's [load] wrench convention, G f = w)",
            "N" if force else "N.m", float(w)))
    for name in ACCEL_NAMES:
        v.append(Variable(name, "Real", I,
                          f"Acceleration a of the part's centre of mass, {name[-1]} (object-frame "
                          "axes; gravity not included)", "m/s2", 0.0))
    for name in ALPHA_NAMES:
        v.append(Variable(name, "Real", I,
                          f"Angular acceleration alpha of the part, {name[-1]} (object-frame axes)",
                          "rad/s2", 0.0))
    for name, d in zip(GRAVITY_NAMES, g_dir):
        v.append(Variable(name, "Real", I,
                          f"Direction of gravity, {name[-1]} (object frame; normalised by the "
                          "FMU, the zero vector means no gravity)", None, float(d)))
    for i, (name, angle) in enumerate(zip(scenario.clamp_names, scenario.angles_deg)):
        tag = f"clamp {i + 1} ({name}, at {angle:.4g} deg)"
        v += [
            Variable(f"clamp_{i + 1}_force_x", "Real", O,
                     f"Force of {tag} on the part, x (object frame)", "N"),
            Variable(f"clamp_{i + 1}_force_y", "Real", O,
                     f"Force of {tag} on the part, y (object frame)", "N"),
            Variable(f"clamp_{i + 1}_force_z", "Real", O,
                     f"Force of {tag} on the part, z (object frame)", "N"),
            Variable(f"clamp_{i + 1}_normal_force", "Real", O,
                     f"Normal force f_iz of {tag}, along its inward normal", "N"),
            Variable(f"clamp_{i + 1}_pressure", "Real", O,
                     f"Cylinder pressure (gauge) of {tag}, from the arm statics "
                     "(0 with compute_pressures false)",
                     "Pa"),
        ]
    v += [
        Variable("objective", "Real", O,
                 f"phi of Eq. 14 at the optimum, evaluated with forces in {unit}"),
        Variable("min_cone_margin", "Real", O,
                 "Smallest cone margin mu f_z - ||f_t|| over the clamps (> 0 strictly inside)",
                 "N"),
        Variable("max_pressure", "Real", O, "Largest clamp pressure", "Pa"),
        Variable("min_supply_pressure", "Real", O,
                 "The least supply pressure that holds this step's load with these arms (the "
                 "min-pressure objective's least peak pressure, its capacity at its own arm "
                 "poses)", "Pa"),
        Variable("disturbance_margin", "Real", O,
                 "Worst-direction disturbance margin: the largest extra wrench the clamps hold "
                 "on top of this step's load within their arms' capacity at supply_pressure, "
                 "moments counted as the force at the part radius (0 when the load itself is "
                 "not held there)", "N"),
        *(Variable(f"total_{n}", "Real", O,
                   f"Wrench w balanced at this step, {n[7:]}: {n} "
                   + ("minus the motion load m (g - a)" if n[7] == "f" else
                      "minus the motion load's moment c x m (g - a) - I alpha"),
                   "N" if n[7] == "f" else "N.m", depends_on=total_dependencies(n))
          for n in WRENCH_NAMES),
        Variable("feasible", "Boolean", O,
                 "The outputs are clamp forces strictly inside every friction cone that balance "
                 "this step's wrench; false after an infeasible or non-finite input (outputs then "
                 "hold the last feasible values)"),
        Variable("pressures_within_limits", "Boolean", O,
                 "Every arm within all its limits, supply pressure included (false with "
                 "compute_pressures false)"),
        Variable("status", "Integer", O,
                 "0 converged optimum, 1 not converged within max_iterations, 2 bad input "
                 "(non-finite input, invalid parameter, or a load beyond "
                 f"{MAX_LOAD_N:g} N or N m), "
                 "3 infeasible load, 4 internal error", min=0, max=4),
        Variable("iterations", "Integer", O,
                 "Newton iterations of this step (both runs when a warm start was retried)",
                 min=0),
    ]
    return tuple(v)


TIME = Variable("time", "Real", "independent", "Simulation time", "s")  # type: ignore[arg-type]
"""FMI 3.0's independent variable (FMI 2.0 has none)."""


def fmi_table(variables, fmi: int) -> tuple[Variable, ...]:
    """The variables of an FMI ``fmi`` FMU, in value-reference order: FMI 3.0 appends ``time``."""
    return tuple(variables) + ((TIME,) if fmi == 3 else ())


def by_causality(variables, causality: str, type_: str | None = None) -> tuple[Variable, ...]:
    """The variables of one causality (and optionally one type), in table order."""
    return tuple(
        x for x in variables if x.causality == causality and (type_ is None or x.type == type_)
    )
