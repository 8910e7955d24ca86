"""The fixture as a system package: SSP 1.0 (System Structure and Parameterization).

:func:`write_ssp` writes one ``.ssp`` (a zip) holding

- ``SystemStructure.ssd``: the system ``fixture`` with two components, ``plant`` and
  ``optimizer`` (FMUs in ``resources/``), wired as ``twin cosim`` wires them: every plant
  output that is an optimizer input (``gravity_dir_*``, ``accel_*``, ``alpha_*``), plant to
  optimizer; its default experiment (start and stop time; the communication step in a
  ``org.twin.cosim`` annotation, SSP 1.0 having none);
- ``resources/optimizer.ssv`` and ``resources/plant.ssv``: the parameter sets, bound to each
  component: the scenario's values of every optimizer parameter (the FMU's start values,
  written out) and its wrench inputs at 0 N (the plant supplies weight and inertia, as in
  ``twin cosim``), and the plant's parameters.

:func:`read_ssp` reads one back and :func:`run_ssp` runs it with the project's own master
(:func:`twin.fmu.cosim.run_cosim`), taking the wiring, the parameter values and the
experiment from the package instead of the command line. The XML is SSP 1.0.1's schemas'
(``tests/data/ssp/``, from the Modelica Association's ssp-standard repository).
"""

from __future__ import annotations

import shutil
import tempfile
import xml.etree.ElementTree as ET
import zipfile
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path

from ..errors import FmuError
from ..scenario import load_scenario
from .build import build_optimizer_fmu, build_plant_fmu
from .cosim import CosimResult, run_cosim
from .description import start_text
from .plant import plant_variables
from .variables import Variable, optimizer_variables

SSD = "http://ssp-standard.org/SSP1/SystemStructureDescription"
SSC = "http://ssp-standard.org/SSP1/SystemStructureCommon"
SSV = "http://ssp-standard.org/SSP1/SystemStructureParameterValues"
TWIN = "https://twin.invalid/ssp/cosim"
"""Namespace of twin's annotation (the communication step)."""
ANNOTATION = "org.twin.cosim"
FMU_TYPE = "application/x-fmu-sharedlibrary"
SSD_NAME = "SystemStructure.ssd"

for _prefix, _uri in (("ssd", SSD), ("ssc", SSC), ("ssv", SSV), ("twin", TWIN)):
    ET.register_namespace(_prefix, _uri)

_SSC_TYPES = {"Real": "Real", "Integer": "Integer", "Boolean": "Boolean"}


@dataclass
class SspSystem:
    """A system package read back.

    Attributes:
        path: The ``.ssp``.
        components: Component name -> its FMU, extracted to ``folder``.
        connections: (start element, start connector, end element, end connector).
        parameters: Component name -> {variable name: value} from its parameter set.
        start_time, stop_time, step: The default experiment [s].
        folder: Where the package was extracted (removed by :meth:`close`).
    """

    path: Path
    components: dict[str, Path]
    connections: list[tuple[str, str, str, str]]
    parameters: dict[str, dict[str, float | int | bool]]
    start_time: float
    stop_time: float
    step: float
    folder: Path = field(repr=False)

    def close(self) -> None:
        shutil.rmtree(self.folder, ignore_errors=True)


def _q(ns: str, tag: str) -> str:
    return f"{{{ns}}}{tag}"


def _connectors(parent: ET.Element, variables, kinds: dict[str, str]) -> None:
    """``<ssd:Connectors>`` of a component: each variable whose causality is in ``kinds``."""
    connectors = ET.SubElement(parent, _q(SSD, "Connectors"))
    for v in variables:
        if v.causality not in kinds:
            continue
        c = ET.SubElement(connectors, _q(SSD, "Connector"), name=v.name,
                          kind=kinds[v.causality], description=v.description)
        typed = {"unit": v.unit} if v.unit and v.type == "Real" else {}
        ET.SubElement(c, _q(SSC, _SSC_TYPES[v.type]), typed)


def _parameter_set(name: str, values: list[tuple[Variable, float | int | bool]]) -> bytes:
    root = ET.Element(_q(SSV, "ParameterSet"), version="1.0", name=name)
    parameters = ET.SubElement(root, _q(SSV, "Parameters"))
    for v, value in values:
        p = ET.SubElement(parameters, _q(SSV, "Parameter"), name=v.name)
        typed = {"value": start_text(value)}
        if v.unit and v.type == "Real":
            typed["unit"] = v.unit
        ET.SubElement(p, _q(SSV, _SSC_TYPES[v.type]), typed)
    ET.indent(root, space="  ")
    return ET.tostring(root, encoding="UTF-8", xml_declaration=True) + b"\n"


def _typed(v: Variable, value):
    if v.type == "Boolean":
        return bool(value)
    if v.type == "Integer":
        return int(value)
    return float(value)


