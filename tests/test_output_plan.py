"""Issue 22, item 10: every output validated before anything is written (twin.io's output plan),
existing files keep their mode, temporary names fit the file system, figures are written to
exactly their path, atomically, and JSON is standard JSON."""

from __future__ import annotations

import json
import math
import os
import stat
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from twin.errors import OutputError, ScenarioError
from twin.io import (
    FIGURE_FORMATS,
    Output,
    OutputPlan,
    atomic_write_text,
    check_plan,
    dumps_json,
    dumps_json_indented,
    json_safe,
    save_figure,
    write_json,
)

# --- the output-path rules, as a property ------------------------------------------------
#
# A folder holds entries of known kinds; a plan names 1 to 4 of them (or new names) as outputs,
# and one of them may be the input. The rules, stated independently of twin.io:
#   - a file output must not be a folder, a read-only file, or lie under a regular file;
#   - a new file's folder must be creatable (its nearest existing folder writable);
#   - --rrd must end in .rrd, --figure in a figure type;
#   - no output may be the input; no two outputs may be one file (devices excepted);
#   - a folder output must not be a regular file.
# check_plan must accept exactly the plans these rules accept, and never write anything.

KINDS = ("new", "file", "folder", "read-only", "under-file", "link-to-file", "in-read-only",
         "device", "new-in-new-folder")
NAMES = ("a.json", "b.rrd", "c.png", "d.txt", "e")


def _make(folder: Path, kind: str, name: str) -> Path:
    """An entry of ``kind`` for ``name`` in ``folder``; returns the path an output would name.
    Entries of one kind and name are one path; a link points at the "file" entry of its name."""
    if kind == "new":
        return folder / f"n-{name}"
    if kind == "new-in-new-folder":
        return folder / "sub" / "deeper" / f"n-{name}"
    if kind in ("file", "link-to-file"):
        target = folder / f"f-{name}"
        if not target.exists():
            target.write_text("old")
        if kind == "file":
            return target
        link = folder / f"l-{name}"
        if not link.is_symlink():
            link.symlink_to(target)
        return link
    if kind == "folder":
        (folder / f"d-{name}").mkdir(exist_ok=True)
        return folder / f"d-{name}"
    if kind == "read-only":
        path = folder / f"r-{name}"
        if not path.exists():
            path.write_text("old")
        path.chmod(0o444)
        return path
    if kind == "under-file":
        (folder / "plain").write_text("x")
        return folder / "plain" / name
    if kind == "in-read-only":
        (folder / "locked").mkdir(exist_ok=True)
        (folder / "locked").chmod(0o555)
        return folder / "locked" / name
    return Path("/dev/null")


_KEY = {"new": "n-{}", "new-in-new-folder": "deep/n-{}", "file": "f-{}", "link-to-file": "f-{}",
        "folder": "d-{}"}


def _expected_ok(entries, options, folders, input_index) -> bool:
    resolved = []
    for (kind, name), option, is_folder in zip(entries, options, folders):
        if is_folder:
            if kind not in ("new", "new-in-new-folder", "folder"):
                return False
        else:
            if kind in ("folder", "read-only", "under-file", "in-read-only"):
                return False
            suffix = "" if kind == "device" else os.path.splitext(name)[1]  # /dev/null has none
            if option == "--rrd" and suffix != ".rrd":
                return False
            if option == "--figure" and suffix.lower().lstrip(".") not in FIGURE_FORMATS:
                return False
        if kind != "device":
            resolved.append(_KEY[kind].format(name))
    if input_index is not None and entries[input_index][0] != "device":
        return False
    return len(resolved) == len(set(resolved))


def _tree(folder: Path) -> dict:
    out = {}
    for path in sorted(folder.rglob("*")):
        info = path.lstat()
        out[str(path)] = (stat.S_IFMT(info.st_mode), info.st_size, info.st_mtime_ns,
                          stat.S_IMODE(info.st_mode))
    return out


plans = st.lists(
    st.tuples(st.sampled_from(KINDS), st.sampled_from(NAMES),
              st.sampled_from(("--json", "--rrd", "--figure", "--csv", "-o")), st.booleans()),
    min_size=1, max_size=4,
)


