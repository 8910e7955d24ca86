"""Optional system packages: a test that needs one skips, naming it and its install command.

The README's test command must pass on a machine with only the README's prerequisites, so a
test that needs a system library or program asks for it through one of the ``require_*``
helpers below. Each returns what it loaded (a module, a path) or calls ``pytest.skip`` with
the reason the loader gave (``ImportError``, ``OSError`` of a missing shared library, a
program that will not start: whatever it raised) and the command that installs the package.
:data:`PACKAGES` is the one list of them; the README's "Optional system packages" quotes it.
"""

from __future__ import annotations

import ctypes.util
import glob
import importlib
import shutil
import subprocess
from dataclasses import dataclass

import pytest


@dataclass(frozen=True)
class SystemPackage:
    """A Debian package some tests need, what it unlocks and how to install it."""

    packages: str  # Debian package names, space-separated
    unlocks: str

    @property
    def install(self) -> str:
        return f"apt-get install -y {self.packages}"

    def skip(self, reason: str):
        """Skip the calling test: ``reason``, then the package and its install command."""
        pytest.skip(f"{reason}; needs {self.packages} ({self.install})")


PACKAGES = {
    "tbb": SystemPackage("libtbb12", "the ecos co-simulation engine (the ecospy wheel's C++ "
                         "ecos) runs the native FMUs without Python"),
    "valgrind": SystemPackage("valgrind", "the FMU memory test (no invalid access, no leak, no "
                              "allocation per step)"),
    "vulkan": SystemPackage("mesa-vulkan-drivers libvulkan1", "the headless Rerun viewer: "
                            "screenshots of the recordings (twin record --screenshots)"),
    "wine": SystemPackage("wine64", "the Windows FMU binaries run under wine"),
    "qemu-arm64": SystemPackage("qemu-user libc6-arm64-cross", "the aarch64 Linux FMU "
                                "binaries run under qemu-aarch64"),
}
"""Key -> the package(s); the keys are what the tests pass to the ``require_*`` helpers."""


def require_import(module: str, package: str):
    """``importlib.import_module(module)``, or skip when loading it fails in any way (a Python
    package that loads a shared library raises OSError, not ImportError, when it is missing).
    A module that is not installed at all is a pip extra, said as such."""
    try:
        return importlib.import_module(module)
    except ModuleNotFoundError as exc:
        if exc.name == module.split(".")[0]:
            pytest.skip(f"{module} is not installed (pip install -e '.[test]')")
        PACKAGES[package].skip(f"import {module} failed: {type(exc).__name__}: {exc}")
    except Exception as exc:  # noqa: BLE001 - whatever the loader raises is a reason to skip
        PACKAGES[package].skip(f"import {module} failed: {type(exc).__name__}: {exc}")


def require_program(name: str, package: str) -> str:
    """The path of program ``name`` on PATH, or skip."""
    path = shutil.which(name)
    if path is None:
        PACKAGES[package].skip(f"{name} is not installed")
    return path


def require_runs(command: list[str], package: str, timeout: float = 60) -> None:
    """Skip unless ``command`` starts and exits 0 (a binary whose shared libraries are missing
    exits 127 with the loader's message, which becomes the reason)."""
    try:
        done = subprocess.run(command, capture_output=True, text=True, timeout=timeout,
                              check=False)
    except (OSError, subprocess.TimeoutExpired) as exc:
        PACKAGES[package].skip(f"{command[0]} does not start: {type(exc).__name__}: {exc}")
    if done.returncode != 0:
        said = (done.stderr or done.stdout).strip().splitlines()
        PACKAGES[package].skip(f"{command[0]} exits {done.returncode}: "
                               f"{said[-1] if said else 'no message'}")


def has_vulkan() -> bool:
    """A Vulkan loader and at least one installable client driver (ICD)."""
    return bool(ctypes.util.find_library("vulkan")) and bool(
        glob.glob("/usr/share/vulkan/icd.d/*.json")
    )


def require_vulkan() -> None:
    """Skip unless the headless viewer can find a Vulkan driver."""
    if not has_vulkan():
        PACKAGES["vulkan"].skip("no Vulkan loader or driver for the headless Rerun viewer")
