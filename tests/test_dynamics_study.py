"""The fastest-roll study type: the scan and bisection over the time-scaled profile, the bracket,
non-monotone samples, its summary and lines; the bracket against the boundary found with five
times the slip checks."""

import numpy as np
import pandas as pd
import pytest
from matplotlib.figure import Figure

import twin
from twin.dynamics import motion_options
from twin.motion.profile import build_profile
from twin.study import kind_fastest_roll as kind


@pytest.mark.parametrize("threshold", [3.0, 37.0, 400.0, 1000.0])
def test_the_bracket_contains_the_boundary_to_five_percent(monkeypatch, threshold):
    """With a roll that holds exactly below a threshold rate, the bracket [fastest that held,
    slowest that slipped] contains the threshold and is at most 5 % wide; 0 when even the
    lowest slips, the highest when nothing slips; no non-monotone sample."""
    monkeypatch.setattr(kind, "_holds", lambda scenario, rate, arms: (rate <= threshold, 0.1))
    monkeypatch.setattr(kind, "_motion", lambda scenario, rate: {"accel_deg_per_s2": rate})
    monkeypatch.setattr(kind, "_move_s", lambda scenario, rate: 1.0)
    out = kind.fastest_rate(object(), arms=object())
    lo, hi = out["bracket_low_deg_per_s"], out["bracket_high_deg_per_s"]
    assert out["fastest_rate_deg_per_s"] == lo and out["non_monotone"] == 0
    if threshold < kind.LOWEST:
        assert lo == 0 and out["slips_at_lowest"]
    elif threshold >= kind.HIGHEST:
        assert lo == kind.HIGHEST and out["holds_at_highest"]
    else:
        assert lo <= threshold < hi <= kind.RESOLUTION * lo


def test_a_hold_above_a_slip_is_reported_as_non_monotone(monkeypatch):
    """Holds up to 40 deg/s and again between 100 and 150: the boundary is the first slip from
    below (40 to 42 deg/s); the scan's hold at 137 deg/s is reported as non-monotone."""
    monkeypatch.setattr(kind, "_holds",
                        lambda s, rate, arms: (rate <= 40.0 or 100.0 < rate < 150.0, 0.1))
    monkeypatch.setattr(kind, "_motion", lambda scenario, rate: {"accel_deg_per_s2": rate})
    monkeypatch.setattr(kind, "_move_s", lambda scenario, rate: 1.0)
    out = kind.fastest_rate(object(), arms=object())
    assert out["bracket_low_deg_per_s"] <= 40.0 < out["bracket_high_deg_per_s"]
    assert out["non_monotone"] == 1 and "held" in out["non_monotone_rates"]
    assert out["non_monotone_rates"].startswith("137.")


def test_the_time_scaled_profile_reaches_its_nominal_rate(root):
    """The study's profiles (the base [motion] scaled in time: rate c v0, acceleration c^2 a0,
    jerk c^3 j0) reach their nominal peak rate and acceleration at every scale, by the
    profile's own kinematics (sampled), and keep their shape (the angle turned while
    accelerating is the same share of the turn)."""
    scenario = twin.load_scenario(root / "scenarios" / "roll-2t.toml").updated(
        {"motion.turn_deg": 90.0})
    shares = []
    for rate in (5.0, 40.0, 300.0):
        mo = motion_options(scenario, **kind._motion(scenario, rate))
        p = build_profile(np.radians(mo.turn_deg), np.radians(mo.rate_deg_per_s),
                          np.radians(mo.accel_deg_per_s2), np.radians(mo.jerk_deg_per_s3),
                          mo.settle_s)
        t = np.linspace(0, p.duration_s, 400001)
        th, om, al = p(t)
        assert np.degrees(om.max()) == pytest.approx(rate, rel=1e-9)
        assert np.degrees(np.abs(al).max()) == pytest.approx(mo.accel_deg_per_s2, rel=1e-6)
        assert p.limited_by == "rate" and not p.rate_lowered
        accelerating = th[om < 0.999 * om.max()]
        shares.append(np.degrees(accelerating[accelerating < np.radians(45)].max()) / 90.0)
    np.testing.assert_allclose(shares, shares[0], rtol=1e-3)


def test_summary_lines_and_map():
    """The summary lists each case; the lines say 'slips even' for 0, '>=' for the highest,
    the bracket and the acceleration otherwise, and the non-monotone samples."""
    table = pd.DataFrame({"pneumatics.valve_C_m3_per_s_Pa": [1e-8, 1e-8, 3e-8, 3e-8],
                          "part.mass_kg": [1000.0, 2000.0, 1000.0, 2000.0],
                          "fastest_rate_deg_per_s": [0.0, 120.0, 720.0, 300.0],
                          "bracket_high_deg_per_s": [5.0, 125.0, np.inf, 310.0],
                          "accel_at_fastest_deg_per_s2": [np.nan, 1440.0, 5e4, 9000.0],
                          "move_s_at_fastest": [np.nan, 1.2, 0.2, 0.5],
                          "non_monotone_rates": ["", "", "", "320 (held)"]})

    class V:
        def __init__(self, column):
            self.column, self.label = column, column

    class S:
        def __init__(self):
            self.variables = [V("pneumatics.valve_C_m3_per_s_Pa"), V("part.mass_kg")]

    summary = kind.summarise(S(), table)
    lines = kind.lines(summary)
    assert "slips even" in lines[0] and "120 deg/s" in lines[1] and ">= 720" in lines[2]
    assert "bracket 120 to 125" in lines[1] and "1440 deg/s^2" in lines[1]
    assert "non-monotone samples: 320 (held)" in lines[3]
    kind.plot(S(), table, summary, Figure())


@pytest.mark.slow
def test_the_bracket_contains_the_boundary_found_at_five_times_the_check_rate(root):
    """A 2 t part with a small valve (C = 0.5 dm^3/(s bar)), 30 deg turn: the fastest roll's
    bracket at the default check rate (200 Hz) and the one found checking five times as often
    (1000 Hz) overlap within one bracket width: the verdict does not hang on the check rate."""
    base = twin.load_scenario(root / "scenarios" / "roll-2t.toml").updated(
        {"motion.turn_deg": 30.0, "motion.settle_s": 0.5,
         "pneumatics.valve_C_m3_per_s_Pa": 0.5e-8,
         # the optimizer's targets with a 2 bar squeeze (roll-2t rolls on hold setpoints)
         "pneumatics.objective": "paper", "pneumatics.squeeze_Pa": 2e5})
    brackets = []
    for check in (None, 1000.0):
        case = base if check is None else base.updated({"pneumatics.check_Hz": check})
        out = kind.fastest_rate(case)
        brackets.append((out["bracket_low_deg_per_s"], out["bracket_high_deg_per_s"]))
    (lo, hi), (lo5, hi5) = brackets
    assert 0 < lo < hi < np.inf
    width = hi - lo
    assert lo - width <= lo5 <= hi + width and lo - width <= hi5 <= hi + 2 * width
