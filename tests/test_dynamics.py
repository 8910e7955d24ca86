"""The dynamic twin: motion profiles, the Newton-Euler wrench against Pinocchio, the targets at a
vanishing rate against the quasi-static rolling study, the controller's steady state, slip."""

import json

import numpy as np
import pinocchio as pin
import pytest

import twin
from twin.arm import FixtureArms
from twin.cli import main
from twin.dynamics import motion_options, roll
from twin.dynamics.targets import dynamic_targets
from twin.errors import ScenarioError
from twin.motion.profile import build_profile
from twin.motion.wrench import roll_wrench, roll_wrench_at, scenario_roll_wrench
from twin.study import run_study, study_from_dict


@pytest.fixture(scope="module")
def rolling(root):
    return twin.load_scenario(root / "scenarios" / "roll-2t.toml")


@pytest.mark.parametrize("jerk", [None, np.radians(40.0)])
def test_profiles_turn_by_the_angle_and_stop(jerk):
    """Trapezoid and S-curve: rest at both ends, the full turn, the peak rate and acceleration
    respected; continuous rate (and for the S-curve acceleration)."""
    turn, rate, accel = np.radians(90.0), np.radians(20.0), np.radians(30.0)
    p = build_profile(turn, rate, accel, jerk, settle_s=0.5)
    t = np.linspace(0, p.duration_s, 20001)
    th, om, al = p(t)
    assert th[0] == 0 and th[-1] == pytest.approx(turn, rel=1e-12)
    assert om[0] == om[-1] == 0
    assert om.max() == pytest.approx(rate, rel=1e-9) and np.abs(al).max() <= accel * (1 + 1e-12)
    assert np.abs(np.diff(om)).max() < 1e-3 * rate
    if jerk is not None:
        assert np.abs(np.diff(al)).max() < 1e-2 * accel
    short = build_profile(np.radians(2.0), rate, accel, jerk)
    assert short.peak_rate_radps < rate and short(short.duration_s)[0] == pytest.approx(
        np.radians(2.0), rel=1e-9)


def _free_flyer(m, c, inertia, g0):
    model = pin.Model()
    joint = model.addJoint(0, pin.JointModelFreeFlyer(), pin.SE3.Identity(), "part")
    model.appendBodyToJoint(joint, pin.Inertia(m, np.asarray(c), np.asarray(inertia)),
                            pin.SE3.Identity())
    model.gravity = pin.Motion(np.asarray(g0), np.zeros(3))
    return model, model.createData()


def test_the_inertial_wrench_equals_pinocchios_free_flyer():
    """w = [m (a_c - g); I_c alpha + omega x I_c omega + c x m (a_c - g)] equals Pinocchio's RNEA
    of a free-flying part (origin on the axis, v = (0, omega e_x), a = (0, alpha e_x)) to 1e-9,
    with a centre-of-mass offset and a full inertia tensor (gyroscopic term included)."""
    m, c = 2000.0, np.array([0.05, 0.03, -0.02])
    inertia = np.array([[980.0, 12.0, -5.0], [12.0, 1200.0, 7.0], [-5.0, 7.0, 1150.0]])
    g0 = np.array([0.0, 0.0, -9.80665])
    model, data = _free_flyer(m, c, inertia, g0)
    rng = np.random.default_rng(3)
    for theta, omega, alpha in rng.uniform([-4, -2, -3], [4, 2, 3], size=(8, 3)):
        rotation = pin.utils.rpyToMatrix(theta, 0.0, 0.0)
        q = np.concatenate([np.zeros(3), pin.Quaternion(rotation).coeffs()])
        v = np.array([0, 0, 0, omega, 0, 0.0])
        a = np.array([0, 0, 0, alpha, 0, 0.0])
        expected = pin.rnea(model, data, q, v, a)
        w, _ = roll_wrench(m, c, inertia, g0, theta, omega, alpha)
        np.testing.assert_allclose(w[0], expected, rtol=0, atol=1e-9 * np.abs(expected).max())
        w1, _ = roll_wrench_at(m, c, inertia, g0, theta, omega, alpha)
        np.testing.assert_allclose(w1, w[0], rtol=0, atol=1e-12 * np.abs(expected).max())


