"""Issues 16 and 22: no traceback on any input, outputs that never clobber, a scale-free verdict.

The corpus in ``tests/data/bad/`` (``cases.toml`` says how to read it and how to add a case) runs
every command line of every case; the other tests build their inputs here.
"""

from __future__ import annotations

import os
import shutil
import signal
import stat
import subprocess
import sys
import time
import tomllib
from pathlib import Path

import numpy as np
import pytest

import twin
from twin.cli import main

ROOT = Path(__file__).resolve().parents[1]
BAD = Path(__file__).parent / "data" / "bad"
CASES = tomllib.loads((BAD / "cases.toml").read_text(encoding="utf-8"))["cases"]
PAPER = ROOT / "scenarios" / "paper-15t.toml"

WRAP_STUDY = """[study]
name = "wrap"
scenario = {scenario!r}
[[variables]]
field = "fixture.mu"
values = [0.4]
"""

GROUPS: dict[str, list[tuple[list[str], str]]] = {
    "scenario": [
        (["solve", "{file}"], "{file}"),
        (["hold", "{file}", "--from-solve"], "{file}"),
        (["roll", "{file}", "--no-progress"], "{file}"),
        (["check-forces", "{file}", "--normal-forces-kN", "1"], "{file}"),
        (["fmu", "build", "{file}", "-o", "x.fmu"], "{file}"),
        (["demo", "{file}", "--out", "demo"], "{file}"),
        (["reproduce", "{file}", "--no-experiment", "--out", "r.md", "--figures-dir", "figures",
          "--no-progress"], "{file}"),
        (["record", "--scenarios", "shipped", "--out", "recordings", "--only", "paper-15t.rrd"],
         "shipped/paper-15t.toml"),
        (["study", "wrap.toml", "--out", "wrap", "--no-progress"], "{file}"),
    ],
    "study": [
        (["study", "{file}", "--out", "out", "--no-progress"], "{file}"),
        (["study", "{file}", "--no-progress"], "{file}"),  # results/<name>
    ],
}
"""Command groups of ``cases.toml``: (arguments, the input file the message may name)."""


def _expand(text: str, file: Path) -> str:
    return text.format(file=file, root=ROOT, scenarios=ROOT / "scenarios",
                       studies=ROOT / "studies", input="{input}")


def _commands(case: dict) -> list[tuple[list[str], str]]:
    out = []
    for verb in case.get("verbs", ["scenario"]):
        out += GROUPS[verb] if isinstance(verb, str) else [(verb, "{file}")]
    return [(argv, reads) for argv, reads in out if argv[0] not in case.get("skip", [])]


CORPUS = [(name, k) for name, case in sorted(CASES.items())
          for k in range(len(_commands(case)))]


def _file(name: str) -> Path:
    return BAD / CASES[name].get("file", name)


def _snapshot(*roots: Path) -> dict[str, tuple]:
    """Every file and folder under ``roots``: (kind, size, mtime, mode, content hash)."""
    import hashlib

    state = {}
    for root in roots:
        for path in [root, *root.rglob("*")] if root.exists() else []:
            info = path.lstat()
            digest = (hashlib.sha256(path.read_bytes()).hexdigest()
                      if stat.S_ISREG(info.st_mode) else None)
            state[str(path)] = (stat.S_IFMT(info.st_mode), info.st_size, info.st_mtime_ns,
                                stat.S_IMODE(info.st_mode), digest)
    return state


def _setup(case: dict, file: Path, folder: Path, capsys) -> None:
    setup = case.get("setup", {})
    for name, source in setup.get("copy", {}).items():
        shutil.copyfile(_expand(source, file), folder / name)
    for name, text in setup.get("files", {}).items():
        (folder / name).write_text(text, encoding="utf-8")
    for argv in setup.get("prepare", []):
        code = main([_expand(a, file) for a in argv])
        assert code == 0, capsys.readouterr()
    for name in setup.get("remove", []):
        (folder / name).unlink()
    for name in setup.get("folders", []):
        (folder / name).mkdir(parents=True)
    for name, text in setup.get("damage", {}).items():
        (folder / name).write_text(text, encoding="utf-8")
    for name, mode in setup.get("modes", {}).items():
        (folder / name).chmod(mode)
    capsys.readouterr()


