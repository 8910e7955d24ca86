"""Recordings of a sequence of load cases: the ring rolling the 2 t part, read back."""

import numpy as np
import pytest

import twin
from twin.frames import roll_gravity
from twin.pipeline import rolling_loads, run_many
from twin.record import RecordingInputError, record_sequence
from twin.record.reader import mat3x3, read_blueprint, read_rrd, series, verify
from twin.record.timeline import sequence_timeline

ANGLES = np.arange(0.0, 181.0, 15.0)
TOP_ANGLES = np.arange(0.0, 361.0, 30.0)


def _rolled(scenario, angles):
    """Outcomes of the roll, forces only (no arms)."""
    return run_many(scenario, rolling_loads(scenario, angles), arms=False)


def _results(outcomes):
    """ForceResult, or the InfeasibleLoad, per load case."""
    return [o.result if o.feasible else o.infeasible for o in outcomes]


@pytest.fixture(scope="module")
def rolled(experiment, tmp_path_factory):
    """The 2 t part rolled 0..180 deg in 15 deg steps, recorded and read back."""
    outcomes = _rolled(experiment, ANGLES)
    path = record_sequence(tmp_path_factory.mktemp("seq") / "roll.rrd", "angle", ANGLES, outcomes)
    return _results(outcomes), path, read_rrd(path)


@pytest.fixture(scope="module")
def top_rolled(experiment, tmp_path_factory):
    """Three clamps on top (50, 90, 130 deg), rolled 0..360 deg: they hold the part upside down."""
    top = experiment.updated({"fixture.clamps": [{"angle_deg": a} for a in (50.0, 90.0, 130.0)]})
    outcomes = _rolled(top, TOP_ANGLES)
    results = _results(outcomes)
    path = record_sequence(tmp_path_factory.mktemp("seq") / "top.rrd", "angle", TOP_ANGLES,
                           outcomes)
    solved = np.array([not isinstance(r, twin.InfeasibleLoad) for r in results])
    return results, solved, path, read_rrd(path)


def test_rolling_turns_gravity_about_the_part_axis(experiment):
    """g(theta) keeps |g| and g_x; at 90 deg the weight (-Z0 at 0) points along -Y0."""
    g0 = np.array(experiment.load.gravity_mps2)
    g = roll_gravity(g0, ANGLES)
    np.testing.assert_allclose(np.linalg.norm(g, axis=1), np.linalg.norm(g0))
    np.testing.assert_allclose(roll_gravity(g0, [90.0])[0], [0.0, -9.80665, 0.0], atol=1e-12)


def test_forces_are_logged_per_load_case_on_the_angle_timeline(rolled):
    """force_N per clamp at tick theta [deg] equals each result's forces to 1e-9 N."""
    results, _, data = rolled
    names = results[0].problem.names
    for i, name in enumerate(names):
        rows = data[f"fixture/{name}/force"]["force_N"]
        assert [t["angle_deg"] for t, _ in rows] == list(np.rint(ANGLES).astype(int))
        for k, (_, value) in enumerate(rows):
            np.testing.assert_allclose(value, results[k].forces_N[i], rtol=0, atol=1e-9)


def test_each_sequence_series_has_one_value_per_solved_case(rolled):
    """Normal forces, objective and iterations: a row per solved case; the exact angle per case."""
    results, _, data = rolled
    solved = list(range(len(ANGLES)))
    ticks = np.rint(ANGLES[solved]).astype(int)
    for i, name in enumerate(results[0].problem.names):
        group = "upper" if results[0].problem.frames.positions[i, 2] > 0 else "lower"
        t, v = series(data, f"signals/normal_force/{group}/{name}", "angle_deg")
        np.testing.assert_array_equal(t, ticks)
        np.testing.assert_allclose(
            v, [results[k].normal_forces_N[i] for k in solved], rtol=0, atol=1e-9
        )
    t, phi = series(data, "signals/objective", "angle_deg")
    np.testing.assert_allclose(phi, [results[k].objective for k in solved], rtol=0, atol=1e-12)
    _, iterations = series(data, "signals/iterations", "angle_deg")
    np.testing.assert_array_equal(iterations, [results[k].iterations for k in solved])


def test_the_load_turns_with_the_angle(rolled, experiment):
    """The logged load on the part is m g(theta) at each angle (the weight rolling about X0)."""
    _, _, data = rolled
    weight = experiment.part.mass_kg * roll_gravity(experiment.load.gravity_mps2, ANGLES)
    logged = np.array([v for _, v in data["fixture/load"]["load_wrench_N"]])
    np.testing.assert_allclose(logged[:, :3], weight, atol=1e-9)


