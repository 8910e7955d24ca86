"""The ``sources/`` of a native FMU: the C files, the generated ones, the wrappers and the token.

:func:`sources` gives every file of ``sources/`` for one :class:`NativeModel` (what the
optimizer or the plant contributes: its variable table, its C files, its generated
constants and its cross-check run) and FMI version:

- the FMU's own C files of ``twin/native`` (``fmi2.c`` or ``fmi3.c`` + ``fmi3_stubs.c``,
  ``fmu_common.c``, the model's ``fmu_*.c``): every symbol they declare outside the FMI API is
  ``FMU_INTERNAL``, a hidden-visibility attribute in the C itself (``fmu_model.h``);
- the files of the compiled core (``newton.c``, ``arm.c``, ...), shipped as they are, and for
  each a generated wrapper ``fmu_hidden_<name>.c`` that includes the system headers it uses,
  pushes hidden visibility (``#pragma GCC visibility push(hidden)``) and includes it: the
  wrappers are what is compiled, so a binary rebuilt from ``sources/`` exports only the
  ``fmi*`` functions whatever the compiler flags (on Windows only ``__declspec(dllexport)``
  symbols are exported anyway);
- ``twin_fmu_generated.h`` (value references, :mod:`twin.fmu.ctable`) and
  ``twin_fmu_generated.c`` (variable table, the model's constants, the token).

:func:`compiled_files` are the ones to compile, in order: the model description's
``SourceFiles`` (FMI 2.0) and ``buildDescription.xml`` (FMI 3.0) list exactly these.

The token (FMI 2.0 GUID, FMI 3.0 instantiation token) is a UUID derived from the SHA-256 of
every source file, the variable table and the FMI version.
"""

from __future__ import annotations

import hashlib
import keyword
import re
import uuid
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path

from ..errors import FmuError
from . import ctable
from .variables import Variable, fmi_table

NATIVE_DIR = Path(__file__).resolve().parents[1] / "native"
"""twin/native: the C sources (the core's and the FMU's)."""

COMMON_FILES = ("fmu_model.h", "fmu_common.c")
FMI_FILES = {2: ("fmi2.c",), 3: ("fmi3.c", "fmi3_stubs.c")}
GENERATED_HEADER = "twin_fmu_generated.h"
GENERATED_SOURCE = "twin_fmu_generated.c"
HIDDEN_PREFIX = "fmu_hidden_"
"""Prefix of the generated wrappers that compile a core file with hidden visibility."""
TOKEN_NAMESPACE = uuid.UUID("5f1d3c52-6b1e-4a0e-9a43-7d2f0e8a9c11")
"""Namespace of the content-derived tokens (uuid5 of the content hash)."""

FMU_FILES = ("fmi", "fmu_")
"""This FMU layer's own files in twin/native (prefixes): their symbols are hidden in their own
C (``FMU_INTERNAL``)."""
EXTENSION_FILES = ("py_", "loop.", "coulomb.", "stick.")
"""The Python extension's own files (prefixes): the bindings, the dynamic twin's closed loop
(loop.c, ``twin.dynamics.plant``), the forward twin's return map (coulomb.c,
``twin.forward.coulomb``) and its batched sticking solve (stick.c, ``twin.setpoints``), which
no FMU runs."""


@dataclass
class NativeModel:
    """What one kind of native FMU contributes to the build.

    Attributes:
        kind: ``"optimizer"`` or ``"plant"``.
        variables: Its variable table (without FMI 3.0's ``time``).
        files: Files of twin/native it needs (model, arm, core), in compile order.
        model_header: The header defining its ``fmu_model_state``.
        constants: C source appended to the generated file (fixture constants), or "".
        macros: Extra macros for the generated header (sizes).
        model_name, description: For the model description.
        default_experiment: ``startTime``, ``stopTime``, ``stepSize`` [s].
        cross_check: Function (draft_fmu_path) -> :class:`~twin.fmu.crosscheck.CheckRun`:
            simulates the FMU and raises FmuError if it disagrees with the reference.
        count: Clamps (0 for the plant), for the documentation's plot.
        resources: Files for ``resources/`` (the scenario, for ``twin cosim --rrd``).
    """

    kind: str
    variables: tuple[Variable, ...]
    files: tuple[str, ...]
    model_header: str
    model_name: str
    description: str
    default_experiment: dict
    constants: str = ""
    macros: dict[str, str] = field(default_factory=dict)
    cross_check: Callable | None = None
    count: int = 0
    resources: dict[str, bytes] = field(default_factory=dict)


def model_identifier(stem: str) -> str:
    """A C identifier from a file stem: ``paper-15t-fmi3`` -> ``Paper15tFmi3``."""
    words = [w for w in re.split(r"[^0-9A-Za-z]+", stem) if w]
    name = "".join(w[0].upper() + w[1:] for w in words) or "Fmu"
    if name[0].isdigit() or keyword.iskeyword(name):
        name = "Fmu" + name
    return name


