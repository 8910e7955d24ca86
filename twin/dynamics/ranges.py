"""The ranges the roll's solvers handle, checked before anything is computed.

The ``[motion]`` and ``[pneumatics]`` tables are validated field by field (:mod:`.options`:
types, signs); this adds the ranges within which the profile, the stiff integrator and the
pneumatics' equations give sound answers, and the roll's duration. Outside them
:class:`~twin.errors.ScenarioError` names the field and the range (``twin roll`` exits 2).
"""

from __future__ import annotations

from typing import Any

from ..errors import ScenarioError

MOTION = {
    "rate_deg_per_s": (1e-2, 720.0, "deg/s"),
    "accel_deg_per_s2": (1e-2, 1e5, "deg/s^2"),
    "jerk_deg_per_s3": (1e-2, 1e8, "deg/s^3"),
    "settle_s": (0.0, 3600.0, "s"),
}
PNEUMATICS = {
    "valve_C_m3_per_s_Pa": (1e-10, 1e-6, "m^3/(s Pa)"),
    "supply_pressure_Pa": (1e3, 1e7, "Pa"),
    "atmosphere_Pa": (1e4, 2e5, "Pa"),
    "temperature_K": (200.0, 400.0, "K"),
    "dead_volume_m3": (1e-7, 1.0, "m^3"),
    "clamped_stroke_m": (0.0, 1.0, "m"),
    "breakaway_pressure_Pa": (0.0, 1e6, "Pa"),
    "viscous_N_s_per_m": (1.0, 1e7, "N s/m"),
    "kp_per_Pa": (1e-9, 1e-2, "1/Pa"),
    "ki_per_Pa_s": (0.0, 1.0, "1/(Pa s)"),
    "force_trim_per_s": (0.0, 1e3, "1/s"),
    "target_scale": (1e-3, 10.0, "-"),
    "squeeze_Pa": (0.0, 1e7, "Pa"),
    "slip_tolerance_m": (1e-9, 0.1, "m"),
}
"""field -> (least, largest, unit): what the solvers handle."""
MAX_DURATION_S = 86400.0
"""The longest roll simulated [s] (a day)."""


def _check(table: str, options: Any, ranges: dict[str, tuple[float, float, str]]) -> None:
    for name, (low, high, unit) in ranges.items():
        value = getattr(options, name)
        if value is None:
            continue
        if not low <= value <= high:
            raise ScenarioError(f"{table}.{name}", f"must be in [{low:g}, {high:g}] {unit} (the "
                                f"range the roll's solvers handle), got {value:g}")


def check_motion(options: Any) -> None:
    """ScenarioError naming ``motion.<field>`` outside :data:`MOTION`."""
    _check("motion", options, MOTION)


def check_pneumatics(options: Any) -> None:
    """ScenarioError naming ``pneumatics.<field>`` outside :data:`PNEUMATICS`."""
    _check("pneumatics", options, PNEUMATICS)


def check_duration(profile: Any) -> None:
    """ScenarioError naming the motion when the roll would last longer than a day."""
    if profile.duration_s > MAX_DURATION_S:
        raise ScenarioError(
            "motion.rate_deg_per_s", f"the roll would last {profile.duration_s / 3600:.3g} h, "
            f"more than the {MAX_DURATION_S / 3600:g} h the roll simulates: raise the rate or "
            "the acceleration, or shorten the turn")
