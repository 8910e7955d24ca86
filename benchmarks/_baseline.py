"""Another commit of twin, installed beside this one, for figures measured in the same run.

A benchmark that compares with an earlier version (``--against main``) installs that commit
once into ``out/baseline/<commit>/`` (``git archive`` of the commit, then ``pip install
--no-deps --target``: its own extension, compiled by its own build), and runs its measurement
in a child process whose ``PYTHONPATH`` starts there, alternating with a child of this
checkout, so that both see the same machine state. Only twin itself comes from the baseline;
numpy, scipy and the rest are this environment's.

    from _baseline import install, measure
    site = install("main")                # path of the installed baseline (cached)
    figures = measure(site, script, args)  # the JSON the script's --emit mode prints
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
import tarfile
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
CACHE = ROOT / "out" / "baseline"


def commit_of(ref: str) -> str:
    """The full commit id of a git ref of this repository."""
    return subprocess.run(["git", "rev-parse", "--verify", f"{ref}^{{commit}}"], cwd=ROOT,
                          check=True, capture_output=True, text=True).stdout.strip()


def install(ref: str) -> Path:
    """twin at ``ref`` installed into out/baseline/<commit>/site (once; reused after)."""
    commit = commit_of(ref)
    site = CACHE / commit[:12] / "site"
    if (site / "twin").is_dir():
        return site
    with tempfile.TemporaryDirectory() as tmp:
        archive = Path(tmp) / "src.tar"
        subprocess.run(["git", "archive", "--format=tar", "-o", str(archive), commit], cwd=ROOT,
                       check=True)
        source = Path(tmp) / "src"
        with tarfile.open(archive) as tar:
            tar.extractall(source, filter="data")
        print(f"installing the baseline {ref} ({commit[:12]}) into {site} ...", file=sys.stderr)
        subprocess.run([sys.executable, "-m", "pip", "install", "--quiet", "--no-deps",
                        "--target", str(site), str(source)], check=True)
    return site


def measure(site: Path | None, script: Path, args: list[str]) -> dict:
    """Run ``script --emit ARGS`` with twin from ``site`` (None: this checkout); its JSON."""
    env = dict(os.environ)
    if site is not None:
        env["PYTHONPATH"] = os.pathsep.join([str(site), *filter(None, [env.get("PYTHONPATH")])])
    run = subprocess.run([sys.executable, str(script), "--emit", *args], env=env, check=True,
                         capture_output=True, text=True, cwd=ROOT)
    return json.loads(run.stdout.strip().splitlines()[-1])


def alternate(site: Path, script: Path, args: list[str], rounds: int) -> tuple[dict, dict]:
    """(this checkout's, the baseline's) figures: each the best of ``rounds`` runs, the two
    alternating so that both meet the same load on a shared machine (best: noise only ever
    slows a run down)."""
    mine: list[dict] = []
    theirs: list[dict] = []
    for _ in range(rounds):
        theirs.append(measure(site, script, args))
        mine.append(measure(None, script, args))
    return _best(mine), _best(theirs)


def _best(runs: list[dict]) -> dict:
    """Per figure the best run: the least time (keys ending in ``_ms`` or ``_us``), else the
    largest value (rates such as the real-time factor)."""
    best = {}
    for key in runs[0]:
        values = [r[key] for r in runs if r.get(key) is not None]
        if not values:
            best[key] = None
        elif key.endswith(("_ms", "_us", "_s")):
            best[key] = min(values)
        else:
            best[key] = max(values)
    return best
