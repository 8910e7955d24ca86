"""Hold setpoints: the linear stick model against the forward twin, every case re-checked by the
forward twin itself, optimality against a bisection, groups, the regulator error, the supply
and the compliance that bind."""

import numpy as np
import pytest

import twin
from twin.arm import FixtureArms
from twin.errors import ScenarioError
from twin.forward import forward_fixture, forward_options, hold, solve_forward
from twin.forward.newton import follow
from twin.setpoints import hold_spec, solve_setpoints, with_tolerance
from twin.setpoints.cases import hold_cases, roll_angles_deg
from twin.setpoints.model import linear_stick
from twin.setpoints.program import BACKOFF
from twin.setpoints.stack import base_fixture, stack
from twin.setpoints.sticking import solve_stacked

STEP = 45.0  # roll angles every 45 deg keeps the tests quick; the shipped default is 5


@pytest.fixture(scope="module")
def hold2t(root):
    return twin.load_scenario(root / "scenarios" / "hold-2t.toml")


@pytest.fixture(scope="module")
def rolled(hold2t):
    """hold-2t's setpoints over the roll, every 45 deg."""
    return solve_setpoints(hold2t, roll_step_deg=STEP)


def _case_fixture(scenario, arms, pressures, wrench, gravity):
    fopts = forward_options(scenario)
    from twin.arm.compliance import actuator_torque_Nm

    return fopts, forward_fixture(scenario, arms, actuator_torque_Nm(arms.arrays, pressures),
                                  wrench, gravity, fopts)


def test_sticking_solve_is_the_forward_twin(experiment):
    """With every pad sticking, the batched sticking solve and twin.hold (Coulomb at every pad,
    its own Newton) give the same forces to 1e-9 of the load and the same displacement."""
    arms = FixtureArms.from_scenario(experiment)
    p = np.array([4.0, 4.2, 3.8, 4.0, 4.1, 3.9, 4.0, 4.3]) * 1e5
    r = hold(experiment, p, arms=arms)
    assert r.held and set(r.states) == {"stick"}
    fx = base_fixture(experiment, arms, forward_options(experiment))
    g = arms.default_gravity_mps2
    st = stack(fx, experiment.wrench_N[None], g[None], g[None], p[None], p[None])
    load = np.linalg.norm(experiment.wrench_N[:3])
    for tol_N in (1e-7, forward_options(experiment).tolerance * load):  # below the C floor, and
        out = solve_stacked(st, tol_N)                                  # the callers' own
        assert out.converged.all()
        assert np.abs(out.f - r.forces_N).max() < 1e-9 * load
        np.testing.assert_allclose(out.d[0], np.r_[r.translation_m, r.rotation_rad], atol=1e-12)
    # two cases, only the first below the compiled floor: each still the forward twin's
    two = stack(fx, np.repeat(experiment.wrench_N[None], 2, 0), np.repeat(g[None], 2, 0),
                np.repeat(g[None], 2, 0), np.repeat(p[None], 2, 0), np.repeat(p[None], 2, 0))
    out = solve_stacked(two, np.array([1e-7, 1e-5]))
    assert out.converged.all() and out.d.shape == (2, 6) and out.f.shape == (16, 3)
    assert np.abs(out.f - np.tile(r.forces_N, (2, 1))).max() < 1e-9 * load


def test_linear_model_against_finite_differences(experiment):
    """The model's d f / d p and d f / d w against central differences of the nonlinear twin:
    within the frozen swing path's error (the displacement over the arm's reach, < 1 %)."""
    arms = FixtureArms.from_scenario(experiment)
    fx = base_fixture(experiment, arms, forward_options(experiment))
    g = arms.default_gravity_mps2[None]
    p = np.full((1, 8), 3e5)
    w = experiment.wrench_N[None]
    st = stack(fx, w, g, g, p, p)
    states = solve_stacked(st, 1e-7)
    model = linear_stick(st, states, p, p)
    h = 2e3
    for j in (0, 3, 6):
        dp = np.zeros((1, 8))
        dp[0, j] = h
        up = solve_stacked(stack(fx, w, g, g, p + dp, p + dp), 1e-7).f
        down = solve_stacked(stack(fx, w, g, g, p - dp, p - dp), 1e-7).f
        fd = ((up - down) / (2 * h)).reshape(8, 3)
        J = model.J_now[0, :, :, j] + model.J_touch[0, :, :, j]
        assert np.abs(J - fd).max() <= 0.01 * np.abs(fd).max()
    dw = np.zeros((1, 6))
    dw[0, 2] = 200.0
    up = solve_stacked(stack(fx, w + dw, g, g, p, p), 1e-7).f
    down = solve_stacked(stack(fx, w - dw, g, g, p, p), 1e-7).f
    fd = ((up - down) / 400.0).reshape(8, 3)
    assert np.abs(model.F_w[0, :, :, 2] - fd).max() <= 0.01 * np.abs(fd).max()


