"""tests/_system.py: a missing system package is a skip with the loader's reason and the
install command, whatever the loader raised; a missing pip package names the extra."""

from __future__ import annotations

import importlib

import pytest
from _system import PACKAGES, require_import, require_program, require_runs


def _skip_reason(call) -> str:
    with pytest.raises(pytest.skip.Exception) as skipped:
        call()
    return str(skipped.value)


def test_an_oserror_of_a_missing_shared_library_is_a_skip(monkeypatch):
    """ecospy without libtbb12 raises OSError at import, not ImportError."""
    def broken(name):
        raise OSError("libtbb.so.12: cannot open shared object file: No such file or directory")

    monkeypatch.setattr(importlib, "import_module", broken)
    reason = _skip_reason(lambda: require_import("ecospy", "tbb"))
    assert "OSError: libtbb.so.12" in reason and "apt-get install -y libtbb12" in reason


def test_any_loader_error_is_a_skip_and_a_missing_module_names_the_extra(monkeypatch):
    def broken(name):
        raise RuntimeError("the wheel's binary is for another CPU")

    monkeypatch.setattr(importlib, "import_module", broken)
    assert "RuntimeError" in _skip_reason(lambda: require_import("ecospy", "tbb"))
    monkeypatch.undo()
    reason = _skip_reason(lambda: require_import("no_such_module_here", "tbb"))
    assert "is not installed" in reason and "pip install" in reason


def test_a_missing_program_or_one_that_will_not_start_is_a_skip(tmp_path):
    reason = _skip_reason(lambda: require_program("no-such-program-here", "valgrind"))
    assert "no-such-program-here is not installed" in reason
    assert "apt-get install -y valgrind" in reason
    script = tmp_path / "ecos"
    script.write_text("#!/bin/sh\necho 'error while loading shared libraries: libtbb.so.12' >&2\n"
                      "exit 127\n")
    script.chmod(0o755)
    reason = _skip_reason(lambda: require_runs([str(script), "--version"], "tbb"))
    assert "exits 127" in reason and "libtbb.so.12" in reason and "libtbb12" in reason


def test_every_optional_package_says_what_it_unlocks_and_the_readme_lists_it(root):
    readme = (root / "README.md").read_text()
    for package in PACKAGES.values():
        assert package.unlocks and package.install.startswith("apt-get install -y ")
        assert f"`{package.packages}`" in readme, package.packages
