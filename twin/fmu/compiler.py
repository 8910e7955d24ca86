"""The platforms a native FMU ships binaries for, and the C toolchains that build them.

=================  ===============  ===================  ================================
platform           FMI 2.0 folder   FMI 3.0 folder       built with
=================  ===============  ===================  ================================
``linux64``        ``linux64``      ``x86_64-linux``     zig, ``x86_64-linux-gnu.2.17``
``win64``          ``win64``        ``x86_64-windows``   zig, ``x86_64-windows-gnu``
``aarch64-linux``  ``aarch64-linux`` ``aarch64-linux``   zig, ``aarch64-linux-gnu.2.17``
``darwin64``       ``darwin64``     ``x86_64-darwin``    zig, ``x86_64-macos``
``aarch64-darwin`` (in darwin64)    ``aarch64-darwin``   zig, ``aarch64-macos``
=================  ===============  ===================  ================================

The cross toolchain is the ``ziglang`` wheel (``python -m ziglang cc -target ...``): one
compiler for every target, with its own C libraries, so no system package is needed, and a
glibc floor of 2.17 (RHEL/CentOS 7) for the Linux binaries. FMI 2.0 names the platforms it
knows (``linux64``, ``win64``, ``darwin64``) and, since 2.0.4, allows the FMI 3.0 tuple for
the others (``aarch64-linux``); its ``darwin64`` binary is a universal Mach-O file holding
both Mac slices (:func:`universal_binary`). The host's own C compiler (``CC``, Python's
configured compiler, ``cc``, ``gcc``, ``clang``) stays the fallback for the native platform
when zig is missing; its binary needs the host's glibc.

Every binary is compiled from exactly the files that go into the FMU's ``sources/``
(C99, ``-O2``, warnings on and none allowed, hidden visibility, libm only).
"""

from __future__ import annotations

import os
import platform as _platform
import shlex
import shutil
import struct
import subprocess
import sys
import sysconfig
from dataclasses import dataclass
from pathlib import Path

from ..errors import CompilerError

FLAGS = ("-std=c99", "-O2", "-Wall", "-Wextra", "-pedantic", "-fPIC", "-fvisibility=hidden",
         "-shared")
ZIG_FLAGS = ("-fno-sanitize=undefined",)
"""zig's clang traps undefined behaviour in debug builds only; -O2 has none, but say so."""


@dataclass(frozen=True)
class Platform:
    """One binary platform of an FMU.

    Attributes:
        name: twin's name (``--platforms``): the FMI 2.0 folder, or the tuple where FMI 2.0
            has none.
        fmi2, fmi3: The ``binaries/`` folder under each FMI version (``fmi2`` None: the slice
            goes into the universal ``darwin64`` binary).
        zig_target: The ``-target`` of ``python -m ziglang cc``.
        suffix: The shared library's suffix.
        machine, system: Python's ``platform.machine()`` (normalised) and ``sys.platform`` of a
            host that runs it.
    """

    name: str
    fmi2: str | None
    fmi3: str
    zig_target: str
    suffix: str
    machine: str
    system: str

    def folder(self, fmi: int) -> str | None:
        return self.fmi2 if fmi == 2 else self.fmi3


PLATFORMS: dict[str, Platform] = {p.name: p for p in (
    Platform("linux64", "linux64", "x86_64-linux", "x86_64-linux-gnu.2.17", ".so", "x86_64",
             "linux"),
    Platform("win64", "win64", "x86_64-windows", "x86_64-windows-gnu", ".dll", "x86_64",
             "win32"),
    Platform("aarch64-linux", "aarch64-linux", "aarch64-linux", "aarch64-linux-gnu.2.17", ".so",
             "aarch64", "linux"),
    Platform("darwin64", "darwin64", "x86_64-darwin", "x86_64-macos", ".dylib", "x86_64",
             "darwin"),
    Platform("aarch64-darwin", None, "aarch64-darwin", "aarch64-macos", ".dylib", "aarch64",
             "darwin"),
)}
"""Every platform twin can build, by name."""

GLIBC_FLOOR = (2, 17)
"""The newest glibc symbol version a Linux binary may need (RHEL/CentOS 7)."""


def _machine() -> str:
    machine = _platform.machine().lower()
    return {"amd64": "x86_64", "x64": "x86_64", "arm64": "aarch64"}.get(machine, machine)


def host_platform() -> Platform | None:
    """The platform of this machine, or None if twin builds none for it."""
    for p in PLATFORMS.values():
        if p.machine == _machine() and sys.platform.startswith(p.system):
            return p
    return None


def parse_platforms(text: str | None) -> list[Platform]:
    """``--platforms``: ``all``, ``native`` (default: this machine's) or a comma list of names.

    Raises:
        CompilerError: an unknown name (the message lists the known ones).
    """
    if text is None or text == "native":
        host = host_platform()
        if host is None:
            raise CompilerError(f"this machine ({_machine()}, {sys.platform}) is none of the "
                                f"FMU platforms ({', '.join(PLATFORMS)}); give --platforms")
        return [host]
    if text == "all":
        return list(PLATFORMS.values())
    names = [n.strip() for n in text.split(",") if n.strip()]
    unknown = [n for n in names if n not in PLATFORMS]
    if unknown or not names:
        raise CompilerError(f"--platforms {text!r}: unknown platform(s) "
                            f"{', '.join(unknown) or '(none given)'}; known: all, native, "
                            f"{', '.join(PLATFORMS)}")
    return [PLATFORMS[n] for n in dict.fromkeys(names)]


def zig_command() -> list[str] | None:
    """``python -m ziglang cc`` when the ziglang wheel is installed, else None."""
    import importlib.util

    if importlib.util.find_spec("ziglang") is None:
        return None
    return [sys.executable, "-m", "ziglang", "cc"]