def test_model_agrees_with_the_forward_twin_at_the_answer(rolled, hold2t):
    """At the answer the linear model (linearised in the last round) and the nonlinear forward
    twin agree to 1e-6 of the force scale in every case; recomputed here from scratch."""
    assert rolled.feasible
    assert rolled.agreement <= 1e-6
    s = rolled.extra["setup"]
    model = rolled.extra["model"]
    x = rolled.extra["x_bar"]
    p_now, p_touch = s.layout.pressures(x)
    f_lin, _ = model.predict(p_now, p_touch)
    c = s.cases
    fresh = solve_stacked(stack(s.fixture, c.wrench_N, c.gravity_mps2, c.touch_gravity_mps2,
                                p_now, p_touch), s.tol_N)
    error = np.abs(f_lin - fresh.f.reshape(f_lin.shape)).max(axis=(1, 2)) / s.scales_N()
    assert error.max() <= 1e-6


def test_every_case_rechecked_by_the_forward_twin(rolled, hold2t):
    """The static case by twin.hold, each roll case by the forward twin's own continuation
    (twin.forward.newton.follow, Coulomb at every pad) from the clamps closed at the start:
    every pad sticks, cone use at most 1 / friction_safety, every pad within the tolerance."""
    arms = FixtureArms.from_scenario(hold2t)
    p = rolled.pressures_Pa
    bound = 1.0 / rolled.friction_safety
    r = hold(hold2t, p, arms=arms)
    assert r.held and set(r.states) == {"stick"}
    assert r.cone_use.max() <= bound * (1 + 1e-6)
    assert r.pad_displacement_m <= rolled.position_tolerance_m
    s = rolled.extra["setup"]
    c = s.cases
    fopts, fx0 = _case_fixture(hold2t, arms, p, c.wrench_N[0], c.touch_gravity_mps2[1])
    fx0, _, rest = solve_forward(fx0, fopts)
    assert rest.converged
    tol = fopts.tolerance * 2e4
    checked = 0
    for k in range(c.count):
        if c.kinds[k] != "roll":
            continue
        fx_to = fx0.__class__(**{**{f: getattr(fx0, f) for f in (
            "rows", "torque_Nm", "points_m", "normals", "tangents", "mu", "length_m",
            "touch_m", "part_compliance_m_per_N")},
            "gravity_mps2": np.broadcast_to(c.gravity_mps2[k], (8, 3)).copy(),
            "wrench_N": c.wrench_N[k]})
        out = follow(fx0, fx_to, rest.state, tol, fopts.max_displacement_m)
        assert out.converged and not out.slipping.any(), c.names[k]
        f = out.state.f
        n = np.einsum("mk,mk->m", fx0.normals, f)
        t = np.linalg.norm(np.einsum("mka,mk->ma", fx0.tangents, f), axis=1)
        assert (t / (c.mu * n)).max() <= bound * (1 + 1e-6), c.names[k]
        moved = np.linalg.norm(np.einsum("mkj,j->mk", fx0.B, out.state.d), axis=1)
        assert moved.max() <= rolled.position_tolerance_m * (1 + 1e-6)
        np.testing.assert_allclose(f, rolled.forces_N[k], atol=1e-6 * 2e4)
        checked += 1
    assert checked == c.count - 1


def test_the_cone_bound_binds(rolled):
    """The least peak is set by a friction cone: some pad in some case sits at the bound
    (1 - eps_b) / s, none above it."""
    bound = (1.0 - BACKOFF) / rolled.friction_safety
    assert rolled.cone_use.max() == pytest.approx(bound, rel=1e-5)
    assert rolled.binding_constraint == "friction"


