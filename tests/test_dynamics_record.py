"""The roll's recording read back: the fixture turns by the roll angle with gravity staying
down, the arms are posed by the statics of the delivered forces, the pads turn red once they
slip, and the series are the result's."""

import numpy as np
import pytest
from rerun.chunk import RrdReader
from test_record_arms import _reference
from test_record_static import check_only_what_changes

import twin
from twin.arm import FixtureArms
from twin.dynamics import roll
from twin.record import roll as roll_module
from twin.record.colors import SLIP_RGB, STICK_RGB, pressure_rgb
from twin.record.reader import mat3x3, read_blueprint, read_rrd, series, verify
from twin.record.roll import record_roll, sample_rows
from twin.record.world import world_rotation

POSES, DRAWN = 12, 40


def _rgb(packed) -> tuple[int, ...]:
    return tuple(int(packed).to_bytes(4, "big")[:3])


def _at(rows, ns: int):
    """The value of a component at time ``ns``: its last row at or before it (or static)."""
    static = [v for t, v in rows if not t]
    timed = [(t["time"], v) for t, v in rows if t]
    before = [v for t, v in timed if t <= ns]
    return before[-1] if before else static[-1]


def _ns(seconds) -> np.ndarray:
    """Seconds as the duration timeline stores them: nanoseconds, truncated."""
    return (np.asarray(seconds, dtype=float) * 1e9).astype(np.int64)


@pytest.fixture(scope="module")
def slipping(experiment, tmp_path_factory):
    """experiment-2t rolled 30 deg at the optimizer's bare pressures: clamp_7 slips. Recorded
    with few poses and drawn samples, so the file subsamples."""
    r = roll(experiment, motion={"turn_deg": 30.0, "rate_deg_per_s": 20.0, "settle_s": 0.2})
    assert r.slipped and len(r.series["time_s"]) > DRAWN
    with pytest.MonkeyPatch.context() as patch:
        patch.setattr(roll_module, "MAX_POSES", POSES)
        patch.setattr(roll_module, "MAX_DRAWN", DRAWN)
        path = record_roll(tmp_path_factory.mktemp("roll") / "slip.rrd", r)
    return r, path, read_rrd(path)


@pytest.fixture(scope="module")
def steady(root, tmp_path_factory):
    """roll-2t over 10 deg (on its hold setpoints): no pad slips."""
    scenario = twin.load_scenario(root / "scenarios" / "roll-2t.toml")
    r = roll(scenario, motion={"turn_deg": 10.0, "rate_deg_per_s": 20.0, "settle_s": 0.2})
    path = record_roll(tmp_path_factory.mktemp("roll") / "steady.rrd", r)
    return r, path, read_rrd(path)


def test_the_files_verify_have_their_own_identity_and_log_only_what_changes(slipping, steady):
    """rerun rrd verify passes; the roll's application id on recording and blueprint; no
    component both static and temporal; the blueprint's panels collapsed, on ``time``, with
    both 3D views and the four plots; the file is far below 5 MB."""
    for r, path, _ in (slipping, steady):
        assert verify(path)[0] == 0
        reader = RrdReader(path)
        app = f"twin_{r.scenario.name}_roll"
        assert reader.recordings()[0].application_id == app
        assert reader.blueprints()[-1].application_id == app
        assert check_only_what_changes(path) > 50
        assert path.stat().st_size < 5e6
        layout = read_blueprint(path)
        assert layout["timeline"] == "time"
        assert set(layout["panels"].values()) == {"collapsed"}
        classes = [v["class"] for v in layout["views"]]
        assert classes.count("3D") == 2 and classes.count("TimeSeries") == 5
        assert {v["origin"] for v in layout["views"] if v["class"] == "TimeSeries"} == {
            f"signals/{k}" for k in ("normal_force", "pressure", "slip_margin", "slip")}


def test_the_fixture_turns_by_the_roll_angle_and_gravity_stays_down(slipping):
    """One rotation per sample, R_WB(0) R_x(theta) (float32); the result's gravity in the
    object frame, turned by the logged rotation, points straight down in the world at every
    sample (the physics of the roll, from the file)."""
    r, _, data = slipping
    s = r.series
    rows = [row for row in data["fixture"]["Transform3D:mat3x3"] if row[0]]
    assert [row[0]["time"] for row in rows] == _ns(s["time_s"]).tolist()
    R0 = world_rotation(s["gravity_mps2"][0])
    for (_, flat), theta, g in zip(rows, s["angle_rad"], s["gravity_mps2"]):
        R = mat3x3(flat[0])
        c, sn = np.cos(theta), np.sin(theta)
        np.testing.assert_allclose(R, R0 @ [[1, 0, 0], [0, c, -sn], [0, sn, c]], atol=1e-6)
        np.testing.assert_allclose(R @ g, [0.0, 0.0, -np.linalg.norm(g)], atol=1e-5)
    assert np.ptp(s["angle_rad"]) == pytest.approx(np.radians(30.0))


