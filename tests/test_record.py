"""Recordings of one solve, read back from the .rrd file and checked against the solver."""

import numpy as np
import pytest

import twin
from twin.feasibility import up
from twin.pipeline import Outcome, run
from twin.record import RecordingInputError, record_solve
from twin.record.colors import cone_tint, cone_use_rgb
from twin.record.reader import mat3x3, read_blueprint, read_rrd, series, verify

ATOL_N = 1e-9


@pytest.fixture(scope="module")
def solved(paper, tmp_path_factory):
    """The paper example solved by safe-flow (many iterations), recorded, and read back."""
    result = twin.solve(paper, method="safe-flow", max_iter=400)
    path = record_solve(
        tmp_path_factory.mktemp("rec") / "paper.rrd", Outcome(paper, result.problem, result)
    )
    return result, path, read_rrd(path)


def _static(data, entity, component):
    ((times, value),) = data[entity][component]
    assert times == {}
    return value


def _contact_frame(data, name):
    """Position (3,) and rotation [t1 t2 z] (3, 3) of a contact frame as logged (float32)."""
    entity = f"fixture/{name}/contact"
    p = _static(data, entity, "Transform3D:translation")[0].astype(float)
    R = mat3x3(_static(data, entity, "Transform3D:mat3x3")[0]).astype(float)
    return p, R


def test_logged_forces_equal_the_solvers_output(solved):
    """force_N, normal_force_N and cone_use on every force entity equal the solver's."""
    result, _, data = solved
    start = result.problem.to_object_frame(result.start_x)
    for i, name in enumerate(result.problem.names):
        force = f"fixture/{name}/force"
        np.testing.assert_allclose(_static(data, force, "force_N"), result.forces_N[i], atol=ATOL_N)
        np.testing.assert_allclose(
            _static(data, force, "normal_force_N"), [result.normal_forces_N[i]], atol=ATOL_N
        )
        np.testing.assert_allclose(_static(data, force, "cone_use"), [result.cone_use[i]])
        np.testing.assert_allclose(
            _static(data, f"fixture/{name}/start_force", "force_N"), start[i], atol=ATOL_N
        )


def test_logged_scene_balances_the_logged_load(solved):
    """From the file alone: sum f_i = -L_F and sum r_i x f_i = -L_M (G f = w), r_i logged."""
    result, _, data = solved
    force, moment = np.zeros(3), np.zeros(3)
    for name in result.problem.names:
        f = _static(data, f"fixture/{name}/force", "force_N")
        r, _ = _contact_frame(data, name)
        force += f
        moment += np.cross(r, f)
    load = _static(data, "fixture/load", "load_wrench_N")
    scale = np.abs(load).max()
    np.testing.assert_allclose(force, -load[:3], rtol=0, atol=1e-9 * scale)
    np.testing.assert_allclose(moment, -load[3:], rtol=0, atol=1e-6 * scale)  # float32 positions


def test_arrow_lengths_are_force_times_the_stated_scale(solved):
    """|arrow| = |f| / newtons_per_metre (the legend's), the legend arrow too, and the scale is
    the round number that draws the largest force at most 0.5 R long."""
    result, _, data = solved
    per_metre = _static(data, "world/legend", "newtons_per_metre")[0]
    legend_force = _static(data, "world/legend", "legend_force_N")[0]
    legend = _static(data, "world/legend", "Arrows3D:vectors")[0].astype(float)
    assert np.linalg.norm(legend) == pytest.approx(legend_force / per_metre, rel=1e-6)
    largest = np.linalg.norm(result.forces_N, axis=1).max()
    assert largest / per_metre <= 0.5 * 0.7 * (1 + 1e-9) < 2.5 * largest / per_metre
    for i, name in enumerate(result.problem.names):
        arrow = _static(data, f"fixture/{name}/force", "Arrows3D:vectors")[0].astype(float)
        np.testing.assert_allclose(
            np.linalg.norm(arrow), np.linalg.norm(result.forces_N[i]) / per_metre, rtol=1e-6
        )
        np.testing.assert_allclose(arrow * per_metre, result.forces_N[i], atol=1e-6 * largest)


