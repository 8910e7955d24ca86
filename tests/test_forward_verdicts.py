"""Honest verdicts of the forward twin: the admissible interval against an independent linear
program and its closed form, an end stop as a stiff support against the hand solution of one
clamp, the knife-edge band, the shipped cases of the issue, no load and no pressure."""

import json
import subprocess
import sys
import textwrap

import numpy as np
import pytest
from scipy.optimize import linprog

import twin
from twin.arm import FixtureArms
from twin.arm.compliance import actuator_torque_Nm, pad_compliance
from twin.cli import main
from twin.forward import forward_fixture, forward_options, hold, limits, solve_forward
from twin.forward.verdict import VERDICTS
from twin.pipeline import run

NO_GRAVITY = (0.0, 0.0, 0.0)


def _scenario(clamps, wrench, mu=0.4):
    return twin.scenario_from_dict({
        "name": "hand", "force_unit": "kN", "part": {"radius_m": 0.7, "mass_kg": 500.0},
        "fixture": {"mu": mu, "clamps": clamps}, "load": {"wrench": list(wrench)}})


CROSS = [{"angle_deg": a} for a in (0.0, 90.0, 180.0, 270.0)]
CROSS_BAR = np.array([1.0, 0.5, 1.0, 3.0])  # sides equal, the top weak, the bottom strong
CROSS_LOAD_N = 5000.0  # the clamps must push the part up by this


def _cross_limits():
    scenario = _scenario(CROSS, [0, 0, CROSS_LOAD_N, 0, 0, 0])
    arms = FixtureArms.from_scenario(scenario)
    fx = forward_fixture(scenario, arms, actuator_torque_Nm(arms.arrays, 1e5 * CROSS_BAR),
                         gravity_mps2=np.zeros(3))
    fx, (_, f_touch, _), _ = solve_forward(fx, forward_options(scenario))
    interval = limits.admissible_interval(fx, arms, np.zeros(3), fx.torque_Nm, f_touch)
    return scenario, arms, fx, interval


def _planar_lp(fx, arms, forces_N, sense):
    """The hand-derived planar program: per clamp a normal force n_i and a circumferential
    friction t_i (along e_c = e_x x e_r), the swing's torque line a_i . (n_i z_i + t_i e_c,i)
    = tau_i - offset_i linearised at ``forces_N``, the in-plane equilibrium (Y, Z forces and the
    moment about X) with lambda w, and |t_i| <= mu n_i; max (sense -1) or min (+1) lambda,
    solved by HiGHS (an LP: nothing of the cone program is shared)."""
    pc = pad_compliance(arms, forces_N, np.zeros(3))
    a = pc.torque_gradient_m
    offset = pc.actuator_torque_Nm - np.einsum("mk,mk->m", a, forces_N)
    theta = np.radians([0.0, 90.0, 180.0, 270.0])
    e_r = np.stack([np.zeros(4), np.cos(theta), np.sin(theta)], axis=1)
    e_c = np.stack([np.zeros(4), -np.sin(theta), np.cos(theta)], axis=1)
    z, R, mu = -e_r, 0.7, fx.mu
    nv = 9  # n (4), t (4), lambda
    A_eq, b_eq = [], []
    for i in range(4):  # torque lines
        row = np.zeros(nv)
        row[i], row[4 + i] = a[i] @ z[i], a[i] @ e_c[i]
        A_eq.append(row)
        b_eq.append(fx.torque_Nm[i] - offset[i])
    for k in (1, 2):  # Y and Z forces
        row = np.zeros(nv)
        row[:4], row[4:8], row[8] = z[:, k], e_c[:, k], -fx.wrench_N[k]
        A_eq.append(row)
        b_eq.append(0.0)
    row = np.zeros(nv)  # moment about X: the circumferential forces at radius R
    row[4:8], row[8] = R, -fx.wrench_N[3]
    A_eq.append(row)
    b_eq.append(0.0)
    A_ub, b_ub = [], []
    for i in range(4):
        for sign in (1.0, -1.0):
            row = np.zeros(nv)
            row[4 + i], row[i] = sign, -mu
            A_ub.append(row)
            b_ub.append(0.0)
    cost = np.zeros(nv)
    cost[8] = sense
    out = linprog(cost, A_ub=np.array(A_ub), b_ub=b_ub, A_eq=np.array(A_eq), b_eq=b_eq,
                  bounds=[(0, None)] * 4 + [(None, None)] * 5, method="highs")
    assert out.status == 0
    return out.x[8], a, offset, z, e_c


