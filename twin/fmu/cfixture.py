"""The optimizer FMU's fixture as C constants, computed once at build time by the Python side.

What :mod:`twin/native/fmu_optimizer.h` declares: the wrench bases G_i and the
contact frames (object frame), the internal squeeze x_c (``G x_c = 0``, strictly
inside every cone: :func:`twin.feasibility.internal_force`, a clarabel cone
program, or none when the fixture has no force closure), the force unit, the
reference length of the residuals, the part's radius and length (shell inertia),
the arms' default gravity and one :c:type:`twin_arm` per clamp
(:class:`twin.arm.geometry.ArmArrays`, the row the batch statics use).
"""

from __future__ import annotations

from collections.abc import Iterable

import numpy as np

from ..arm import FixtureArms
from ..arm.capacity import ARM_FIELDS
from ..feasibility import internal_force
from ..scenario import MU_MAX, Scenario
from .ctable import c_double, c_string
from .variables import MAX_LOAD_N, STATUS_NAMES


def _array(ctype: str, name: str, values: Iterable[float], per_line: int = 4) -> str:
    items = [c_double(v) for v in np.asarray(list(values), dtype=float).ravel()]
    lines = [", ".join(items[i:i + per_line]) for i in range(0, len(items), per_line)]
    body = ",\n    ".join(lines) if lines else "0.0"
    return f"const {ctype} {name}[] = {{\n    {body}\n}};\n"


def arm_values(arrays, i: int) -> dict[str, np.ndarray]:
    """Row i of ArmArrays as the fields of twin_arm (name -> doubles)."""
    return {c: np.ravel(getattr(arrays, py)[i]).astype(float) for c, py, _ in ARM_FIELDS}


def _arm(arrays, i: int) -> str:
    """A designated initializer of twin_arm from row i of ArmArrays."""
    items = []
    for (name, _, size), values in zip(ARM_FIELDS, arm_values(arrays, i).values()):
        text = ", ".join(c_double(v) for v in values)
        items.append(f".{name} = " + (text if size == 1 else "{" + text + "}"))
    return "    {" + ", ".join(items) + "},"


def squeeze(scenario: Scenario) -> np.ndarray | None:
    """The fixture's internal force x_c, (N, k + 1) [objective unit], or None."""
    return internal_force(scenario.problem())


def fixture_macros(scenario: Scenario) -> dict[str, str]:
    """Sizes, statuses, the load range and mu's upper bound for ``twin_fmu_generated.h``."""
    problem = scenario.problem()
    macros = {"TWIN_FMU_COUNT": str(problem.count), "TWIN_FMU_SIZE": str(problem.size),
              "TWIN_FMU_MAX_LOAD": c_double(MAX_LOAD_N), "TWIN_FMU_MU_MAX": c_double(MU_MAX)}
    macros.update({f"TWIN_FMU_STATUS_{name}": str(code) for code, name in STATUS_NAMES.items()})
    return macros


def fixture_constants(scenario: Scenario) -> str:
    """The C definitions of the constants declared in fmu_optimizer.h."""
    problem = scenario.problem()
    frames = problem.frames
    x_c = squeeze(scenario)
    arms = FixtureArms.from_scenario(scenario)
    part = scenario.part
    tangents = np.concatenate([frames.tangents_1, frames.tangents_2], axis=1)
    names = ", ".join(c_string(n) for n in scenario.clamp_names)
    parts = [
        "/* The fixture of scenario " + c_string(scenario.name)[1:-1].replace("*/", "* /")
        + " (twin/fmu/cfixture.py). */",
        _array("double", "twin_fmu_blocks", problem.blocks),
        _array("double", "twin_fmu_normals", frames.normals, 3),
        _array("double", "twin_fmu_tangents", tangents, 3),
        _array("double", "twin_fmu_squeeze",
               np.zeros(problem.count * problem.size) if x_c is None else x_c, problem.size),
        f"const int twin_fmu_has_squeeze = {0 if x_c is None else 1};",
        f"const double twin_fmu_scale = {c_double(problem.scale)};",
        f"const double twin_fmu_reference_length = {c_double(problem.reference_length_m)};",
        f"const double twin_fmu_part_radius = {c_double(part.radius_m)};",
        f"const double twin_fmu_part_length = {c_double(part.length_m or 0.0)};",
        _array("double", "twin_fmu_arm_gravity", arms.default_gravity_mps2, 3),
        "const twin_arm twin_fmu_arms[TWIN_FMU_COUNT] = {",
        *(_arm(arms.arrays, i) for i in range(problem.count)),
        "};",
        f"const char *const twin_fmu_clamp_names[TWIN_FMU_COUNT] = {{{names}}};",
        "",
        hold_constants(scenario, arms),
    ]
    return "\n".join(parts)


def hold_constants(scenario: Scenario, arms) -> str:
    """objective_kind 3: the hold setpoints over the roll angle (:mod:`twin.setpoints.fmu`)."""
    from ..setpoints.fmu import c_constants, hold_table

    return c_constants(hold_table(scenario, arms), c_double, c_string)
