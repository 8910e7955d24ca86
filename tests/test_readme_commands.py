"""Every command the README shows leaves the checkout clean: `git status` says nothing after them.

The README's bash blocks are run as they are, block by block, in a copy of the working tree
that is its own git repository, with this environment's `twin` on the PATH. Left out: the
commands that install (`./quickstart`'s pip, `pip install`, `apt-get`), the test command
itself, the commands the README names as the ways to refresh committed files (`twin docs`,
`twin record --out recordings`, `sh fmu/build.sh`, a benchmark's `--save`, an explicit
`-o fmu/...`), and the long fastest-roll study, whose output folder is checked to be ignored
instead. `./quickstart` is run as what it runs, `twin demo`.
"""

from __future__ import annotations

import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

INSTALLS = ("pip install", "apt-get", "python -m venv", ".venv/bin/python -m pytest",
            "python -m pytest", "ruff ")
REFRESHES = ("twin docs", "sh fmu/build.sh", "--save", "-o fmu/", "--out recordings",
             "--out docs")
LONG = {"twin study studies/fastest-roll.toml": "out/fastest-roll"}


def bash_blocks(text: str) -> list[str]:
    return re.findall(r"```bash\n(.*?)```", text, flags=re.DOTALL)


def runnable(block: str) -> tuple[str, list[str]]:
    """The block without the lines left out (see the module docstring), and those lines."""
    kept, left = [], []
    for line in block.splitlines():
        command = line.split("#", 1)[0].strip()
        if not command:
            continue
        if command == "./quickstart":
            kept.append("twin demo")
        elif any(command.startswith(p) or f" {p}" in command for p in INSTALLS) or any(
                r in command for r in REFRESHES) or any(command.startswith(c) for c in LONG):
            left.append(command)
        else:
            kept.append(line)
    return "\n".join(kept), left


def _copy_tree(root: Path, where: Path) -> Path:
    """The working tree's tracked files, as a fresh repository with one commit."""
    files = subprocess.run(["git", "ls-files", "-z"], cwd=root, capture_output=True,
                           check=True).stdout.decode().split("\0")
    for rel in filter(None, files):
        source = root / rel
        if source.is_file():
            (where / rel).parent.mkdir(parents=True, exist_ok=True)
            shutil.copy2(source, where / rel)
    git = ["git", "-c", "user.name=t", "-c", "user.email=t@t", "-c", "commit.gpgsign=false"]
    subprocess.run(["git", "init", "-q"], cwd=where, check=True)
    subprocess.run(["git", "add", "-A"], cwd=where, check=True)
    subprocess.run([*git, "commit", "-qm", "copy"], cwd=where, check=True)
    return where


def test_the_readme_blocks_are_read_as_expected(root):
    blocks = [runnable(b) for b in bash_blocks((root / "README.md").read_text())]
    kept = "\n".join(k for k, _ in blocks)
    left = [c for _, cs in blocks for c in cs]
    assert kept.startswith("twin demo\n")
    assert "twin solve scenarios/paper-15t.toml" in kept and "twin study" in kept
    assert any(c.startswith("twin docs") for c in left)
    assert not any(c.startswith("twin solve") for c in left)


@pytest.mark.slow
def test_the_readme_commands_leave_git_status_clean(root, tmp_path):
    copy = _copy_tree(root, tmp_path / "clone")
    bin_dir = str(Path(sys.executable).parent)
    env = {**os.environ, "PATH": f"{bin_dir}{os.pathsep}{os.environ.get('PATH', '')}",
           "TWIN_QUIET": "1", "MPLBACKEND": "Agg"}
    ran = []
    for block in bash_blocks((root / "README.md").read_text()):
        script, _ = runnable(block)
        if not script:
            continue
        done = subprocess.run(["bash", "-c", script], cwd=copy, env=env, capture_output=True,
                              text=True, timeout=1800, check=False)
        assert "Traceback" not in done.stderr, f"{script}\n{done.stderr[-3000:]}"
        ran.append(script)
    assert len(ran) >= 6
    status = subprocess.run(["git", "status", "--porcelain", "--untracked-files=all"], cwd=copy,
                            capture_output=True, text=True, check=True).stdout
    assert status == "", f"the README's commands changed or left files:\n{status}"
    for folder in LONG.values():
        ignored = subprocess.run(["git", "check-ignore", "-q", f"{folder}/results.csv"],
                                 cwd=copy, check=False)
        assert ignored.returncode == 0, f"{folder} is not ignored by git"
