"""Scenario files: the part, the fixture, the load and the objective weights (TOML).

Parsing and validation only: a :class:`Scenario` gives the contact frames and the
:class:`~twin.problem.ForceProblem`; it computes nothing else. Every error names
the field (``fixture.clamps[2].angle_deg``) and the reason.

The load: ``[load] wrench`` is w itself, the wrench the clamp forces must exert on
the part (G f = w, object frame, N and N m). ``[load] gravity_mps2`` adds the
part's weight as a load L = m g (applied at ``part.center_of_mass_m``), so
w gains -L. ``part.mass_kg`` alone adds nothing.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import TYPE_CHECKING, Annotated, Any, Literal

import numpy as np
from pydantic import (
    Field,
    ValidationError,
    field_validator,
    model_validator,
)

from .contact import contact_model
from .errors import ClampSpacingError, ScenarioError
from .frames import ContactFrames, ring_frames
from .io import MAX_NESTING
from .problem import ForceProblem
from .validation import FieldError as _FieldError
from .validation import (
    StrictTable,
    check_name,
    field_name,
    located,
    parse_field_path,
    reason,
    show,
)

if TYPE_CHECKING:  # the wall and the pad load when a scenario asks for them
    from .contact.felt import Felt
    from .contact.patch import Pad
    from .wall import Layout, Wall

MU_MAX = 3.0
"""Largest friction coefficient accepted: felt or rubber on steel is 0.2 to 1.5."""

MIN_CLAMP_SPACING_M = 0.05
"""Two pads closer than this cannot both touch the part: an arm is wider."""

MAX_FORCE_N = 1e12
MAX_MOMENT_NM = 1e13
"""Largest load components accepted field by field (beyond, the numbers are a typo or an
overflow, not a load); the load as a whole, weight included, must also be within
:data:`LOAD_RANGE` (2.2e9 N for the shipped scenarios), which binds first."""

LOAD_RANGE = 1e7
"""The largest load twin solves, as a multiple of phi's own force scale sqrt(W_i / W_p) (in
the scenario's force unit; 224 N for the shipped kN scenarios, so 2.2e9 N). Eq. 14's optimum
keeps each contact about that scale inside its cone, so at a load L the forces sit a share
sqrt(W_i / W_p) / L from the cone boundary: beyond 1e-7, Newton's steps and the KKT test
drown in the rounding of phi's gradient (measured: 24 load directions on the shipped
fixtures converge at 1e9 N and 3e10 N; at 1e10 N and 1e11 N one to five of them stop on the
iteration limit, at 1e12 N most). The validator refuses larger loads naming this range."""

MAX_LENGTH_M = 1e3
MAX_MASS_KG = 1e8
MAX_GRAVITY_MPS2 = 1e3
MAX_DEVIATION_SHARE = 0.5
"""A radius deviation of half the radius is not a part tolerance but another part."""
WEIGHT_RANGE = (1e-6, 1e6)
"""W_p and W_i of Eq. 14: beyond six decades either way one term is lost in rounding."""

# Strict numbers: a string ("0.7") or a boolean (true) where a number belongs is an error,
# not silently converted (TOML integers are accepted as numbers).
Finite = Annotated[float, Field(strict=True, allow_inf_nan=False)]
Positive = Annotated[float, Field(strict=True, gt=0, allow_inf_nan=False)]
Length = Annotated[float, Field(strict=True, ge=-MAX_LENGTH_M, le=MAX_LENGTH_M,
                                allow_inf_nan=False)]
Size = Annotated[float, Field(strict=True, gt=0, le=MAX_LENGTH_M, allow_inf_nan=False)]
Force = Annotated[float, Field(strict=True, ge=-MAX_FORCE_N, le=MAX_FORCE_N, allow_inf_nan=False)]
Moment = Annotated[float, Field(strict=True, ge=-MAX_MOMENT_NM, le=MAX_MOMENT_NM,
                                allow_inf_nan=False)]
Acceleration = Annotated[float, Field(strict=True, ge=-MAX_GRAVITY_MPS2, le=MAX_GRAVITY_MPS2,
                                      allow_inf_nan=False)]
Weight = Annotated[float, Field(strict=True, ge=WEIGHT_RANGE[0], le=WEIGHT_RANGE[1],
                                allow_inf_nan=False)]


def load_limit_N(wp: float, wi: float, force_unit: str) -> float:
    """The largest load magnitude twin solves [N]: :data:`LOAD_RANGE` x sqrt(W_i / W_p) in the
    force unit (moments count over the part radius)."""
    from .units import force_scale

    return LOAD_RANGE * float(np.sqrt(wi / wp)) * force_scale(force_unit)


def load_range_reason(scenario: Any, wrench_N: Any) -> str | None:
    """Why the load w (6,) [N, N m] is beyond what twin solves on ``scenario``, or None."""
    limit = load_limit_N(scenario.objective.wp, scenario.objective.wi, scenario.force_unit)
    w = np.asarray(wrench_N, dtype=float)
    radius = scenario.part.radius_m
    size = float(np.hypot(np.linalg.norm(w[:3]), np.linalg.norm(w[3:]) / radius))
    if size <= limit:
        return None
    wider = ("a larger objective.wi widens it" if scenario.force_unit == "kN"
             else "force_unit = 'kN' or a larger objective.wi widens it")
    return (f"the load w = wrench - m g is {size:.4g} N (moments over R = {show(radius)} m), "
            f"beyond the {limit:.4g} N twin solves: loads up to {LOAD_RANGE:.0e} x "
            f"sqrt(W_i / W_p) in force_unit {scenario.force_unit!r} (beyond, Eq. 14's optimum "
            f"sits closer to the cone boundary than rounding resolves; {wider})")


def check_load_range(scenario: Any, wrench_N: Any) -> None:
    """Raise a ScenarioError (field ``load``) for a load beyond :func:`load_limit_N` that
    comes from elsewhere than the scenario's own fields (a roll's dynamic wrench, a study)."""
    reason = load_range_reason(scenario, wrench_N)
    if reason:
        raise ScenarioError("load", reason)
PadSize = Annotated[float, Field(strict=True, gt=0, le=2.0, allow_inf_nan=False)]
"""A pad plate's side: at most 2 m (a pad is a hand's width, not a wall)."""


class _Table(StrictTable):
    """A scenario table: unknown fields refused, strict numbers (:class:`StrictTable`)."""


def _length_check(names: str):
    count = len(names.split(", "))

    def check(value):
        if isinstance(value, (list, tuple)) and len(value) != count:
            raise ValueError(f"must have {count} values ({names}), got {len(value)}")
        return value

    return check


class WallFrame(_Table):
    """A ring frame (stiffener) of the part's wall, ``[[part.frames]]``."""

    axial_m: Length = Field(description="Axial station along X0, object frame [m]")
    area_m2: Annotated[float, Field(strict=True, gt=0, le=1.0, allow_inf_nan=False)] = Field(
        description="Cross-section area [m^2]")
    inertia_m4: Annotated[float, Field(strict=True, gt=0, le=1.0, allow_inf_nan=False)] = Field(
        description="Second moment of area for in-plane (ovalising) bending [m^4]")