def test_the_admissible_interval_equals_an_independent_lp_and_its_closed_form():
    """Two opposed clamps of unequal pressure (top 0.5, bottom 3 bar) between two equal side
    clamps (1 bar), the part to be pushed up by 5 kN: the cone program's [lambda_min,
    lambda_max] equals a planar LP on the hand-derived equations (same torque lines) to 1e-6,
    and its closed form, with m_i = (tau_i - offset_i) / a_n,i, c = a_c / a_n of the sides,
    lambda W = m_bot - m_top +- 2 (1 + c^2) mu m_s / (1 - mu^2 c^2), to 2 %. Here the pressures
    push the part out: lambda_min > 1."""
    scenario, arms, fx, interval = _cross_limits()
    ends = {}
    for name, state, sense in (("min", interval.low, 1.0), ("max", interval.high, -1.0)):
        lp, a, offset, z, e_c = _planar_lp(fx, arms, state.forces_N, sense)
        assert state.value == pytest.approx(lp, rel=1e-6)
        m = (fx.torque_Nm - offset) / np.einsum("mk,mk->m", a, z)
        c = np.einsum("mk,mk->m", a, e_c) / np.einsum("mk,mk->m", a, z)
        cs, mu = 0.5 * (c[0] + c[2]), fx.mu
        friction = 2 * (1 + cs**2) * mu * 0.5 * (m[0] + m[2]) / (1 - mu**2 * cs**2)
        ends[name] = ((m[3] - m[1] + (friction if name == "max" else -friction))
                      / CROSS_LOAD_N, state.value)
    for closed, value in ends.values():
        assert value == pytest.approx(closed, rel=0.02)
    assert 1.0 < interval.lambda_min < interval.lambda_max
    r = hold(scenario, 1e5 * CROSS_BAR, gravity_mps2=NO_GRAVITY)
    assert r.verdict == "not_held" and r.failing_side == "over-pressure"
    assert r.lambda_min == pytest.approx(interval.lambda_min, rel=1e-6)
    assert "no force state balances the load" in r.verdict_text


def test_a_swing_at_its_end_stop_is_a_stiff_support_as_the_hand_solution_of_one_clamp():
    """Clamp 1 at 3 bar against two clamps of 1 bar on the opposite side (at X0 = +-0.5 m), no
    load, no arm weight: clamp 1 pushes the part until its swing reaches its closing stop
    (30 mrad); there it is no longer a force source but a stiff support pressed by the other
    two: n_1 = 2 n_2 exactly (n_2 what a 1 bar swing delivers), no tangential force, and the
    stop takes the rest of the cylinder's torque: tau_act - eta A r_c p(f_1), p(f_1) the
    pressure the Pinocchio arm statics give for clamp 1's force, and by the lever L1 n_1 to
    1e-3. The two force sources deliver exactly their set pressures. With every swing a force
    source no state balances these pressures (the interval is empty): not held, the stop named."""
    clamps = [{"angle_deg": 0.0, "axial_m": 0.0}, {"angle_deg": 180.0, "axial_m": 0.5},
              {"angle_deg": 180.0, "axial_m": -0.5}]
    scenario = _scenario(clamps, [0, 0, 0, 0, 0, 0])
    p = np.array([3e5, 1e5, 1e5])
    r = hold(scenario, p, gravity_mps2=NO_GRAVITY)
    assert r.verdict == "not_held" and r.equilibrium and r.lambda_max is None
    assert r.joints_at_stop == ("clamp_1 swing",)
    assert any("clamp_1 swing at the stop" in why for why in r.reasons)
    assert list(r.stop_state) == [1, 0, 0]
    arms = FixtureArms.from_scenario(scenario)
    rows = arms.arrays
    assert r.joint_positions[0, 0] == pytest.approx(rows.upper[0, 0], abs=1e-9)
    np.testing.assert_allclose(r.normal_forces_N[0], 2 * r.normal_forces_N[1], rtol=1e-9)
    np.testing.assert_allclose(r.normal_forces_N[1:], r.touch_normal_forces_N[1:], rtol=1e-6)
    np.testing.assert_allclose(r.tangential_forces_N, 0.0, atol=1e-6 * r.normal_forces_N[0])
    statics = arms.statics(r.forces_N, np.zeros(3))
    torque = rows.efficiency * rows.clamp_area_m2 * rows.moment_arm_m
    np.testing.assert_allclose(statics.pressure_Pa[1:], p[1:], rtol=1e-6)
    assert statics.pressure_Pa[0] < p[0]
    taken = torque[0] * (p[0] - statics.pressure_Pa[0])
    assert r.stop_torque_Nm[0] == pytest.approx(taken, rel=1e-6)
    assert r.stop_torque_Nm[0] == pytest.approx(torque[0] * p[0]
                                                - rows.lever_m[0] * r.normal_forces_N[0],
                                                rel=1e-3)
    np.testing.assert_allclose(r.stop_torque_Nm[1:], 0.0)
    assert r.to_dict()["clamps"][0]["swing_stop"] == "closing"


