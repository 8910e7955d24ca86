"""What a recording says at a glance, read back from the file: its verdict in a view the default
blueprint shows, bars at the clamps' numbers with a lost clamp marked, the cosim recording
turning the fixture with the roll, degrees on the rolling timeline."""

from __future__ import annotations

import numpy as np
import pytest

import twin
from twin.pipeline import rolling_loads, run, run_many
from twin.record import record_sequence, record_solve
from twin.record.charts import clamp_numbers
from twin.record.colors import LOST_RGB
from twin.record.hold import record_hold
from twin.record.reader import mat3x3, read_rrd, shown_views
from twin.record.world import reference_gravity, world_rotation


def _text(data, entity: str) -> str:
    return " ".join(str(t) for _, row in data[entity]["TextDocument:text"] for t in row)


def _shown_text(path, data) -> str:
    views = shown_views(path)
    texts = [v["name"] for v in views]
    texts += [_text(data, v["origin"]) for v in views if v["class"] == "TextDocument"]
    return " | ".join(texts)


@pytest.fixture(scope="module")
def not_held(paper, tmp_path_factory):
    """paper-15t at 12.3 bar on every clamp: not held (the README's forward table)."""
    result = twin.hold(paper, np.full(paper.count, 12.3e5))
    assert not result.held
    path = record_hold(tmp_path_factory.mktemp("hold") / "not-held.rrd", result)
    return result, path, read_rrd(path)


def test_the_not_held_recording_says_not_held_in_a_view_it_opens_with(not_held):
    """The default blueprint shows the verdict view (not behind a tab), and it reads NOT HELD
    and over supply (12.3 bar against 6); the text log still has it too."""
    _, path, data = not_held
    views = shown_views(path)
    assert any(v["origin"] == "verdict" and v["class"] == "TextDocument" for v in views)
    shown = _shown_text(path, data)
    assert "NOT HELD" in shown and "OVER SUPPLY" in shown and "12.30 bar of 6" in shown
    assert data["verdict"]["level"][0][1] == ["fail"]


def test_a_held_check_says_held_within_supply(experiment, tmp_path):
    outcome = run(experiment, capacity=True)
    result = twin.hold(experiment, outcome.statics.pressure_Pa, chambers=outcome.statics.chamber,
                       arms=outcome.arms, targets_N=outcome.result.forces_N)
    path = record_hold(tmp_path / "held.rrd", result)
    shown = _shown_text(path, read_rrd(path))
    assert "HELD, within supply" in shown and "NOT HELD" not in shown


def test_a_solve_over_the_supply_names_the_clamps_in_its_first_view(paper, tmp_path):
    """paper-15t: clamps 3, 5 and 7 need 11.6 to 12.3 bar of 6: the verdict names them; the
    drawn gravity (+Z0, from the load) is not the one the arms felt (-Z0): said there too."""
    outcome = run(paper, capacity=True)
    path = record_solve(tmp_path / "p.rrd", outcome)
    shown = _shown_text(path, read_rrd(path))
    over = [n for n, p in zip(outcome.statics.names, outcome.statics.pressure_Pa) if p > 6e5]
    assert over == ["clamp_3", "clamp_5", "clamp_7"]
    assert f"OVER SUPPLY: {', '.join(over)} need up to 12.26 bar of 6" in shown
    assert "another gravity" in shown
    same = run(paper, capacity=True, gravity_mps2=reference_gravity(paper)[0])
    path = record_solve(tmp_path / "q.rrd", same)
    assert "another gravity" not in _shown_text(path, read_rrd(path))


def test_bars_stand_at_the_clamps_numbers_and_a_lost_clamp_is_marked(experiment, tmp_path):
    """clamp_2 lost: clamp_7's bars at x = 7 (not at its index 6), a dark grey marker below the
    axis at x = 2 in both charts, the supply band from 1 to 8."""
    clamps = [c for i, c in enumerate(experiment.fixture.clamps) if i != 1]
    names = [n for i, n in enumerate(experiment.clamp_names) if i != 1]
    lost = experiment.updated({"fixture.clamps": [
        {"angle_deg": c.angle_deg, "name": n} for c, n in zip(clamps, names)]})
    assert clamp_numbers(lost.clamp_names) == ([1, 3, 4, 5, 6, 7, 8], [2])
    path = record_solve(tmp_path / "lost.rrd", run(lost, capacity=True))
    data = read_rrd(path)
    for kind in ("pressure", "normal_force"):
        left = data[f"charts/{kind}/clamp_7"]["BarChart:abscissa"][0][1][0]["buffer"][0]
        width = data[f"charts/{kind}/clamp_7"]["BarChart:widths"][0][1][0]
        assert left + width / 2 == pytest.approx(7.0)
        marker = data[f"charts/{kind}/lost_2"]
        assert marker["BarChart:values"][0][1][0]["buffer"][0] < 0
        colour = marker["BarChart:color"][0][1][0]
        assert tuple(int(colour) >> s & 255 for s in (24, 16, 8)) == LOST_RGB
    band = data["charts/pressure/supply"]
    left = band["BarChart:abscissa"][0][1][0]["buffer"][0]
    assert left + band["BarChart:widths"][0][1][0] == pytest.approx(8.35)


