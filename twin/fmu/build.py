"""Build the optimizer and plant FMUs: native C, for one or more platforms.

One direction, one step after the other (each module imports only the ones before it):

1. the model description (:mod:`twin.fmu.description`, from :mod:`twin.fmu.variables`);
2. the sources (:mod:`twin.fmu.sources`: the C files, generated constants and wrappers, the
   token);
3. the binaries, one per platform (:mod:`twin.fmu.native`, :mod:`twin.fmu.compiler`);
4. the checks (:mod:`twin.fmu.crosscheck`): the freshly built FMU is simulated with fmpy,
   with this machine's binary, on the model's input signal and compared with its
   independent reference (the Python API); a difference is a build error. (A build for
   other platforms only compiles this machine's binary for the check, and ships it not.)
5. the documentation (:mod:`twin.fmu.documentation`): the cross-check files, index.html and
   its plot;
6. the zip, with fixed member dates and order, validated by ``fmpy.validation`` before it
   takes the target's place (:func:`twin.io.atomic_output`: a failed build leaves an older
   FMU there as it was, and an unwritable target is an OutputError naming it).

The model identifier (binary name) comes from the target's file name:
``out/fmu/paper-15t-fmi3.fmu`` -> ``Paper15tFmi3``.
"""

from __future__ import annotations

import tempfile
from collections.abc import Callable
from pathlib import Path

from ..errors import FmuError
from ..scenario import load_scenario
from . import compiler, crosscheck, description, documentation, native
from .crosscheck import validate
from .models import optimizer_model, plant_model
from .sources import NativeModel, compiled_files, model_identifier, sources, twin_version
from .variables import fmi_table

SCENARIO_RESOURCE = "scenario.toml"
"""Name of the bundled scenario inside the optimizer FMU's ``resources/``."""

__all__ = ["SCENARIO_RESOURCE", "build_native_fmu", "build_optimizer_fmu", "build_plant_fmu",
           "check_target", "validate"]


def check_target(output, fmi: int) -> Path:
    """The target as a Path; FmuError unless it ends in .fmu and fmi is 2 or 3."""
    output = Path(output)
    if output.suffix != ".fmu":
        raise FmuError(f"output {output}: an FMU file name must end in .fmu")
    if fmi not in (2, 3):
        raise FmuError(f"--fmi must be 2 or 3, not {fmi!r}")
    return output


def build_optimizer_fmu(scenario_path: str | Path, output: str | Path, fmi: int = 2,
                        platforms: str | list | None = None,
                        progress: Callable[[str], None] | None = None) -> Path:
    """Build the optimizer FMU of a scenario.

    Args:
        scenario_path: Scenario TOML (validated first; bundled as ``resources/scenario.toml``).
        output: Target ``.fmu`` path; its stem gives the model identifier.
        fmi: 2 (FMI 2.0) or 3 (FMI 3.0).
        platforms: ``"native"`` (default: this machine's), ``"all"``, a comma list of
            :data:`twin.fmu.compiler.PLATFORMS` names, or a list of Platform objects.
        progress: Called with a line of text as each stage starts and ends.

    Returns:
        The target path.

    Raises:
        ScenarioError: the scenario is invalid.
        FmuError: bad target name, FMI version or platform, no C compiler, a build
            failure, a cross-check difference or a validation problem.
    """
    scenario = load_scenario(scenario_path)
    model = optimizer_model(scenario)
    model.resources[SCENARIO_RESOURCE] = Path(scenario_path).read_bytes()
    return build_native_fmu(model, output, fmi, platforms, progress)


def build_plant_fmu(output: str | Path, fmi: int = 2, platforms: str | list | None = None,
                    progress: Callable[[str], None] | None = None) -> Path:
    """Build the plant FMU (:mod:`twin.fmu.plant`) at ``output``; see
    :func:`build_optimizer_fmu`."""
    return build_native_fmu(plant_model(), output, fmi, platforms, progress)


def _platforms(platforms) -> list[compiler.Platform]:
    if isinstance(platforms, list | tuple):
        return [p if isinstance(p, compiler.Platform) else compiler.parse_platforms(p)[0]
                for p in platforms]
    return compiler.parse_platforms(platforms)


def build_native_fmu(model: NativeModel, output: str | Path, fmi: int = 2,
                     platforms: str | list | None = None,
                     progress: Callable[[str], None] | None = None) -> Path:
    """Build, cross-check and validate the native FMU of ``model`` at ``output``.

    Raises:
        FmuError: a bad target, FMI version or platform, no C compiler (CompilerError), a
            cross-check difference or a validation problem; ``output`` is left as it was.
        OutputError: the target cannot be written.
    """
    from ..io import atomic_output

    output = check_target(output, fmi)
    targets = _platforms(platforms)
    say = progress or (lambda text: None)
    identifier = model_identifier(output.stem)
    files, token = sources(model, fmi, identifier)
    table = fmi_table(model.variables, fmi)
    members = {f"sources/{name}": data for name, data in files.items()}
    members.update({f"resources/{name}": data for name, data in model.resources.items()})
    members.update(native.compile_binaries(files, identifier, fmi, targets, say))
    compiled = compiled_files(files)
    members["modelDescription.xml"] = description.model_description(
        table, fmi=fmi, identifier=identifier, token=token, model_name=model.model_name,
        description=model.description, version=twin_version(),
        default_experiment=model.default_experiment, sources=compiled)
    if fmi == 3:
        members["sources/buildDescription.xml"] = description.build_description(
            identifier, compiled)
    if model.cross_check is not None:
        draft = dict(members)
        host = compiler.host_platform()
        if host is not None and host not in targets:  # the check runs this machine's binary
            draft.update(native.compile_binaries(files, identifier, fmi, [host], say))
        say(f"cross-checking {identifier} against the Python API ...")
        with tempfile.TemporaryDirectory(prefix="twin_check_") as tmp:
            path = Path(tmp) / f"{identifier}.fmu"
            native.write_zip(draft, path)
            run = model.cross_check(path)
        members.update(_documentation(model, run, fmi, identifier, token, table, targets))
    with atomic_output(output) as tmp:  # an old FMU at output stays if anything fails
        native.write_zip(members, tmp)
        problems = validate(tmp)
        if problems:
            raise FmuError(f"{output}: fmpy validation found {len(problems)} problem(s): "
                           + "; ".join(problems))
    return output


def _documentation(model: NativeModel, run, fmi: int, identifier: str, token: str, table,
                   targets) -> dict[str, bytes]:
    """documentation/: index.html, result.png and the cross-check files."""
    files = {f"documentation/{name}": data
             for name, data in crosscheck.cross_check_files(run, identifier, model.description)}
    files["documentation/result.png"] = documentation.result_plot(
        run, model.kind, model.count, f"{identifier}: cross-check run")
    folders = sorted({p.folder(fmi) or "darwin64" for p in targets})
    files["documentation/index.html"] = documentation.index_html(
        identifier=identifier, model_name=model.model_name, description=model.description,
        fmi=fmi, version=twin_version(), platform=", ".join(folders), token=token,
        experiment=model.default_experiment, variables=table, kind=model.kind, run=run)
    return files
