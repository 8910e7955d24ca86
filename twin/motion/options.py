"""The scenario's ``[motion]`` table, validated (pydantic): the roll of the part about X0.

```toml
[motion]                       # the roll of the part about X0 (docs/dynamics.md)
profile = "s-curve"            # or "trapezoid"
turn_deg = 360.0
rate_deg_per_s = 6.0           # peak rate
accel_deg_per_s2 = 6.0         # peak angular acceleration
jerk_deg_per_s3 = 24.0         # s-curve only
settle_s = 1.0                 # held still before and after the turn
inertia_model = "shell"        # or "solid"; or inertia_kgm2 = [[...], [...], [...]] about the COM
```

Every field has a default (the sources are in docs/dynamics.md); an unknown key, a non-finite
or out-of-range value raises :class:`~twin.errors.ScenarioError` naming ``motion.<key>``.
"""

from __future__ import annotations

from typing import Annotated, Literal

from pydantic import ConfigDict, Field, model_validator

from ..forward.options import validate_table
from ..validation import StrictTable

Positive = Annotated[float, Field(gt=0, allow_inf_nan=False)]
NonNegative = Annotated[float, Field(ge=0, allow_inf_nan=False)]
Finite = Annotated[float, Field(allow_inf_nan=False)]


class _Table(StrictTable):  # strict numbers, as in [part]
    model_config = ConfigDict(extra="forbid", frozen=True, allow_inf_nan=False)


class MotionOptions(_Table):
    """The roll profile and the part's inertia."""

    profile: Literal["trapezoid", "s-curve"] = "s-curve"
    turn_deg: Annotated[float, Field(gt=0, le=3600, allow_inf_nan=False)] = 360.0
    start_deg: Finite = 0.0
    rate_deg_per_s: Annotated[float, Field(gt=0, le=720, allow_inf_nan=False)] = 6.0
    accel_deg_per_s2: Positive = 6.0
    jerk_deg_per_s3: Positive = 24.0
    settle_s: NonNegative = 1.0
    inertia_model: Literal["shell", "solid"] = "shell"
    inertia_kgm2: tuple[tuple[Finite, Finite, Finite], tuple[Finite, Finite, Finite],
                        tuple[Finite, Finite, Finite]] | None = None

    @model_validator(mode="after")
    def _inertia_physical(self):
        if self.inertia_kgm2 is not None:
            import numpy as np

            I = np.asarray(self.inertia_kgm2)
            if not np.allclose(I, I.T, rtol=1e-9, atol=1e-12 * np.abs(I).max()):
                raise ValueError("inertia_kgm2 must be symmetric")
            if np.linalg.eigvalsh(I).min() <= 0:
                raise ValueError("inertia_kgm2 must be positive definite")
        return self


def motion_options(scenario, **overrides) -> MotionOptions:
    """The scenario's ``[motion]`` table, with CLI overrides (None values ignored)."""
    data = {**scenario.motion, **{k: v for k, v in overrides.items() if v is not None}}
    return validate_table(MotionOptions, data, "motion")