@pytest.mark.parametrize("name, k", CORPUS, ids=[f"{n}-{k}" for n, k in CORPUS])
def test_the_corpus(name, k, tmp_path, monkeypatch, capsys):
    """Each command line of each case: its exit code, the field and phrase named (on stderr for
    a refusal), no traceback, and no file changed outside the case's outputs."""
    case, file = CASES[name], _file(name)
    argv, reads = _commands(case)[k]
    folder = tmp_path / "a" / "b" / "case"  # room above it, for paths that would escape
    folder.mkdir(parents=True)
    monkeypatch.chdir(folder)
    (folder / "shipped").mkdir()
    shutil.copyfile(file, folder / "shipped" / "paper-15t.toml")
    (folder / "wrap.toml").write_text(WRAP_STUDY.format(scenario=str(file)), encoding="utf-8")
    _setup(case, file, folder, capsys)
    watched = (tmp_path, BAD, ROOT / "scenarios", ROOT / "studies")
    before = _snapshot(*watched)
    code = main([_expand(a, file) for a in argv])
    after = _snapshot(*watched)
    for path in folder.rglob("*"):  # let pytest clean up what setup made read-only
        if path.is_dir() and not path.is_symlink():
            path.chmod(0o755)
    out = capsys.readouterr()
    text = out.out + out.err
    message = out.err if case["exit"] == 2 else text
    assert code == case["exit"], text
    assert "Traceback" not in text
    field = _expand(case["field"], file).replace("{input}", _expand(reads, file))
    assert field in message, message
    assert case["phrase"] in message, message
    allowed = [str(folder / o) for o in case.get("outputs", [])]
    changed = sorted(p for p in set(before) | set(after) if before.get(p) != after.get(p)
                     and not any(p == a or p.startswith(a + os.sep) for a in allowed)
                     and not (code == 0 and p == str(folder)))
    if "{file}" in reads and case["exit"] == 0:
        changed = [p for p in changed if not p.endswith(".lock")]
    assert not changed, f"changed outside the outputs: {changed}"


def test_the_corpus_uses_every_file():
    """No file in tests/data/bad goes untested, and every case names a file that is there."""
    used = {CASES[name].get("file", name) for name in CASES}
    assert used == {p.name for p in BAD.iterdir() if p.name != "cases.toml"}


@pytest.mark.parametrize("verb", [("study",), ("fmu", "build")])
def test_non_utf8_input_is_bad_input_for_every_verb(verb, capsys, tmp_path):
    """twin study and twin fmu build name the file too (not a UnicodeDecodeError)."""
    extra = ["-o", tmp_path / "x.fmu"] if verb[0] == "fmu" else []
    code, text = _run(capsys, *verb, BAD / "not-utf8.toml", *extra)
    assert code == 2 and "is not UTF-8 text" in text


def _run(capsys, *argv) -> tuple[int, str]:
    """Exit code and everything printed, of ``twin ARGV`` run in this process."""
    code = main([str(a) for a in argv])
    out = capsys.readouterr()
    return code, out.out + out.err


def test_a_fifo_is_refused_not_read(tmp_path, capsys):
    """A FIFO as the scenario path: exit 2 at once (reading it would hang)."""
    fifo = tmp_path / "scenario.toml"
    os.mkfifo(fifo)
    code, text = _run(capsys, "solve", fifo)
    assert code == 2 and "not a regular file" in text


def _json_target(tmp_path: Path, kind: str) -> Path:
    if kind == "directory":
        return tmp_path
    if kind == "under-a-file":
        (tmp_path / "file").write_text("x")
        return tmp_path / "file" / "out.json"
    if kind == "read-only":
        target = tmp_path / "ro.json"
        target.write_text("old\n")
        target.chmod(0o444)
        return target
    return Path("/dev/full")


@pytest.mark.parametrize(
    "kind, reason",
    [
        ("directory", "is a directory"),
        ("under-a-file", "a folder on its path is a regular file"),
        ("read-only", "is read-only"),
        ("full-disk", "no space left on the device"),
    ],
)
def test_a_json_output_that_cannot_be_written_names_it(tmp_path, capsys, kind, reason):
    """--json to a directory, under a file, read-only, a full disk: exit 2 naming the output."""
    target = _json_target(tmp_path, kind)
    before = target.read_text() if kind == "read-only" else None
    code, text = _run(capsys, "solve", PAPER, "--json", target)
    assert code == 2
    assert f"cannot write {target} (--json): {reason}" in text
    if before is not None:
        assert target.read_text() == before


