"""The dynamic twin's honest figures: the rate and acceleration reached against the profile's own
kinematics, the slip check's rate and its linear stick regime, the angle at which the part is
lost, setpoints over the supply, the solvers' ranges, memory over a long roll."""

import json
import subprocess
import sys
import textwrap

import numpy as np
import pytest

import twin
from twin.cli import main
from twin.dynamics import motion_options, roll
from twin.motion.profile import build_profile


@pytest.fixture(scope="module")
def rolling(root):
    # the optimizer's targets with roll-2t's former 2 bar squeeze (roll-2t itself rolls on
    # hold setpoints, twin.setpoints)
    return twin.load_scenario(root / "scenarios" / "roll-2t.toml").updated(
        {"pneumatics.objective": "paper", "pneumatics.squeeze_Pa": 2e5})


@pytest.fixture(scope="module")
def short(rolling):
    """A 90 deg roll asked at 120 deg/s and 60 deg/s^2 (jerk 240): too short to reach 120."""
    return roll(rolling, motion={"turn_deg": 90.0, "rate_deg_per_s": 120.0,
                                 "accel_deg_per_s2": 60.0, "jerk_deg_per_s3": 240.0,
                                 "settle_s": 0.5})


def test_the_rate_reached_is_the_profiles_own(short):
    """The peak rate and acceleration the roll reports equal the maxima of the profile sampled
    at 0.1 ms (its own kinematics): 120 deg/s is not reached in a 90 deg turn at 60 deg/s^2
    (the acceleration limits the roll; the lines say the rate was lowered and why), the
    acceleration is; the series' rate is the profile's at the samples."""
    p = build_profile(np.radians(90.0), np.radians(120.0), np.radians(60.0),
                      np.radians(240.0), 0.5)
    t = np.arange(0.0, p.duration_s, 1e-4)
    _, om, al = p(t)
    assert short.peak_rate_deg_per_s == pytest.approx(np.degrees(om.max()), rel=1e-6)
    assert short.peak_accel_deg_per_s2 == pytest.approx(np.degrees(np.abs(al).max()), rel=1e-6)
    assert short.peak_rate_deg_per_s < 120.0 * 0.9
    assert short.nominal_rate_deg_per_s == 120.0 and short.limited_by == "acceleration"
    assert any(line.startswith("rate lowered: 120 deg/s asked") for line in short.lines())
    assert not short.accel_lowered
    s = short.series
    np.testing.assert_allclose(s["rate_radps"], p(s["time_s"])[1], rtol=0, atol=1e-12)
    data = short.to_dict()
    assert data["limited_by"] == "acceleration" and data["lowered"]
    assert data["peak_accel_deg_per_s2"] == pytest.approx(60.0)


def test_a_jerk_limited_s_curve_says_the_acceleration_was_lowered(rolling):
    """With a small jerk the S-curve never reaches its acceleration: said so."""
    p = build_profile(np.radians(90.0), np.radians(20.0), np.radians(60.0), np.radians(40.0))
    assert p.accel_lowered and np.degrees(p.peak_accel_radps2) == pytest.approx(
        np.sqrt(20.0 * 40.0), rel=1e-9)


def test_the_slip_check_runs_at_200_hz_or_more_on_the_linear_stick_regime(short):
    """The default check rate is at least 200 Hz (chosen from the pressure loop's bandwidth),
    every check instant is checked until the end, the full forward solve runs where needed
    (at least every 0.25 s), and the least margin is over all checks (never above the
    margin at the outputs)."""
    assert short.check_Hz >= 200.0
    assert short.checks >= short.simulated_s * short.check_Hz
    assert short.full_solves >= short.simulated_s / 0.25
    assert short.full_solves < short.checks
    margins = 1.0 - np.nanmax(short.series["cone_use"], axis=1)
    assert short.min_margin <= margins.min() + 1e-12


def test_the_linear_stick_map_is_the_stick_models_response(experiment):
    """LinearStick (one affine map in tau, gamma, w) gives StickModel.forces exactly, for a
    change of every input at once."""
    from twin.arm import FixtureArms
    from twin.arm.compliance import actuator_torque_Nm
    from twin.dynamics.stick import StickModel
    from twin.forward import forward_fixture, forward_options, solve_forward

    arms = FixtureArms.from_scenario(experiment)
    fx = forward_fixture(experiment, arms, actuator_torque_Nm(arms.arrays, np.full(8, 4e5)))
    fx, _, rest = solve_forward(fx, forward_options(experiment))
    model = StickModel.at(fx, rest.state)
    linear = model.linear()
    rng = np.random.default_rng(5)
    tau = model.tau0 * (1 + 0.03 * rng.standard_normal(8))
    gamma = model.gamma0 + 0.2 * rng.standard_normal(3)
    w = model.w0 + 50.0 * rng.standard_normal(6)
    f, d = model.forces(tau, gamma, w)
    f_lin, d_lin = linear.forces(np.concatenate([tau, gamma, w]))
    np.testing.assert_allclose(f_lin, f, rtol=0, atol=1e-9 * np.abs(f).max())
    np.testing.assert_allclose(d_lin - linear.d, d, rtol=0, atol=1e-12)
    np.testing.assert_allclose(linear.cone_use(f), model.cone(f)[0], rtol=1e-12)


