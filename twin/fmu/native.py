"""Native FMUs: C sources generated and compiled at build time, no Python on the importing host.

:func:`build_native_fmu` writes one FMU from a :class:`NativeModel` (what the
optimizer or the plant contributes: its variable table, its C files, its
generated constants and its cross-check run):

1. ``sources/``: the C files of ``twin/native`` the model needs, plus the
   generated ``twin_fmu_generated.h`` (value references, :mod:`twin.fmu.ctable`)
   and ``twin_fmu_generated.c`` (variable table, the model's constants, the token);
2. the token (FMI 2.0 GUID, FMI 3.0 instantiation token): a UUID derived from
   the SHA-256 of every source file, the variable table and the FMI version;
3. ``binaries/<platform>/<modelIdentifier>.so`` compiled from exactly those
   files (:mod:`twin.fmu.compiler`);
4. ``modelDescription.xml`` and, for FMI 3.0, ``sources/buildDescription.xml``
   (:mod:`twin.fmu.description`);
5. the cross-check run: the freshly built FMU is simulated with fmpy on the
   model's input signal and compared with the model's independent reference
   (the Python API); a difference is a build error. The files
   ``documentation/cross-check/<Model>_in.csv``, ``_ref.csv``, ``_ref.opt``,
   ``ReadMe.txt`` and ``documentation/index.html`` (variables, a plot of the
   run) are written from it (:mod:`twin.fmu.crosscheck`, :mod:`twin.fmu.documentation`);
6. the zip, with fixed member dates and order, validated by ``fmpy.validation`` before
   it takes the target's place (:func:`twin.io.atomic_output`: a failed build leaves an
   older FMU there as it was, and an unwritable target is an OutputError naming it).
"""

from __future__ import annotations

import hashlib
import tempfile
import uuid
import zipfile
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path

from ..errors import FmuError
from . import compiler, ctable, description
from .templates import model_identifier
from .variables import Variable, fmi_table

NATIVE_DIR = Path(__file__).resolve().parents[1] / "native"
"""twin/native: the C sources (the core's and the FMU's)."""

COMMON_FILES = ("fmu_model.h", "fmu_common.c")
FMI_FILES = {2: ("fmi2.c",), 3: ("fmi3.c", "fmi3_stubs.c")}
GENERATED_HEADER = "twin_fmu_generated.h"
GENERATED_SOURCE = "twin_fmu_generated.c"
TOKEN_NAMESPACE = uuid.UUID("5f1d3c52-6b1e-4a0e-9a43-7d2f0e8a9c11")
"""Namespace of the content-derived tokens (uuid5 of the content hash)."""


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


FMU_FILES = ("arm.", "fmi", "fmu_")
"""This FMU layer's own files in twin/native (prefixes); py_* belong to the Python extension."""
EXTENSION_FILES = ("py_", "loop.", "coulomb.", "stick.")
"""The Python extension's own files (prefixes): the bindings, the dynamic twin's closed loop
(loop.c, ``twin.dynamics.plant``), the forward twin's return map (coulomb.c,
``twin.forward.coulomb``) and its batched sticking solve (stick.c, ``twin.setpoints``), which
no FMU runs."""


def core_files() -> tuple[str, ...]:
    """The compiled core's C files (twin_core.h first): twin/native less the extension's own
    files and the FMU's."""
    names = sorted(p.name for p in NATIVE_DIR.iterdir() if p.suffix in (".c", ".h"))
    core = [n for n in names if not n.startswith(EXTENSION_FILES) and not n.startswith(FMU_FILES)]
    if "twin_core.h" not in core:
        raise FmuError(f"{NATIVE_DIR}: the compiled core (twin_core.h) is missing")
    return ("twin_core.h", *(n for n in core if n != "twin_core.h"))