def test_json_through_a_symlink_writes_its_target(tmp_path, capsys):
    """--json link.json replaces the link's target and keeps the link."""
    target = tmp_path / "target.json"
    target.write_text("{}")
    link = tmp_path / "link.json"
    link.symlink_to(target)
    code, _ = _run(capsys, "solve", PAPER, "--json", link)
    assert code == 0
    assert link.is_symlink() and '"objective"' in target.read_text()


def test_json_to_a_device_writes_to_it(capsys):
    """--json /dev/null writes to the device and leaves it a device."""
    code, _ = _run(capsys, "solve", PAPER, "--json", "/dev/null")
    assert code == 0
    assert stat.S_ISCHR(os.stat("/dev/null").st_mode)


def test_stale_temporaries_of_a_killed_writer_are_removed(tmp_path, capsys):
    """A temporary left by a process that is gone disappears on the next write there."""
    dead = subprocess.run([sys.executable, "-c", "import os; print(os.getpid())"],
                          capture_output=True, text=True, check=True)
    stale = tmp_path / f".out.json.{dead.stdout.strip()}.abc123.tmp"
    stale.write_text("half")
    code, _ = _run(capsys, "solve", PAPER, "--json", tmp_path / "out.json")
    assert code == 0 and not stale.exists()
    assert [p.name for p in tmp_path.iterdir()] == ["out.json"]


def test_new_outputs_follow_the_umask(tmp_path, capsys):
    """A new JSON gets 0666 less the umask (0644 with the usual 022), like the manifests."""
    umask = os.umask(0o022)
    os.umask(umask)
    _run(capsys, "solve", PAPER, "--json", tmp_path / "out.json")
    assert stat.S_IMODE((tmp_path / "out.json").stat().st_mode) == 0o666 & ~umask


def test_study_out_that_is_a_file_is_bad_input(tmp_path, capsys, root):
    """twin study --out FILE: exit 2 naming --out."""
    (tmp_path / "file").write_text("x")
    code, text = _run(capsys, "study", root / "studies" / "tolerance.toml", "--out",
                      tmp_path / "file")
    assert code == 2 and "--out" in text and "is a file" in text


SLOW_NUMPY = """
import pathlib, sys, time


class SlowNumpy:
    \"\"\"Holds the first import of numpy for a while, after saying so in a marker file.\"\"\"

    def find_spec(self, name, path=None, target=None):
        if name == "numpy":
            sys.meta_path.remove(self)
            pathlib.Path({marker!r}).write_text("importing numpy")
            time.sleep(60)
        return None


sys.meta_path.insert(0, SlowNumpy())
"""


def _default_sigint() -> None:
    """In the child before exec: SIGINT back to its default, whatever the parent inherited."""
    signal.signal(signal.SIGINT, signal.SIG_DFL)


def test_ctrl_c_during_start_up_is_a_clean_exit(tmp_path):
    """SIGINT while twin imports its numerical packages: exit 130 and one line, no traceback.

    A sitecustomize holds the child's first import of numpy (after the verb's own imports have
    begun) until the signal comes, so the test does not race the start-up on a busy machine.
    The child starts with SIGINT at its default: a test run started in the background by a
    non-interactive shell (``pytest &``, CI scripts) inherits SIGINT ignored, and a Python
    started so keeps ignoring it, which made the child sleep through the signal (the 60 s
    hang seen under load).
    """
    marker = tmp_path / "importing"
    (tmp_path / "sitecustomize.py").write_text(SLOW_NUMPY.format(marker=str(marker)))
    env = {**os.environ, "PYTHONPATH": os.pathsep.join(
        [str(tmp_path), *filter(None, [os.environ.get("PYTHONPATH")])])}
    process = subprocess.Popen([sys.executable, "-m", "twin.cli", "solve", str(PAPER)],
                               stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                               env=env, preexec_fn=_default_sigint)  # noqa: PLW1509 (no threads)
    deadline = time.monotonic() + 60
    while not marker.exists() and process.poll() is None and time.monotonic() < deadline:
        time.sleep(0.01)
    assert marker.exists(), "the child never began importing numpy"
    process.send_signal(signal.SIGINT)
    _, err = process.communicate(timeout=60)
    assert process.returncode == 130, err
    assert "Traceback" not in err
    assert len(err.strip().splitlines()) == 1, err


def _six_up(mu: float, scale: float = 1.0):
    """Six clamps at 30 to 150 deg holding the part up: feasible only above mu = tan 30 deg."""
    from conftest import ring_scenario

    return ring_scenario([30, 54, 78, 102, 126, 150], mu=mu,
                         wrench=(0, 0, 20e3 * scale, 0, 0, 0)).problem()


