"""Run an FMU's binary on its own platform from this Linux machine: a plain C master, emulated.

One C master (``twin/data/fmu/master.c``, kernel32 only on Windows, dlopen elsewhere),
cross-compiled with zig, loads one binary of an FMU, runs a job (values, inputs row by row,
the outputs to read) as fmpy's ``simulate_fmu`` does, and writes what it read:

============================  =============================================================
binary                        host that runs it here
============================  =============================================================
``win64``, ``x86_64-windows`` the Windows master under wine (``/usr/lib/wine/wine64``)
``aarch64-linux``             the aarch64 master under ``qemu-aarch64 -L /usr/aarch64-linux-gnu``
``linux64``, ``x86_64-linux`` the x86-64 master (glibc 2.17 build) under the loader of
                              Debian 11's glibc 2.31 (``fmu/old-glibc.sh``), and natively
``darwin64``, ``*-darwin``    none (no macOS here): its exports are checked, not its run
============================  =============================================================

:func:`hosts` says which of these this machine has, and why not; :func:`run_binary` runs one.
"""

from __future__ import annotations

import os
import shutil
import struct
import subprocess
import time
import zipfile
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..errors import FmuError
from .compiler import zig_cache_dir, zig_command

MASTER = Path(__file__).resolve().parents[1] / "data" / "fmu" / "master.c"
WINE = "/usr/lib/wine/wine64"
AARCH64_ROOT = Path("/usr/aarch64-linux-gnu")
TYPES = {"Real": 0, "Float64": 0, "Integer": 1, "Int32": 1, "Boolean": 2}


def old_glibc_root() -> Path:
    """Where ``fmu/old-glibc.sh`` unpacks Debian 11's glibc: ``$TWIN_OLD_GLIBC``, else
    ``$XDG_CACHE_HOME/twin/debian11-glibc`` (``~/.cache``)."""
    if os.environ.get("TWIN_OLD_GLIBC"):
        return Path(os.environ["TWIN_OLD_GLIBC"])
    cache = Path(os.environ.get("XDG_CACHE_HOME") or Path.home() / ".cache")
    return cache / "twin" / "debian11-glibc"


@dataclass(frozen=True)
class Host:
    """How this machine runs one kind of binary.

    Attributes:
        name: What runs it (``wine``, ``qemu-aarch64``, ``glibc 2.31 loader``, ``native``).
        master: The master's key in :func:`build_masters`.
        prefix: The command before the master (the emulator or the loader).
        missing: Why it cannot run here, with the install command ("" if it can).
    """

    name: str
    master: str
    prefix: tuple[str, ...]
    missing: str = ""


def hosts() -> dict[str, Host]:
    """The host of each binary folder (FMI 2.0 and 3.0 names), available or not."""
    wine = Host("wine", "win64", (WINE,),
                "" if os.access(WINE, os.X_OK) else f"no {WINE} (apt-get install -y wine64)")
    qemu = shutil.which("qemu-aarch64")
    arm = Host("qemu-aarch64", "aarch64-linux",
               (qemu or "qemu-aarch64", "-L", str(AARCH64_ROOT)),
               "" if qemu and (AARCH64_ROOT / "lib" / "ld-linux-aarch64.so.1").exists()
               else "no qemu-aarch64 or aarch64 C library "
                    "(apt-get install -y qemu-user libc6-arm64-cross)")
    loader = old_glibc_root() / "lib" / "x86_64-linux-gnu" / "ld-linux-x86-64.so.2"
    old = Host("glibc 2.31 loader (Debian 11)", "linux64",
               (str(loader), "--library-path", str(loader.parent)),
               "" if loader.exists() else f"no Debian 11 glibc at {loader.parent} "
                                          "(sh fmu/old-glibc.sh)")
    return {"win64": wine, "x86_64-windows": wine, "aarch64-linux": arm,
            "linux64": old, "x86_64-linux": old}


def native_host() -> Host:
    """The x86-64 master run directly (this machine's glibc)."""
    return Host("native", "linux64", ())


def build_masters(where: Path) -> dict[str, Path]:
    """The master for Windows, aarch64-linux and x86_64-linux (glibc 2.17), built with zig in
    ``where`` (a second each: the Windows one needs no C runtime).

    Raises:
        FmuError: zig is missing or a build fails.
    """
    zig = zig_command()
    if zig is None:
        raise FmuError("the platform master is built with the ziglang wheel (pip install ziglang)")
    env = {**os.environ}
    env.setdefault("ZIG_GLOBAL_CACHE_DIR", str(zig_cache_dir()))
    jobs = {
        "win64": ["-target", "x86_64-windows-gnu", "-nostdlib", "-lkernel32",
                  "-Wl,--entry=start", "-o", "master.exe"],
        "aarch64-linux": ["-target", "aarch64-linux-gnu.2.17", "-ldl", "-o", "master-aarch64"],
        "linux64": ["-target", "x86_64-linux-gnu.2.17", "-ldl", "-o", "master-x86_64"],
    }
    out = {}
    for name, flags in jobs.items():
        done = subprocess.run([*zig, "-std=c99", "-O1", "-Wall", "-Wextra", str(MASTER), *flags],
                              cwd=where, capture_output=True, text=True, timeout=600, env=env,
                              check=False)
        if done.returncode != 0 or done.stderr.strip():
            raise FmuError(f"building the {name} master failed:\n{done.stderr.strip()}")
        out[name] = where / flags[-1]
    return out