def test_arrows_lie_inside_their_cones(solved):
    """Each arrow, in its logged contact frame, is inside its cone of half-angle atan(mu)."""
    result, _, data = solved
    mu = result.problem.mu
    for name in result.problem.names:
        arrow = _static(data, f"fixture/{name}/force", "Arrows3D:vectors")[0].astype(float)
        origin = _static(data, f"fixture/{name}/force", "Arrows3D:origins")[0]
        r, R = _contact_frame(data, name)
        np.testing.assert_allclose(origin, r, atol=1e-6)
        t1, t2, z = R.T @ arrow
        assert np.hypot(t1, t2) < mu * z
        cone = _static(data, f"fixture/{name}/contact/cone", "Mesh3D:vertex_positions")
        rim = cone[1:-1]  # apex first, base centre last: the rim's radius / height is mu
        np.testing.assert_allclose(np.hypot(rim[:, 0], rim[:, 1]) / rim[:, 2], mu, rtol=1e-6)


def test_arrow_and_cone_colours_follow_cone_use(solved):
    """Arrow and cone of each clamp carry the colour of its cone use ||f_t|| / (mu f_z),
    computed here from the logged arrow in the logged contact frame."""
    result, _, data = solved
    mu = result.problem.mu
    for name in result.problem.names:
        arrow = _static(data, f"fixture/{name}/force", "Arrows3D:vectors")[0].astype(float)
        _, R = _contact_frame(data, name)
        t1, t2, z = R.T @ arrow
        expected = cone_use_rgb(np.hypot(t1, t2) / (mu * z))[0]
        colour = _static(data, f"fixture/{name}/force", "Arrows3D:colors")[0]
        rgba = int(colour).to_bytes(4, "big")
        assert np.abs(np.array(list(rgba[:3])) - expected).max() <= 1
        cone = _static(data, f"fixture/{name}/contact/cone", "Mesh3D:albedo_factor")[0]
        assert list(int(cone).to_bytes(4, "big")) == list(cone_tint(np.array([list(rgba[:3])]))[0])


def test_each_series_has_one_value_per_iteration(solved):
    """objective and each clamp's normal force: one row per iterate (0..K), equal to the history."""
    result, _, data = solved
    count = len(result.history.objective)
    ticks, phi = series(data, "signals/objective", "iteration")
    np.testing.assert_array_equal(ticks, np.arange(count))
    np.testing.assert_allclose(phi, result.history.objective, rtol=0, atol=1e-12)
    normal = result.history.normal_forces(result.problem.scale)
    for i, name in enumerate(result.problem.names):
        entity = next(e for e in data if e.startswith("signals/normal_force/") and e.endswith(name))
        ticks, values = series(data, entity, "iteration")
        np.testing.assert_array_equal(ticks, np.arange(count))
        np.testing.assert_allclose(values, normal[:, i], rtol=0, atol=ATOL_N)


def test_paper_15t_is_drawn_with_gravity_along_plus_z0(solved):
    """paper-15t's wrench is a weight only with g along +Z0: the fixture is turned so, the load
    arrow points down in the Z-up world, and the clamps at Z0 > 0 are the lower ones."""
    _, _, data = solved
    assert _static(data, "", "ViewCoordinates:xyz")[0].tolist() == [3, 5, 1]  # right, fwd, up
    R = mat3x3(_static(data, "fixture", "Transform3D:mat3x3")[0]).astype(float)
    np.testing.assert_allclose(R, np.diag([1.0, -1.0, -1.0]), atol=1e-7)
    load = _static(data, "fixture/load", "Arrows3D:vectors")[0].astype(float)
    assert (R @ load)[2] < -0.9 * np.linalg.norm(load)  # points down in the world
    gravity = _static(data, "world/gravity", "Arrows3D:vectors")[0]
    assert gravity[2] < 0 and np.allclose(gravity[:2], 0)
    np.testing.assert_allclose(_static(data, "world/gravity", "gravity_mps2"), [0, 0, 9.80665])
    lower = sorted(e.rsplit("/", 1)[1] for e in data if e.startswith("signals/normal_force/lower/"))
    assert lower == ["clamp_1", "clamp_3", "clamp_5", "clamp_7"]  # Z0 > 0: below the part here


def test_experiment_2t_keeps_z0_up(experiment, tmp_path):
    """A scenario with gravity -Z0 is drawn unturned; the upper clamps are those at Z0 > 0."""
    data = read_rrd(record_solve(tmp_path / "e.rrd", run(experiment, arms=False)))
    R = mat3x3(_static(data, "fixture", "Transform3D:mat3x3")[0]).astype(float)
    np.testing.assert_allclose(R, np.eye(3), atol=1e-7)
    upper = sorted(e.rsplit("/", 1)[1] for e in data if e.startswith("signals/normal_force/upper/"))
    assert upper == ["clamp_1", "clamp_3", "clamp_5", "clamp_7"]