@pytest.mark.parametrize("scale", [1e-8, 1e-4, 1.0, 1e2, 1e4])
def test_the_verdict_does_not_depend_on_the_loads_scale(paper, scale):
    """The paper load times 1e-8 to 1e4 is held (the fixture squeezes), and Newton converges."""
    problem = paper.problem()
    result = twin.solve(problem.with_load(problem.wrench_N * scale))
    assert result.converged, result.message
    assert result.equilibrium_residual_N <= 1e-9 * problem.load_norm_N() * scale


@pytest.mark.parametrize("scale", [1e-8, 1.0, 1e4])
def test_the_verdict_on_a_fixture_without_closure_is_scale_free(scale):
    """Below tan 30 deg the six clamps cannot lift the part at any scale: the same verdict."""
    with pytest.raises(twin.InfeasibleLoad) as caught:
        twin.solve(_six_up(np.tan(np.radians(30)) * 0.99, scale))
    assert caught.value.min_mu == pytest.approx(np.tan(np.radians(30)), rel=1e-5)


def test_a_pure_moment_at_tiny_friction_is_held_by_squeezing(paper):
    """M_X = 5 kN m at mu = 1.5e-4 on the paper ring: held, with a huge normal force."""
    scenario = paper.updated({"fixture.mu": 1.5e-4, "load.wrench": [0, 0, 0, 5e3, 0, 0]})
    result = twin.solve(scenario)
    assert result.converged, result.message
    lever = scenario.part.radius_m
    # friction mu * sum(f_n) * R must carry the moment: sum(f_n) >= M / (mu R)
    assert result.normal_forces_N.sum() >= 5e3 / (1.5e-4 * lever) * (1 - 1e-9)


@pytest.mark.parametrize("seed", range(6))
def test_near_the_boundary_the_verdict_agrees_with_an_independent_program(seed):
    """Random clamp arcs lifting the part, mu 0.1 % either side of the smallest that holds:
    above it twin solves (and cvxpy finds a strictly feasible force), below it twin says
    infeasible (and cvxpy finds no positive margin)."""
    from conftest import ring_scenario
    from reference import reference_margin

    from twin.feasibility import smallest_mu

    rng = np.random.default_rng(seed)
    start = rng.uniform(10.0, 40.0)
    angles = np.sort(start + rng.uniform(0.0, 180.0 - 2 * start, size=int(rng.integers(3, 7))))
    angles = np.unique(np.round(angles, 1))
    angles = angles[np.concatenate([[True], np.diff(angles) > 5.0])]
    if len(angles) < 3:
        angles = np.array([start, 90.0, 180.0 - start])
    axial = rng.uniform(-0.3, 0.3, size=len(angles))
    load = (0.0, rng.uniform(-5e3, 5e3), 20e3, 0.0, 0.0, 0.0)
    base = ring_scenario(angles, mu=0.5, wrench=load, axial=axial)
    mu_c = smallest_mu(base.problem())
    assert np.isfinite(mu_c)
    above = base.updated({"fixture.mu": mu_c * (1 + 1e-3)}).problem()
    below = base.updated({"fixture.mu": mu_c * (1 - 1e-3)}).problem()
    assert reference_margin(above) > 0
    result = twin.solve(above)
    assert result.converged, result.message
    assert reference_margin(below) <= 1e-9 * above.load_norm_N() / above.scale
    with pytest.raises(twin.InfeasibleLoad):
        twin.solve(below)


def test_a_zero_load_is_the_pure_squeeze_at_phis_own_scale(paper):
    """w = 0: every clamp pushes sqrt(W_i / W_p) / mu (where W_p 3a and W_i 3/a balance)."""
    problem = paper.problem(wrench_N=np.zeros(6))
    result = twin.solve(problem)
    assert result.converged
    expected = np.sqrt(problem.wi / problem.wp) / problem.mu * problem.scale
    np.testing.assert_allclose(result.normal_forces_N, expected, rtol=1e-12)
    np.testing.assert_allclose(result.tangential_forces_N, 0.0, atol=1e-9)


# --- issue 22 ------------------------------------------------------------------------------