ALUMINIUM_E_PA = 72.4e9
ALUMINIUM_NU = 0.33
"""The wall's defaults: aluminium 2024-T3 sheet, E = 10.5e3 ksi and nu = 0.33 (MIL-HDBK-5J,
Table 3.2.3.0(b)); a steel or composite wall gives its own."""

STRESS_SAFETY_FACTOR = 1.5
"""The default factor of safety on the wall's allowable stress: the aerospace factor of safety
of 1.5 (14 CFR 25.303, CS 25.303)."""


class Part(_Table):
    """The clamped part, a cylinder about X0.

    The wall fields (``wall_thickness_m`` and the rest) make the part a thin wall
    (:mod:`twin.wall`); without ``wall_thickness_m`` it is rigid. The bounds
    (``max_radial_deflection_m``, ``allowable_stress_Pa``, ``allowable_contact_pressure_Pa``)
    are None by default: unbounded.
    """

    radius_m: Annotated[float, Field(strict=True, ge=0.01, le=100.0, allow_inf_nan=False)] = Field(
        description="Nominal radius R [m], 0.01 to 100"
    )
    mass_kg: (
        Annotated[float, Field(strict=True, gt=0, le=MAX_MASS_KG, allow_inf_nan=False)] | None
    ) = Field(None, description="Mass m [kg]; a weight needs load.gravity_mps2")
    length_m: Size | None = Field(None, description="Length along X0 [m], for drawings")
    radius_deviation_m: Length = Field(0.0, description="Actual minus nominal radius [m]")
    center_of_mass_m: tuple[Length, Length, Length] = Field(
        (0.0, 0.0, 0.0), description="Centre of mass in the object frame [m]"
    )

    # the thin wall (twin.wall) and the upper bounds on the clamp forces (twin.bounded)
    wall_thickness_m: (
        Annotated[float, Field(strict=True, gt=0, le=10.0, allow_inf_nan=False)] | None
    ) = Field(None, description="Wall thickness h [m]; None: a rigid part (needs length_m)")
    youngs_modulus_Pa: Annotated[float, Field(strict=True, gt=0, le=1e13,
                                              allow_inf_nan=False)] = Field(
        ALUMINIUM_E_PA, description="Wall's Young's modulus E [Pa] (default aluminium 2024-T3, "
        "MIL-HDBK-5J)")
    poisson_ratio: Annotated[float, Field(strict=True, gt=-1.0, lt=0.5,
                                          allow_inf_nan=False)] = Field(
        ALUMINIUM_NU, description="Wall's Poisson ratio nu (default aluminium, 0.33)")
    frames: list[WallFrame] = Field(default_factory=list,
                                    description="Ring frames of the wall (needs the wall)")
    max_radial_deflection_m: Annotated[float, Field(strict=True, gt=0, le=1.0,
                                                    allow_inf_nan=False)] | None = Field(
        None, description="Largest radial deflection of the wall at a pad [m] (needs the "
        "wall); None: unbounded")
    allowable_stress_Pa: Annotated[float, Field(strict=True, gt=0, le=1e12,
                                                allow_inf_nan=False)] | None = Field(
        None, description="Allowable von Mises stress of the wall at a pad [Pa] (needs the "
        "wall), divided by stress_safety_factor; None: unbounded")
    stress_safety_factor: Annotated[float, Field(strict=True, ge=1.0, le=100.0,
                                                 allow_inf_nan=False)] = Field(
        STRESS_SAFETY_FACTOR, description="Factor of safety on allowable_stress_Pa (default "
        "1.5, 14 CFR 25.303)")
    allowable_contact_pressure_Pa: Annotated[float, Field(strict=True, gt=0, le=1e10,
                                                          allow_inf_nan=False)] | None = Field(
        None, description="Largest skin pressure under a pad's felt [Pa]; None: unbounded (no "
        "default: a paint system's or a composite skin's bearing allowable is the part "
        "maker's figure)")

    _com_length = field_validator("center_of_mass_m", mode="before")(_length_check("x, y, z"))

    @model_validator(mode="after")
    def _wall_fields_need_the_wall(self):
        if self.wall_thickness_m is None:
            for name in ("max_radial_deflection_m", "allowable_stress_Pa"):
                if getattr(self, name) is not None:
                    raise _FieldError(f"part.{name}", "bounds the wall: it needs "
                                      "part.wall_thickness_m (the part is rigid without it)")
            if self.frames:
                raise _FieldError("part.frames", "stiffen the wall: they need "
                                  "part.wall_thickness_m (the part is rigid without it)")
            return self
        if self.length_m is None:
            raise _FieldError("part.wall_thickness_m", "a thin wall needs part.length_m (the "
                              "shell is simply supported at its two ends)")
        if self.wall_thickness_m >= 0.5 * self.radius_m:
            raise _FieldError("part.wall_thickness_m", f"{show(self.wall_thickness_m)} m is not "
                              f"a thin wall on a {show(self.radius_m)} m radius (at most half "
                              "of it; thin-shell theory wants R/h >= 10)")
        for i, frame in enumerate(self.frames):
            if abs(frame.axial_m) >= 0.5 * self.length_m:
                raise _FieldError(f"part.frames[{i}].axial_m", f"{show(frame.axial_m)} m is "
                                  f"outside the part (|x| < {show(0.5 * self.length_m)} m, "
                                  "half of part.length_m)")
        return self

    @model_validator(mode="after")
    def _deviation_smaller_than_radius(self):
        if abs(self.radius_deviation_m) >= MAX_DEVIATION_SHARE * self.radius_m:
            raise ValueError(
                f"radius_deviation_m = {show(self.radius_deviation_m)} m is not a tolerance on "
                f"a {show(self.radius_m)} m radius (at most {MAX_DEVIATION_SHARE:.0%} of it "
                "either way)"
            )
        return self


