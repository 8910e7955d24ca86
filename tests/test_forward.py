"""The forward twin: actual forces at set pressures, against the arm statics, equilibrium, the
friction cones, a hand-derived case and known slip cases."""

import numpy as np
import pytest

import twin
from twin.arm import FixtureArms
from twin.errors import ScenarioError
from twin.forward import hold
from twin.pipeline import run


@pytest.fixture(scope="module")
def optimum(root):
    """Both shipped scenarios through the optimizer, and the forward check at its pressures
    (the 15 t part's also x1.05: at x1 the forward solve finds no equilibrium)."""
    out = {}
    for name in ("experiment-2t", "paper-15t"):
        scenario = twin.load_scenario(root / "scenarios" / f"{name}.toml")
        outcome = run(scenario)
        result = hold(scenario, outcome.statics.pressure_Pa, chambers=outcome.statics.chamber,
                      targets_N=outcome.result.forces_N, arms=outcome.arms)
        out[name] = (scenario, outcome, result)
        if name == "paper-15t":
            out["paper-15t-x1.05"] = (scenario, outcome, hold(
                scenario, 1.05 * outcome.statics.pressure_Pa, chambers=outcome.statics.chamber,
                arms=outcome.arms))
    common = out["experiment-2t"][0]
    out["common-3bar"] = (common, None, hold(common, np.full(common.count, 3e5)))
    return out


CASES = ("experiment-2t", "paper-15t-x1.05", "common-3bar")


def test_the_verdicts_of_the_shipped_cases(optimum):
    """The 2 t part at the optimizer's pressures and at 3 bar on every clamp is held; the 15 t
    part at the optimizer's pressures x1.05 is in equilibrium but moved 34 mm (by slip: the
    independent model of the issue finds 34.5 mm), and at x1 it is not held."""
    assert optimum["experiment-2t"][2].verdict == "held"
    assert optimum["common-3bar"][2].verdict == "held"
    moved = optimum["paper-15t-x1.05"][2]
    assert moved.verdict == "moved" and moved.moved_by == "slip" and not moved.held
    assert 0.033 < moved.pad_displacement_m < 0.036
    assert optimum["paper-15t"][2].verdict in ("end_stop", "indeterminate")


@pytest.mark.parametrize("name", CASES)
def test_arm_statics_of_the_actual_forces_give_back_the_set_pressures(optimum, name):
    """arms.statics (Pinocchio, per case) on the forward solve's own forces returns the set
    pressures to 1e-6 (relative): the forward twin inverts the inverse twin."""
    scenario, _, r = optimum[name]
    assert r.equilibrium
    statics = FixtureArms.from_scenario(scenario).statics(r.forces_N)
    np.testing.assert_allclose(statics.pressure_Pa, r.pressures_Pa, rtol=1e-6)


@pytest.mark.parametrize("name", CASES)
def test_actual_forces_balance_the_load(optimum, name):
    """G f = w for the actual forces, to 1e-8 of the load."""
    scenario, _, r = optimum[name]
    problem = scenario.problem()
    residual = problem.wrench_of(problem.from_object_frame(r.forces_N)) * problem.scale
    residual -= problem.wrench_N
    residual[3:] /= problem.reference_length_m
    assert np.linalg.norm(residual) < 1e-8 * problem.load_norm_N()


@pytest.mark.parametrize("name", CASES)
def test_no_actual_force_is_outside_its_cone(optimum, name):
    """Every force presses (n > 0) and stays in its cone; the slipping pads are on it."""
    _, _, r = optimum[name]
    assert (r.normal_forces_N > 0).all()
    assert (r.cone_use <= 1 + 1e-9).all()
    for state, use in zip(r.states, r.cone_use):
        if state == "slip":
            assert use == pytest.approx(1.0, abs=1e-9)


def test_the_optimizer_comparison_is_reported(optimum):
    """With the optimizer's targets, each clamp reports target and actual forces; the normal
    forces of the paper example's last equilibrium stay within 10 % of the targets (same
    pressures), the tangential split is the fixture's own."""
    _, outcome, r = optimum["paper-15t"]
    data = r.to_dict()
    for clamp, target in zip(data["clamps"], outcome.result.forces_N):
        np.testing.assert_allclose(clamp["target_force_N"], target)
        for key in ("target_normal_force_N", "normal_force_error_N", "tangential_force_error_N",
                    "target_cone_use", "cone_use", "state", "force_N"):
            assert key in clamp
    np.testing.assert_allclose(r.normal_forces_N, outcome.result.normal_forces_N, rtol=0.1)


def _ring(pressure_pairs, fx_N, mu=0.4):
    data = {
        "name": "pairs", "force_unit": "kN", "part": {"radius_m": 0.7, "mass_kg": 500.0},
        "fixture": {"mu": mu, "clamps": [{"angle_deg": a} for a in (45.0, 135.0, 225.0, 315.0)]},
        "load": {"wrench": [fx_N, 0, 0, 0, 0, 0]},
    }
    scenario = twin.scenario_from_dict(data)
    low, high = pressure_pairs
    return scenario, hold(scenario, [low, high, low, high], gravity_mps2=(0.0, 0.0, 0.0))


