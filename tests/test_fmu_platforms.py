"""The shipped FMUs' binaries run on their platforms, not just link (issue 25).

One plain C master (``twin/data/fmu/master.c``, :mod:`twin.fmu.platforms`), built with the ziglang
wheel, runs the paper example's cross-check input (the build-time check's signal, 101
communication points) through the committed ``fmu/paper-15t.fmu`` (FMI 2.0) and
``fmu/paper-15t-fmi3.fmu`` (FMI 3.0):

- ``win64`` / ``x86_64-windows``: the master built for Windows (kernel32 only) under wine;
- ``aarch64-linux``: the master built for aarch64 (dynamically linked) under
  ``qemu-aarch64 -L /usr/aarch64-linux-gnu``;
- ``linux64`` / ``x86_64-linux``: the master under the loader of Debian 11's glibc 2.31
  (``fmu/old-glibc.sh`` unpacks it), and no symbol newer than GLIBC_2.17 in ``objdump -T``.

Each run's forces and pressures must equal the Python API's (``twin.solve`` warm-started row
by row, the Pinocchio arm statics) to 1e-8 of the largest value. Tools that are missing skip
their test with the reason and the command that installs them.
"""

from __future__ import annotations

import os
import re
import shutil
import struct
import subprocess
import sys
import zipfile
from pathlib import Path

import numpy as np
import pytest
from fmpy import read_model_description

ROOT = Path(__file__).resolve().parents[1]
COMMITTED = {2: ROOT / "fmu" / "paper-15t.fmu", 3: ROOT / "fmu" / "paper-15t-fmi3.fmu"}
TOLERANCE = 1e-8


def _committed(fmi: int, folder: str) -> Path:
    path = COMMITTED[fmi]
    if not path.is_file():
        pytest.skip(f"{path} is not built (run fmu/build.sh)")
    with zipfile.ZipFile(path) as z:
        if not any(n.startswith(f"binaries/{folder}/") for n in z.namelist()):
            pytest.skip(f"{path} carries no binaries/{folder} (run fmu/build.sh with zig)")
    return path


@pytest.fixture(scope="module")
def masters(tmp_path_factory) -> dict[str, Path]:
    """The master for Windows, aarch64-linux and x86_64-linux (glibc 2.17), built with zig."""
    from twin.fmu.compiler import zig_command
    from twin.fmu.platforms import build_masters

    if zig_command() is None:
        pytest.skip("the ziglang wheel is not installed (pip install ziglang)")
    return build_masters(tmp_path_factory.mktemp("master"))


@pytest.fixture(scope="module")
def reference(paper):
    """The cross-check input (every input's signal) and the API's answer for it."""
    from twin.fmu.crosscheck import _optimizer_reference, optimizer_signal
    from twin.fmu.models import OPTIMIZER_EXPERIMENT, _times
    from twin.fmu.variables import optimizer_variables

    variables = optimizer_variables(paper)
    times = _times(OPTIMIZER_EXPERIMENT)
    inputs = optimizer_signal(paper, variables, times)
    return times, inputs, _optimizer_reference(paper, variables, inputs, paper.count)


def _host(folder: str):
    from twin.fmu.platforms import hosts

    host = hosts()[folder]
    if host.missing:
        pytest.skip(f"{folder} cannot run here: {host.missing}")
    return host


def _check(fmi: int, folder: str, masters, reference, tmp_path, host=None) -> None:
    """Run the committed FMU's ``folder`` binary on the cross-check input; assert the API's
    forces and pressures to 1e-8 of the largest, feasible where the API is, no error."""
    from twin.fmu.platforms import deviation, run_binary

    host = host or _host(folder)
    fmu = _committed(fmi, folder)
    times, inputs, ref = reference
    outputs = [n for n in ref if n != "feasible"] + ["feasible", "status"]
    run = run_binary(fmu, folder, host, masters, tmp_path, inputs, outputs, times)
    assert np.all(run.status <= 1), "a call returned worse than a warning"
    good = ref["feasible"] == 1.0
    assert good.sum() > 90  # the paper load is held at almost every point
    np.testing.assert_array_equal(run.outputs["feasible"] != 0, good)
    for kind in ("_force", "pressure"):
        assert deviation(run, ref, kind) <= TOLERANCE, kind


@pytest.mark.parametrize("fmi", [2, 3])
def test_win64_binary_under_wine_gives_the_api_answer(masters, reference, tmp_path, fmi):
    """The Windows DLL, loaded and stepped by the Windows master under wine: forces and
    pressures equal the API's to 1e-8 of the largest."""
    _check(fmi, "win64" if fmi == 2 else "x86_64-windows", masters, reference, tmp_path)