def test_the_rolling_timeline_counts_degrees(experiment, tmp_path):
    """Whole-degree angles tick in degrees on ``angle_deg`` (a fractional one: milli-degrees)."""
    angles = np.array([0.0, 15.0, 30.0])
    outcomes = run_many(experiment, rolling_loads(experiment, angles))
    data = read_rrd(record_sequence(tmp_path / "r.rrd", "angle", angles, outcomes,
                                    roll_deg=angles))
    rows = [t["angle_deg"] for t, _ in data["fixture"]["Transform3D:mat3x3"] if t]
    assert rows == [0, 15, 30]
    data = read_rrd(record_sequence(tmp_path / "f.rrd", "angle", [0.0, 12.5, 30.0],
                                    run_many(experiment, rolling_loads(experiment,
                                                                       [0.0, 12.5, 30.0]))))
    assert [t["angle_mdeg"] for t, _ in data["log"]["TextLog:text"]] == [0, 12500, 30000]


@pytest.mark.slow
def test_the_cosim_recording_turns_the_fixture_with_the_roll(built_fmus, tmp_path):
    """`twin cosim --rrd`: at every recorded step the fixture's rotation is R_WB(0) R_x(psi)
    with psi the plant's roll angle, and the gravity the plant gives in the object frame,
    turned by it, points down in the world (so the load no longer points up at 180 deg)."""
    from twin.fmu.cosim import bundled_scenario, record_cosim, run_cosim

    plant = {"roll_start": 0.1, "roll_duration": 1.2, "brake_start": 0.3, "brake_duration": 0.6}
    result = run_cosim(built_fmus["experiment2"], built_fmus["plant2"], 1.5, 0.01,
                       plant_values=plant)
    scenario = bundled_scenario(built_fmus["experiment2"])
    path = tmp_path / "cosim.rrd"
    assert record_cosim(result, scenario, path, max_frames=31)
    data = read_rrd(path)
    rows = [(t["time"], flat) for t, flat in data["fixture"]["Transform3D:mat3x3"] if t]
    steps = np.unique(np.linspace(0, len(result.time_s) - 1, 31).astype(int))
    assert len(rows) == len(steps)
    psi = result.columns["roll_angle"][steps]
    assert np.ptp(psi) > np.radians(90)  # the ring turns the part well past a quarter turn
    R0 = world_rotation(reference_gravity(scenario)[0])
    g = np.column_stack([result.columns[f"gravity_dir_{a}"][steps] for a in "xyz"])
    pitch = result.columns["pitch_angle"][steps]
    for (time_ns, flat), k, angle, down, theta in zip(rows, steps, psi, g, pitch):
        assert time_ns == pytest.approx(result.time_s[k] * 1e9, abs=1)
        c, s = np.cos(angle), np.sin(angle)
        R = mat3x3(flat[0])
        np.testing.assert_allclose(R, R0 @ [[1, 0, 0], [0, c, -s], [0, s, c]], atol=1e-6)
        if abs(theta) < 1e-9:  # no pitch: gravity straight down in the drawn world
            np.testing.assert_allclose(R @ down, [0, 0, -np.linalg.norm(down)], atol=1e-5)


def test_supply_words_within_at_and_over():
    """A pressure a few ppm above the supply (a chamber the valve has filled) is at the supply,
    not over it; beyond SUPPLY_RTOL it is over, as the arms' red."""
    from twin.record.colors import SUPPLY_RTOL
    from twin.record.verdict import supply_words

    names = ["clamp_1", "clamp_2", "clamp_3"]
    words, level, _ = supply_words([2e5, 3.87e5, 1e5], 6e5, names)
    assert (words, level) == ("within supply (peak 3.87 of 6 bar)", "ok")
    words, level, _ = supply_words([2e5, 6e5 * (1 + 1e-6), 1e5], 6e5, names)
    assert (words, level) == ("AT SUPPLY: clamp_2 reaches the 6 bar supply", "warn")
    words, level, lines = supply_words([12.3e5, 6e5 * (1 + 2 * SUPPLY_RTOL), 1e5], 6e5, names)
    assert words == "OVER SUPPLY: clamp_1, clamp_2 need up to 12.30 bar of 6" and level == "warn"
    assert "clamp_1 12.30 bar" in lines[0]