def _axial_stiffness(scenario, normal_N):
    """Hand derivation: the tilt spring K_t at the holder's length l = L2 + t - n/k (the felt
    compressed), softened by the normal force on that strut: k = (K_t - l n) / l^2 [N/m]."""
    p = FixtureArms.from_scenario(scenario).parameters[0]
    length = p.holder_length_m + p.felt_thickness_m - normal_N / p.felt_stiffness_N_per_m
    return (p.tilt_stiffness_Nm_per_rad - length * normal_N) / length**2


def test_two_clamp_pairs_stick_like_a_beam_on_two_springs():
    """An axial load on two opposite pairs of clamps (no arm weight): the part slides along X0
    by u = -F / sum k_i, every pad sticking (the beam on two springs), to 1e-5."""
    scenario, r = _ring((0.5e5, 3e5), 2000.0)
    assert r.equilibrium and r.states == ("stick",) * 4
    k = _axial_stiffness(scenario, r.touch_normal_forces_N)
    u = -2000.0 / k.sum()
    assert r.translation_m[0] == pytest.approx(u, rel=1e-5)
    # the other five components vanish to the wrist's second-order coupling (1e-3 of u)
    np.testing.assert_allclose(r.translation_m[1:], 0.0, atol=1e-3 * abs(u))
    np.testing.assert_allclose(0.7 * r.rotation_rad, 0.0, atol=1e-3 * abs(u))
    np.testing.assert_allclose(r.forces_N[:, 0], -k * u, rtol=1e-5)


def test_two_clamp_pairs_with_the_weak_pair_slipping():
    """A larger axial load: the low-pressure pair slips at mu n, the other carries the rest:
    u = -(F - 2 mu n_low) / (2 k_high); the weak pads slip by |u| - mu n_low / k_low. (Only two
    pads stick: a rotation about their line moves the slipping pads along their slip, a neutral
    mode; the symmetric equilibrium is found.)"""
    scenario, r = _ring((0.5e5, 3e5), 4000.0)
    assert r.equilibrium and r.states == ("slip", "stick", "slip", "stick")
    n = r.touch_normal_forces_N
    k = _axial_stiffness(scenario, n)
    mu = scenario.fixture.mu
    u = -(4000.0 - 2 * mu * n[0]) / (2 * k[1])
    # 0.27 mm tilts the holders by 3 mrad: the linear springs hold to (3e-3)^2 ~ 1e-5
    assert r.translation_m[0] == pytest.approx(u, rel=5e-5)
    slip = abs(u) - mu * n[0] / k[0]
    np.testing.assert_allclose(np.abs(r.slip_m[[0, 2], 0]), slip, rtol=1e-4)
    np.testing.assert_allclose(r.slip_m[[1, 3]], 0.0)
    np.testing.assert_allclose(r.forces_N[[0, 2], 0], mu * r.normal_forces_N[[0, 2]], rtol=1e-8)


def test_too_little_pressure_slips_down_with_every_weak_pad(experiment):
    """1 bar at every clamp cannot carry the 2 t weight: not held (the load wins), the part
    falls (along gravity, -Z0); x(1 + 1e-3) the reported pressure scale (the least with the
    2 % verdict margin) puts the load inside its interval with the margin and the forward
    solve finds an equilibrium; x0.97 of it the load wins again."""
    r = hold(experiment, np.full(experiment.count, 1e5))
    assert r.verdict == "not_held" and r.failing_side == "under-pressure"
    mode = r.slip_mode
    assert mode.translation_direction @ np.array([0.0, 0.0, -1.0]) > 0.99
    assert len(mode.pads) >= 4
    assert 0 < r.load_factor < 1
    scale = r.pressure_scale_to_hold
    enough = hold(experiment, np.full(experiment.count, 1e5 * scale * 1.001))
    assert enough.equilibrium and enough.lambda_max >= 1.02
    assert enough.verdict in ("held", "moved")
    short = hold(experiment, np.full(experiment.count, 1e5 * scale * 0.97))
    assert short.verdict == "not_held" and short.failing_side == "under-pressure"
    assert r.to_dict()["slip_mode"]["pads"] == list(mode.pads)


def test_low_friction_is_not_held_at_the_optimizers_pressures(experiment):
    """The pressures the optimizer found at mu = 0.4 do not hold the part at mu = 0.2."""
    outcome = run(experiment)
    slippery = experiment.updated({"fixture.mu": 0.2})
    r = hold(slippery, outcome.statics.pressure_Pa)
    assert r.verdict == "not_held" and r.failing_side == "under-pressure"
    assert r.load_factor < 1
    assert r.slip_mode.translation_direction[2] < -0.8


def test_bad_pressures_name_the_field(experiment):
    """Wrong count, NaN and negative pressures are bad input naming pressures_Pa."""
    for bad, where in (([1e5] * 3, "pressures_Pa"), ([1e5] * 7 + [np.nan], "pressures_Pa[7]"),
                       ([1e5] * 7 + [-1.0], "pressures_Pa[7]")):
        with pytest.raises(ScenarioError) as err:
            hold(experiment, bad)
        assert err.value.field == where


def test_unknown_forward_option_names_the_field(experiment):
    """[forward] is validated: an unknown key names forward.<key>."""
    bad = experiment.updated({"forward": {"tolerence": 1e-9}})
    with pytest.raises(ScenarioError, match="forward.tolerence"):
        hold(bad, np.full(bad.count, 3e5))
