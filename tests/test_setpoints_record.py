"""The setpoint solve's recording read back: one tick per case, the forces and the fixture's
turn per case are the result's, the pads coloured by their margin, the binding case marked,
the Monte Carlo's samples scattered over mu and mass."""

import numpy as np
import pytest

import twin
from twin.record.colors import cone_use_rgb
from twin.record.reader import read_rrd, series, verify
from twin.record.setpoints import record_setpoints
from twin.record.world import roll_rotation, world_rotation
from twin.setpoints import solve_setpoints
from twin.setpoints.montecarlo import monte_carlo


def _rgb(packed) -> tuple[int, ...]:
    return tuple(int(packed).to_bytes(4, "big")[:3])


@pytest.fixture(scope="module")
def recorded(root, tmp_path_factory):
    scenario = twin.load_scenario(root / "scenarios" / "hold-2t.toml")
    r = solve_setpoints(scenario, roll_step_deg=45.0)
    mc = monte_carlo(scenario, r.pressures_Pa, 30, seed=2, label="hold")
    low = monte_carlo(scenario, 0.5 * r.pressures_Pa, 4, seed=2, label="half")
    path = record_setpoints(tmp_path_factory.mktemp("setpoints") / "hold.rrd", r, [mc, low])
    return r, (mc, low), path, read_rrd(path)


def test_the_file_verifies(recorded):
    _, _, path, _ = recorded
    assert verify(path)[0] == 0


def test_one_tick_per_case_with_the_results_forces(recorded):
    r, _, _, data = recorded
    C = len(r.case_names)
    rows = data["fixture/clamp_3/force"]["force_N"]
    timed = [(t["case"], v) for t, v in rows if t]
    assert [k for k, _ in timed] == list(range(C))
    np.testing.assert_allclose(np.array([v for _, v in timed]), r.forces_N[:, 2], rtol=1e-12)
    ticks, margin = series(data, "signals/cone_margin/least", "case")
    np.testing.assert_array_equal(ticks, np.arange(C))
    np.testing.assert_allclose(margin, 1 - r.cone_use.max(axis=1))
    _, shown = series(data, "signals/displacement/largest", "case")
    np.testing.assert_allclose(shown, 1e3 * r.pad_displacement_m.max(axis=1))


def test_the_fixture_turns_by_each_cases_angle(recorded):
    r, _, _, data = recorded
    rows = [v for t, v in data["fixture"]["Transform3D:mat3x3"] if t]
    k = r.case_names.index("roll 90 deg w=0 a=+10")
    R = np.asarray(rows[k]).reshape(3, 3, order="F")
    expected = world_rotation(np.array([0, 0, -9.80665])) @ roll_rotation([90.0])[0]
    np.testing.assert_allclose(R, expected, atol=1e-12)


def test_pads_coloured_by_their_margin(recorded):
    r, _, _, data = recorded
    bound = 1 / r.friction_safety
    k = r.static_index
    felt = data["fixture/clamp_1/arm/felt"]
    colours = [v for t, v in felt["Boxes3D:colors"] if t] if "Boxes3D:colors" in felt else [
        v for t, v in felt["Cylinders3D:colors"] if t]
    expected = tuple(cone_use_rgb([r.cone_use[k, 0] / bound])[0])
    assert _rgb(colours[k][0]) == expected


def test_the_binding_case_is_marked(recorded):
    r, _, _, data = recorded
    b = r.case_names.index(r.binding_case)
    ticks, value = series(data, "signals/cone_margin/binding", "case")
    assert list(ticks) == [b] and value[0] == pytest.approx(1 - r.cone_use[b].max())
    log = data["log"]["TextLog:text"]
    assert any(t.get("case") == b and "binding case" in v[0] for t, v in log)


def test_monte_carlo_scatter(recorded):
    _, (mc, low), _, data = recorded
    for run in (mc, low):
        for name, mask in (("held", run.table["held"]), ("failed", ~run.table["held"])):
            points = data[f"monte_carlo/{run.label}/{name}"]["Points2D:positions"][0][1]
            expected = np.column_stack([run.table["mu"][mask], run.table["mass_kg"][mask] / 1e3])
            np.testing.assert_allclose(points.reshape(-1, 2), expected)
    assert low.held < low.samples  # half the pressures: some samples fail, drawn red