@pytest.mark.parametrize("name", ['c "1"', "a<b>&c", "tab\tand\u00e9", "ctl\x01\x1f", "x]]>y"])
def test_any_clamp_name_gives_a_well_formed_urdf(name):
    """The URDF carries the name escaped (controls XML cannot hold become '?'); Pinocchio
    builds the same arm from it."""
    from xml.etree import ElementTree

    from twin.arm.parameters import ArmParameters
    from twin.arm.urdf import arm_model, arm_urdf

    urdf = arm_urdf(ArmParameters(), np.eye(3), np.zeros(3), name)
    robot = ElementTree.fromstring(urdf)
    assert robot.get("name") == "".join(c if c >= " " or c in "\t\n\r" else "?" for c in name)
    assert arm_model(urdf).nq == 4


def test_hostile_clamp_names_reach_the_json_and_the_study_table(tmp_path, capsys, monkeypatch):
    """Names with quotes, <, &, $, a dot and a comma: the JSON lists them as written, a study's
    table has one column set per clamp (none merged), its CSV reads back."""
    import pandas as pd

    monkeypatch.chdir(tmp_path)
    scenario = twin.load_scenario(BAD / "names-hostile.toml")
    code, _ = _run(capsys, "solve", BAD / "names-hostile.toml", "--json", "o.json")
    assert code == 0
    import json

    rows = json.loads((tmp_path / "o.json").read_text())
    listed = json.dumps(rows)
    assert all(json.dumps(n)[1:-1] in listed for n in scenario.clamp_names)
    (tmp_path / "s.toml").write_text(
        f'[study]\nname = "h"\nscenario = "{BAD / "names-hostile.toml"}"\n'
        '[[variables]]\nfield = "fixture.mu"\nvalues = [0.4, 0.5]\n')
    code, _ = _run(capsys, "study", "s.toml", "--out", "out", "--no-progress")
    assert code == 0
    table = pd.read_csv(tmp_path / "out" / "results.csv")
    assert [c for c in table.columns if c.endswith(".normal_N")] == [
        f"{n}.normal_N" for n in scenario.clamp_names]


def test_a_damaged_store_restarts_cleanly_with_restart(tmp_path, capsys, monkeypatch):
    """manifest.json a folder, a garbage chunk: exit 2 without --restart, a full run with it."""
    monkeypatch.chdir(tmp_path)
    study = BAD / "study-tiny.toml"
    assert _run(capsys, "study", study, "--out", "store", "--no-progress")[0] == 0
    (tmp_path / "store" / "manifest.json").unlink()
    (tmp_path / "store" / "manifest.json").mkdir()
    (tmp_path / "store" / "chunks" / "part-000000000-garbage.parquet").write_text("garbage")
    assert _run(capsys, "study", study, "--out", "store", "--no-progress")[0] == 2
    code, text = _run(capsys, "study", study, "--out", "store", "--no-progress", "--restart")
    assert code == 0, text
    assert "computed 2, reused 0" in text


def test_ctrl_c_of_a_study_with_workers_is_one_line(tmp_path):
    """Ctrl-C in the terminal (SIGINT to the whole process group) while two workers solve:
    exit 130, one line on stderr, no worker's traceback, no process left behind."""
    out = tmp_path / "out"
    process = subprocess.Popen(
        [sys.executable, "-m", "twin.cli", "study", str(ROOT / "studies" / "tolerance.toml"),
         "--out", str(out), "--workers", "2", "--chunk-size", "1", "--no-progress"],
        stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, start_new_session=True)
    try:
        deadline = time.monotonic() + 600  # the workers' start-up, on a busy shared machine
        while not list(out.glob("chunks/part-*.parquet")) and time.monotonic() < deadline:
            if process.poll() is not None:
                break
            time.sleep(0.05)
        assert list(out.glob("chunks/part-*.parquet")), "no chunk was solved in time"
        assert process.poll() is None, process.communicate()
        os.killpg(process.pid, signal.SIGINT)
        _, err = process.communicate(timeout=300)
    finally:
        if process.poll() is None:
            os.killpg(process.pid, signal.SIGKILL)
            process.communicate()
    assert process.returncode == 130, err
    assert err.strip() == "twin: interrupted", err
    deadline = time.monotonic() + 30  # the workers are gone with it (reaped once orphaned)
    while time.monotonic() < deadline:
        try:
            os.killpg(process.pid, 0)
        except ProcessLookupError:
            break
        time.sleep(0.1)
    with pytest.raises(ProcessLookupError):
        os.killpg(process.pid, 0)


def test_no_study_path_leaves_the_results_folder(tmp_path):
    """twin.study.report.inside: the names a study writes stay in --out."""
    from twin.study.report import inside

    assert inside(tmp_path, "x.png") == tmp_path / "x.png"
    for escape in ("../x.png", "/etc/x.png", "a/../../x.png"):
        with pytest.raises(twin.ScenarioError, match="outside the results folder"):
            inside(tmp_path, escape)


