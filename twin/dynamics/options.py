"""The scenario's ``[pneumatics]`` table, validated (pydantic); ``[motion]`` is
:mod:`twin.motion.options`.

```toml
[pneumatics]                   # per clamp: valve, chamber, cylinder friction, controller
valve_C_m3_per_s_Pa = 3.5e-8   # ISO 6358 sonic conductance (3.5 dm3/(s bar))
valve_b = 0.3                  # critical pressure ratio
```

Every field has a default (the sources are in docs/dynamics.md); an unknown key, a non-finite
or out-of-range value raises :class:`~twin.errors.ScenarioError` naming ``pneumatics.<key>``.
"""

from __future__ import annotations

from typing import Annotated, Literal

from pydantic import Field

from ..forward.options import validate_table
from ..motion.options import NonNegative, Positive, _Table


class PneumaticOptions(_Table):
    """Valves, chambers, cylinder friction and the force controller, the same for every clamp."""

    valve_C_m3_per_s_Pa: Positive = Field(3.5e-8, description="ISO 6358 sonic conductance C")
    valve_b: Annotated[float, Field(ge=0, lt=1, allow_inf_nan=False)] = Field(
        0.3, description="ISO 6358 critical pressure ratio b")
    valve_m: Annotated[float, Field(gt=0, le=1, allow_inf_nan=False)] = Field(
        0.5, description="ISO 6358 subsonic index m (0.5: the elliptic law)")
    supply_pressure_Pa: Positive | None = Field(
        None, description="Supply, gauge [Pa]; default each arm's supply_pressure_Pa")
    atmosphere_Pa: Positive = 101325.0
    temperature_K: Positive = 293.15
    polytropic_n: Annotated[float, Field(ge=1, le=1.4, allow_inf_nan=False)] = 1.2
    dead_volume_m3: Positive = Field(3.0e-4, description="Line and port volume [m^3]")
    clamped_stroke_m: NonNegative = Field(
        0.02, description="Piston travel from the cap end at the clamped pose [m]")
    breakaway_pressure_Pa: NonNegative = Field(
        2.0e4, description="Coulomb seal friction at zero pressure, as a pressure [Pa]")
    viscous_N_s_per_m: Positive = Field(2000.0, description="Viscous friction of the piston")
    feedback: Literal["force", "pressure"] = Field(
        "force", description="pressure: the PI pressure loop alone; force: plus a slow integral "
        "trim of its setpoint on the pad's normal-force error (a load cell at the pad)")
    kp_per_Pa: Positive = Field(5e-5, description="Pressure loop: valve opening per Pa of error")
    ki_per_Pa_s: NonNegative = Field(5e-4, description="Pressure loop: opening per Pa s of error")
    force_trim_per_s: NonNegative = Field(
        20.0, description="Force loop: setpoint trim rate per unit of relative force error [1/s]")
    optimizer_rate_Hz: Annotated[float, Field(ge=1, le=10000, allow_inf_nan=False)] = 100.0
    integrator: Literal["Radau", "BDF"] = Field(
        "BDF", description="The stiff integrator (scipy.integrate): Radau IIA (order 5, "
        "L-stable) or BDF (variable order 1 to 5)")
    sample_Hz: Annotated[float, Field(ge=1, le=10000, allow_inf_nan=False)] = Field(
        20.0, description="Rate of the outputs and of the slip check [Hz]")
    target_scale: Positive = Field(
        1.0, description="Factor on the optimizer's force targets")
    squeeze_Pa: NonNegative = Field(
        0.0, description="Pressure added to every clamp's target (a balanced clamping reserve) "
        "[Pa]; its normal force is added to the normal-force targets")
    objective: Literal["paper", "paper-limited", "min-pressure", "hold"] | None = Field(
        None, description="The re-solved optimizer's objective (default the scenario's); "
        "hold: the hold setpoints (twin.setpoints) as the feedforward, nothing re-solved")
    slip_tolerance_m: Positive = Field(
        1e-4, description="A pad counts as slipping once it has slid this far during the roll")
    check_Hz: Annotated[float, Field(ge=1, le=20000, allow_inf_nan=False)] | None = Field(
        None, description="Rate of the slip and forward check [Hz] (the linear stick regime, "
        "the full forward solve near a cone and at every output sample); default chosen from "
        "the pressure loop's bandwidth, at least 200 Hz")


def pneumatic_options(scenario, **overrides) -> PneumaticOptions:
    """The scenario's ``[pneumatics]`` table, with overrides (None values ignored)."""
    data = {**scenario.pneumatics, **{k: v for k, v in overrides.items() if v is not None}}
    return validate_table(PneumaticOptions, data, "pneumatics")