def test_least_common_pressure_against_a_bisection(experiment):
    """All clamps in one group: the program's least common pressure equals a bisection on the
    common pressure with twin.hold (the forward twin) for cone use <= 0.8 and the tolerance."""
    grouped = experiment.updated({f"fixture.clamps[{i}].group": "all" for i in range(8)})
    r = solve_setpoints(grouped, roll=False)
    assert r.feasible
    assert np.ptp(r.pressures_Pa) == 0.0
    arms = FixtureArms.from_scenario(experiment)

    def ok(p):
        h = hold(experiment, np.full(8, p), arms=arms, limit_analysis=False)
        return (h.held and set(h.states) == {"stick"} and h.cone_use.max() <= 0.8 * (1 - BACKOFF)
                and h.pad_displacement_m <= 0.002)

    lo, hi = 0.5e5, 6e5
    assert ok(hi) and not ok(lo)
    for _ in range(30):
        mid = 0.5 * (lo + hi)
        lo, hi = (lo, mid) if ok(mid) else (mid, hi)
    assert r.pressures_Pa[0] == pytest.approx(hi, rel=1e-5)


def test_groups_share_one_pressure_and_cost_pressure(experiment):
    """Clamps 180 deg apart in pairs (the paper's groups): equal pressures within a group, and
    the peak no lower than with free clamps (a restriction cannot lower the least peak)."""
    free = solve_setpoints(experiment, roll=False)
    pairs = experiment.updated({f"fixture.clamps[{i}].group": "ABCD"[i // 2] for i in range(8)})
    grouped = solve_setpoints(pairs, roll=False)
    assert grouped.feasible
    p = grouped.pressures_Pa.reshape(4, 2)
    np.testing.assert_array_equal(p[:, 0], p[:, 1])
    assert grouped.groups == ("A", "A", "B", "B", "C", "C", "D", "D")
    assert p.max() >= free.pressures_Pa.max() * (1 - 1e-6)
    h = hold(pairs, grouped.pressures_Pa)
    assert h.held and h.cone_use.max() <= 0.8


def test_regulator_error_is_held_at_every_vertex(experiment):
    """With regulator_error_Pa = 0.05 bar every pressure may be off by that much: at every
    sampled vertex of the error box the forward twin keeps every pad within 1 / s."""
    e = 5e3
    r = solve_setpoints(experiment, roll=False, regulator_error_Pa=e)
    nominal = solve_setpoints(experiment, roll=False)
    assert r.feasible and r.pressures_Pa.max() > nominal.pressures_Pa.max()
    arms = FixtureArms.from_scenario(experiment)
    rng = np.random.default_rng(3)
    for signs in [np.ones(8), -np.ones(8), *rng.choice([-1.0, 1.0], size=(6, 8))]:
        h = hold(experiment, r.pressures_Pa + e * signs, arms=arms, limit_analysis=False)
        assert h.held and h.cone_use.max() <= 0.8 * (1 + 1e-6)


def test_supply_binds_and_the_least_supply_holds(paper):
    """paper-15t with its 160 mm bores needs more than the 6 bar supply: not feasible, the
    least supply named; at that supply + 1 % the setpoints solve and every pad sticks in the
    forward twin."""
    r = solve_setpoints(paper, position_tolerance_m=0.025)
    assert not r.feasible and r.binding_constraint == "supply"
    least = r.min_supply_pressure_Pa
    assert least > 6e5
    assert r.pressures_Pa.max() == pytest.approx(least, rel=1e-5)
    again = solve_setpoints(paper, position_tolerance_m=0.025, supply_pressure_Pa=1.01 * least)
    assert again.feasible
    h = hold(with_tolerance(paper, 0.025), again.pressures_Pa)  # the verdict at 25 mm
    assert h.held and set(h.states) == {"stick"} and h.cone_use.max() <= 0.8 * (1 + 1e-6)


def test_compliance_binds_and_stiffer_wrists_do(hold2t):
    """A 1 mm tolerance on hold-2t's roll: the arms' own compliance binds (the part sinks
    about 1.6 mm at any pressure); with the wrist springs the answer names, the solve holds
    within 1 mm."""
    r = solve_setpoints(hold2t, roll_step_deg=STEP, position_tolerance_m=0.001)
    assert not r.feasible and r.binding_constraint == "position"
    c = r.compliance
    assert 0.0015 < c.least_displacement_m < 0.0018
    assert c.wrist_factor is not None and c.wrist_factor > 1
    adapt, tilt = (float(k) for k in c.wrist_stiffness_Nm_per_rad[0])
    stiff = hold2t.updated({"arm": {"adapt_stiffness_Nm_per_rad": adapt,
                                    "tilt_stiffness_Nm_per_rad": tilt}})
    again = solve_setpoints(stiff, roll_step_deg=STEP, position_tolerance_m=0.001)
    assert again.feasible and again.displacements_m.max() <= 0.001


def test_schedule_is_no_higher_than_constant_and_holds(rolled, hold2t):
    """A schedule over the roll angle: its peak is at most the constant setpoints' peak (these
    are one schedule), the constraints hold at every angle, and the touch is the first angle's."""
    sched = solve_setpoints(hold2t, roll_step_deg=STEP, schedule=True)
    assert sched.feasible
    np.testing.assert_allclose(sched.schedule_angles_deg, roll_angles_deg(0.0, 360.0, STEP))
    assert sched.schedule_Pa.shape == (8, 8)
    assert sched.schedule_Pa.max() <= rolled.pressures_Pa.max() * (1 + 1e-6)
    assert sched.cone_use.max() <= 0.8 and sched.displacements_m.max() <= 0.002
    assert sched.agreement <= 1e-6


def test_schedule_step_limit(hold2t):
    """schedule_step_Pa bounds the change from one sampled angle to the next (the last to the
    first over a full turn), at some cost in peak or total, never in feasibility here."""
    free = solve_setpoints(hold2t, roll_step_deg=STEP, schedule=True)
    limited = solve_setpoints(hold2t, roll_step_deg=STEP, schedule=True, schedule_step_Pa=2e4)
    assert limited.feasible
    p = limited.schedule_Pa
    steps = np.abs(np.diff(np.vstack([p, p[:1]]), axis=0))
    assert steps.max() <= 2e4 * (1 + 1e-6)
    assert np.abs(np.diff(np.vstack([free.schedule_Pa, free.schedule_Pa[:1]]), axis=0)).max() > 2e4
    assert p.max() >= free.schedule_Pa.max() * (1 - 1e-6)


def test_cases_vertices_and_their_wrenches(hold2t):
    """The roll's cases: every 45 deg, the Newton-Euler vertices at the peak rate and
    acceleration (the centre of mass on the axis: the rate drops out), and a robust box's 2 x 4
    part vertices (mass, centre of mass in Y0 and Z0), each wrench against its closed form."""
    arms = FixtureArms.from_scenario(hold2t)
    spec = hold_spec(hold2t, arms, roll_step_deg=STEP)
    c = hold_cases(hold2t, spec)
    assert c.count == 1 + 8 * 2
    assert c.peak_rate_radps == pytest.approx(np.radians(10.0))
    assert c.peak_accel_radps2 == pytest.approx(np.radians(10.0))
    m, g, R = 2000.0, 9.80665, 0.7
    k = c.names.index("roll 90 deg w=0 a=+10")
    # at 90 deg gravity reads -g along Y0 in the object frame: the clamps push +m g along Y0
    assert c.gravity_mps2[k] == pytest.approx([0.0, -g, 0.0], abs=1e-12)
    expected = np.array([0.0, m * g, 0.0, m * R**2 * np.radians(10.0), 0.0, 0.0])
    np.testing.assert_allclose(c.wrench_N[k], expected, atol=1e-9)
    robust = hold_cases(hold2t, hold_spec(hold2t, arms, roll_step_deg=STEP, robust=True))
    # static: c x m g does not see c_z under gravity along Z0, so 2 masses x 2 c_y (merged);
    # rolling: 2 x 4 part vertices x 4 motion vertices (c off the axis: the rate counts)
    assert robust.count == 2 * 2 + 8 * (2 * 4) * 4
    assert robust.mu == 0.32


def test_hold_options_errors(experiment):
    arms = FixtureArms.from_scenario(experiment)
    bad = [({"friction_safety": 0.9}, "hold.friction_safety"),
           ({"mu_range": [0.5, 0.3]}, "hold.mu_range"),
           ({"roll_step_deg": "5"}, "hold.roll_step_deg"),
           ({"typo": 1.0}, "hold.typo"),
           ({"min_pressure_Pa": 7e5}, "hold.min_pressure_Pa")]
    for change, field in bad:
        with pytest.raises(ScenarioError) as err:
            hold_spec(experiment.updated({"hold": change}), arms)
        assert err.value.field == field


def test_a_joint_beyond_its_travel_is_not_held(experiment):
    """A swing travel that ends where the sticking equilibrium's swing already is (0.1 mrad of
    closing travel): the setpoints are refused (binding: travel), naming the joints."""
    tight = experiment.updated({"arm": {"swing_limits_rad": [-0.5, 0.0001]}})
    r = solve_setpoints(tight, roll=False)
    free = solve_setpoints(experiment, roll=False)
    assert free.feasible
    assert not r.feasible and r.binding_constraint == "travel" and "swing" in r.message
    assert hold(tight, r.pressures_Pa).verdict == "end_stop"  # the forward twin agrees