@pytest.fixture(scope="module")
def edge(experiment):
    """The least common pressure p* [Pa] whose lambda_max is 1 (2 t part)."""
    arms = FixtureArms.from_scenario(experiment)
    fx = forward_fixture(experiment, arms, actuator_torque_Nm(arms.arrays, np.full(8, 2.6e5)))
    fx, (_, f_touch, _), _ = solve_forward(fx, forward_options(experiment))
    scale = limits.pressure_scale(fx, arms, fx.gravity_mps2[0], fx.torque_Nm, f_touch).value
    return 2.6e5 * scale


def test_the_knife_edge_band_is_indeterminate(experiment, edge):
    """Just below p* the load wins (not held, under-pressure); 1 % above it the load is inside
    its interval but within the 2 % margin: indeterminate; 5 % above it is not; with
    verdict_margin = 0 the 1 % case is not indeterminate either."""
    below = hold(experiment, np.full(8, 0.99 * edge))
    assert below.verdict == "not_held" and below.failing_side == "under-pressure"
    assert below.lambda_max < 1
    near = hold(experiment, np.full(8, 1.01 * edge))
    assert near.verdict == "indeterminate"
    assert 1.0 < near.lambda_max < 1.02
    lo, hi = near.pressure_scale_range
    assert 1.0 < lo < 1.02 and hi > 1.0
    assert near.pressure_scale_to_hold == lo
    clear = hold(experiment, np.full(8, 1.05 * edge))
    assert clear.verdict != "indeterminate" and clear.lambda_max > 1.02
    bare = experiment.updated({"forward": {"verdict_margin": 0.0}})
    assert hold(bare, np.full(8, 1.01 * edge)).verdict != "indeterminate"


def test_holding_the_min_pressure_answer_states_a_consistent_scale(experiment):
    """The min-pressure answer sits on lambda_max = 1: its verdict is indeterminate (not a bare
    NOT HELD), and the printed scale that would give the margin is above 1."""
    outcome = run(experiment, objective="min-pressure")
    r = hold(experiment, outcome.statics.pressure_Pa, chambers=outcome.statics.chamber,
             arms=outcome.arms)
    assert r.verdict == "indeterminate"
    assert r.lambda_max == pytest.approx(1.0, abs=1e-3)
    assert r.pressure_scale_range[0] > 1.0


def test_paper_15t_at_the_optimizers_pressures_exits_3_naming_the_swing_stops(root, tmp_path,
                                                                             capsys):
    """`twin hold scenarios/paper-15t.toml --from-solve`: exit 3; the swings of clamps 2, 4
    and 6 reach their 30 mrad stop on the way (the forward solve finds no equilibrium with
    them there) and the load is within 2 % of lambda_max; the JSON carries the verdict and
    joints_at_stop."""
    out = tmp_path / "hold.json"
    code = main(["hold", str(root / "scenarios" / "paper-15t.toml"), "--from-solve", "--json",
                 str(out)])
    text = capsys.readouterr().out
    assert code == 3
    assert "HELD:" not in text.replace("NOT HELD", "")
    data = json.loads(out.read_text())
    assert data["verdict"] == "end_stop" and data["held"] is False
    assert set(data["joints_at_stop"]) >= {"clamp_2 swing", "clamp_4 swing", "clamp_6 swing"}
    assert "clamp_4 swing" in text and "stop" in text
    assert data["lambda_max"] < 1.02 and data["lambda_min"] < 1