def test_setpoints_above_the_supply_are_said_in_bar(short, capsys):
    """A setpoint (target plus squeeze) that peaks above the 6 bar supply is listed with its
    peak, in bar, in the lines and the JSON."""
    assert short.over_supply
    name, peak, supply = short.over_supply[0]
    assert peak > supply == 6e5
    assert any(line.startswith(f"over supply: {name}'s pressure setpoint peaks at "
                               f"{peak / 1e5:.3f} bar") for line in short.lines())
    assert short.to_dict()["over_supply"][0]["peak_pressure_Pa"] == peak


@pytest.mark.parametrize("case, field", [
    (["--rate", "1e-300"], "motion.rate_deg_per_s"),
    (["--accel", "1e-300"], "motion.accel_deg_per_s2"),
    (("settle_s = 1.0", "settle_s = 1e300"), "motion.settle_s"),
    (("jerk_deg_per_s3 = 40.0", "jerk_deg_per_s3 = 1e-300"), "motion.jerk_deg_per_s3"),
    (("\n[pneumatics]\n", "\n[pneumatics]\nsupply_pressure_Pa = 1e300\n"),
     "pneumatics.supply_pressure_Pa"),
    (("\n[pneumatics]\n", "\n[pneumatics]\nvalve_C_m3_per_s_Pa = 1e300\n"),
     "pneumatics.valve_C_m3_per_s_Pa"),
])
def test_values_outside_the_solvers_range_exit_2_naming_the_field(root, tmp_path, capsys,
                                                                   rolling, case, field):
    """The issue's inputs: exit 2, the field and its range named, no traceback."""
    path = root / "scenarios" / "roll-2t.toml"
    args = []
    if isinstance(case, list):
        args = case
    else:
        text = path.read_text()
        assert case[0] in text
        path = tmp_path / "bad.toml"
        path.write_text(text.replace(case[0], case[1]))
    code = main(["roll", str(path), "--no-progress", *args])
    err = capsys.readouterr().err
    assert code == 2
    assert field in err and "must be in [" in err and "Traceback" not in err


def test_a_roll_longer_than_a_day_is_refused(rolling):
    """3600 deg at 0.01 deg/s would last 100 h: refused naming the rate."""
    from twin.errors import ScenarioError

    with pytest.raises(ScenarioError, match="motion.rate_deg_per_s"):
        roll(rolling, motion={"turn_deg": 3600.0, "rate_deg_per_s": 0.01})


@pytest.mark.slow
def test_the_angle_at_which_the_part_is_lost_is_said(root, tmp_path, capsys):
    """`twin roll scenarios/experiment-2t.toml` (the optimizer's bare pressures): a pad slips
    within 2 deg and later the part is lost, at the profile's angle of that instant, said in
    the lines and the JSON; exit 3."""
    out = tmp_path / "roll.json"
    code = main(["roll", str(root / "scenarios" / "experiment-2t.toml"), "--no-progress",
                 "--json", str(out)])
    text = capsys.readouterr().out
    assert code == 3
    data = json.loads(out.read_text())
    assert data["lost"] and 30.0 < data["lost_angle_deg"] < 360.0
    assert data["first_slip_time_s"] < data["lost_time_s"]
    mo = motion_options(twin.load_scenario(root / "scenarios" / "experiment-2t.toml"))
    p = build_profile(np.radians(mo.turn_deg), np.radians(mo.rate_deg_per_s),
                      np.radians(mo.accel_deg_per_s2), np.radians(mo.jerk_deg_per_s3),
                      mo.settle_s)
    angle = np.degrees(p(np.array([data["lost_time_s"]]))[0][0])
    assert data["lost_angle_deg"] == pytest.approx(angle, abs=1e-9)
    assert np.degrees(p(np.array([data["first_slip_time_s"]]))[0][0]) < 2.0
    assert f"the part is lost at {data['lost_angle_deg']:.1f} deg" in text


@pytest.mark.slow
def test_ten_simulated_minutes_stay_in_bounded_memory():
    """A 600 s roll (360 deg at 0.6 deg/s) after a 62 s one (36 deg) in the same process: the
    peak RSS (resource, in a subprocess) grows by less than 64 MB from the short roll to the
    long one, and stays under 768 MB (the footprint of the imports and the hold setpoints'
    solve, about 0.6 GB, most of it before the first step): the targets are solved in windows,
    the outputs kept at most MAX_SAMPLES."""
    code = textwrap.dedent("""
        import resource, twin
        from twin.dynamics import roll
        s = twin.load_scenario("scenarios/roll-2t.toml")
        for turn in (36.0, 360.0):
            r = roll(s, motion={"turn_deg": turn, "rate_deg_per_s": 0.6})
            print(r.simulated_s, resource.getrusage(resource.RUSAGE_SELF).ru_maxrss)
    """)
    from pathlib import Path

    run = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         timeout=3000, check=True, cwd=Path(__file__).resolve().parents[1])
    (short_s, short_kB), (long_s, long_kB) = (line.split() for line in run.stdout.split("\n")
                                              if line.strip())
    assert float(short_s) < 70.0 and float(long_s) > 600.0
    assert int(long_kB) - int(short_kB) < 64 * 1024
    assert int(long_kB) < 768 * 1024