@pytest.mark.parametrize("fmi", [2, 3])
def test_aarch64_binary_under_qemu_gives_the_api_answer(masters, reference, tmp_path, fmi):
    """The aarch64 .so, loaded by the aarch64 master under qemu-user: the API's answer to
    1e-8 of the largest."""
    _check(fmi, "aarch64-linux", masters, reference, tmp_path)


@pytest.mark.parametrize("fmi", [2, 3])
def test_linux64_binary_loads_with_debian_11_glibc(masters, reference, tmp_path, fmi):
    """Under the loader and C library of Debian 11 (glibc 2.31), the linux64 binary loads
    and gives the API's answer (and natively too)."""
    from twin.fmu.platforms import native_host, old_glibc_root

    folder = "linux64" if fmi == 2 else "x86_64-linux"
    host = _host(folder)
    assert (old_glibc_root() / "lib" / "x86_64-linux-gnu" / "libc-2.31.so").is_file()
    _check(fmi, folder, masters, reference, tmp_path / "old", host)
    _check(fmi, folder, masters, reference, tmp_path / "native", native_host())


def test_the_host_compilers_binary_does_not_load_with_debian_11_glibc(masters, tmp_path):
    """The negative control: the sources compiled by the host's compiler need the host's
    glibc (hypot@GLIBC_2.35, log@GLIBC_2.29 on Debian 12) and dlopen refuses them under 2.31."""
    from twin.fmu.compiler import compile_library
    from twin.fmu.platforms import write_job
    from twin.fmu.sources import compiled_files, fmi_headers_dir

    host = _host("linux64")
    fmu = _committed(2, "linux64")
    md = read_model_description(str(fmu))
    with zipfile.ZipFile(fmu) as z:
        z.extractall(tmp_path / "fmu")
    sources = tmp_path / "fmu" / "sources"
    files = compiled_files(sorted(p.name for p in sources.iterdir()))
    library = compile_library([sources / n for n in files], [sources], tmp_path / "host.so",
                              system_dirs=(fmi_headers_dir(),))
    if _glibc_needed(library) <= (2, 31):
        pytest.skip("this host's glibc is not newer than 2.31: no negative control here")
    write_job(tmp_path / "job.bin", md, str(library), {}, [], [0.0, 0.01])
    done = subprocess.run([*host.prefix, str(masters["linux64"])], cwd=tmp_path,
                          capture_output=True, text=True, timeout=60, check=False)
    assert done.returncode == 3 and "GLIBC_2.3" in done.stderr, done.stderr


def _unpack(fmu: Path, where: Path) -> Path:
    with zipfile.ZipFile(fmu) as z:
        z.extractall(where / "fmu")
    return where / "fmu"


def _glibc_needed(library: Path) -> tuple[int, ...]:
    """The newest GLIBC_x.y version a shared object references (readelf, any architecture)."""
    done = subprocess.run(["readelf", "-V", "-W", str(library)], capture_output=True, text=True,
                          check=True)
    versions = {tuple(int(x) for x in v.split(".")) for v in
                re.findall(r"GLIBC_(\d+(?:\.\d+)+)", done.stdout)}
    return max(versions, default=(0,))


@pytest.mark.parametrize("fmi", [2, 3])
def test_linux_binaries_need_nothing_newer_than_glibc_2_17(tmp_path, fmi):
    """objdump -T (readelf for aarch64) of every Linux binary: no symbol newer than 2.17."""
    from twin.fmu.compiler import GLIBC_FLOOR

    if not shutil.which("readelf"):
        pytest.skip("readelf is missing (apt-get install -y binutils)")
    unpacked = _unpack(_committed(fmi, "linux64" if fmi == 2 else "x86_64-linux"), tmp_path)
    libraries = [p for p in (unpacked / "binaries").rglob("*.so")]
    assert {p.parent.name for p in libraries} >= {"linux64" if fmi == 2 else "x86_64-linux"}
    for library in libraries:
        assert _glibc_needed(library) <= GLIBC_FLOOR, library
    x86 = next(p for p in libraries if p.parent.name in ("linux64", "x86_64-linux"))
    if shutil.which("objdump"):
        dump = subprocess.run(["objdump", "-T", str(x86)], capture_output=True, text=True,
                              check=True).stdout
        versions = re.findall(r"GLIBC_(\d+\.\d+)", dump)
        assert versions and max(tuple(map(int, v.split("."))) for v in versions) <= GLIBC_FLOOR


