"""The binaries of a native FMU, one per platform, and its zip.

:func:`compile_binaries` compiles the FMU's ``sources/`` (:mod:`twin.fmu.sources`) for each
requested platform (:mod:`twin.fmu.compiler`: zig for every target, the host's compiler as
the native fallback) into ``binaries/<folder>/<modelIdentifier><suffix>``: the FMI 2.0 or
3.0 folder name of the platform, and for FMI 2.0 one universal ``darwin64`` binary holding
both Mac slices. :func:`write_zip` writes the members with fixed dates and order.
"""

from __future__ import annotations

import tempfile
import time
import zipfile
from collections.abc import Callable
from pathlib import Path

from . import compiler
from .sources import compiled_files, fmi_headers_dir


def binary_name(platform: compiler.Platform, fmi: int, identifier: str) -> str | None:
    """The zip member of ``platform``'s binary (None: an FMI 2.0 Mac slice, inside
    ``darwin64``)."""
    folder = platform.folder(fmi)
    return None if folder is None else f"binaries/{folder}/{identifier}{platform.suffix}"


def compile_binaries(files: dict[str, bytes], identifier: str, fmi: int,
                     platforms: list[compiler.Platform],
                     progress: Callable[[str], None] | None = None) -> dict[str, bytes]:
    """``binaries/...`` members for ``platforms``, compiled from ``files`` (``sources/``).

    ``progress(text)`` is told of each platform as it starts and ends (with its time).

    Raises:
        CompilerError: a platform has no toolchain here, or its compile fails.
    """
    members: dict[str, bytes] = {}
    slices: dict[str, bytes] = {}
    with tempfile.TemporaryDirectory(prefix="twin_native_") as tmp:
        tmp = Path(tmp)
        (tmp / "sources").mkdir()
        for name, data in files.items():
            (tmp / "sources" / name).write_bytes(data)
        c_files = [tmp / "sources" / n for n in compiled_files(files)]
        for platform in platforms:
            where = tmp / platform.name
            where.mkdir()
            start = time.perf_counter()
            if progress:
                progress(f"compiling {identifier} for {platform.name} ...")
            library = compiler.compile_library(
                c_files, [tmp / "sources"], where / f"{identifier}{platform.suffix}",
                target=platform, system_dirs=(fmi_headers_dir(),))
            if progress:
                progress(f"compiled {identifier} for {platform.name} in "
                         f"{time.perf_counter() - start:.1f} s")
            member = binary_name(platform, fmi, identifier)
            if fmi == 2 and platform.system == "darwin":
                slices[platform.machine] = library.read_bytes()
            else:
                members[member] = library.read_bytes()
    if slices:
        name = f"binaries/darwin64/{identifier}.dylib"
        members[name] = (next(iter(slices.values())) if len(slices) == 1
                         else compiler.universal_binary(dict(sorted(slices.items(),
                                                                    reverse=True))))
    return members


def write_zip(members: dict[str, bytes], target: Path) -> None:
    """Write the FMU zip: deflated, fixed dates, sorted members, mode 0644 (0755 binaries)."""
    with zipfile.ZipFile(target, "w", zipfile.ZIP_DEFLATED, compresslevel=9) as z:
        for name in sorted(members):
            info = zipfile.ZipInfo(name, date_time=(1980, 1, 1, 0, 0, 0))
            info.compress_type = zipfile.ZIP_DEFLATED
            info.external_attr = (0o755 if name.startswith("binaries/") else 0o644) << 16
            z.writestr(info, members[name])