def test_the_arms_are_posed_by_the_statics_of_the_delivered_forces(slipping):
    """At each posed sample (evenly spaced, at most POSES + the first slip) every body's exact
    placement is Pinocchio's oMg on fresh data at the arm statics of the delivered forces under
    that sample's gravity; the structure has the chamber pressure's colour; the pad plate and
    felt are green until the pad has slid past the tolerance and red from then on."""
    r, _, data = slipping
    s = r.series
    arms = FixtureArms.from_scenario(r.scenario)
    first = int(np.searchsorted(s["time_s"], r.first_slip_time_s))
    posed = sample_rows(len(s["time_s"]), POSES, first)
    assert first in posed and len(posed) <= POSES + 1
    felt_times = {t["time"] for t, _ in data["fixture/clamp_1/arm/felt"]["Boxes3D:colors"] if t}
    assert felt_times <= set(_ns(s["time_s"][posed]).tolist())
    tol = r.pneumatics.slip_tolerance_m
    reds = 0
    for k in posed:
        ns = int(_ns(s["time_s"][k]))
        statics = arms.statics(s["forces_N"][k], s["gravity_mps2"][k])
        tint = pressure_rgb(s["pressure_Pa"][k], statics.supply_pressure_Pa)
        for i, (clamp, bodies) in enumerate(_reference(arms, statics).items()):
            for body, T in bodies.items():
                placement = _at(data[f"fixture/{clamp}/arm/{body}"]["placement"], ns)
                np.testing.assert_allclose(placement.reshape(4, 4), T, atol=1e-9)
            lever = _at(data[f"fixture/{clamp}/arm/lever_bar"]["Boxes3D:colors"], ns)[0]
            assert _rgb(lever) == tuple(tint[i].tolist())
            slid = bool(np.any(np.nan_to_num(s["slip_m"][: k + 1, i], nan=np.inf) > tol))
            felt = _rgb(_at(data[f"fixture/{clamp}/arm/felt"]["Boxes3D:colors"], ns)[0])
            assert felt == (SLIP_RGB if slid else STICK_RGB)
            reds += slid
    assert reds > 0


def test_forces_and_labels_follow_the_drawn_samples(slipping):
    """At each drawn sample the arrows carry the delivered forces exactly, the labels the
    delivered normal force, with "slipped" once the pad has slid; the log names the first
    slip."""
    r, _, data = slipping
    s = r.series
    first = int(np.searchsorted(s["time_s"], r.first_slip_time_s))
    drawn = sample_rows(len(s["time_s"]), DRAWN, first)
    forces = data["fixture/clamp_1/force"]["force_N"]
    assert [t["time"] for t, _ in forces] == _ns(s["time_s"][drawn]).tolist()
    for i, clamp in enumerate(r.names):
        rows = data[f"fixture/{clamp}/force"]["force_N"]
        labels = data[f"fixture/{clamp}/label"]["Points3D:labels"]
        for (_, f), (_, text), k in zip(rows, labels, drawn):
            np.testing.assert_array_equal(f, s["forces_N"][k, i])
            expected = f"{clamp} {s['normal_N'][k, i] / 1e3:.1f} kN"
            slid = np.nanmax(s["slip_m"][: k + 1, i]) > r.pneumatics.slip_tolerance_m
            assert text == [expected + (" slipped" if slid else "")]
    log = " ".join(t for row in data["log"]["TextLog:text"] for t in row[1])
    assert f"SLIP: {r.first_slip_clamp}" in log


def test_the_series_are_the_results(slipping, steady):
    """Each clamp's target and delivered normal force and chamber pressure read back as the
    result's over every sample, its slip in mm beside the tolerance; the least slip margin is
    1 - the largest cone use; the steady roll's log says no pad slips, its pads stay green."""
    for r, _, data in (slipping, steady):
        s = r.series
        for i, name in enumerate(r.names):
            for entity, expected in (
                (f"normal_force/{name}/target", s["target_N"][:, i]),
                (f"normal_force/{name}/delivered", s["normal_N"][:, i]),
                (f"pressure/{name}", s["pressure_Pa"][:, i]),
                (f"slip/{name}", 1e3 * s["slip_m"][:, i]),
            ):
                ticks, values = series(data, f"signals/{entity}", "time")
                assert ticks.tolist() == _ns(s["time_s"]).tolist()
                np.testing.assert_array_equal(values, expected)
        _, margin = series(data, "signals/slip_margin", "time")
        np.testing.assert_allclose(margin, 1.0 - np.max(s["cone_use"], axis=1), rtol=0,
                                   atol=1e-15)
        _, tolerance = series(data, "signals/slip/tolerance", "time")
        assert set(tolerance) == {1e3 * r.pneumatics.slip_tolerance_m}
    r, _, data = steady
    assert "no pad slips" in " ".join(t for row in data["log"]["TextLog:text"] for t in row[1])
    for clamp in r.names:
        assert {_rgb(v[0]) == STICK_RGB for _, v in data[f"fixture/{clamp}/arm/felt"][
            "Boxes3D:colors"]} == {True}


def test_sample_rows_are_evenly_spaced_with_the_ends_and_the_first_slip():
    """All samples when few; else ``limit`` evenly spaced ones, the first, the last and the
    first slip among them."""
    assert sample_rows(5, 10).tolist() == [0, 1, 2, 3, 4]
    rows = sample_rows(1000, 50, first_slip=333)
    assert rows[0] == 0 and rows[-1] == 999 and 333 in rows and len(rows) == 51
    assert np.ptp(np.diff(np.setdiff1d(rows, [333]))) <= 1