def _text(value: str) -> bytes:
    data = value.encode() + b"\0"
    data += b"\0" * (-len(data) % 8)
    return struct.pack("<I", len(data)) + data


def write_job(path: Path, md, library: str, inputs: dict, outputs: list[str], times,
              values: dict | None = None) -> None:
    """``job.bin`` for master.c (see its header): values set in Initialization Mode, every
    input's row, the outputs to read."""
    variables = {v.name: v for v in md.modelVariables}
    ins, values = list(inputs), values or {}
    rows = (np.column_stack([inputs[n] for n in ins]) if ins else np.zeros((len(times), 0)))
    token = md.guid if md.fmiVersion.startswith("2") else md.instantiationToken
    data = b"TWINJOB1" + struct.pack("<5I", int(md.fmiVersion[0]), len(values), len(ins),
                                     len(outputs), len(times))
    data += struct.pack("<2d", float(times[0]), float(times[1] - times[0]))
    data += _text(library) + _text(token)
    for name, value in values.items():
        v = variables[name]
        data += struct.pack("<2Id", TYPES[v.type], v.valueReference, float(value))
    for name in ins + outputs:
        data += struct.pack("<2I", TYPES[variables[name].type], variables[name].valueReference)
    data += np.ascontiguousarray(rows, dtype="<f8").tobytes()
    path.write_bytes(data)


def read_result(path: Path) -> np.ndarray:
    """(rows, 1 + outputs): the worst status of each row's calls, then the values."""
    data = path.read_bytes()
    if data[:8] != b"TWINRES1":
        raise FmuError(f"{path}: not a master result")
    rows, count = struct.unpack("<2I", data[8:16])
    return np.frombuffer(data[16:], dtype="<f8").reshape(rows, count + 1)


@dataclass
class Run:
    """One run of a binary by the master: outputs by name (rows,), statuses (rows,) and the
    wall time [s] of the master's process (emulator start-up included)."""

    outputs: dict[str, np.ndarray]
    status: np.ndarray
    wall_s: float


def run_binary(fmu: Path, folder: str, host: Host, masters: dict[str, Path], where: Path,
               inputs: dict, outputs: list[str], times, values: dict | None = None) -> Run:
    """Run the binary of ``fmu`` in ``binaries/<folder>/`` under ``host`` in ``where``.

    Raises:
        FmuError: the host is missing (its reason), the FMU has no such binary, or the master
            fails (its exit code and the FMU's last messages).
    """
    from fmpy import read_model_description

    if host.missing:
        raise FmuError(f"{folder}: {host.missing}")
    md = read_model_description(str(fmu))
    with zipfile.ZipFile(fmu) as z:
        names = [n for n in z.namelist() if n.startswith(f"binaries/{folder}/")
                 and not n.endswith("/")]
        if not names:
            raise FmuError(f"{fmu}: no binaries/{folder}/")
        z.extractall(where / "fmu", members=names)
    library = where / "fmu" / names[0]
    master = shutil.copy(masters[host.master], where)
    path = ("Z:" + str(library).replace("/", "\\")) if host.master == "win64" else str(library)
    write_job(where / "job.bin", md, path, inputs, outputs, times, values)
    start = time.perf_counter()
    done = subprocess.run([*host.prefix, str(Path(master).resolve())], cwd=where,
                          capture_output=True, text=True, timeout=900,
                          env={**os.environ, "WINEDEBUG": "-all"}, check=False)
    wall = time.perf_counter() - start
    if done.returncode != 0:
        raise FmuError(f"{folder} under {host.name}: master exit {done.returncode}: "
                       f"{done.stderr.strip()[-1500:]}")
    result = read_result(where / "result.bin")
    return Run(dict(zip(outputs, result[:, 1:].T)), result[:, 0], wall)


def deviation(run: Run, reference: dict, kind: str) -> float:
    """Largest |run - reference| over the feasible rows, relative to the largest |reference|,
    of the outputs whose names hold ``kind`` (``_force``, ``pressure``)."""
    good = reference["feasible"] == 1.0
    names = [n for n in reference if kind in n and n != "min_supply_pressure"]
    scale = max(float(np.abs(reference[n][good]).max()) for n in names)
    return max(float(np.abs(run.outputs[n][good] - reference[n][good]).max())
               for n in names) / scale