def twin_version() -> str:
    """The installed twin's version (``generationTool`` and ``version`` of the FMU)."""
    from importlib.metadata import PackageNotFoundError, version

    try:
        return version("twin")
    except PackageNotFoundError:
        return "unknown"


def fmi_headers_dir() -> Path:
    """The FMI 2.0 and 3.0 headers that fmpy ships (``fmpy/c-code``)."""
    import fmpy

    path = Path(fmpy.__file__).parent / "c-code"
    if not (path / "fmi2Functions.h").is_file():
        raise FmuError(f"fmpy's FMI headers are missing from {path}")
    return path


def core_files() -> tuple[str, ...]:
    """The compiled core's C files (twin_core.h first): twin/native less the extension's own
    files and the FMU's."""
    names = sorted(p.name for p in NATIVE_DIR.iterdir() if p.suffix in (".c", ".h"))
    core = [n for n in names if not n.startswith(EXTENSION_FILES) and not n.startswith(FMU_FILES)]
    if "twin_core.h" not in core:
        raise FmuError(f"{NATIVE_DIR}: the compiled core (twin_core.h) is missing")
    return ("twin_core.h", *(n for n in core if n != "twin_core.h"))


def is_own(name: str) -> bool:
    """A file of the FMU layer (its symbols hidden in its own C), not of the core."""
    return name.startswith(FMU_FILES) or name in (GENERATED_HEADER, GENERATED_SOURCE)


_SYSTEM_INCLUDE = re.compile(rb"^\s*#\s*include\s*<([^>]+)>", re.MULTILINE)


def hidden_wrapper(name: str, text: bytes) -> bytes:
    """The wrapper compiling the core file ``name`` with hidden visibility (see the module doc).

    The system headers come first, outside the pragma, so that the C library's own
    declarations keep their default visibility."""
    headers = sorted({m.decode() for m in _SYSTEM_INCLUDE.findall(text)})
    lines = [f"/* Generated by twin.fmu.sources: {name} compiled with hidden visibility, so that",
             " * the FMU exports only its fmi* functions (compile this file, not the one it",
             " * includes). */",
             *(f"#include <{h}>" for h in headers),
             "",
             "#if defined(__GNUC__) && !defined(_WIN32) && !defined(__CYGWIN__)",
             "#pragma GCC visibility push(hidden)",
             "#endif",
             f'#include "{name}"',
             "#if defined(__GNUC__) && !defined(_WIN32) && !defined(__CYGWIN__)",
             "#pragma GCC visibility pop",
             "#endif",
             ""]
    return "\n".join(lines).encode()


def _static_files(model: NativeModel, fmi: int) -> dict[str, bytes]:
    names = (*COMMON_FILES, *FMI_FILES[fmi], *model.files)
    out = {}
    for name in names:
        path = NATIVE_DIR / name
        if not path.is_file():
            raise FmuError(f"{path}: a source of the native FMU is missing")
        out[name] = path.read_bytes()
    for name in list(out):
        if name.endswith(".c") and not is_own(name):
            out[HIDDEN_PREFIX + name] = hidden_wrapper(name, out[name])
    return out


def compiled_files(names) -> list[str]:
    """The files of ``sources/`` to compile, in order: the FMU's own and the core's wrappers
    (each core file is compiled through its wrapper, never alone)."""
    names = list(names)
    wrapped = {n[len(HIDDEN_PREFIX):] for n in names if n.startswith(HIDDEN_PREFIX)}
    return [n for n in names if n.endswith(".c") and n not in wrapped]


def _token(files: dict[str, bytes], table: tuple[Variable, ...], fmi: int) -> str:
    digest = hashlib.sha256(f"FMI {fmi}\n".encode())
    for name in sorted(files):
        digest.update(name.encode() + b"\0" + files[name] + b"\0")
    for v in table:
        digest.update(repr(v).encode())
    return "{" + str(uuid.uuid5(TOKEN_NAMESPACE, digest.hexdigest())) + "}"


def sources(model: NativeModel, fmi: int, identifier: str) -> tuple[dict[str, bytes], str]:
    """Every file of ``sources/`` (name -> bytes, compile order) and the token."""
    table = fmi_table(model.variables, fmi)
    macros = dict(model.macros)
    macros.setdefault("FMU_FMI_VERSION", str(fmi))
    header = ctable.variable_header(table, model.model_header, macros)
    body = "\n".join([
        "/* Generated by twin.fmu.sources: the variable table and the model's constants. */",
        '#include "fmu_model.h"', "", ctable.variable_table(table), model.constants, ""])
    files = _static_files(model, fmi)
    files[GENERATED_HEADER] = header.encode()
    files[GENERATED_SOURCE] = body.encode()
    token = _token(files, table, fmi)
    files[GENERATED_SOURCE] += (
        f"const char fmu_token[] = {ctable.c_string(token)};\n"
        f"const char fmu_model_identifier[] = {ctable.c_string(identifier)};\n").encode()
    return files, token