def test_targets_at_a_vanishing_rate_equal_the_quasi_static_rolling_study(rolling, root):
    """The optimizer re-solved on the dynamic wrench at omega, alpha -> 0 gives the quasi-static
    rolling study's normal forces at the same angles, to 1e-6."""
    angles = [0.0, 30.0, 90.0, 135.0, 200.0, 315.0]
    study = study_from_dict({"study": {"name": "q", "type": "rolling",
                                       "scenario": "roll-2t.toml"},
                             "variables": [{"field": "roll_deg", "values": angles}]},
                            root / "scenarios")
    table = run_study(study).table
    quasi = np.array([[float(table.iloc[k][f"{n}.normal_N"]) for n in rolling.clamp_names]
                      for k in range(len(angles))])
    theta = np.radians(angles)
    mo = motion_options(rolling)
    w, g = scenario_roll_wrench(rolling, mo, theta, np.full(len(theta), 1e-7),
                                np.full(len(theta), 1e-9))
    targets = dynamic_targets(rolling, FixtureArms.from_scenario(rolling), np.arange(len(theta)),
                              w, g, "paper", 1.0)
    np.testing.assert_allclose(targets.normal_N, quasi, rtol=0, atol=1e-6 * np.abs(quasi).max())


@pytest.mark.parametrize("feedback", ["force", "pressure"])
def test_the_controller_settles_within_one_percent_of_its_target(rolling, feedback):
    """Targets held still (a 0.01 deg turn) for 3 s: the force loop brings every pad's delivered
    normal force (the forward twin's) within 1 % of its target; the pressure loop brings every
    chamber within 1 % of its setpoint (the target's pressure plus the seal's breakaway over
    eta, so the rod delivers eta p A as the inverse twin assumes)."""
    r = roll(rolling, motion={"turn_deg": 0.01, "settle_s": 3.0},
             pneumatics={"feedback": feedback})
    s = r.series
    if feedback == "force":
        np.testing.assert_allclose(s["normal_N"][-1], s["target_N"][-1], rtol=0.01)
    else:  # the setpoint: the target pressure (squeeze included) + the breakaway over eta
        eta = FixtureArms.from_scenario(rolling).arrays.efficiency
        setpoint = s["target_pressure_Pa"][-1] + r.pneumatics.breakaway_pressure_Pa / eta
        np.testing.assert_allclose(s["pressure_Pa"][-1], setpoint, rtol=0.01)
    assert not r.slipped and r.held_at_rest


@pytest.mark.slow
def test_a_roll_fast_enough_to_slip_is_reported_with_the_time_and_the_clamp(rolling):
    """With the optimizer's targets and a 1 bar squeeze a 90 deg roll at 160 deg/s holds; at
    480 deg/s (and 480 deg/s^2) a pad slides more than the tolerance: reported with the time
    (during the move) and the clamp."""
    squeeze = {"squeeze_Pa": 1e5, "objective": "paper"}  # roll-2t itself rolls on hold setpoints
    slow = roll(rolling, motion={"turn_deg": 90.0, "rate_deg_per_s": 160.0,
                                 "accel_deg_per_s2": 160.0, "jerk_deg_per_s3": 640.0},
                pneumatics=squeeze)
    fast = roll(rolling, motion={"turn_deg": 90.0, "rate_deg_per_s": 480.0,
                                 "accel_deg_per_s2": 480.0, "jerk_deg_per_s3": 1920.0},
                pneumatics=squeeze)
    assert not slow.slipped and slow.min_margin > 0
    assert fast.slipped and fast.first_slip_clamp in rolling.clamp_names
    settle = fast.motion.settle_s
    assert settle < fast.first_slip_time_s < fast.simulated_s - settle
    k = int(np.searchsorted(fast.series["time_s"], fast.first_slip_time_s))
    i = rolling.clamp_names.index(fast.first_slip_clamp)
    assert fast.series["slip_m"][k, i] > fast.pneumatics.slip_tolerance_m
    assert "SLIPS" in fast.lines()[1] and fast.first_slip_clamp in fast.lines()[1]