@settings(max_examples=150, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(plan=plans, input_choice=st.integers(-1, 3))
def test_the_plan_accepts_exactly_what_the_rules_accept_and_writes_nothing(
        tmp_path_factory, plan, input_choice):
    folder = tmp_path_factory.mktemp("plan")
    try:
        entries = [(kind, name) for kind, name, _, _ in plan]
        options = [option for _, _, option, _ in plan]
        folders = [as_folder and option == "-o" for _, _, option, as_folder in plan]
        paths = [_make(folder, kind, name) for kind, name in entries]
        input_index = input_choice if 0 <= input_choice < len(plan) else None
        inputs = () if input_index is None else (str(paths[input_index]),)
        outputs = tuple(
            Output(option, str(path), "folder" if is_folder else
                   ("figure" if option == "--figure" else "file"),
                   (".rrd",) if option == "--rrd" else ())
            for option, path, is_folder in zip(options, paths, folders))
        before = _tree(folder)
        try:
            check_plan(OutputPlan(outputs, inputs))
            accepted, error = True, None
        except (ScenarioError, OutputError) as exc:
            accepted, error = False, exc
        assert _tree(folder) == before, "checking a plan wrote something"
        assert accepted == _expected_ok(entries, options, folders, input_index), (plan, error)
        if error is not None:  # the refusal names the option
            assert (getattr(error, "option", None) or error.field) in options
        if accepted:  # and what it accepted can be written
            for output in outputs:
                if output.kind != "folder":
                    atomic_write_text(output.path, "new")
    finally:
        for path in folder.rglob("*"):
            if path.is_dir() and not path.is_symlink():
                path.chmod(0o755)


# --- modes, names, figures ----------------------------------------------------------------

@pytest.mark.parametrize("mode", [0o600, 0o640, 0o604])
def test_an_existing_output_keeps_its_mode(tmp_path, mode):
    target = tmp_path / "out.json"
    target.write_text("{}")
    target.chmod(mode)
    write_json(target, {"a": 1})
    assert stat.S_IMODE(target.stat().st_mode) == mode
    assert json.loads(target.read_text()) == {"a": 1}


def test_a_legal_name_near_the_limit_is_written_and_leaves_no_temporary(tmp_path):
    """250 characters (the limit is 255): the temporary's name is shortened, not the output's."""
    limit = os.pathconf(tmp_path, "PC_NAME_MAX")
    name = "n" * (limit - 5) + ".json"
    atomic_write_text(tmp_path / name, "x")
    assert [p.name for p in tmp_path.iterdir()] == [name]
    atomic_write_text(tmp_path / name, "y")  # and replaced again, with its stale check
    assert (tmp_path / name).read_text() == "y"


def test_a_name_beyond_the_limit_is_refused_before_writing(tmp_path):
    with pytest.raises(OutputError, match="this file system takes at most"):
        check_plan(OutputPlan((Output("--json", str(tmp_path / ("n" * 300 + ".json"))),)))


def _figure():
    from matplotlib.figure import Figure

    fig = Figure(figsize=(2, 2))
    fig.subplots().plot([0, 1], [1, 0])
    return fig


@pytest.mark.parametrize("suffix", [".png", ".svg", ".pdf", ".PNG"])
def test_a_figure_goes_to_exactly_its_path(tmp_path, suffix):
    path = save_figure(_figure(), tmp_path / f"f{suffix}")
    assert [p.name for p in tmp_path.iterdir()] == [f"f{suffix}"]
    head = path.read_bytes()[:8]
    assert {".png": b"\x89PNG", ".svg": b"<?xml", ".pdf": b"%PDF"}[suffix.lower()] in head


def test_a_figure_that_fails_half_way_leaves_the_old_file(tmp_path):
    target = tmp_path / "f.png"
    target.write_bytes(b"old figure")
    fig = _figure()

    def broken(handle, **options):
        handle.write(b"half")
        raise RuntimeError("renderer failed")

    fig.savefig = broken
    with pytest.raises(RuntimeError):
        save_figure(fig, target)
    assert target.read_bytes() == b"old figure"
    assert [p.name for p in tmp_path.iterdir()] == ["f.png"]


def test_every_figure_type_is_one_matplotlib_writes():
    from matplotlib.backend_bases import FigureCanvasBase

    assert set(FIGURE_FORMATS) <= set(FigureCanvasBase.get_supported_filetypes())


# --- JSON ----------------------------------------------------------------------------------

def _strict(text: str):
    def refuse(constant):
        raise ValueError(f"non-standard JSON constant {constant}")

    return json.loads(text, parse_constant=refuse)


def test_json_is_standard_a_non_finite_number_is_null():
    import numpy as np

    data = {"safety_factor": math.inf, "rows": [{"x": -math.inf, "y": 1.5}],
            "nested": {"v": [math.nan, 2.0, (math.inf,)]}, "np": np.float64("inf"),
            "ok": 3.0}
    for text in (dumps_json(data), dumps_json_indented(data)):
        parsed = _strict(text)
        assert parsed["safety_factor"] is None
        assert parsed["rows"] == [{"x": None, "y": 1.5}]
        assert parsed["nested"] == {"v": [None, 2.0, [None]]}
        assert parsed["np"] is None and parsed["ok"] == 3.0
    assert json_safe([1, math.nan]) == [1, None]


def test_solve_json_of_a_tiny_part_is_standard_json(tmp_path, root, capsys):
    """The issue's `mass_kg = 1e-300 --margin` JSON (7 Infinity before): standard JSON now."""
    from twin.cli import main

    scenario = (root / "scenarios" / "experiment-2t.toml").read_text().replace(
        "mass_kg = 2000", "mass_kg = 1e-300")
    (tmp_path / "tiny.toml").write_text(scenario)
    main(["solve", str(tmp_path / "tiny.toml"), "--margin", "--json", str(tmp_path / "o.json")])
    capsys.readouterr()
    _strict((tmp_path / "o.json").read_text())