def _exports(library: Path) -> list[str] | None:
    """The exported function names of an ELF, PE or Mach-O library (None: no tool here)."""
    data = library.read_bytes()[:4]
    if data == b"\x7fELF":
        out = subprocess.run(["readelf", "--dyn-syms", "-W", str(library)], capture_output=True,
                             text=True, check=True).stdout
        return [f[7] for f in (line.split() for line in out.splitlines())
                if len(f) >= 8 and f[4] == "GLOBAL" and f[6] != "UND"]
    if data[:2] == b"MZ":
        if not shutil.which("objdump"):
            return None
        out = subprocess.run(["objdump", "-p", str(library)], capture_output=True, text=True,
                             check=True).stdout
        table = out.split("[Ordinal/Name Pointer] Table", 1)[1].split("\n\n", 1)[0]
        return re.findall(r"\]\s+(\w+)\s*$", table, re.MULTILINE)
    tool = shutil.which("llvm-objdump") or next(
        (str(p) for p in sorted(Path("/usr/lib").glob("llvm-*/bin/llvm-objdump"))), None)
    if tool is None:
        return None
    names = []
    for arch in ("x86_64", "arm64"):
        out = subprocess.run([tool, "--macho", "--exports-trie", f"--arch={arch}", str(library)],
                             capture_output=True, text=True, check=False).stdout
        names += re.findall(r"^0x[0-9A-F]+\s+_(\w+)", out, re.MULTILINE)
    return names


@pytest.mark.parametrize("fmi", [2, 3])
def test_every_binary_exports_only_the_fmi_functions(tmp_path, fmi):
    """ELF, PE and Mach-O: the exported functions are fmi2* / fmi3* (Mach-O's linker adds
    __mh_dylib_header and ___dso_handle), on every platform the FMU carries."""
    fmu = COMMITTED[fmi]
    if not fmu.is_file():
        pytest.skip(f"{fmu} is not built (run fmu/build.sh)")
    unpacked = _unpack(fmu, tmp_path)
    checked = 0
    for library in sorted(p for p in (unpacked / "binaries").rglob("*") if p.is_file()):
        names = _exports(library)
        if names is None:
            continue
        linker = {"_mh_dylib_header", "__dso_handle"}
        strange = [n for n in names if not n.startswith(f"fmi{fmi}") and n not in linker]
        assert not strange, f"{library}: {strange[:10]}"
        assert len([n for n in names if n.startswith(f"fmi{fmi}")]) >= 40, library
        checked += 1
    assert checked >= 1


def test_the_committed_fmus_carry_every_platform():
    """unzip -l: FMI 2.0 linux64, win64, aarch64-linux, darwin64 (both Mac slices); FMI 3.0
    the platform tuples; every shipped FMU the same."""
    expected = {2: {"linux64", "win64", "aarch64-linux", "darwin64"},
                3: {"x86_64-linux", "x86_64-windows", "aarch64-linux", "x86_64-darwin",
                    "aarch64-darwin"}}
    shipped = sorted((ROOT / "fmu").glob("*.fmu"))
    if not shipped:
        pytest.skip("fmu/ has no FMUs (run fmu/build.sh)")
    for path in shipped:
        fmi = int(read_model_description(str(path)).fmiVersion[0])
        with zipfile.ZipFile(path) as z:
            folders = {n.split("/")[1] for n in z.namelist() if n.startswith("binaries/")}
            assert folders == expected[fmi], path
            mac = [n for n in z.namelist() if n.startswith("binaries/darwin64/")]
            if mac:
                head = z.read(mac[0])[:8]
                assert struct.unpack(">II", head) == (0xCAFEBABE, 2)  # x86_64 and arm64


def test_universal_binary_layout():
    """The fat header lipo writes: magic, count, then (cpu, subtype, offset, size, align) per
    slice, each slice at a 2^14 boundary, bytes intact."""
    from twin.fmu.compiler import universal_binary

    fat = universal_binary({"x86_64": b"\xcf\xfa\xed\xfe" + b"a" * 100,
                            "aarch64": b"\xcf\xfa\xed\xfe" + b"b" * 5000})
    magic, count = struct.unpack(">II", fat[:8])
    assert (magic, count) == (0xCAFEBABE, 2)
    slices = [struct.unpack(">iiIII", fat[8 + 20 * i:28 + 20 * i]) for i in range(2)]
    assert [s[0] for s in slices] == [0x01000007, 0x0100000C]
    for (_, _, offset, size, align), fill in zip(slices, (b"a", b"b")):
        assert offset % (1 << align) == 0 and align == 14
        assert fat[offset:offset + size] == b"\xcf\xfa\xed\xfe" + fill * (size - 4)


def test_platform_names_and_errors():
    """--platforms: all, native, names; an unknown name lists the known ones."""
    from twin.errors import CompilerError
    from twin.fmu.compiler import PLATFORMS, parse_platforms

    assert [p.name for p in parse_platforms("all")] == list(PLATFORMS)
    assert [p.fmi3 for p in parse_platforms("win64,aarch64-linux")] == ["x86_64-windows",
                                                                         "aarch64-linux"]
    if sys.platform.startswith("linux") and os.uname().machine == "x86_64":
        assert parse_platforms("native")[0].name == "linux64"
    with pytest.raises(CompilerError, match="known: all, native, linux64"):
        parse_platforms("linux64,solaris")