def test_the_over_pressure_case_exits_3_with_its_own_collapse_mode(root, tmp_path, capsys):
    """The optimizer's pressures of the 2 t part x2: exit 3, "no force state balances the
    load", lambda_min > 1, and the slip mode points up, along the part's own motion (the
    pressures push it up), not along the load."""
    out = tmp_path / "hold.json"
    bar = "0.16279,0.52868,0.11156,3.69728,0.10850,4.40802,0.15315,0.58420"
    code = main(["hold", str(root / "scenarios" / "experiment-2t.toml"), "--pressures-bar",
                 bar, "--json", str(out)])
    text = capsys.readouterr().out
    assert code == 3
    assert "no force state balances the load" in text.splitlines()[10]
    data = json.loads(out.read_text())
    assert data["verdict"] == "not_held" and data["failing_side"] == "over-pressure"
    assert data["lambda_min"] > 1.5 and data["lambda_max"] > data["lambda_min"]
    assert data["slip_mode"]["translation_direction"][2] > 0.5
    assert data["displacement"]["translation_m"][2] > 0  # the part itself goes up


NO_LOAD_CASES = {
    "no gravity": lambda s: s.replace('gravity_mps2 = [0.0, 0.0, -9.80665]', ''),
    "a 1e-300 N load": lambda s: s.replace('gravity_mps2 = [0.0, 0.0, -9.80665]',
                                           'wrench = [0, 0, 1e-300, 0, 0, 0]'),
    "2e-6 kg": lambda s: s.replace("mass_kg = 2000", "mass_kg = 2e-6"),
    "no [load]": lambda s: s.replace("[load]\n", "").replace(
        'gravity_mps2 = [0.0, 0.0, -9.80665]', ''),
}


@pytest.mark.parametrize("case", list(NO_LOAD_CASES))
def test_no_load_is_held_with_nothing_moving(root, tmp_path, capsys, case):
    """No load at 2 bar on every clamp: held (exit 0), the interval unbounded or huge, the
    part all but still; no 'could not decide'."""
    text = NO_LOAD_CASES[case]((root / "scenarios" / "experiment-2t.toml").read_text())
    path = tmp_path / "case.toml"
    path.write_text(text)
    out = tmp_path / "hold.json"
    code = main(["hold", str(path), "--pressures-bar", ",".join(["2"] * 8), "--json", str(out)])
    captured = capsys.readouterr()
    assert code == 0, captured.out + captured.err
    data = json.loads(out.read_text())
    assert data["verdict"] == "held"
    assert data["displacement"]["largest_at_pads_m"] < 1e-4
    assert data["lambda_max"] is None or data["lambda_max"] > 1e6


def test_no_pressure_is_not_held_with_the_reason(experiment):
    """All pressures 0: the lower arms' weight lifts their pads off the part: not held, the
    reason named; the interval is empty; no traceback, valid JSON."""
    r = hold(experiment, np.zeros(8))
    assert r.verdict == "not_held"
    assert "do not press on the part" in r.verdict_text
    assert "clamp_2" in r.verdict_text
    json.dumps(r.to_dict(), allow_nan=False)


def test_hold_memory_is_linear_in_the_clamps():
    """2000 clamps (50 rings of 40) are checked in under 1 GB of peak RSS (measured in a
    subprocess with resource; about 0.3 GB here), the limit programs built sparse."""
    code = textwrap.dedent("""
        import resource, numpy as np, twin
        from twin.forward import hold
        n, per = 2000, 40
        rings = n // per
        clamps = [{"angle_deg": 360.0 * (k % per) / per + 4.5 * ((k // per) % 2),
                   "axial_m": 0.1 * (k // per) - 0.05 * rings} for k in range(n)]
        s = twin.scenario_from_dict({"name": "big", "force_unit": "kN",
            "part": {"radius_m": 0.7, "mass_kg": 2000.0, "length_m": 0.1 * rings + 1},
            "fixture": {"mu": 0.4, "clamps": clamps},
            "load": {"gravity_mps2": [0, 0, -9.80665]}})
        r = hold(s, np.full(n, 0.3e5))
        print(r.verdict, resource.getrusage(resource.RUSAGE_SELF).ru_maxrss)
    """)
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         timeout=600, check=True)
    verdict, rss_kB = out.stdout.split()
    assert verdict in VERDICTS
    assert int(rss_kB) < 1024**2