# --- issue 22, round two ---------------------------------------------------------------------

def _strict_json(path: Path):
    """The JSON at ``path``, refusing Infinity and NaN (not JSON)."""
    import json

    def refuse(name):
        raise AssertionError(f"{path} holds {name}, which is not JSON")

    return json.loads(path.read_text(), parse_constant=refuse)


@pytest.mark.parametrize("name", ["experiment-2t", "paper-15t"])
def test_every_load_the_validator_accepts_solves_and_one_beyond_is_refused(name):
    """At the accepted limit (LOAD_RANGE x sqrt(W_i / W_p)) Newton converges along every axis,
    each sign, with equilibrium to 1e-9 of the load; 1 % beyond, the scenario is refused
    naming load.wrench and the range (the validator's range is the solver's)."""
    from twin.scenario import load_limit_N

    scenario = twin.load_scenario(ROOT / "scenarios" / f"{name}.toml")
    limit = load_limit_N(scenario.objective.wp, scenario.objective.wi, scenario.force_unit)
    radius = scenario.part.radius_m
    for j in range(6):
        for sign in (1.0, -1.0):
            wrench = np.zeros(6)
            wrench[j] = sign * limit * (radius if j >= 3 else 1.0)
            inside = scenario.updated({"load.wrench": list(0.999 * wrench),
                                       "load.gravity_mps2": None})
            result = twin.solve(inside)
            assert result.converged, (j, sign, result.message)
            assert result.equilibrium_residual_N <= 1e-9 * inside.problem().load_norm_N()
            with pytest.raises(twin.ScenarioError, match="beyond the .* N twin solves") as caught:
                scenario.updated({"load.wrench": list(1.01 * wrench), "load.gravity_mps2": None})
            assert caught.value.field == "load.wrench"


@pytest.mark.parametrize("wp, wi, unit", [(2.0, 0.1, "N"), (1.0, 1.0, "kN"), (1e3, 1e-3, "kN")])
def test_the_load_range_follows_phis_own_force_scale(wp, wi, unit):
    """The range is a multiple of sqrt(W_i / W_p) in the force unit, not a fixed number of
    newtons: at the limit of each weighting the solve converges (a second check of the law
    behind LOAD_RANGE, at other weights and units than the shipped ones)."""
    from twin.scenario import load_limit_N

    base = twin.load_scenario(ROOT / "scenarios" / "experiment-2t.toml")
    scenario = base.updated({"objective.wp": wp, "objective.wi": wi, "force_unit": unit,
                             "load.gravity_mps2": None})
    limit = load_limit_N(wp, wi, unit)
    assert limit == pytest.approx(1e7 * np.sqrt(wi / wp) * (1e3 if unit == "kN" else 1.0))
    problem = scenario.problem()
    for d in np.eye(3):
        result = twin.solve(problem.with_load(np.concatenate([d * 0.999 * limit, np.zeros(3)])))
        assert result.converged, result.message


def test_a_failed_capacity_step_keeps_the_answer(tmp_path, capsys, monkeypatch):
    """The least-supply step raising: twin solve still prints the table and writes the forces,
    with the reason beside them (text and JSON: capacity null, capacity_error), exit 0."""
    import twin.objectives

    def broken(outcome):
        raise twin.SolverError("min-pressure: injected failure")

    monkeypatch.setattr(twin.objectives, "capacity_report", broken)
    code, text = _run(capsys, "solve", ROOT / "scenarios" / "experiment-2t.toml",
                      "--json", tmp_path / "o.json")
    assert code == 0, text
    assert "objective phi = 62.17925" in text
    assert ("capacity: no least supply pressure (the force targets above stand): min-pressure: "
            "injected failure") in text
    data = _strict_json(tmp_path / "o.json")
    assert data["capacity"] is None and data["capacity_error"] == "min-pressure: injected failure"
    assert len(data["clamps"]) == 8


