"""Recordings of the pad and the part (issue 23): the felt's pressure on each pad, the wall's
deformed sections, the pressure window's bars, read back from the files."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from twin.contact.patch import felt_patch
from twin.pipeline import run
from twin.record.part import EXAGGERATE_TO, PATCH_INSET_M, patch_grid, record_window
from twin.record.reader import read_rrd, verify
from twin.record.solve import record_solve
from twin.scenario import load_scenario
from twin.window import pressure_window

WALL_2T = Path(__file__).resolve().parents[1] / "tests" / "data" / "wall-2t.toml"


@pytest.fixture(scope="module")
def outcome():
    return run(load_scenario(WALL_2T))


def test_the_patch_grid_is_the_felt_patchs_pressure(outcome):
    s = outcome.scenario
    fn = outcome.result.normal_forces_N
    direct = felt_patch(fn, s.contact_radii_m, s.pad(), s.felt())
    for i in range(s.count):
        _, ss, p = patch_grid(s.pad(), s.felt(), s.contact_radii_m[i],
                               float(direct.approach_m[i]), 9, 401)
        # the centre reads the centre compression, the largest is the peak, and the pressure
        # integrates to the normal force (trapezoids across the strip, uniform along the pad)
        assert p[4, 200] == pytest.approx(s.felt().pressure(direct.centre_compression_m[i]))
        assert p.max() == pytest.approx(direct.peak_pressure_Pa[i], rel=1e-12)
        force = np.trapezoid(p[4], ss[4]) * s.pad().length_m
        assert force == pytest.approx(fn[i], rel=2e-3)


def test_the_solve_recording_holds_the_patches_and_the_deformed_wall(outcome, tmp_path):
    path = record_solve(tmp_path / "s.rrd", outcome)
    assert verify(path)[0] == 0
    data = read_rrd(path)
    s = outcome.scenario
    for i, name in enumerate(s.clamp_names):
        v = np.asarray(data[f"fixture/{name}/patch"]["Mesh3D:vertex_positions"][0][1])
        v = v.reshape(-1, 3)
        radius = np.hypot(v[:, 1], v[:, 2])
        assert np.allclose(radius, s.contact_radii_m[i] - PATCH_INSET_M)
        assert np.isclose(np.degrees(np.arctan2(v[:, 2], v[:, 1])).mean() % 360,
                          s.angles_deg[i] % 360, atol=0.5)
    label = data["fixture/part_deformed/label"]
    point = np.asarray(label["Points3D:positions"][0][1]).reshape(3)
    drawn = np.hypot(point[1], point[2]) - s.part.radius_m
    assert abs(drawn) == pytest.approx(EXAGGERATE_TO * s.part.radius_m, rel=1e-6)  # float32
    text = str(label["Points3D:labels"][0][1])
    assert "wall distortion x" in text


def test_the_window_recording_has_its_bars(tmp_path):
    s = load_scenario(WALL_2T)
    window = pressure_window(s)
    path = record_window(tmp_path / "w.rrd", s, window)
    assert verify(path)[0] == 0
    data = read_rrd(path)
    for name, lo, hi in zip(s.clamp_names, window.low, window.high):
        low = data[f"charts/window/low/{name}"]["BarChart:values"][0][1][0]["buffer"]
        high = data[f"charts/window/high/{name}"]["BarChart:values"][0][1][0]["buffer"]
        assert float(np.ravel(low)[0]) == pytest.approx(lo.pressure_Pa / 1e5)
        assert float(np.ravel(high)[0]) == pytest.approx(hi.pressure_Pa / 1e5)