class Clamp(_Table):
    """One clamp arm on the ring."""

    angle_deg: Annotated[
        float, Field(strict=True, ge=-720.0, le=720.0, allow_inf_nan=False)
    ] = Field(description="Angle about X0 from +Y0 towards +Z0 [deg], -720 to 720")
    axial_m: Length = Field(0.0, description="Position along X0 [m]")
    name: str | None = Field(None, description="Name (default clamp_<number>), unique")
    radius_deviation_m: Length = Field(0.0, description="Local radius deviation at this clamp [m]")
    arm: dict[str, Any] = Field(default_factory=dict, description="Arm parameters for this clamp")
    group: str | None = Field(None, description="Regulator group: clamps of a group share one "
                              "pressure (twin.setpoints)")

    @field_validator("name", "group")
    @classmethod
    def _printable(cls, name: str | None) -> str | None:
        return None if name is None else check_name(name)


class Fixture(_Table):
    """The ring fixture: friction, contact model and clamps."""

    mu: Finite = Field(description="Friction coefficient at every pad")
    contact_model: Literal["frictionless", "point", "soft", "patch"] = Field(
        "point", description="patch: soft contact with e from the felt patch (twin.contact)")
    soft_contact_length_m: Annotated[float, Field(strict=True, gt=0, le=10.0,
                                                  allow_inf_nan=False)] = Field(
        0.03, description="Pad length e of the soft-contact torsion limit [m], at most 10"
    )
    # the pad and its felt (twin.contact.patch: Pad, Felt; defaults as there, docs/contact.md)
    pad_length_m: PadSize = Field(0.160, description="Pad plate's axial length L [m]")
    pad_width_m: PadSize = Field(0.125, description="Pad plate's circumferential width W [m]")
    pad_radius_m: Annotated[float, Field(strict=True, gt=0, le=MAX_LENGTH_M,
                                         allow_inf_nan=False)] | None = Field(
        None, description="Radius R_p of a curved pad, concave towards the part [m]; None: flat")
    felt_modulus_Pa: Annotated[float, Field(strict=True, gt=0, le=1e11,
                                            allow_inf_nan=False)] = Field(
        1.0e7, description="Felt's compression modulus E_0 [Pa] (Winkler layer)")
    felt_thickness_m: Annotated[float, Field(strict=True, gt=0, le=0.5,
                                             allow_inf_nan=False)] = Field(
        0.005, description="Felt's free thickness t [m]")
    tangent_convention: Literal["right-handed", "paper"] = "right-handed"
    clamps: list[Clamp] = Field(min_length=1)

    @field_validator("mu")
    @classmethod
    def _physical_mu(cls, mu: float) -> float:
        if mu <= 0:
            raise ValueError(
                f"must be > 0 (got {show(mu)}): a clamp needs friction to carry tangential load"
            )
        if mu > MU_MAX:
            raise ValueError(
                f"{show(mu)} is not a physical friction coefficient for a clamp pad "
                f"(at most {show(MU_MAX)})"
            )
        return mu


