"""The scenario's ``[hold]`` table: what the pressure setpoints must hold, validated (pydantic).

```toml
[hold]                              # every field optional; the defaults below
friction_safety = 1.25              # every pad at most 1 / 1.25 = 80 % of its friction cone
position_tolerance_m = 0.002        # largest pad displacement (default: [forward]'s, else 2 mm)
min_pressure_Pa = 5.0e4             # the least pressure a regulator sets (0.5 bar)
supply_pressure_Pa = 6.0e5          # default: each arm's supply_pressure_Pa
roll = true                         # the roll's cases (default: with a [motion] table)
roll_step_deg = 5.0                 # gravity every 5 deg over [motion]'s turn
mu_range = [0.32, 0.48]             # default [fixture.mu, fixture.mu]; the lower end binds
mass_range_kg = [1900.0, 2100.0]    # default [part.mass_kg, part.mass_kg]
center_of_mass_box_m = [0.0, 0.01, 0.01]   # half-widths about part.center_of_mass_m
regulator_error_Pa = 5.0e3          # each pressure may be off by this, either way
angle_error_deg = 0.2               # Monte Carlo only: each clamp's angle error
distribution = "uniform"            # Monte Carlo: "uniform" over the ranges, or "normal"
robust = true                       # design for every vertex of the ranges (false: nominal)
schedule_step_Pa = 2.0e4            # --schedule: the most a pressure changes per roll step
```

The ranges are the cases the setpoints are designed for (:mod:`.cases`; with
``robust = false`` only the nominal part, mu and pressures, the friction safety being the
margin) and the ranges the Monte Carlo samples (:mod:`.montecarlo`).
``distribution = "normal"`` draws each quantity with its range's centre as the mean and a
third of its half-width as the standard deviation (the range is +-3 sigma), not truncated.
An unknown key, a non-finite or out-of-range value, or a range whose ends are swapped raises
:class:`~twin.errors.ScenarioError` naming ``hold.<key>``.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Annotated, Literal

import numpy as np
from pydantic import Field, field_validator

from ..errors import ScenarioError
from ..forward.options import validate_table
from ..validation import StrictTable

Positive = Annotated[float, Field(strict=True, gt=0, allow_inf_nan=False)]
NonNegative = Annotated[float, Field(strict=True, ge=0, allow_inf_nan=False)]

DEFAULT_POSITION_TOLERANCE_M = 0.002
"""The small-displacement range of the forward twin (docs/forward.md), when ``[forward]`` has
no ``position_tolerance_m``."""


def _ordered(value):
    if value is not None and value[0] > value[1]:
        raise ValueError(f"must be [low, high] with low <= high (got [{value[0]:g}, "
                         f"{value[1]:g}])")
    return value


class HoldOptions(StrictTable):
    """What the setpoints must hold, and the uncertainties (all optional)."""

    friction_safety: Annotated[float, Field(strict=True, ge=1, le=10, allow_inf_nan=False)] = Field(
        1.25, description="Every pad's cone use at most 1 / friction_safety [-]")
    position_tolerance_m: Positive | None = Field(
        None, description="Largest pad displacement [m]; default [forward] position_tolerance_m, "
        "else 2 mm")
    min_pressure_Pa: NonNegative = Field(
        5.0e4, description="Least pressure a regulator sets, gauge [Pa]")
    supply_pressure_Pa: Positive | None = Field(
        None, description="Supply, gauge [Pa]; default each arm's supply_pressure_Pa")
    roll: bool | None = Field(
        None, description="Hold the roll's cases ([motion]); default: when the scenario has a "
        "[motion] table (and a weight)")
    roll_step_deg: Annotated[float, Field(strict=True, gt=0, le=90, allow_inf_nan=False)] = Field(
        5.0, description="Roll angles sampled every roll_step_deg [deg]")
    mu_range: tuple[Positive, Positive] | None = Field(
        None, description="Friction coefficient range; default [fixture.mu, fixture.mu]")
    mass_range_kg: tuple[Positive, Positive] | None = Field(
        None, description="Part mass range [kg]; default [part.mass_kg, part.mass_kg]")
    center_of_mass_box_m: tuple[NonNegative, NonNegative, NonNegative] = Field(
        (0.0, 0.0, 0.0), description="Half-widths of the centre-of-mass box about "
        "part.center_of_mass_m, object frame [m]")
    regulator_error_Pa: NonNegative = Field(
        0.0, description="Each set pressure may be off by this much, either way [Pa]")
    angle_error_deg: Annotated[float, Field(strict=True, ge=0, le=5, allow_inf_nan=False)] = Field(
        0.2, description="Monte Carlo: each clamp's angle may be off by this much [deg]")
    distribution: Literal["uniform", "normal"] = Field(
        "uniform", description="Monte Carlo: uniform over the ranges, or normal (range = +-3 "
        "sigma)")
    schedule_step_Pa: Positive | None = Field(
        None, description="With a schedule: the most a pressure may change from one sampled "
        "roll angle to the next [Pa]; None: no limit")
    robust: bool = Field(
        True, description="Design for every vertex of the ranges and every regulator error; "
        "false: for the nominal part, mu and pressures (the ranges then serve the Monte Carlo)")

    _mu_order = field_validator("mu_range")(lambda v: _ordered(v))
    _mass_order = field_validator("mass_range_kg")(lambda v: _ordered(v))


@dataclass(frozen=True)
class HoldSpec:
    """``[hold]`` resolved against its scenario: every default filled in.

    Attributes:
        options: The validated table.
        friction_safety: s [-]; cone use at most 1 / s.
        position_tolerance_m: Largest pad displacement [m].
        min_pressure_Pa: Least set pressure [Pa].
        supply_Pa: Each clamp's supply, gauge (N,) [Pa].
        roll: The roll's cases are held.
        robust: The design holds the ranges' vertices and the regulator error.
        mu_range: (low, high); the low end is the binding one.
        mass_range_kg: (low, high), or None without a mass.
        com_m: The nominal centre of mass (3,) [m]; com_box_m its half-widths (3,) [m].
        regulator_error_Pa, angle_error_deg, distribution: As in the table.
        nominal_mu: The scenario's ``fixture.mu``.
    """

    options: HoldOptions
    friction_safety: float
    position_tolerance_m: float
    min_pressure_Pa: float
    supply_Pa: np.ndarray
    roll: bool
    robust: bool
    mu_range: tuple[float, float]
    mass_range_kg: tuple[float, float] | None
    com_m: np.ndarray
    com_box_m: np.ndarray
    regulator_error_Pa: float
    angle_error_deg: float
    distribution: str
    nominal_mu: float

    @property
    def cone_bound(self) -> float:
        """1 / friction_safety: the largest cone use allowed [-]."""
        return 1.0 / self.friction_safety

    @property
    def design_mu(self) -> float:
        """The mu the design checks the cones at: the range's low end (robust), else the
        scenario's ``fixture.mu``."""
        return self.mu_range[0] if self.robust else self.nominal_mu

    @property
    def design_error_Pa(self) -> float:
        """The regulator error the design holds (0 unless robust)."""
        return self.regulator_error_Pa if self.robust else 0.0


