"""The committed recordings (recordings/*.rrd), their screenshots, and the command that
regenerates them."""

import ctypes.util
import glob
import re

import numpy as np
import pytest
from rerun.chunk import RrdReader
from test_record_static import check_only_what_changes

import twin
from twin.cli import main
from twin.record.reader import read_blueprint, read_rrd, verify
from twin.record.shipped import SHIPPED
from twin.record.writer import check_complete

MAX_BYTES = 5 * 2**20
PNG = b"\x89PNG\r\n\x1a\n"


@pytest.fixture(scope="module")
def committed(root):
    files = sorted((root / "recordings").glob("*.rrd"))
    assert files, "recordings/ holds no .rrd file: run `twin record` from the project root"
    return files


def test_rerun_verify_passes_on_every_committed_recording(committed):
    """`rerun rrd verify recordings/*.rrd` exits 0."""
    code, output = verify(*committed)
    assert code == 0, output


def test_committed_recordings_are_complete_small_and_laid_out(committed):
    """Each file has its RRD trailer and footer, is under 5 MB and carries a blueprint."""
    for path in committed:
        check_complete(path)
        assert path.stat().st_size < MAX_BYTES, f"{path.name}: {path.stat().st_size} bytes"
        assert read_blueprint(path)["present"], path.name


def test_each_committed_recording_has_a_blueprint_of_its_own(committed):
    """The viewer keeps one blueprint per application id: every file has its own."""
    ids = [RrdReader(p).blueprints()[-1].application_id for p in committed]
    assert len(set(ids)) == len(committed), ids
    assert all(i.startswith("twin_") for i in ids)
    assert [RrdReader(p).recordings()[0].application_id for p in committed] == ids


def test_committed_recordings_log_per_tick_only_what_changes(committed):
    """No component of a committed file is on a timeline without changing."""
    for path in committed:
        check_only_what_changes(path)


def test_the_docs_show_a_screenshot_of_each_committed_recording(root):
    """docs/recordings.md shows docs/figures/rec_<name>.png for every shipped recording, and
    each is a 1600 x 900 PNG (as `twin record --screenshots docs/figures/` renders them)."""
    text = (root / "docs" / "recordings.md").read_text(encoding="utf-8")
    for item in SHIPPED:
        png = root / "docs" / "figures" / item.figure
        assert f"figures/{item.figure}" in text, item.figure
        head = png.read_bytes()[:24]
        assert head.startswith(PNG), png
        width, height = int.from_bytes(head[16:20], "big"), int.from_bytes(head[20:24], "big")
        assert (width, height) == (1600, 900), (png.name, width, height)


def _has_vulkan() -> bool:
    return bool(ctypes.util.find_library("vulkan")) and bool(
        glob.glob("/usr/share/vulkan/icd.d/*.json")
    )


@pytest.mark.skipif(not _has_vulkan(), reason="no Vulkan driver for the headless viewer")
def test_twin_record_renders_screenshots_with_the_viewer(root, tmp_path, capsys):
    """`twin record --screenshots DIR --only experiment-2t.rrd` writes a 1600 x 900 PNG."""
    code = main(["record", "--out", str(root / "recordings"), "--only", "experiment-2t.rrd",
                 "--screenshots", str(tmp_path)])
    assert code == 0
    head = (tmp_path / "rec_experiment-2t.png").read_bytes()[:24]
    assert head.startswith(PNG) and int.from_bytes(head[16:20], "big") == 1600
    assert re.search(r"rec_experiment-2t\.png: \d+ KiB", capsys.readouterr().out)


def test_screenshots_of_missing_recordings_are_bad_input(tmp_path, capsys):
    """--screenshots with an --out folder that lacks the files exits 2 and names them."""
    code = main(["record", "--out", str(tmp_path), "--screenshots", str(tmp_path / "f")])
    assert code == 2
    assert "paper-15t.rrd" in capsys.readouterr().err  # errors on stderr (issue 22)
    assert not (tmp_path / "f").exists()


def test_the_committed_recordings_are_the_shipped_list(committed):
    """recordings/ holds exactly the files `twin record` writes (none stale, none missing)."""
    assert {p.name for p in committed} == {s.file for s in SHIPPED}


def test_the_committed_paper_recording_holds_todays_optimum(committed, paper):
    """paper-15t.rrd's forces equal a fresh newton solve to 1e-6 N (regenerate it if this fails)."""
    path = next(p for p in committed if p.name == "paper-15t.rrd")
    data = read_rrd(path)
    result = twin.solve(paper)
    for i, name in enumerate(result.problem.names):
        ((_, f),) = data[f"fixture/{name}/force"]["force_N"]
        np.testing.assert_allclose(f, result.forces_N[i], rtol=0, atol=1e-6)


def test_twin_record_regenerates_one_recording(root, tmp_path, experiment, capsys):
    """`twin record --only experiment-2t.rrd --out DIR` exits 0 and writes a verified file."""
    code = main(
        [
            "record",
            "--out",
            str(tmp_path),
            "--scenarios",
            str(root / "scenarios"),
            "--only",
            "experiment-2t.rrd",
        ]
    )
    assert code == 0
    assert [p.name for p in tmp_path.iterdir()] == ["experiment-2t.rrd"]
    assert verify(tmp_path / "experiment-2t.rrd")[0] == 0
    assert "MiB" in capsys.readouterr().out
    result = twin.solve(experiment)
    ((_, f),) = read_rrd(tmp_path / "experiment-2t.rrd")["fixture/clamp_1/force"]["force_N"]
    np.testing.assert_allclose(f, result.forces_N[0], rtol=0, atol=1e-9)


def test_twin_record_without_a_scenarios_folder_is_bad_input(tmp_path):
    """A missing --scenarios folder exits 2 and writes nothing."""
    assert main(["record", "--out", str(tmp_path), "--scenarios", str(tmp_path / "none")]) == 2
    assert list(tmp_path.iterdir()) == []