def test_bad_motion_and_pneumatics_fields_are_named(rolling):
    """[motion] and [pneumatics] are validated: the field is named."""
    with pytest.raises(ScenarioError, match="motion.rate_deg_per_s"):
        roll(rolling, motion={"rate_deg_per_s": -1.0})
    with pytest.raises(ScenarioError, match="pneumatics.valve_b"):
        roll(rolling, pneumatics={"valve_b": 1.5})
    with pytest.raises(ScenarioError, match="pneumatics.valves"):
        roll(rolling.updated({"pneumatics": {"valves": 1}}))


@pytest.mark.slow
def test_cli_roll_writes_the_series_and_the_verdict(rolling, root, tmp_path, capsys):
    """`twin roll`: exit 0 without slip, the CSV columns and JSON fields of the issue; exit 2 for
    a bad turn."""
    csv, out = tmp_path / "r.csv", tmp_path / "r.json"
    code = main(["roll", str(root / "scenarios" / "roll-2t.toml"), "--turn", "20", "--rate",
                 "20", "--csv", str(csv), "--json", str(out), "--no-progress"])
    assert code == 0
    header = csv.read_text().splitlines()[0].split(",")
    assert header[:2] == ["time_s", "angle_deg"]
    for i in range(1, 9):
        for q in ("target_N", "normal_N", "pressure_Pa", "cone_use"):
            assert f"clamp_{i}_{q}" in header
    data = json.loads(out.read_text())
    for key in ("slipped", "first_slip_time_s", "first_slip_clamp", "min_margin",
                "max_tracking_error_N", "simulated_s", "wall_s"):
        assert key in data
    assert data["slipped"] is False and "x real time" in capsys.readouterr().out
    assert main(["roll", str(root / "scenarios" / "roll-2t.toml"), "--turn", "-5"]) == 2


def test_the_linear_stick_regime_matches_the_nonlinear_forward_step(experiment):
    """The stick model's forces for a 2 % torque change at one clamp and a 0.5 deg turn of
    gravity equal the forward twin's nonlinear load step (no pad slips) to 1 % of the change."""
    from dataclasses import replace

    from twin.arm.compliance import actuator_torque_Nm
    from twin.dynamics.stick import StickModel
    from twin.forward import forward_fixture, forward_options, solve_forward
    from twin.forward.newton import follow
    from twin.frames import roll_gravity

    arms = FixtureArms.from_scenario(experiment)
    fx = forward_fixture(experiment, arms, actuator_torque_Nm(arms.arrays, np.full(8, 4e5)))
    fx, _, rest = solve_forward(fx, forward_options(experiment))
    model = StickModel.at(fx, rest.state)
    g1 = roll_gravity([0.0, 0.0, -9.80665], [0.5])[0]
    w1 = -np.concatenate([2000.0 * g1, np.zeros(3)])
    tau1 = fx.torque_Nm.copy()
    tau1[2] *= 1.02
    linear, _ = model.forces(tau1, g1, w1)
    moved = replace(fx, torque_Nm=tau1, gravity_mps2=np.tile(g1, (8, 1)), wrench_N=w1)
    out = follow(fx, moved, rest.state, 1e-8)
    assert out.converged and not out.slipping.any()
    change = np.abs(out.state.f - rest.state.f).max()
    np.testing.assert_allclose(linear, out.state.f, rtol=0, atol=0.01 * change)
    use, _ = model.cone(linear)
    assert (use < 1).all()