def _static_files(model: NativeModel, fmi: int) -> dict[str, bytes]:
    names = (*COMMON_FILES, *FMI_FILES[fmi], *model.files)
    out = {}
    for name in names:
        path = NATIVE_DIR / name
        if not path.is_file():
            raise FmuError(f"{path}: a source of the native FMU is missing")
        out[name] = path.read_bytes()
    return out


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
    if fmi == 3:
        macros.setdefault("FMU_FMI_VERSION", "3")
    else:
        macros.setdefault("FMU_FMI_VERSION", "2")
    header = ctable.variable_header(table, model.model_header, macros)
    body = "\n".join([
        "/* Generated by twin.fmu.native: the variable table and the model's constants. */",
        '#include "fmu_model.h"', "", ctable.variable_table(table), model.constants, ""])
    files = _static_files(model, fmi)
    files[GENERATED_HEADER] = header.encode()
    files[GENERATED_SOURCE] = body.encode()
    token = _token(files, table, fmi)
    files[GENERATED_SOURCE] += (
        f"const char fmu_token[] = {ctable.c_string(token)};\n"
        f"const char fmu_model_identifier[] = {ctable.c_string(identifier)};\n").encode()
    return files, token


def _zip(members: dict[str, bytes], target: Path) -> None:
    """Write the FMU zip: deflated, fixed dates, sorted members, mode 0644 (0755 binaries)."""
    with zipfile.ZipFile(target, "w", zipfile.ZIP_DEFLATED, compresslevel=9) as z:
        for name in sorted(members):
            info = zipfile.ZipInfo(name, date_time=(1980, 1, 1, 0, 0, 0))
            info.compress_type = zipfile.ZIP_DEFLATED
            info.external_attr = (0o755 if name.startswith("binaries/") else 0o644) << 16
            z.writestr(info, members[name])


def _documentation(model: NativeModel, run, fmi: int, identifier: str, token: str,
                   table) -> dict[str, bytes]:
    """documentation/: index.html, result.png and the cross-check files."""
    from . import crosscheck, documentation

    files = {f"documentation/{name}": data
             for name, data in crosscheck.cross_check_files(run, identifier, model.description)}
    files["documentation/result.png"] = documentation.result_plot(
        run, model.kind, model.count, f"{identifier}: cross-check run")
    files["documentation/index.html"] = documentation.index_html(
        identifier=identifier, model_name=model.model_name, description=model.description,
        fmi=fmi, version=twin_version(), platform=compiler.platform_folder(fmi), token=token,
        experiment=model.default_experiment, variables=table, kind=model.kind, run=run)
    return files


def build_native_fmu(model: NativeModel, output: str | Path, fmi: int = 2) -> Path:
    """Build, cross-check and validate the native FMU of ``model`` at ``output``.

    Raises:
        FmuError: a bad target or FMI version, no C compiler (CompilerError), a
            cross-check difference or a validation problem; ``output`` is left as it was.
        OutputError: the target cannot be written.
    """
    from ..io import atomic_output
    from .build import check_target, validate

    output = check_target(output, fmi)
    identifier = model_identifier(output.stem)
    files, token = sources(model, fmi, identifier)
    table = fmi_table(model.variables, fmi)
    members = {f"sources/{name}": data for name, data in files.items()}
    members.update({f"resources/{name}": data for name, data in model.resources.items()})
    binary = f"binaries/{compiler.platform_folder(fmi)}/{identifier}{compiler.library_suffix()}"
    with tempfile.TemporaryDirectory(prefix="twin_native_") as tmp:
        tmp = Path(tmp)
        (tmp / "sources").mkdir()
        for name, data in files.items():
            (tmp / "sources" / name).write_bytes(data)
        c_files = [tmp / "sources" / n for n in files if n.endswith(".c")]
        library = compiler.compile_library(c_files, [tmp / "sources", fmi_headers_dir()],
                                           tmp / f"{identifier}{compiler.library_suffix()}")
        members[binary] = library.read_bytes()
    members["modelDescription.xml"] = description.model_description(
        table, fmi=fmi, identifier=identifier, token=token, model_name=model.model_name,
        description=model.description, version=twin_version(),
        default_experiment=model.default_experiment, sources=list(files))
    if fmi == 3:
        members["sources/buildDescription.xml"] = description.build_description(
            identifier, list(files))
    if model.cross_check is not None:
        with tempfile.TemporaryDirectory(prefix="twin_check_") as tmp:
            draft = Path(tmp) / f"{identifier}.fmu"
            _zip(members, draft)
            run = model.cross_check(draft)
        members.update(_documentation(model, run, fmi, identifier, token, table))
    with atomic_output(output) as tmp:  # an old FMU at output stays if anything fails
        _zip(members, tmp)
        problems = validate(tmp)
        if problems:
            raise FmuError(f"{output}: fmpy validation found {len(problems)} problem(s): "
                           + "; ".join(problems))
    return output