def hold_options(scenario, **overrides) -> HoldOptions:
    """The scenario's validated ``[hold]`` table, with overrides (None values ignored)."""
    data = {**getattr(scenario, "hold", {}), **{k: v for k, v in overrides.items()
                                               if v is not None}}
    return validate_table(HoldOptions, data, "hold")


def hold_spec(scenario, arms, **overrides) -> HoldSpec:
    """``[hold]`` with every default resolved (arms: the scenario's FixtureArms).

    Raises:
        ScenarioError: a bad ``[hold]`` field, a mass range without a part mass, a roll
            without gravity, a supply below the least pressure.
    """
    o = hold_options(scenario, **overrides)
    tolerance = o.position_tolerance_m
    if tolerance is None:
        tolerance = float(scenario.forward.get("position_tolerance_m",
                                               DEFAULT_POSITION_TOLERANCE_M))
    mass = scenario.part.mass_kg
    weighted = scenario.load.gravity_mps2 is not None and mass is not None
    if o.mass_range_kg is not None and mass is None:
        raise ScenarioError("hold.mass_range_kg", "needs part.mass_kg")
    if o.roll and not weighted:
        raise ScenarioError("hold.roll", "rolling needs load.gravity_mps2 and part.mass_kg")
    supply = (arms.arrays.supply_Pa.copy() if o.supply_pressure_Pa is None
              else np.full(arms.count, o.supply_pressure_Pa))
    if supply.min() <= o.min_pressure_Pa:
        raise ScenarioError("hold.min_pressure_Pa", f"{o.min_pressure_Pa:g} Pa is not below the "
                            f"supply ({supply.min():g} Pa)")
    mu = scenario.fixture.mu
    return HoldSpec(
        options=o, friction_safety=o.friction_safety, position_tolerance_m=float(tolerance),
        min_pressure_Pa=o.min_pressure_Pa, supply_Pa=supply,
        roll=(weighted and bool(scenario.motion)) if o.roll is None else o.roll,
        robust=o.robust,
        mu_range=tuple(o.mu_range) if o.mu_range is not None else (mu, mu),
        mass_range_kg=(tuple(o.mass_range_kg) if o.mass_range_kg is not None
                       else (None if mass is None else (mass, mass))),
        com_m=np.asarray(scenario.part.center_of_mass_m, dtype=float),
        com_box_m=np.asarray(o.center_of_mass_box_m, dtype=float),
        regulator_error_Pa=o.regulator_error_Pa, angle_error_deg=o.angle_error_deg,
        distribution=o.distribution, nominal_mu=mu,
    )


def with_tolerance(scenario, tolerance_m: float):
    """The scenario whose forward check (``twin.hold``'s verdict) uses the position tolerance
    the setpoints were designed for: ``[forward] position_tolerance_m`` set to it (the same
    scenario when it already is)."""
    if scenario.forward.get("position_tolerance_m") == tolerance_m or (
            "position_tolerance_m" not in scenario.forward
            and tolerance_m == DEFAULT_POSITION_TOLERANCE_M):
        return scenario
    return scenario.updated({"forward.position_tolerance_m": float(tolerance_m)})