def test_the_fixture_rolls_in_the_world_and_gravity_stays_down(experiment, tmp_path):
    """With roll_deg the fixture's rotation at each angle is R_x(theta) (gravity -Z0 at 0 deg),
    so the object-frame gravity g(theta) of each case points straight down in the world."""
    outcomes = _rolled(experiment, ANGLES)
    data = read_rrd(record_sequence(tmp_path / "r.rrd", "angle", ANGLES, outcomes, roll_deg=ANGLES))
    rows = data["fixture"]["Transform3D:mat3x3"]
    assert [t["angle_deg"] for t, _ in rows] == list(np.rint(ANGLES).astype(int))
    for (_, R), g in zip(rows, roll_gravity(experiment.load.gravity_mps2, ANGLES)):
        down = mat3x3(R[0]).astype(float) @ g / np.linalg.norm(g)
        np.testing.assert_allclose(down, [0.0, 0.0, -1.0], atol=1e-6)
    ((times, _),) = data["world/gravity"]["Arrows3D:vectors"]
    assert times == {}  # gravity does not turn with the part


def test_rolling_three_top_clamps_mixes_solved_and_infeasible_cases(top_rolled):
    """Only gravity towards +Z0 (the clamps push down) can be held: 150, 180, 210 deg."""
    _, solved, _, _ = top_rolled
    assert list(TOP_ANGLES[solved]) == [150.0, 180.0, 210.0]


def test_infeasible_cases_get_an_error_entry_and_no_arrows(top_rolled):
    """Each infeasible angle: an ERROR entry with the reason at its tick, its arrows cleared."""
    results, solved, path, data = top_rolled
    levels = data["log"]["TextLog:level"]
    texts = data["log"]["TextLog:text"]
    assert [t["angle_deg"] for t, _ in levels] == list(np.rint(TOP_ANGLES).astype(int))
    for k, ((_, level), (_, text)) in enumerate(zip(levels, texts)):
        assert level == (["INFO"] if solved[k] else ["ERROR"])
        assert text[0].startswith(f"angle = {TOP_ANGLES[k]:g} deg")
        if not solved[k]:
            assert str(results[k]) in text[0]
    for k, (_, value) in enumerate(data["fixture/clamp_2/force"]["force_N"]):
        assert value.size == (3 if solved[k] else 0)
    entity = next(e for e in data if e.startswith("signals/normal_force/") and
                  e.endswith("clamp_2"))
    ticks, _ = series(data, entity, "angle_deg")
    np.testing.assert_array_equal(ticks, np.rint(TOP_ANGLES[solved]))
    assert verify(path)[0] == 0


def test_the_sequence_blueprint_follows_the_angle_timeline(rolled):
    """The blueprint is present, on the angle timeline, with the 3D, force and solver views."""
    _, path, _ = rolled
    bp = read_blueprint(path)
    assert bp["present"] and bp["timeline"] == "angle_deg"
    origins = {v["origin"] for v in bp["views"]}
    assert {"/", "signals/normal_force", "signals/iterations", "charts/normal_force"} <= origins


def test_a_time_timeline_is_a_duration_in_seconds(experiment, tmp_path):
    """'time' values [s] are stored as nanoseconds on a 'time' timeline."""
    outcomes = _rolled(experiment, ANGLES[:3])
    path = record_sequence(tmp_path / "t.rrd", "time", [0.0, 0.25, 0.5], outcomes)
    ticks, _ = series(read_rrd(path), "signals/objective", "time")
    np.testing.assert_array_equal(ticks, [0, 250_000_000, 500_000_000])


@pytest.mark.parametrize(
    "name, values, reason",
    [
        ("angle", [0.0, 10.0, 10.0], "increase strictly"),
        ("angle", [0.0, 0.0004, 1.0], "closer than 0.001 deg"),
        ("load_case", [0, 1.5, 2], "needs integers"),
        ("time", [0.0, np.nan, 1.0], "NaN"),
        ("time", [0.0, 1.0], "2 values for 3 load cases"),
        ("iteration", [0, 1, 2], "must be 'time', 'angle'"),
    ],
)
def test_a_bad_timeline_names_the_field(name, values, reason):
    """Each malformed timeline raises RecordingInputError naming the argument and the reason."""
    with pytest.raises(RecordingInputError, match=reason) as caught:
        sequence_timeline(name, values, 3)
    assert caught.value.field in ("timeline_name", "timeline_values")


def test_outcomes_must_be_outcomes(experiment, tmp_path):
    """A None among the outcomes is rejected with its index; nothing is written."""
    outcomes = _rolled(experiment, ANGLES[:2])
    with pytest.raises(RecordingInputError, match=r"^outcomes\[1\]"):
        record_sequence(tmp_path / "x.rrd", "angle", ANGLES[:2], [outcomes[0], None])
    assert list(tmp_path.iterdir()) == []