def test_at_2e9_newtons_the_answer_stands_and_its_json_is_json(tmp_path, capsys):
    """Inside the load range but far beyond the arms' travel: the forces balance the load to
    1e-9 of it (recomputed here from the JSON's forces and the clamping matrix), the capacity
    step says why it has no number, the JSON is standard."""
    code, text = _run(capsys, "solve", BAD / "load-2e9.toml", "--json", tmp_path / "o.json")
    assert code == 0, text
    data = _strict_json(tmp_path / "o.json")
    scenario = twin.load_scenario(BAD / "load-2e9.toml")
    problem = scenario.problem()
    forces = np.array([c["force_N"] for c in data["clamps"]])
    x = problem.from_object_frame(forces)
    residual = problem.equilibrium_residual_N(x)
    assert residual <= 1e-9 * problem.load_norm_N()
    assert "did not settle" in data["capacity_error"]


def _printed_least_supply_bar(text: str) -> float:
    return float(text.split("least supply pressure that holds the load ")[1].split(" bar")[0])


def test_the_printed_least_supply_holds_and_a_step_below_does_not(tmp_path, capsys):
    """The least supply is printed rounded up: paper-limited with the printed value as the
    supply holds the load (exit 0), with 1e-4 bar less it does not (exit 3)."""
    scenario = ROOT / "scenarios" / "experiment-2t.toml"
    code, text = _run(capsys, "solve", scenario)
    assert code == 0
    least = _printed_least_supply_bar(text)
    codes = []
    for supply in (least, least - 1e-4):
        path = tmp_path / f"s{supply}.toml"
        path.write_text(scenario.read_text() + f"\n[arm]\nsupply_pressure_Pa = {supply * 1e5!r}\n")
        codes.append(_run(capsys, "solve", path, "--objective", "paper-limited")[0])
    assert codes == [0, 3]


def test_the_printed_least_mu_holds():
    """The smallest mu is printed rounded up to 6 digits: at the printed value the six clamps
    lift the part (tan 30 deg is the closed form), 1e-5 below it they do not."""
    import re

    with pytest.raises(twin.InfeasibleLoad) as caught:
        twin.solve(_six_up(0.5))
    printed = float(re.search(r"mu = ([0-9.e+-]+) \(rounded up", str(caught.value)).group(1))
    assert printed >= np.tan(np.radians(30)) and printed - np.tan(np.radians(30)) < 1e-5
    assert twin.solve(_six_up(printed)).converged
    with pytest.raises(twin.InfeasibleLoad):
        twin.solve(_six_up(printed - 1e-5))


@pytest.mark.parametrize("scale", [1e-9, 1e-6, 1e-3])
def test_a_load_below_one_newton_is_not_held_on_the_cone_boundary(scale):
    """0.02 mN to 20 N lifted by six clamps below tan 30 deg: the least mu is tan 30 deg at
    every scale, and the message no longer says 'held only on the cone boundary' (the 1 N
    floor of load_norm_N made any load below 1 N look balanced)."""
    with pytest.raises(twin.InfeasibleLoad) as caught:
        twin.solve(_six_up(np.tan(np.radians(30)) * 0.99, scale))
    assert caught.value.min_mu == pytest.approx(np.tan(np.radians(30)), rel=1e-5)
    assert "cone boundary" not in str(caught.value)


def _big_ring(n: int, path: Path) -> Path:
    """experiment-2t with n clamps evenly on a 50 m ring (pads 63 mm apart at n = 5000)."""
    base = (ROOT / "scenarios" / "experiment-2t.toml").read_text()
    head = base.split("[[fixture.clamps]]")[0].replace("radius_m = 0.7", "radius_m = 50.0")
    clamps = "".join(f"[[fixture.clamps]]\nangle_deg = {360 * i / n + 0.1:.6f}\n"
                     for i in range(n))
    path.write_text(head + clamps + "\n" + base[base.index("[load]"):])
    return path


HOLD_RSS = """
import resource, sys
from twin.cli import main
code = main(["hold", sys.argv[1], "--from-solve", "--quiet"])
print(code, resource.getrusage(resource.RUSAGE_SELF).ru_maxrss)
"""


@pytest.mark.slow
def test_twin_hold_on_2000_clamps_stays_under_a_gigabyte(tmp_path):
    """twin hold --from-solve (the solve, its capacity step, the forward twin, the limit
    programs) on 2000 clamps: peak RSS under 1 GB, measured by resource in a subprocess
    (about 0.49 GB here; 0.20 / 0.25 / 0.33 GB at 250 / 500 / 1000: linear in N)."""
    path = _big_ring(2000, tmp_path / "big.toml")
    out = subprocess.run([sys.executable, "-c", HOLD_RSS, str(path)], capture_output=True,
                         text=True, timeout=900, cwd=tmp_path, check=False)
    assert "Traceback" not in out.stderr, out.stderr
    code, rss_kB = out.stdout.split()[-2:]
    assert code == "0", out.stdout[-2000:]
    assert int(rss_kB) < 1024**2


