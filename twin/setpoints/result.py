"""The setpoint solve's result: :class:`SetpointResult`, its JSON dict and its printed lines."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

BAR = 1e5


@dataclass(frozen=True)
class Compliance:
    """When the arms' own compliance keeps the part beyond the position tolerance.

    Attributes:
        least_displacement_m: The least largest pad displacement any pressures give (every
            pad sticking at the friction safety) [m].
        case: The case where it is reached.
        wrist_factor: The factor on the wrist springs (adapt and tilt) that brings it within
            the tolerance (None: no wrist stiffness does: the rest of the arm alone exceeds
            it).
        wrist_stiffness_Nm_per_rad: The wrist springs' stiffness that would do, per clamp
            (adapt, tilt) (N, 2) [N m/rad], or None.
        other_compliance_m: What is left with rigid wrists (the felt, the swing's geometric
            stiffness) [m].
    """

    least_displacement_m: float
    case: str
    wrist_factor: float | None
    wrist_stiffness_Nm_per_rad: np.ndarray | None
    other_compliance_m: float

    def to_dict(self) -> dict:
        return {
            "least_displacement_m": self.least_displacement_m,
            "case": self.case,
            "wrist_factor": self.wrist_factor,
            "wrist_stiffness_Nm_per_rad": (None if self.wrist_stiffness_Nm_per_rad is None
                                           else self.wrist_stiffness_Nm_per_rad.tolist()),
            "other_compliance_m": self.other_compliance_m,
        }


@dataclass(frozen=True)
class SetpointResult:
    """The pressures to set, and what the forward twin does with them in every case.

    Attributes:
        scenario: The scenario.
        names: Clamp names (N,); groups: each clamp's regulator group (N,).
        pressures_Pa: The setpoints (N,) [Pa] (with a schedule: at the first angle); None
            when no pressures were found at all.
        feasible: The setpoints hold every case within the supply.
        message: What was found, or what binds.
        binding_case: The case that decides the peak pressure (or the one that cannot be held).
        binding_constraint: "friction", "position", "supply", "travel" or "min_pressure"
            (what binds there).
        friction_safety, position_tolerance_m: The demands.
        supply_pressure_Pa: The supply (the least of the clamps') [Pa].
        min_supply_pressure_Pa: The least supply that holds every case (the least peak) [Pa],
            or None.
        case_names: (C,); case_kinds: "static" / "roll" (C,); case_angles_deg (C,) (nan: static).
        forces_N: The nonlinear forward twin's forces in every case (C, N, 3) [N].
        cone_use: At the least mu (C, N) [-]; pad_displacement_m: |B_i d| (C, N) [m].
        mu: The least mu, where the cones are checked.
        agreement: Largest difference of the linear model's forces from the nonlinear twin's
            at the answer, over the force scale [-].
        rounds: Re-linearisations; wall_time_s: the solve's wall time [s].
        schedule_angles_deg (K,), schedule_Pa (K, N): the pressure schedule over the roll, or
            None.
        compliance: When the arms' compliance binds (:class:`Compliance`), else None.
    """

    scenario: object
    names: tuple[str, ...]
    groups: tuple[str, ...]
    pressures_Pa: np.ndarray | None
    feasible: bool
    message: str
    binding_case: str | None
    binding_constraint: str | None
    friction_safety: float
    position_tolerance_m: float
    supply_pressure_Pa: float
    min_supply_pressure_Pa: float | None
    case_names: tuple[str, ...]
    case_kinds: tuple[str, ...]
    case_angles_deg: np.ndarray
    forces_N: np.ndarray | None
    cone_use: np.ndarray | None
    pad_displacement_m: np.ndarray | None
    mu: float
    agreement: float
    rounds: int
    wall_time_s: float
    schedule_angles_deg: np.ndarray | None = None
    schedule_Pa: np.ndarray | None = None
    compliance: Compliance | None = None
    extra: dict = field(default_factory=dict)

    @property
    def static_index(self) -> int:
        return self.case_kinds.index("static")

    @property
    def cone_margins(self) -> np.ndarray:
        """Each case's least cone margin 1 - cone use (C,) [-]."""
        return 1.0 - self.cone_use.max(axis=1)

    @property
    def displacements_m(self) -> np.ndarray:
        """Each case's largest pad displacement (C,) [m]."""
        return self.pad_displacement_m.max(axis=1)

    def to_dict(self) -> dict:
        """The JSON of ``twin solve --objective hold`` (SI)."""
        out = {
            "scenario": self.scenario.name,
            "objective_kind": "hold",
            "feasible": bool(self.feasible),
            "message": self.message,
            "friction_safety": self.friction_safety,
            "position_tolerance_m": self.position_tolerance_m,
            "mu": self.mu,
            "supply_pressure_Pa": self.supply_pressure_Pa,
            "min_supply_pressure_Pa": self.min_supply_pressure_Pa,
            "binding_case": self.binding_case,
            "binding_constraint": self.binding_constraint,
            "agreement": self.agreement,
            "rounds": self.rounds,
            "wall_time_s": self.wall_time_s,
        }
        clamps = []
        k = self.static_index
        for i, name in enumerate(self.names):
            clamp = {"name": name, "group": self.groups[i],
                     "pressure_Pa": None if self.pressures_Pa is None
                     else float(self.pressures_Pa[i])}
            if self.forces_N is not None:
                clamp.update({
                    "force_N": self.forces_N[k, i].tolist(),
                    "state": "stick" if self.cone_use[k, i] <= 1.0 else "slip",
                    "cone_use": float(self.cone_use[k, i]),
                    "displacement_m": float(self.pad_displacement_m[k, i]),
                })
            clamps.append(clamp)
        out["clamps"] = clamps
        if self.cone_use is not None:
            out["cases"] = [
                {"name": n, "kind": kind,
                 "angle_deg": None if not np.isfinite(a) else float(a),
                 "cone_margin": float(m), "displacement_m": float(d)}
                for n, kind, a, m, d in zip(self.case_names, self.case_kinds,
                                            self.case_angles_deg, self.cone_margins,
                                            self.displacements_m)]
        if self.schedule_Pa is not None:
            out["schedule"] = {"angles_deg": self.schedule_angles_deg.tolist(),
                               "pressures_Pa": self.schedule_Pa.tolist()}
        if self.compliance is not None:
            out["compliance"] = self.compliance.to_dict()
        return out

    def lines(self) -> list[str]:
        """What ``twin solve --objective hold`` prints, every number with its unit."""
        count = len(self.case_names)
        head = (f"{self.scenario.name}: hold setpoints for {count} case{'s' * (count != 1)} "
                f"(friction safety {self.friction_safety:g} at mu = {self.mu:g}, position "
                f"tolerance {1e3 * self.position_tolerance_m:g} mm)")
        out = [head, self.message]
        if self.pressures_Pa is not None:
            out.append("pressures [bar]: " + ", ".join(
                f"{n} {p / BAR:.4f}" for n, p in zip(self.names, self.pressures_Pa)))
        if self.cone_use is not None:
            worst = int(np.argmin(self.cone_margins))
            far = int(np.argmax(self.displacements_m))
            out.append(f"least cone margin {self.cone_margins[worst]:.4f} "
                       f"({self.case_names[worst]}), largest pad displacement "
                       f"{1e3 * self.displacements_m[far]:.3f} mm ({self.case_names[far]})")
            out.append(f"linear stick model against the forward twin at the answer: "
                       f"{self.agreement:.1e} of the force scale after {self.rounds} "
                       f"re-linearisations ({1e3 * self.wall_time_s:.1f} ms)")
        if self.schedule_Pa is not None:
            out.append(f"schedule over {len(self.schedule_angles_deg)} roll angles: peak "
                       f"{self.schedule_Pa.max() / BAR:.4f} bar")
        return out