class Load(_Table):
    """What the clamps must hold."""

    wrench: tuple[Force, Force, Force, Moment, Moment, Moment] = Field(
        (0.0,) * 6, description="w = (Fx, Fy, Fz, Mx, My, Mz) the clamps exert on the part [N, N m]"
    )
    gravity_mps2: tuple[Acceleration, Acceleration, Acceleration] | None = Field(
        None,
        description="Gravity in the object frame [m/s^2]; the weight m g is a load, w gains -m g",
    )

    _wrench_length = field_validator("wrench", mode="before")(
        _length_check("Fx, Fy, Fz, Mx, My, Mz"))
    _gravity_length = field_validator("gravity_mps2", mode="before")(_length_check("gx, gy, gz"))


OBJECTIVE_KINDS = ("paper", "paper-limited", "min-pressure")
"""What the optimizer minimises (:mod:`twin.objectives`): Eq. 14 alone; Eq. 14 among the forces
the arms deliver at the supply pressure; the largest cylinder pressure (Eq. 14 breaks ties)."""


class Objective(_Table):
    """What the optimizer minimises, and the weights of Eq. 14."""

    kind: Literal[OBJECTIVE_KINDS] = Field("paper", description="Objective (OBJECTIVE_KINDS)")
    wp: Weight = Field(2.0, description="W_p, weight of tr(P), 1e-6 to 1e6")
    wi: Weight = Field(0.1, description="W_i, weight of tr(P^-1), 1e-6 to 1e6")


