"""Issue 16: no traceback on any input, outputs that never clobber, a scale-free verdict.

The corpus in ``tests/data/bad/`` (``cases.toml`` lists each file's exit code and message)
goes through ``twin solve``; the other cases build their inputs here.
"""

from __future__ import annotations

import os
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

BAD = Path(__file__).parent / "data" / "bad"
CASES = tomllib.loads((BAD / "cases.toml").read_text(encoding="utf-8"))["cases"]
PAPER = Path(__file__).resolve().parents[1] / "scenarios" / "paper-15t.toml"


def _run(capsys, *argv) -> tuple[int, str]:
    """Exit code and everything printed, of ``twin ARGV`` run in this process."""
    code = main([str(a) for a in argv])
    out = capsys.readouterr()
    return code, out.out + out.err


@pytest.mark.parametrize("name", sorted(CASES))
def test_each_bad_file_exits_with_its_code_and_message(name, capsys):
    """Every file of the corpus: the expected exit code and phrase, no exception escapes."""
    code, text = _run(capsys, "solve", BAD / name)
    assert code == CASES[name]["exit"], text
    assert CASES[name]["phrase"] in text


def test_the_corpus_lists_every_file():
    """No file in tests/data/bad goes untested."""
    assert sorted(p.name for p in BAD.glob("*.toml") if p.name != "cases.toml") == sorted(CASES)


@pytest.mark.parametrize("verb", [("study",), ("fmu", "build")])
def test_non_utf8_input_is_bad_input_for_every_verb(verb, capsys, tmp_path):
    """twin study and twin fmu build name the file too (not a UnicodeDecodeError)."""
    extra = ["-o", tmp_path / "x.fmu"] if verb[0] == "fmu" else []
    code, text = _run(capsys, *verb, BAD / "not-utf8.toml", *extra)
    assert code == 2 and "is not UTF-8 text" in text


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
    assert f"cannot write {target}: {reason}" in text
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