def system_description(name: str, description: str, optimizer: tuple[Variable, ...],
                       plant: tuple[Variable, ...], optimizer_source: str, plant_source: str,
                       stop_time: float, step: float) -> bytes:
    """``SystemStructure.ssd`` of the fixture (see the module doc)."""
    root = ET.Element(_q(SSD, "SystemStructureDescription"), version="1.0", name=name)
    system = ET.SubElement(root, _q(SSD, "System"), name="fixture", description=description)
    elements = ET.SubElement(system, _q(SSD, "Elements"))
    kinds = {"parameter": "parameter", "input": "input", "output": "output"}
    for component, source, variables, ssv in (("plant", plant_source, plant, "plant.ssv"),
                                              ("optimizer", optimizer_source, optimizer,
                                               "optimizer.ssv")):
        element = ET.SubElement(elements, _q(SSD, "Component"), name=component, type=FMU_TYPE,
                                source=source)
        _connectors(element, variables, kinds)
        bindings = ET.SubElement(element, _q(SSD, "ParameterBindings"))
        ET.SubElement(bindings, _q(SSD, "ParameterBinding"), source=f"resources/{ssv}")
    inputs = {v.name for v in optimizer if v.causality == "input"}
    connections = ET.SubElement(system, _q(SSD, "Connections"))
    for v in plant:
        if v.causality == "output" and v.name in inputs:
            ET.SubElement(connections, _q(SSD, "Connection"), startElement="plant",
                          startConnector=v.name, endElement="optimizer", endConnector=v.name)
    ET.SubElement(root, _q(SSD, "DefaultExperiment"), startTime="0.0",
                  stopTime=repr(float(stop_time)))
    annotations = ET.SubElement(root, _q(SSD, "Annotations"))
    annotation = ET.SubElement(annotations, _q(SSC, "Annotation"), type=ANNOTATION)
    ET.SubElement(annotation, _q(TWIN, "Cosim"), stepSize=repr(float(step)),
                  master="Gauss-Seidel: the plant steps first, then the optimizer")
    ET.indent(root, space="  ")
    return ET.tostring(root, encoding="UTF-8", xml_declaration=True) + b"\n"


def write_ssp(scenario_path: str | Path, output: str | Path, fmi: int = 2,
              platforms: str | list | None = None, stop_time: float = 10.0, step: float = 0.01,
              progress: Callable[[str], None] | None = None) -> Path:
    """Build the optimizer FMU of a scenario and the plant FMU, and package them with their
    wiring and parameter sets as an SSP 1.0 file at ``output`` (see the module doc).

    Raises:
        ScenarioError: the scenario is invalid.
        FmuError: a bad target, step or stop time, or a failed FMU build.
    """
    from ..io import atomic_output

    output = Path(output)
    if output.suffix != ".ssp":
        raise FmuError(f"output {output}: a system package's file name must end in .ssp")
    if not (step > 0 and stop_time > 0 and step <= stop_time):
        raise FmuError(f"step ({step!r} s) and stop time ({stop_time!r} s) must be > 0, with "
                       "the step at most the stop time")
    scenario = load_scenario(scenario_path)
    optimizer = optimizer_variables(scenario)
    plant = plant_variables()
    with tempfile.TemporaryDirectory(prefix="twin_ssp_") as tmp:
        tmp = Path(tmp)
        o_fmu = build_optimizer_fmu(scenario_path, tmp / f"{scenario.name}.fmu", fmi=fmi,
                                    platforms=platforms, progress=progress)
        p_fmu = build_plant_fmu(tmp / "plant.fmu", fmi=fmi, platforms=platforms,
                                progress=progress)
        o_values = [(v, 0.0 if v.name.startswith("wrench_") else _typed(v, v.start))
                    for v in optimizer if v.causality == "parameter"
                    or (v.causality == "input" and v.name.startswith("wrench_"))]
        p_values = [(v, _typed(v, v.start)) for v in plant if v.causality == "parameter"]
        members = {
            SSD_NAME: system_description(
                scenario.name, f"twin: the optimizer of '{scenario.name}' driven by the "
                "transport-and-roll plant", optimizer, plant, f"resources/{o_fmu.name}",
                "resources/plant.fmu", stop_time, step),
            f"resources/{o_fmu.name}": o_fmu.read_bytes(),
            "resources/plant.fmu": p_fmu.read_bytes(),
            "resources/optimizer.ssv": _parameter_set(f"{scenario.name}: the optimizer",
                                                      o_values),
            "resources/plant.ssv": _parameter_set("the plant's defaults", p_values),
        }
    with atomic_output(output) as target, zipfile.ZipFile(target, "w",
                                                           zipfile.ZIP_DEFLATED) as z:
        for name in sorted(members):
            info = zipfile.ZipInfo(name, date_time=(1980, 1, 1, 0, 0, 0))
            info.compress_type = zipfile.ZIP_DEFLATED
            info.external_attr = 0o644 << 16
            z.writestr(info, members[name])
    return output