class Scenario(_Table):
    """A validated scenario."""

    name: str
    description: str = ""
    assumptions: list[str] = Field(default_factory=list)
    force_unit: Literal["N", "kN"] = Field("N", description="Unit in which phi is evaluated")
    part: Part
    fixture: Fixture
    load: Load = Field(default_factory=Load)
    objective: Objective = Field(default_factory=Objective)
    arm: dict[str, Any] = Field(default_factory=dict, description="Arm parameters for every clamp")
    forward: dict[str, Any] = Field(
        default_factory=dict, description="Forward statics options (twin.forward validates them)"
    )
    motion: dict[str, Any] = Field(
        default_factory=dict, description="Roll profile of the part (twin.dynamics validates it)"
    )
    pneumatics: dict[str, Any] = Field(
        default_factory=dict, description="Valves, chambers, controller (twin.dynamics validates)"
    )
    hold: dict[str, Any] = Field(
        default_factory=dict, description="What the pressure setpoints hold (twin.setpoints "
        "validates it)"
    )

    @model_validator(mode="after")
    def _weight_needs_mass(self):
        if self.load.gravity_mps2 is not None and self.part.mass_kg is None:
            raise ValueError("load.gravity_mps2 needs part.mass_kg to turn gravity into a weight")
        return self

    @model_validator(mode="after")
    def _load_within_the_solvers_range(self):
        field = "load.wrench" if np.any(self.load.wrench) else "part.mass_kg"
        reason = load_range_reason(self, self.wrench_N)
        if reason:
            raise _FieldError(field, reason)
        return self

    @model_validator(mode="after")
    def _unique_clamp_names(self):
        first: dict[str, int] = {}
        for i, name in enumerate(self.clamp_names):
            if name in first:
                j = first[name]
                default = "" if self.fixture.clamps[j].name else " (its default name)"
                raise _FieldError(
                    f"fixture.clamps[{i}].name",
                    f"{name!r} is already the name of fixture.clamps[{j}]{default}: clamp names "
                    "must be unique (they label table columns, recordings and FMU variables)",
                )
            first[name] = i
        return self

    @model_validator(mode="after")
    def _local_radius_positive(self):
        part = self.part
        for i, clamp in enumerate(self.fixture.clamps):
            local = part.radius_m + part.radius_deviation_m + clamp.radius_deviation_m
            if abs(local - part.radius_m) >= MAX_DEVIATION_SHARE * part.radius_m:
                raise _FieldError(
                    f"fixture.clamps[{i}].radius_deviation_m",
                    f"gives a local radius of {local:g} m on a {show(part.radius_m)} m part: "
                    f"not a tolerance (at most {MAX_DEVIATION_SHARE:.0%} of the radius either way, "
                    "part and clamp deviations together)",
                )
        return self

    # --- what the rest of the twin reads -----------------------------------
    @property
    def count(self) -> int:
        return len(self.fixture.clamps)

    @property
    def clamp_names(self) -> tuple[str, ...]:
        return tuple(c.name or f"clamp_{i + 1}" for i, c in enumerate(self.fixture.clamps))

    @property
    def angles_deg(self) -> np.ndarray:
        return np.array([c.angle_deg for c in self.fixture.clamps])

    @property
    def contact_radii_m(self) -> np.ndarray:
        """Local part radius at each clamp: R + part and clamp deviations, (N,) [m]."""
        base = self.part.radius_m + self.part.radius_deviation_m
        return np.array([base + c.radius_deviation_m for c in self.fixture.clamps])

    def weight_wrench_N(self, gravity_mps2=None) -> np.ndarray:
        """The part's weight as a load L = (m g, c x m g), (6,) [N, N m]; zero without gravity."""
        g = self.load.gravity_mps2 if gravity_mps2 is None else gravity_mps2
        if g is None:
            return np.zeros(6)
        force = (self.part.mass_kg or 0.0) * np.asarray(g, dtype=float)
        return np.concatenate([force, np.cross(self.part.center_of_mass_m, force)])

    @property
    def wrench_N(self) -> np.ndarray:
        """w = wrench - L_weight, (6,) [N, N m]."""
        return np.asarray(self.load.wrench, dtype=float) - self.weight_wrench_N()

    @property
    def has_wall(self) -> bool:
        """True when the part is a thin wall (``part.wall_thickness_m`` given)."""
        return self.part.wall_thickness_m is not None

    def wall(self) -> Wall | None:
        """The part's :class:`~twin.wall.Wall`, or None for a rigid part."""
        part = self.part
        if part.wall_thickness_m is None or part.length_m is None:
            return None
        from .wall import Frame, Wall

        return Wall(radius_m=part.radius_m, length_m=part.length_m,
                    thickness_m=part.wall_thickness_m,
                    youngs_modulus_Pa=part.youngs_modulus_Pa, poisson_ratio=part.poisson_ratio,
                    frames=tuple(Frame(f.axial_m, f.area_m2, f.inertia_m4)
                                 for f in part.frames))

    def layout(self) -> Layout:
        """The clamps' :class:`~twin.wall.Layout` (angles and axial positions)."""
        from .wall import Layout

        return Layout(tuple(np.radians(self.angles_deg)),
                      tuple(c.axial_m for c in self.fixture.clamps))

    def pad(self) -> Pad:
        """The pad plate, :class:`~twin.contact.patch.Pad`."""
        from .contact.patch import Pad

        f = self.fixture
        return Pad(f.pad_length_m, f.pad_width_m, f.pad_radius_m)

    def felt(self) -> Felt:
        """The felt layer, :class:`~twin.contact.felt.Felt` (linear)."""
        from .contact.felt import Felt

        return Felt(self.fixture.felt_modulus_Pa, self.fixture.felt_thickness_m)

    def frames(self) -> ContactFrames:
        clamps = self.fixture.clamps
        return ring_frames(
            self.angles_deg,
            self.contact_radii_m,
            np.array([c.axial_m for c in clamps]),
            self.fixture.tangent_convention,
        )

    def problem(self, wrench_N=None, torsion_length_m=None) -> ForceProblem:
        """The force problem of this scenario (optionally with another load w [N, N m]).

        ``torsion_length_m``: e per clamp, (N,) [m], for the ``patch`` model (the pipeline's
        rounds settle it, :mod:`twin.bounded.patch`); default ``soft_contact_length_m``.
        """
        return ForceProblem(
            frames=self.frames(),
            model=contact_model(self.fixture.contact_model),
            mu=self.fixture.mu,
            wp=self.objective.wp,
            wi=self.objective.wi,
            wrench_N=self.wrench_N if wrench_N is None else wrench_N,
            force_unit=self.force_unit,
            torsion_length_m=(self.fixture.soft_contact_length_m if torsion_length_m is None
                              else np.asarray(torsion_length_m, dtype=float)),
            names=self.clamp_names,
        )

    def updated(self, changes: dict[str, Any]) -> Scenario:
        """A copy with dotted fields replaced, validated: ``{"fixture.mu": 0.3}``."""
        data = self.model_dump()
        for path, value in changes.items():
            _set_path(data, path, value)
        return scenario_from_dict(data)


