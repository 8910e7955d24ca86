"""The forward statics' result: :class:`HoldResult`, its JSON dict and its verdict line."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from ..arm.geometry import JOINT_NAMES
from .system import Array
from .verdict import LABELS, VERDICTS, interval_text

BAR = 1e5
STOP_NAMES = {0: "free", 1: "closing", -1: "opening", 2: "lifted", 3: "off"}
"""JSON names of ``HoldResult.stop_state``."""


@dataclass(frozen=True)
class SlipMode:
    """How the part goes when the pressures cannot hold it (the collapse mode).

    Attributes:
        pads: Names of the pads that slide.
        translation_direction: Unit direction of the part's translation (object frame), (3,).
        rotation_axis: Unit axis of its rotation, (3,) (zeros if it does not turn).
        rotation_rad_per_m: Rotation per metre of translation [rad/m] (inf: a pure rotation).
    """

    pads: tuple[str, ...]
    translation_direction: Array
    rotation_axis: Array
    rotation_rad_per_m: float

    def to_dict(self) -> dict[str, Any]:
        rate = self.rotation_rad_per_m
        return {
            "pads": list(self.pads),
            "translation_direction": self.translation_direction.tolist(),
            "rotation_axis": self.rotation_axis.tolist(),
            "rotation_rad_per_m": None if not np.isfinite(rate) else float(rate),
        }


@dataclass(frozen=True)
class HoldResult:
    """What the clamps do at the pressures that are set, and the verdict.

    Attributes:
        scenario: The scenario.
        names: Clamp names, (N,).
        pressures_Pa: Set gauge pressures, (N,) [Pa]; chambers: "clamping" or "return".
        held: The verdict is "held" (``verdict == "held"``).
        message: Every reason the verdict found, the first naming it ("; " between).
        translation_m, rotation_rad: The part's displacement from the clamped pose, object
            frame, (3,) each [m], [rad] (the last equilibrium when none was found).
        forces_N: Force each clamp exerts on the part, object frame, (N, 3) [N]; what they
            are: ``forces_shown`` (the equilibrium's; when the load is outside the admissible
            interval, the failing side's limit state).
        normal_forces_N, tangential_forces_N, cone_use: (N,) [N], [N], [-].
        states: "stick" or "slip" per pad.
        slip_m: Each pad's slip, the part relative to the pad since they touched, object
            frame, (N, 3) [m].
        touch_normal_forces_N: Normal force each arm delivers at its pressure with no
            tangential load (the touch state), (N,) [N].
        pad_displacement_m: Largest displacement of the part at a contact point [m].
        stiffness_N_per_m: Pad stiffness at the shown forces (constant pressure), (N, 3, 3).
        load_factor: lambda_max (None if not computed, infeasible or unbounded).
        pressure_scale_to_hold: The least factor on every pressure with which the load lies
            inside its admissible interval with the verdict margin (None when held, not
            computed, or no factor does); the whole range in ``pressure_scale_range``.
        slip_mode: The collapse mode of the failing side when not held (else None).
        target_forces_N: The optimizer's targets when compared, (N, 3) [N], else None.
        equilibrium_residual_N: |sum G_i f_i - share w| of the shown forces (moments over the
            reference length) [N]; share 1 but for a limit state's own share.
        pressure_residual: Largest relative difference between the pressure the arm statics
            give for the shown forces and the set pressure, over the swings that are force
            sources (a swing at its stop delivers less) [-].
        iterations: Newton steps; wall_time_s: the forward solve's wall time [s].
        small_displacement: The displacement is within ``[forward] small_displacement_m``.
        gravity_mps2: Gravity the arms felt, object frame, (3,) [m/s^2] (None: not known).
        verdict: One of "held", "moved", "end_stop", "indeterminate", "not_held"
            (:mod:`twin.forward.verdict`).
        reasons: Every reason found, the first naming the verdict.
        failing_side: "under-pressure" (lambda_max < 1: the load wins), "over-pressure"
            (lambda_min > 1: the pressures push the part out) or None.
        equilibrium: The forward solve found an equilibrium.
        lambda_min, lambda_max: The admissible interval of load shares (+-inf: unbounded;
            None: empty or not computed).
        zero_load: The load was below the limit analysis' zero (any share or none).
        joints_at_stop: "clamp joint" of each joint at its end stop (at the equilibrium, or
            when the solve failed with swings at their stop).
        joints_beyond_travel: "clamp joint" of each joint past its travel (not modelled as a
            stop: adapt, tilt, felt).
        joint_positions: The arms' actual pose, (N, 4) [rad, rad, rad, m].
        stop_torque_Nm: Torque each swing's stop takes, (N,) [N m] (0 where free).
        stop_state: Each swing free (0), at its closing (+1) or opening (-1) stop, at its
            closing stop with the pad lifted off (2), or free with the pad off the part (3),
            (N,); at the equilibrium, or where the failed solve last tried.
        supply_Pa: Each clamp's supply pressure, gauge (N,) [Pa].
        pressure_scale_range: (least, largest) factor on every pressure with which the load
            lies inside the interval with the verdict margin (statically), or None.
        forces_shown: What ``forces_N`` are.
        moved_by: "slip" or "compliance": what most of the largest displacement is.
        position_tolerance_m, verdict_margin: The ``[forward]`` options the verdict used.
    """

    scenario: Any
    names: tuple[str, ...]
    pressures_Pa: Array
    chambers: tuple[str, ...]
    held: bool
    message: str
    translation_m: Array
    rotation_rad: Array
    forces_N: Array
    normal_forces_N: Array
    tangential_forces_N: Array
    cone_use: Array
    states: tuple[str, ...]
    slip_m: Array
    touch_normal_forces_N: Array
    pad_displacement_m: float
    stiffness_N_per_m: Array
    load_factor: float | None
    pressure_scale_to_hold: float | None
    slip_mode: SlipMode | None
    target_forces_N: Array | None
    equilibrium_residual_N: float
    pressure_residual: float
    iterations: int
    wall_time_s: float
    small_displacement: bool
    gravity_mps2: Array | None = None
    verdict: str = "held"
    reasons: tuple[str, ...] = ()
    failing_side: str | None = None
    equilibrium: bool = True
    lambda_min: float | None = None
    lambda_max: float | None = None
    zero_load: bool = False
    joints_at_stop: tuple[str, ...] = ()
    joints_beyond_travel: tuple[str, ...] = ()
    joint_positions: Array | None = None
    stop_torque_Nm: Array | None = None
    stop_state: Any = None
    supply_Pa: Array | None = None
    pressure_scale_range: tuple[float, float] | None = None
    forces_shown: str = "equilibrium"
    moved_by: str | None = None
    position_tolerance_m: float = 0.002
    verdict_margin: float = 0.02

    def __post_init__(self) -> None:
        if self.verdict not in VERDICTS:
            raise ValueError(f"verdict must be one of {VERDICTS}, got {self.verdict!r}")

    @property
    def count(self) -> int:
        return len(self.names)

    @property
    def label(self) -> str:
        """HELD, MOVED, AT AN END STOP, INDETERMINATE or NOT HELD."""
        return LABELS[self.verdict]

    @property
    def verdict_text(self) -> str:
        """One line: the verdict's label and its first reason."""
        reason = self.reasons[0] if self.reasons else self.message
        return f"{self.label}: {reason}"

    @property
    def over_supply(self) -> tuple[tuple[str, float, float], ...]:
        """(clamp, set pressure [Pa], supply [Pa]) of each pressure above its supply."""
        if self.supply_Pa is None:
            return ()
        return tuple((name, float(p), float(s)) for name, p, s in
                     zip(self.names, self.pressures_Pa, self.supply_Pa) if p > s)

    @property
    def interval_text(self) -> str:
        """[lambda_min, lambda_max] as text."""
        return interval_text(self.lambda_min, self.lambda_max)

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready (SI; names carry the unit). Infinite shares are written as null, with
        ``lambda_unbounded`` saying which side."""
        comparison = _comparisons(self)
        clamps = []
        for i, name in enumerate(self.names):
            clamp: dict[str, Any] = {
                "name": name,
                "pressure_Pa": float(self.pressures_Pa[i]),
                "chamber": self.chambers[i],
                "force_N": self.forces_N[i].tolist(),
                "normal_force_N": float(self.normal_forces_N[i]),
                "tangential_force_N": float(self.tangential_forces_N[i]),
                "cone_use": _number(float(self.cone_use[i])),
                "state": self.states[i],
                "slip_m": self.slip_m[i].tolist(),
                "touch_normal_force_N": float(self.touch_normal_forces_N[i]),
            }
            if self.supply_Pa is not None:
                clamp["supply_Pa"] = float(self.supply_Pa[i])
            if self.joint_positions is not None:
                clamp["joints"] = {j: float(self.joint_positions[i, k])
                                   for k, j in enumerate(JOINT_NAMES)}
            if self.stop_torque_Nm is not None:
                clamp["stop_torque_Nm"] = float(self.stop_torque_Nm[i])
            if self.stop_state is not None:
                clamp["swing_stop"] = STOP_NAMES[int(self.stop_state[i])]
            if comparison is not None:
                clamp.update(comparison[i])
            clamps.append(clamp)
        out: dict[str, Any] = {
            "scenario": self.scenario.name,
            "verdict": self.verdict,
            "verdict_text": self.verdict_text,
            "held": bool(self.held),
            "equilibrium": bool(self.equilibrium),
            "message": self.message,
            "reasons": list(self.reasons),
            "lambda_min": _number(self.lambda_min),
            "lambda_max": _number(self.lambda_max),
            "lambda_unbounded": [side for side, v in (("below", self.lambda_min),
                                                      ("above", self.lambda_max))
                                 if v is not None and np.isinf(v)],
            "failing_side": self.failing_side,
            "joints_at_stop": list(self.joints_at_stop),
            "joints_beyond_travel": list(self.joints_beyond_travel),
            "over_supply": [{"clamp": c, "pressure_Pa": p, "supply_Pa": s}
                            for c, p, s in self.over_supply],
            "position_tolerance_m": float(self.position_tolerance_m),
            "verdict_margin": float(self.verdict_margin),
            "displacement": {
                "translation_m": self.translation_m.tolist(),
                "rotation_rad": self.rotation_rad.tolist(),
                "largest_at_pads_m": float(self.pad_displacement_m),
                "small_displacement": bool(self.small_displacement),
                "moved_by": self.moved_by,
            },
            "pressures_Pa": self.pressures_Pa.tolist(),
            "load_factor": _number(self.load_factor),
            "forces_shown": self.forces_shown,
            "equilibrium_residual_N": _number(self.equilibrium_residual_N),
            "pressure_residual": _number(self.pressure_residual),
            "iterations": int(self.iterations),
            "wall_time_s": float(self.wall_time_s),
            "clamps": clamps,
        }
        if not self.held:
            out["slip_mode"] = None if self.slip_mode is None else self.slip_mode.to_dict()
            out["pressure_scale_to_hold"] = _number(self.pressure_scale_to_hold)
            out["pressure_scale_range"] = (None if self.pressure_scale_range is None
                                           else [_number(v) for v in self.pressure_scale_range])
        return out


def _number(value: float | None) -> float | None:
    return None if value is None or not np.isfinite(value) else float(value)


def _comparisons(r: HoldResult) -> list[dict[str, Any]] | None:
    """Per clamp the targets against the shown forces (the problem built once)."""
    if r.target_forces_N is None:
        return None
    problem = r.scenario.problem()
    out = []
    for i in range(r.count):
        target = r.target_forces_N[i]
        z = problem.frames.normals[i]
        normal = float(target @ z)
        tangential = float(np.linalg.norm(target - normal * z))
        out.append({
            "target_force_N": target.tolist(),
            "target_normal_force_N": normal,
            "target_tangential_force_N": tangential,
            "target_cone_use": tangential / (problem.mu * normal) if normal > 0 else None,
            "normal_force_error_N": float(r.normal_forces_N[i] - normal),
            "tangential_force_error_N": float(r.tangential_forces_N[i] - tangential),
        })
    return out