def _value(element: ET.Element):
    tag = element.tag.split("}")[-1]
    text = element.get("value")
    if tag == "Real":
        return float(text)
    if tag == "Integer":
        return int(text)
    if tag == "Boolean":
        return text in ("true", "1")
    raise FmuError(f"parameter type {tag} is not supported (Real, Integer, Boolean)")


def read_ssp(path: str | Path) -> SspSystem:
    """Extract and read a system package (its SSD, FMUs and parameter sets).

    Raises:
        FmuError: not a zip, no SystemStructure.ssd, a component without its FMU, a
            parameter set missing.
    """
    path = Path(path)
    folder = Path(tempfile.mkdtemp(prefix="twin_ssp_"))
    try:
        try:
            with zipfile.ZipFile(path) as z:
                z.extractall(folder)
        except (zipfile.BadZipFile, OSError) as exc:
            raise FmuError(f"{path}: not an SSP file ({exc})") from exc
        ssd = folder / SSD_NAME
        if not ssd.is_file():
            raise FmuError(f"{path}: no {SSD_NAME} (not an SSP file)")
        root = ET.parse(ssd).getroot()
        system = root.find(_q(SSD, "System"))
        components, parameters = {}, {}
        for c in system.iter(_q(SSD, "Component")):
            name, source = c.get("name"), folder / c.get("source")
            if not source.is_file():
                raise FmuError(f"{path}: component {name}: no {c.get('source')} in the package")
            components[name] = source
            values = parameters.setdefault(name, {})
            for binding in c.iter(_q(SSD, "ParameterBinding")):
                ssv = folder / binding.get("source", "")
                if not ssv.is_file():
                    raise FmuError(f"{path}: component {name}: no parameter set "
                                   f"{binding.get('source')}")
                for p in ET.parse(ssv).getroot().iter(_q(SSV, "Parameter")):
                    values[binding.get("prefix", "") + p.get("name")] = _value(p[0])
        connections = [(c.get("startElement"), c.get("startConnector"), c.get("endElement"),
                        c.get("endConnector")) for c in system.iter(_q(SSD, "Connection"))]
        experiment = root.find(_q(SSD, "DefaultExperiment"))
        cosim = root.find(f".//{_q(TWIN, 'Cosim')}")
        return SspSystem(path, components, connections, parameters,
                         float(experiment.get("startTime", 0.0)) if experiment is not None
                         else 0.0,
                         float(experiment.get("stopTime", 10.0)) if experiment is not None
                         else 10.0,
                         float(cosim.get("stepSize")) if cosim is not None else 0.01, folder)
    except BaseException:
        shutil.rmtree(folder, ignore_errors=True)
        raise


def run_ssp(path: str | Path, stop_time: float | None = None, step: float | None = None,
            progress: bool = False, optimizer_values: dict | None = None,
            plant_values: dict | None = None,
            wrench=None) -> tuple[CosimResult, SspSystem]:
    """Run a system package with the project's master: the SSD's wiring (plant to
    optimizer), the parameter sets, and its default experiment unless told otherwise.

    ``optimizer_values``, ``plant_values`` and ``wrench`` (6,) [N, N m] go on top of the
    parameter sets (the command line's --set, --plant-set, --wrench).

    Returns:
        The co-simulation and the package read (call ``.close()`` when done with its FMUs).

    Raises:
        FmuError: the package is not the plant-and-optimizer system twin writes.
    """
    system = read_ssp(path)
    try:
        if set(system.components) != {"plant", "optimizer"}:
            raise FmuError(f"{path}: expected the components plant and optimizer, found "
                           f"{', '.join(system.components) or 'none'}")
        wiring = []
        for start, out, end, inp in system.connections:
            if (start, end) != ("plant", "optimizer"):
                raise FmuError(f"{path}: connection {start}.{out} -> {end}.{inp}: the master "
                               "couples plant outputs to optimizer inputs only")
            wiring.append((out, inp))
        values = {**system.parameters["optimizer"], **(optimizer_values or {})}
        names = ("wrench_fx", "wrench_fy", "wrench_fz", "wrench_mx", "wrench_my", "wrench_mz")
        loads = [float(values.pop(n, 0.0)) for n in names]
        result = run_cosim(system.components["optimizer"], system.components["plant"],
                           stop_time if stop_time is not None else system.stop_time,
                           step if step is not None else system.step, optimizer_values=values,
                           plant_values={**system.parameters["plant"], **(plant_values or {})},
                           wrench=loads if wrench is None else wrench, progress=progress,
                           connections=wiring)
    except BaseException:
        system.close()
        raise
    return result, system