def test_labels_are_short(solved):
    """Each label is the clamp's name and its normal force in kN, one decimal."""
    result, _, data = solved
    for i, name in enumerate(result.problem.names):
        (label,) = _static(data, f"fixture/{name}/label", "Points3D:labels")
        assert label == f"{name} {result.normal_forces_N[i] / 1e3:.1f} kN"


def test_the_bar_chart_and_the_table_hold_the_normal_forces(solved):
    """charts/normal_force/<clamp>: one bar at x = its number, Fn in kN; the table lists each."""
    result, _, data = solved
    table = _static(data, "clamps", "TextDocument:text")[0]
    for i, name in enumerate(result.problem.names):
        bar = f"charts/normal_force/{name}"
        assert _static(data, bar, "BarChart:values")[0]["buffer"] == pytest.approx(
            [result.normal_forces_N[i] / 1e3], rel=1e-12)
        abscissa = _static(data, bar, "BarChart:abscissa")[0]["buffer"][0]
        assert abscissa + 0.35 == pytest.approx(i + 1)
        assert f"| {name} |" in table and f"{result.normal_forces_N[i] / 1e3:.3f}" in table


def test_the_blueprint_lays_out_both_3d_views_the_charts_and_the_series(solved):
    """3D perspective and end-on views, a bar chart, objective, upper/lower series, the tabs."""
    _, path, _ = solved
    bp = read_blueprint(path)
    assert bp["present"] and bp["timeline"] == "iteration"
    views = [(v["class"], v["origin"]) for v in bp["views"]]
    assert views.count(("3D", "/")) == 2
    assert {
        ("BarChart", "charts/normal_force"),
        ("TimeSeries", "signals/objective"),
        ("TimeSeries", "signals/normal_force/upper"),
        ("TimeSeries", "signals/normal_force/lower"),
        ("TextDocument", "clamps"),
        ("TextLog", "log"),
    } <= set(views)


def test_the_text_log_says_how_the_solve_ended(solved):
    """Two entries: the start at iteration 0, the end at iteration K with the solver's message."""
    result, path, data = solved
    rows = data["log"]["TextLog:text"]
    assert [t["iteration"] for t, _ in rows] == [0, len(result.history.objective) - 1]
    assert result.message in rows[-1][1][0]
    assert verify(path)[0] == 0


def test_an_infeasible_load_is_recorded_with_the_reason(experiment, tmp_path):
    """Three clamps on top cannot hold the weight: the file opens, logs an ERROR, shows no force."""
    top = experiment.updated({"fixture.clamps": [{"angle_deg": a} for a in (50.0, 90.0, 130.0)]})
    with pytest.raises(twin.InfeasibleLoad) as caught:
        twin.solve(top)
    path = record_solve(
        tmp_path / "infeasible.rrd", Outcome(top, top.problem(), infeasible=caught.value)
    )
    assert verify(path)[0] == 0
    data = read_rrd(path)
    ((_, level),) = data["log"]["TextLog:level"]
    ((_, text),) = data["log"]["TextLog:text"]
    assert level == ["ERROR"]
    assert "INFEASIBLE" in text[0] and str(caught.value) in text[0]
    assert up(caught.value.min_mu, 4) in text[0]  # rounded up: that mu holds
    assert not any(e.endswith("/force") for e in data)
    assert {"fixture/part", "fixture/clamp_1/contact/cone"} <= set(data)
    np.testing.assert_allclose(
        _static(data, "fixture/load", "load_wrench_N"), -caught.value.wrench_N
    )
    views = {v["class"] for v in read_blueprint(path)["views"]}
    assert {"3D", "TextLog"} <= views


def test_bad_arguments_name_the_field(paper, tmp_path):
    """Neither result nor infeasible, a wrong suffix, and NaN forces each raise naming the field."""
    result = twin.solve(paper)
    with pytest.raises(RecordingInputError, match="^result:"):
        record_solve(tmp_path / "a.rrd", Outcome(paper, paper.problem()))
    with pytest.raises(RecordingInputError, match="^path:"):
        record_solve(tmp_path / "a.txt", Outcome(paper, result.problem, result))
    result.x = result.x * np.nan
    with pytest.raises(RecordingInputError, match="^result: holds NaN"):
        record_solve(tmp_path / "a.rrd", Outcome(paper, result.problem, result))
    assert list(tmp_path.iterdir()) == []
