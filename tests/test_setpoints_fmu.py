"""The native optimizer FMU's objective_kind 3 (hold): the baked setpoints at the roll angle
read off gravity_dir, against the Python table and the forward twin; a co-simulation rolling
on them."""

import numpy as np
import pytest

import twin
from twin.arm import FixtureArms
from twin.forward import hold
from twin.setpoints import solve_setpoints
from twin.setpoints.fmu import hold_table, interpolate, roll_angle

OUTPUTS = ([f"clamp_{i + 1}_pressure" for i in range(8)]
           + [f"clamp_{i + 1}_force_{a}" for i in range(8) for a in "xyz"])


@pytest.fixture(scope="module")
def fmu(root, tmp_path_factory):
    from twin.fmu import build_optimizer_fmu

    return build_optimizer_fmu(root / "scenarios" / "hold-2t.toml",
                               tmp_path_factory.mktemp("fmu") / "hold-2t.fmu")


@pytest.fixture(scope="module")
def scenario(root):
    return twin.load_scenario(root / "scenarios" / "hold-2t.toml")


def _run(fmu, angles_deg, kind=3):
    from twin.fmu.host import Slave

    slave = Slave(fmu, "hold")
    try:
        slave.set({"objective_kind": kind})
        slave.enter_initialization(0.0, 10.0)
        slave.exit_initialization()
        get, status = slave.getter(OUTPUTS), slave.getter(["status"])
        direction = slave.setter(["gravity_dir_x", "gravity_dir_y", "gravity_dir_z"])
        rows, t = [], 0.0
        for deg in angles_deg:
            th = np.radians(deg)
            direction([0.0, -np.sin(th), -np.cos(th)])  # R_x(-theta) (0, 0, -1)
            slave.do_step(t, 0.01)
            t += 0.01
            rows.append((np.array(get()), status()[0]))
        return rows
    finally:
        slave.close()


def test_hold_outputs_are_the_table_at_the_roll_angle(fmu, scenario):
    """At sampled, intermediate and wrapped angles: the pressures are the setpoints and the
    forces the table's linear interpolation (periodic), to rounding; status 0."""
    table = hold_table(scenario)
    r = solve_setpoints(scenario)
    angles = [0.0, 2.5, 5.0, 91.3, 180.0, 357.5, -2.5, 725.0]
    for deg, (out, status) in zip(angles, _run(fmu, angles)):
        g = np.array([0.0, -np.sin(np.radians(deg)), -np.cos(np.radians(deg))])
        assert np.degrees(roll_angle(g, table.g0_mps2)) % 360 == pytest.approx(deg % 360,
                                                                             abs=1e-9)
        p, f = interpolate(table, roll_angle(g, table.g0_mps2))
        np.testing.assert_allclose(out[:8], r.pressures_Pa, rtol=1e-12)
        np.testing.assert_allclose(p, r.pressures_Pa, rtol=1e-12)
        np.testing.assert_allclose(out[8:], f.ravel(), atol=1e-9 * 2e4)
        assert status == 0


def test_the_table_at_rest_is_the_forward_twins_forces(scenario):
    """Row 0 (theta = 0, the clamps closed there) against twin.hold at the setpoints."""
    table = hold_table(scenario)
    h = hold(scenario, table.pressures_Pa[0], arms=FixtureArms.from_scenario(scenario))
    assert h.held
    np.testing.assert_allclose(table.forces_N[0], h.forces_N, atol=1e-6 * 2e4)


def test_objective_kind_4_is_bad_input(fmu):
    (_, status), = _run(fmu, [0.0], kind=4)
    assert status == 2


def test_cosim_rolls_on_the_setpoints(fmu, root):
    """The plant rolls the part 360 deg; the optimizer FMU under objective_kind 3 gives the
    constant setpoints and forces inside every cone at every step."""
    from twin.fmu.cosim import run_cosim

    result = run_cosim(fmu, root / "fmu" / "plant.fmu", 10.0, 0.05,
                       optimizer_values={"objective_kind": 3})
    c = result.columns
    assert (c["status"] == 0).all() and (c["feasible"] == 1).all()
    assert np.ptp(c["roll_angle"]) > np.radians(300)
    r = solve_setpoints(twin.load_scenario(root / "scenarios" / "hold-2t.toml"))
    np.testing.assert_allclose(c["max_pressure"], r.pressures_Pa.max(), rtol=1e-12)
    assert (c["min_cone_margin"] > 0).all()