@pytest.mark.slow
def test_twin_hold_on_5000_clamps_answers_without_a_traceback(tmp_path):
    """5000 clamps: an answer (exit 0 held, 3 not held), never an ArrayMemoryError."""
    path = _big_ring(5000, tmp_path / "big.toml")
    out = subprocess.run([sys.executable, "-m", "twin.cli", "hold", str(path), "--from-solve"],
                         capture_output=True, text=True, timeout=1800, cwd=tmp_path,
                         check=False)
    assert out.returncode in (0, 3), out.stderr[-2000:]
    assert "Traceback" not in out.stderr and "MemoryError" not in out.stderr


def test_a_pressure_scale_range_is_printed_inside_itself(tmp_path, capsys):
    """Not held at the min-pressure answer (exit 3): the printed factor range lies inside the
    JSON's (least rounded up, largest down) and above 1 (the pressures as set do not hold,
    so no printed factor below 1 says they would: the 'NOT HELD ... x0.9996' of issue 22)."""
    code, text = _run(capsys, "hold", ROOT / "scenarios" / "experiment-2t.toml", "--from-solve",
                      "--objective", "min-pressure", "--json", tmp_path / "h.json")
    assert code == 3, text
    low, high = _strict_json(tmp_path / "h.json")["pressure_scale_range"]
    line = text.split("pressure scale for the verdict margin: x")[1]
    shown_low, shown_high = float(line.split(" to x")[0]), float(line.split(" to x")[1].split()[0])
    assert low <= shown_low < low + 1e-4 and high - 1e-4 < shown_high <= high
    assert shown_low > 1.0


@pytest.mark.parametrize("mass_kg", [2e4, 2e6])
def test_paper_and_min_pressure_agree_on_the_least_supply(tmp_path, capsys, mass_kg):
    """x10 and x1000 the 2 t part: the paper objective's capacity step (the min-pressure chain
    from the paper forces) and the min-pressure objective (from the fixture's own start) give
    the same least supply where the arms' poses settle (x10: 11.04 bar), and neither gives a
    boundary where they do not (x1000: the paper's step says why, min-pressure's number is
    marked indicative and its answer not converged) -- never 1075 bar beside 526 bar."""
    base = (ROOT / "scenarios" / "experiment-2t.toml").read_text()
    path = tmp_path / "heavy.toml"
    path.write_text(base.replace("mass_kg = 2000\n", f"mass_kg = {mass_kg!r}\n"))
    out = {}
    for kind in ("paper", "min-pressure"):
        code, _ = _run(capsys, "solve", path, "--objective", kind, "--json", tmp_path / kind)
        out[kind] = (code, _strict_json(tmp_path / kind))
    (paper_code, paper), (least_code, least) = out["paper"], out["min-pressure"]
    assert paper_code == 0
    if mass_kg == 2e4:
        assert least_code == 0 and least["min_supply_settled"] is True
        assert paper["min_supply_pressure_Pa"] == pytest.approx(least["min_supply_pressure_Pa"],
                                                                rel=1e-6)
    else:
        assert paper["capacity"] is None and "did not settle" in paper["capacity_error"]
        assert least_code == 1 and least["min_supply_settled"] is False


@pytest.mark.slow
def test_min_pressure_on_5000_clamps_answers_and_agrees_with_the_paper_step(tmp_path, capsys):
    """5000 clamps on one 50 m ring: the min-pressure chain from the closure start drifts off
    G x = w; it is retried from Eq. 14's forces and converges (exit 0), balancing the load to
    1e-9 of it, with the least supply the paper objective's capacity step finds from the
    paper forces (a second start)."""
    path = _big_ring(5000, tmp_path / "big.toml")
    least = {}
    for kind in ("min-pressure", "paper"):
        code, text = _run(capsys, "solve", path, "--objective", kind, "--json", tmp_path / kind)
        assert code == 0, text[-2000:]
        least[kind] = _strict_json(tmp_path / kind)["min_supply_pressure_Pa"]
    data = _strict_json(tmp_path / "min-pressure")
    problem = twin.load_scenario(path).problem()
    x = problem.from_object_frame(np.array([c["force_N"] for c in data["clamps"]]))
    assert problem.equilibrium_residual_N(x) <= 1e-9 * problem.load_norm_N()
    assert least["min-pressure"] == pytest.approx(least["paper"], rel=1e-6)
