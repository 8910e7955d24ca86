"""The scenario's ``[forward]`` table: options of the forward statics, validated (pydantic).

```toml
[forward]
tolerance = 1e-10                          # relative: residuals below this x the force scale
max_displacement_m = 0.05                  # beyond this the part counts as sliding away
part_tangential_stiffness_N_per_m = 2e7    # local shear stiffness of the part's wall at a pad
small_displacement_m = 0.002               # larger displacements are flagged (model range)
pressure_scale = 1.0                       # forward studies: factor on the optimizer's pressures
position_tolerance_m = 0.002               # held: the part moves at most this at a pad
verdict_margin = 0.02                      # held: the load share 1 this far inside the interval
```

An unknown key, a non-finite or out-of-range value raises :class:`~twin.errors.ScenarioError`
naming ``forward.<key>``. :func:`validate_table` does the same for any raw table.
"""

from __future__ import annotations

from typing import Annotated, Any, TypeVar

from pydantic import BaseModel, ConfigDict, Field, ValidationError

from ..errors import ScenarioError
from ..validation import StrictTable, field_name, reason

Positive = Annotated[float, Field(gt=0, allow_inf_nan=False)]
Model = TypeVar("Model", bound=BaseModel)


class ForwardOptions(StrictTable):  # strict numbers, as in [part]
    """Options of the forward statics (all optional)."""

    model_config = ConfigDict(extra="forbid", frozen=True, allow_inf_nan=False)

    tolerance: Annotated[float, Field(gt=0, lt=1e-3)] = Field(
        1e-10, description="Residuals below tolerance x force scale count as solved [-]"
    )
    max_displacement_m: Positive = Field(
        0.05, description="A displacement beyond this means the part slides away [m]"
    )
    part_tangential_stiffness_N_per_m: Positive | None = Field(
        None, description="Local tangential stiffness of the part's wall under a pad [N/m]; "
        "None: rigid"
    )
    small_displacement_m: Positive = Field(
        0.002, description="Displacements beyond this are outside the small-displacement model [m]"
    )
    pressure_scale: Positive = Field(
        1.0, description="Factor the forward studies apply to the optimizer's pressures [-] "
        "(twin.hold itself takes the pressures as given)"
    )
    position_tolerance_m: Positive = Field(
        0.002, description="Held means the part moves at most this at any pad [m] (the "
        "small-displacement range); beyond it the verdict is 'moved'"
    )
    verdict_margin: Annotated[float, Field(ge=0, lt=0.5, allow_inf_nan=False)] = Field(
        0.02, description="Held means the load share 1 lies at least this far inside the "
        "admissible interval [lambda_min, lambda_max] [-]; within it the verdict is "
        "'indeterminate'"
    )


def validate_table(model: type[Model], data: dict[str, Any], prefix: str) -> Model:
    """``model.model_validate(data)``, errors as ScenarioError naming ``prefix.<field>``."""
    try:
        return model.model_validate(dict(data))
    except ValidationError as exc:
        first: dict[str, Any] = dict(exc.errors()[0])
        where = field_name(first["loc"], root="")
        raise ScenarioError(f"{prefix}.{where}" if where else prefix, reason(first)) from exc


def forward_options(scenario: Any) -> ForwardOptions:
    """The scenario's validated ``[forward]`` table."""
    return validate_table(ForwardOptions, scenario.forward, "forward")