def _set_path(data: dict, path: str, value: Any) -> None:
    """Set the dotted field ``path`` (:func:`twin.validation.parse_field_path`) in ``data``."""
    node: Any = data
    parts = parse_field_path(path)
    where = ""
    for key in parts[:-1]:
        node = _child(node, key, path, where)
        where += f"[{key}]" if isinstance(key, int) else (f".{key}" if where else key)
    last = parts[-1]
    if isinstance(last, int):
        _child(node, last, path, where)  # the index must exist
    elif not isinstance(node, dict):
        raise ScenarioError(path, f"no such field in the scenario ({where} is not a table)")
    node[last] = value


def _child(node: Any, key: str | int, path: str, where: str) -> Any:
    if isinstance(key, int):
        if not isinstance(node, list):
            raise ScenarioError(path, f"no such field in the scenario ({where} is not a list)")
        if key >= len(node):
            raise ScenarioError(path, f"no such field in the scenario ({where} has {len(node)} "
                                      f"entries, numbered 0 to {len(node) - 1})")
        return node[key]
    if not isinstance(node, dict) or key not in node:
        raise ScenarioError(path, "no such field in the scenario")
    return node[key]


def scenario_from_dict(data: dict, source: str = "scenario") -> Scenario:
    """Validate a scenario given as a dict (the parsed TOML)."""
    _reject_nonfinite(data, "")
    try:
        scenario = Scenario.model_validate(data)
    except ValidationError as exc:
        errors = exc.errors()
        named = [located(e) for e in errors]
        fields = [n.field if n else field_name(e["loc"]) for n, e in zip(named, errors)]
        reasons = [n.reason if n else reason(e) for n, e in zip(named, errors)]
        why = reasons[0]
        if len(errors) > 1:
            why += " (also: " + "; ".join(f"{f}: {r}" for f, r in zip(fields[1:4], reasons[1:4]))
            why += ")"
        raise ScenarioError(fields[0], why) from exc
    _check_clamp_spacing(scenario)
    return scenario


