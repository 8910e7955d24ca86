"""What the optimizer and the plant contribute to a native FMU (a
:class:`~twin.fmu.native.NativeModel`).

- optimizer: the compiled core (twin_core.h and its files), the arm statics
  (arm.c) and fmu_optimizer.c, with the scenario's fixture as generated
  constants (:mod:`twin.fmu.cfixture`); default experiment 0 to 1 s, step 0.01 s;
- plant: fmu_plant.c, the closed form of :class:`twin.fmu.plant.TransportRoll`;
  default experiment 0 to 10 s, step 0.01 s.
"""

from __future__ import annotations

import numpy as np

from ..scenario import Scenario
from . import cfixture, crosscheck
from .plant import plant_variables
from .sources import NativeModel, core_files
from .variables import optimizer_variables

OPTIMIZER_EXPERIMENT = {"startTime": 0.0, "stopTime": 1.0, "stepSize": 0.01}
PLANT_EXPERIMENT = {"startTime": 0.0, "stopTime": 10.0, "stepSize": 0.01}


def optimizer_title(scenario: Scenario) -> str:
    return f"twin optimizer FMU of scenario '{scenario.name}': {scenario.description}".rstrip(": ")


LARGE_FIXTURE = 32
"""Clamps above which the build-time cross-check runs 11 points instead of the default
experiment's 101 (its reference, the Pinocchio statics of every arm, costs 0.3 ms an arm)."""


def _times(experiment: dict, count: int = 0) -> np.ndarray:
    step, stop = experiment["stepSize"], experiment["stopTime"]
    if count > LARGE_FIXTURE:
        step = stop / 10
    return np.round(np.arange(0.0, stop + step / 2, step), 12)


def optimizer_model(scenario: Scenario, check: bool = True) -> NativeModel:
    """The native optimizer FMU of ``scenario`` (``check``: with the build-time cross-check)."""
    from ..bounded.bounds import refuse_bounds

    refuse_bounds(scenario, "the optimizer FMU")
    variables = optimizer_variables(scenario)

    def cross_check(fmu):
        times = _times(OPTIMIZER_EXPERIMENT, scenario.count)
        return crosscheck.check_optimizer(scenario, variables, fmu, times)

    return NativeModel(
        kind="optimizer",
        variables=variables,
        files=(*core_files(), "arm.h", "arm.c", "fmu_optimizer.h", "fmu_loads.c",
               "fmu_optimizer.c"),
        model_header="fmu_optimizer.h",
        model_name=f"twin optimizer: {scenario.name}",
        description=(f"Optimal clamp forces and pressures of the ring fixture '{scenario.name}' "
                     f"({scenario.count} clamps): twin optimizer, native C"),
        default_experiment=OPTIMIZER_EXPERIMENT,
        constants=cfixture.fixture_constants(scenario),
        macros=cfixture.fixture_macros(scenario),
        cross_check=cross_check if check else None,
        count=scenario.count,
    )


def plant_model(check: bool = True) -> NativeModel:
    """The native plant FMU (``check``: with the build-time cross-check)."""

    def cross_check(fmu):
        return crosscheck.check_plant(fmu, _times(PLANT_EXPERIMENT))

    return NativeModel(
        kind="plant",
        variables=plant_variables(),
        files=("fmu_plant.h", "fmu_plant.c"),
        model_header="fmu_plant.h",
        model_name="twin plant: transport roll",
        description=("Transport vehicle with road heave, pitch and braking, and a ring rolling "
                     "the part 360 deg: twin plant model, native C"),
        default_experiment=PLANT_EXPERIMENT,
        cross_check=cross_check if check else None,
    )
