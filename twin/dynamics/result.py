"""The roll's outputs over time and its verdict: :class:`RollResult`, CSV rows, JSON, lines.

At every output sample (the controller's cycle, ``[pneumatics] sample_Hz``, thinned to a fixed
coarser rate on very long rolls), per clamp the target normal force and the normal force the
forward twin delivers [N], the chamber's gauge pressure [Pa], the valve opening, the delivered
forces' cone use, and how far each pad has slid since the roll began. The verdict comes from
every check of the roll (:mod:`.roll`: the slip check at ``check_Hz``, the full forward solve
every cycle), not only from the samples: a pad **slips** when it has slid more than
``[pneumatics] slip_tolerance_m``, and the part is **lost** where the forward twin finds no
equilibrium. The slip margin is 1 - the delivered forces' cone use (0: a pad on its cone).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

BAR = 1e5


@dataclass(frozen=True)
class RollResult:
    """A simulated roll.

    Attributes:
        scenario, motion, pneumatics: What was simulated (validated options).
        names: Clamp names.
        series: The sampled outputs, each (K, ...): ``time_s``, ``angle_rad``, ``rate_radps``,
            ``accel_radps2``, ``wrench_N``, ``gravity_mps2``, ``target_N``,
            ``target_pressure_Pa``, ``normal_N``, ``forces_N``, ``pressure_Pa`` (gauge),
            ``rod_force_N``, ``valve``, ``cone_use``, ``slips_m``, ``slip_m``,
            ``displacement``, ``held``.
        slipped: Some pad slipped (slid more than the tolerance), or the part was lost.
        first_slip_time_s, first_slip_clamp: When and where first (None if not).
        min_margin: Least 1 - cone use of the delivered forces over every check and pad
            (0: a pad on its cone); -inf when a pad carried tangential force without pressing
            (or no check ran).
        max_tracking_error_N: Largest |delivered - target| normal force after the first
            settling time, at the samples [N].
        held_at_rest: The forward twin holds the part at rest at the first targets' pressures.
        simulated_s, wall_s: Simulated and wall-clock time [s]; nfev: right-hand sides.
        peak_rate_deg_per_s: The peak rate reached [deg/s] (lower than asked if the turn is
            too short to reach it).
        peak_accel_deg_per_s2: The peak acceleration reached [deg/s^2].
        nominal_rate_deg_per_s, nominal_accel_deg_per_s2: What was asked.
        limited_by: What decides the move: "rate", "acceleration" or "jerk"
            (:attr:`twin.motion.profile.Profile.limited_by`).
        lost_time_s, lost_angle_deg: Where the part is lost: the forward twin finds no
            equilibrium (None if it is not) [s], [deg].
        over_supply: (clamp, peak pressure setpoint [Pa], supply [Pa]) of each clamp whose
            setpoint (target plus squeeze) exceeds its supply at some instant.
        check_Hz: The slip check's rate [Hz]; checks, full_solves, fallbacks: how many slip
            checks, full forward solves, and checks that fell back to the full solve near a cone.
    """

    scenario: object
    motion: object
    pneumatics: object
    names: tuple
    series: dict
    slipped: bool
    first_slip_time_s: float | None
    first_slip_clamp: str | None
    min_margin: float
    max_tracking_error_N: float
    held_at_rest: bool
    simulated_s: float
    wall_s: float
    nfev: int
    peak_rate_deg_per_s: float
    peak_accel_deg_per_s2: float = np.nan
    nominal_rate_deg_per_s: float = np.nan
    nominal_accel_deg_per_s2: float = np.nan
    limited_by: str = "rate"
    lost_time_s: float | None = None
    lost_angle_deg: float | None = None
    over_supply: tuple = ()
    check_Hz: float = np.nan
    checks: int = 0
    full_solves: int = 0
    fallbacks: int = 0

    @classmethod
    def build(cls, scenario, setup, out, nfev, log, wall_s: float) -> RollResult:
        """From the integration's outputs and check log (:func:`twin.dynamics.roll`)."""
        mo, po, profile, rest = setup.mo, setup.po, setup.profile, setup.rest
        names = scenario.clamp_names
        after = (out["time_s"] >= mo.settle_s) & out["held"]
        error = np.abs(out["normal_N"] - out["target_N"])[after]
        slipped = log.first_slip_time_s is not None
        clamp = None if log.first_slip_clamp is None else names[log.first_slip_clamp]
        supply = setup.loop.hw.supply_abs_Pa - po.atmosphere_Pa
        peak = setup.stream.peak_pressure_Pa
        over = tuple((names[i], float(peak[i]), float(supply[i]))
                     for i in np.flatnonzero(peak > supply))
        return cls(
            scenario, mo, po, names, out, slipped,
            log.first_slip_time_s, clamp,
            log.min_margin if np.isfinite(log.min_margin) else -np.inf,
            float(error.max()) if error.size else 0.0,
            bool(rest.converged), float(profile.duration_s), wall_s, int(nfev),
            float(np.degrees(profile.peak_rate_radps)),
            float(np.degrees(profile.peak_accel_radps2)),
            float(mo.rate_deg_per_s), float(mo.accel_deg_per_s2), profile.limited_by,
            log.lost_time_s,
            None if log.lost_angle_rad is None else float(np.degrees(log.lost_angle_rad)),
            over, float(setup.check_Hz), log.checks, log.full_solves, log.fallbacks,
        )

    @property
    def lost(self) -> bool:
        """The forward twin found no equilibrium at some check: the part slides off."""
        return self.lost_time_s is not None

    @property
    def realtime_factor(self) -> float:
        """Simulated seconds per wall-clock second."""
        return self.simulated_s / max(self.wall_s, 1e-12)

    @property
    def rate_lowered(self) -> bool:
        return bool(self.peak_rate_deg_per_s < self.nominal_rate_deg_per_s * (1 - 1e-9))

    @property
    def accel_lowered(self) -> bool:
        return bool(self.peak_accel_deg_per_s2 < self.nominal_accel_deg_per_s2 * (1 - 1e-9))

    @property
    def lowered(self) -> tuple[str, ...]:
        """One line per rate or acceleration that was lowered, with the reason."""
        out = []
        turn = self.motion.turn_deg
        if self.rate_lowered:
            why = ("the acceleration" if self.limited_by == "acceleration"
                   else "the jerk (the acceleration is not reached either)")
            out.append(f"rate lowered: {self.nominal_rate_deg_per_s:.4g} deg/s asked, "
                       f"{self.peak_rate_deg_per_s:.4g} deg/s reached: the {turn:g} deg turn is "
                       f"too short to reach it at {self.nominal_accel_deg_per_s2:.4g} deg/s^2; "
                       f"{why} limits the roll")
        if self.accel_lowered:
            out.append(f"acceleration lowered: {self.nominal_accel_deg_per_s2:.4g} deg/s^2 "
                       f"asked, {self.peak_accel_deg_per_s2:.4g} deg/s^2 reached (the jerk "
                       f"{self.motion.jerk_deg_per_s3:.4g} deg/s^3 reaches the rate first)")
        return tuple(out)

    def csv_columns(self) -> dict[str, np.ndarray]:
        """time_s, angle_deg, and per clamp target_N, normal_N, pressure_Pa, cone_use."""
        s = self.series
        cols = {"time_s": s["time_s"], "angle_deg": np.degrees(s["angle_rad"])}
        for i, name in enumerate(self.names):
            c = name if name.startswith("clamp_") else f"clamp_{i + 1}"
            cols[f"{c}_target_N"] = s["target_N"][:, i]
            cols[f"{c}_normal_N"] = s["normal_N"][:, i]
            cols[f"{c}_pressure_Pa"] = s["pressure_Pa"][:, i]
            cols[f"{c}_cone_use"] = s["cone_use"][:, i]
        return cols

    def to_dict(self) -> dict:
        """The JSON of ``twin roll --json`` (SI and deg)."""
        finite = lambda v: None if v is None or not np.isfinite(v) else float(v)
        return {
            "scenario": self.scenario.name,
            "slipped": self.slipped,
            "first_slip_time_s": self.first_slip_time_s,
            "first_slip_clamp": self.first_slip_clamp,
            "lost": self.lost,
            "lost_time_s": self.lost_time_s,
            "lost_angle_deg": self.lost_angle_deg,
            "min_margin": finite(self.min_margin),
            "max_tracking_error_N": self.max_tracking_error_N,
            "simulated_s": self.simulated_s,
            "wall_s": self.wall_s,
            "held_at_rest": self.held_at_rest,
            "profile": self.motion.profile,
            "turn_deg": self.motion.turn_deg,
            "peak_rate_deg_per_s": self.peak_rate_deg_per_s,
            "peak_accel_deg_per_s2": self.peak_accel_deg_per_s2,
            "nominal_rate_deg_per_s": self.nominal_rate_deg_per_s,
            "nominal_accel_deg_per_s2": self.nominal_accel_deg_per_s2,
            "accel_deg_per_s2": self.motion.accel_deg_per_s2,
            "limited_by": self.limited_by,
            "lowered": list(self.lowered),
            "over_supply": [{"clamp": c, "peak_pressure_Pa": p, "supply_Pa": s}
                            for c, p, s in self.over_supply],
            "valve_C_m3_per_s_Pa": self.pneumatics.valve_C_m3_per_s_Pa,
            "feedback": self.pneumatics.feedback,
            "optimizer_rate_Hz": self.pneumatics.optimizer_rate_Hz,
            "slip_tolerance_m": self.pneumatics.slip_tolerance_m,
            "check_Hz": self.check_Hz,
            "checks": self.checks,
            "full_solves": self.full_solves,
            "fallbacks": self.fallbacks,
            "right_hand_sides": self.nfev,
        }

    def verdict_text(self) -> str:
        """One line: slips (where, when) and lost (where), or no slip."""
        if not self.slipped:
            return "no pad slips over the roll"
        angle = self._angle_at(self.first_slip_time_s)
        text = (f"SLIPS: {self.first_slip_clamp} at t = {self.first_slip_time_s:.3f} s "
                f"(roll angle {angle:.1f} deg)")
        if self.lost:
            text += (f"; the part is lost at {self.lost_angle_deg:.1f} deg (t = "
                     f"{self.lost_time_s:.3f} s): the forward twin finds no equilibrium there")
        return text

    def lines(self) -> list[str]:
        """What ``twin roll`` prints, every number with its unit."""
        out = [
            (f"{self.scenario.name}: {self.motion.profile} roll by {self.motion.turn_deg:g} deg, "
             f"peak rate {self.peak_rate_deg_per_s:.4g} deg/s and acceleration "
             f"{self.peak_accel_deg_per_s2:.4g} deg/s^2 reached (the {self.limited_by} limits "
             f"the roll); " + ("the hold setpoints as the feedforward, nothing re-solved"
                               if self.pneumatics.objective == "hold" else
                               f"optimizer re-solved at {self.pneumatics.optimizer_rate_Hz:g} Hz")),
            self.verdict_text(),
            *self.lowered,
        ]
        for name, peak, supply in self.over_supply:
            out.append(f"over supply: {name}'s pressure setpoint peaks at {peak / BAR:.3f} bar, "
                       f"above its {supply / BAR:.3f} bar supply (its valve cannot deliver it)")
        margin = (f"{self.min_margin:+.3f}" if np.isfinite(self.min_margin) else
                  "-inf (a pad carried tangential force without pressing)" if self.checks else
                  "none (no check)")
        out += [
            (f"least slip margin {margin} (1 - cone use, over every check); largest tracking "
             f"error {self.max_tracking_error_N / 1e3:.3f} kN (normal force, after settling)"),
            (f"checks: {self.checks} slip checks at {self.check_Hz:g} Hz (the forward twin's "
             f"linear stick regime; {self.fallbacks} near a cone fell back to the full solve), "
             f"{self.full_solves} full forward solves in all (near a cone, and to re-anchor the "
             "linear regime)"),
            (f"simulated {self.simulated_s:.2f} s in {self.wall_s:.2f} s wall "
             f"({self.realtime_factor:.1f} x real time, {self.nfev} right-hand sides)"),
        ]
        if not self.held_at_rest:
            out.append("warning: the forward twin did not hold the part at rest at the first "
                       "targets")
        return out

    def _angle_at(self, t: float) -> float:
        """The roll angle at t [deg] (the profile's, not only at a sample)."""
        from ..motion.profile import profile_from_options

        return float(np.degrees(profile_from_options(self.motion)(np.array([t]))[0][0]))