_BRUTE_FORCE_PADS = 64  # below, comparing every pair is cheaper than building a k-d tree


def closest_pads(positions: np.ndarray) -> tuple[int, int, float]:
    """(i, j, distance) of the two closest contact points, i < j; O(N log N) for large N."""
    count = len(positions)
    if count < _BRUTE_FORCE_PADS:
        gaps = np.linalg.norm(positions[:, None] - positions[None], axis=-1)
        gaps[np.tril_indices(count)] = np.inf
        i, j = np.unravel_index(np.argmin(gaps), gaps.shape)
        return int(i), int(j), float(gaps[i, j])
    from scipy.spatial import cKDTree

    distance, neighbour = cKDTree(positions).query(positions, k=2)
    i = int(np.argmin(distance[:, 1]))
    j = int(neighbour[i, 1])
    return min(i, j), max(i, j), float(distance[i, 1])


def _check_clamp_spacing(scenario: Scenario) -> None:
    if scenario.count < 2:
        return
    i, j, gap = closest_pads(scenario.frames().positions)
    if gap < MIN_CLAMP_SPACING_M:
        raise ClampSpacingError(
            f"fixture.clamps[{j}]",
            f"its pad is {1e3 * gap:.1f} mm from the pad of fixture.clamps[{i}]: two arms cannot "
            f"touch the part within {1e3 * MIN_CLAMP_SPACING_M:g} mm of each other",
        )


_LARGEST_INT = 10**300
"""Larger integers cannot become floats (about 1.8e308) and are no physical value."""


def _reject_nonfinite(data: Any, root: str) -> None:
    """Name the field holding a NaN or inf (TOML allows them), or nesting beyond any field."""
    stack = [(data, root, 0)]
    while stack:
        node, path, depth = stack.pop()
        if depth > MAX_NESTING:
            raise ScenarioError(path, f"nests arrays or tables more than {MAX_NESTING} deep")
        if isinstance(node, float) and not math.isfinite(node):
            raise ScenarioError(path or "scenario", f"must be a finite number (got {node!r})")
        if isinstance(node, int) and not isinstance(node, bool) and abs(node) > _LARGEST_INT:
            raise ScenarioError(path or "scenario", f"must be a finite number (an integer of "
                                f"{len(str(abs(node)))} digits is beyond any number twin reads)")
        if isinstance(node, dict):
            stack += [(v, f"{path}.{k}" if path else str(k), depth + 1) for k, v in node.items()]
        elif isinstance(node, list):
            stack += [(v, f"{path}[{i}]", depth + 1) for i, v in enumerate(node)]


def load_scenario(path: str | Path) -> Scenario:
    """Read and validate a scenario TOML file.

    Raises:
        ScenarioError: the file is missing, not TOML, or a field is wrong.
    """
    from .io import read_toml

    return scenario_from_dict(read_toml(path, "scenario file"), source=str(path))