def find_compiler() -> list[str]:
    """The host's C compiler command (a list: ``CC`` may carry options), or CompilerError."""
    candidates = []
    if os.environ.get("CC"):
        candidates.append(os.environ["CC"])
    configured = sysconfig.get_config_var("CC")
    if configured:
        candidates.append(configured)
    candidates += ["cc", "gcc", "clang"]
    for candidate in candidates:
        words = shlex.split(candidate)
        if words and shutil.which(words[0]):
            return words
    raise CompilerError(
        "no C compiler found (tried the ziglang wheel, $CC, Python's configured CC, cc, gcc, "
        "clang): the native FMU compiles its binary at build time; pip install ziglang (or "
        "install one, e.g. apt-get install gcc)")


def toolchain(target: Platform, prefer_host: bool = False) -> tuple[list[str], str]:
    """The compiler command for ``target`` and its name (``zig <target>`` or ``host cc``).

    zig first (the glibc 2.17 floor); the host's compiler for the host's own platform when
    zig is missing (or ``prefer_host``).

    Raises:
        CompilerError: no toolchain builds ``target`` here (the message says how to get one).
    """
    native = target == host_platform()
    zig = zig_command()
    if native and (prefer_host or zig is None):
        return find_compiler(), "host cc"
    if zig is None:
        raise CompilerError(f"platform {target.name}: cross-compiling needs the ziglang wheel "
                            "(pip install ziglang, or pip install 'twin[fmu]')")
    return [*zig, "-target", target.zig_target, *ZIG_FLAGS], f"zig {target.zig_target}"


def compile_library(sources: list[Path], include_dirs: list[Path], output: Path,
                    export_all: bool = False, target: Platform | None = None,
                    prefer_host: bool = False, system_dirs: tuple[Path, ...] = ()) -> Path:
    """Compile C sources into the shared library ``output``; CompilerError with its output.

    Args:
        include_dirs: ``-I`` folders (the FMU's ``sources/``).
        system_dirs: ``-isystem`` folders: the FMI standard's headers, whose own warnings
            (clang's -Wstrict-prototypes in fmi3FunctionTypes.h) are not the FMU's.
        target: The platform (default: this machine's, with the host compiler).
        export_all: Export every function (for tests calling internals through ctypes),
            not only the FMI ones (only the compiler flag: ``FMU_INTERNAL`` still hides).
        prefer_host: Use the host's compiler for the host's platform even if zig is there.
    """
    if target is None:
        target, prefer_host = host_platform(), True
        if target is None:
            raise CompilerError(f"no FMU platform for this machine ({_machine()})")
    compiler, name = toolchain(target, prefer_host)
    flags = [f for f in FLAGS if not (export_all and f.startswith("-fvisibility"))]
    if target.system == "win32":
        flags = [f for f in flags if f != "-fPIC"]  # every Windows DLL is position-independent
    command = [*compiler, *flags, *[f"-I{d}" for d in include_dirs],
               *[a for d in system_dirs for a in ("-isystem", str(d))],
               *map(str, sources), "-o", str(output), "-lm"]
    if target.system == "win32":
        command.remove("-lm")  # the C runtime has the math functions
    env = dict(os.environ)
    if name.startswith("zig"):
        env.setdefault("ZIG_GLOBAL_CACHE_DIR", str(zig_cache_dir()))
    try:
        done = subprocess.run(command, capture_output=True, text=True, timeout=1800,
                              check=False, cwd=output.parent, env=env)
    except (OSError, subprocess.SubprocessError) as exc:
        raise CompilerError(f"the C compiler could not run ({name}: {' '.join(command[:4])}): "
                            f"{exc}") from exc
    if done.returncode != 0:
        raise CompilerError(f"compiling the FMU's sources for {target.name} failed ({name}, "
                            f"exit {done.returncode}):\n{' '.join(command)}\n"
                            f"{done.stderr.strip()}")
    if done.stderr.strip():
        raise CompilerError(f"the FMU's sources compile with warnings for {target.name} "
                            f"({name}; they must not):\n{done.stderr.strip()}")
    return output


def zig_cache_dir() -> Path:
    """zig's cache (its C libraries, built once per target: the Windows one takes minutes the
    first time): ``$ZIG_GLOBAL_CACHE_DIR``, else ``~/.cache/zig``."""
    return Path(os.environ.get("ZIG_GLOBAL_CACHE_DIR") or Path.home() / ".cache" / "zig")


_CPU = {"x86_64": (0x01000007, 3), "aarch64": (0x0100000C, 0)}
"""Mach-O (cputype, cpusubtype) of each machine."""


def universal_binary(slices: dict[str, bytes]) -> bytes:
    """A universal ("fat") Mach-O file of thin slices by machine (``x86_64``, ``aarch64``):
    the FMI 2.0 ``darwin64`` binary, which both kinds of Mac load (what ``lipo -create``
    writes: big-endian header, each slice aligned to 2^14 bytes)."""
    align = 14
    header = struct.pack(">II", 0xCAFEBABE, len(slices))
    offset = -(-(len(header) + 20 * len(slices)) // (1 << align)) * (1 << align)
    entries, body = [], b""
    for machine, data in slices.items():
        cpu, sub = _CPU[machine]
        entries.append(struct.pack(">iiIII", cpu, sub, offset, len(data), align))
        pad = -(-len(data) // (1 << align)) * (1 << align)
        body += data + b"\0" * (pad - len(data))
        offset += pad
    first = header + b"".join(entries)
    return first + b"\0" * (-(-len(first) // (1 << align)) * (1 << align) - len(first)) + body
