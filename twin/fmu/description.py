"""``modelDescription.xml`` and ``buildDescription.xml`` of a native FMU, from the variable table.

Value reference = index in :func:`~twin.fmu.variables.fmi_table`, as in the
generated C (:mod:`twin.fmu.ctable`). What the attributes promise:

- ``needsExecutionTool="false"``: the binary is self-contained C (libm only);
- ``canGetAndSetFMUstate`` / ``canSerializeFMUstate`` (FMI 3.0: ``...FMUState``):
  the warm start, the arm poses and the status are the only memory, copied as plain data;
- ``canHandleVariableCommunicationStepSize``: the optimizer is quasi-static and
  the plant is a closed form of time, any step works;
- parameters ``tunable`` with ``initial="exact"``, outputs ``initial="calculated"``
  (computed lazily from the values set so far: in Initialization Mode when read, in Step
  Mode after a set), all listed as initial unknowns;
- ``min`` / ``max`` on every bounded variable (:class:`~twin.fmu.variables.Variable`);
- output ``dependencies`` (FMI 2.0 ``ModelStructure/Outputs``, FMI 3.0 ``<Output>``): the
  inputs (and FMI 3.0's ``time``) each output is computed from, as the C computes it
  (``Variable.depends_on``); initial unknowns also list the parameters;
- units with their SI base-unit exponents and display units (kN, bar, deg, ...);
- a ``guid`` / ``instantiationToken`` derived from the FMU's content.
"""

from __future__ import annotations

import xml.etree.ElementTree as ET
from collections.abc import Sequence

from .variables import DISPLAY_UNITS, UNITS, Variable

LOG_CATEGORIES = (
    ("logEvents", ("Changes back to normal at info level (\"feasible again\", arms within "
                   "their limits again); on with loggingOn")),
    ("logStatusWarning", ("Infeasible or non-finite inputs, invalid parameters, no "
                          "convergence, an arm outside its limits: each change of status or "
                          "cause")),
    ("logStatusError", ("Misuse of the FMI interface (unknown value reference, wrong type, a "
                        "step size <= 0, a communication point other than the current time, "
                        "a corrupted state) and internal errors")),
)
"""The log categories, in the C's bit order (``FMU_LOG_*`` in twin/native/fmu_model.h).
Warnings and errors are logged from instantiation on, events with ``loggingOn``;
``setDebugLogging`` with no categories turns all on or off, with categories exactly those on
(or those off)."""

_FMI3_TYPES = {"Real": "Float64", "Integer": "Int32", "Boolean": "Boolean"}


def unit_definitions(units) -> ET.Element:
    """``<UnitDefinitions>``: each unit with its SI base-unit exponents and display units."""
    definitions = ET.Element("UnitDefinitions")
    for name in sorted(units):
        unit = ET.SubElement(definitions, "Unit", name=name)
        ET.SubElement(unit, "BaseUnit", {k: str(v) for k, v in UNITS[name].items()})
        for display, factor in DISPLAY_UNITS.get(name, ()):
            ET.SubElement(unit, "DisplayUnit", name=display, factor=repr(factor))
    return definitions


def start_text(value) -> str:
    """An attribute value that round-trips: 17 significant digits for a double."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, int):
        return str(value)
    return repr(float(value))


def dependencies(variables: Sequence[Variable], output: Variable, initial: bool) -> list[int]:
    """Indexes (into ``variables``) of what ``output`` is computed from: its inputs and the
    independent variable, and for an initial unknown (``initial``) also its parameters."""
    kinds = ("input", "independent", "parameter") if initial else ("input", "independent")
    names = output.depends_on
    return [i for i, v in enumerate(variables) if v.causality in kinds
            and (names is None and v.causality != "independent" or names and v.name in names)]


def _variability(v: Variable) -> str:
    if v.causality == "parameter":
        return "tunable"
    return "continuous" if v.type == "Real" else "discrete"


def _common(root: ET.Element, variables: Sequence[Variable], default_experiment: dict) -> None:
    units = sorted({v.unit for v in variables if v.unit})
    if units:
        root.append(unit_definitions(units))
    categories = ET.SubElement(root, "LogCategories")
    for name, text in LOG_CATEGORIES:
        ET.SubElement(categories, "Category", name=name, description=text)
    ET.SubElement(root, "DefaultExperiment",
                  {k: repr(float(x)) for k, x in default_experiment.items()})


def _attributes(vr: int, v: Variable) -> tuple[dict, dict]:
    """(variable attributes, typed attributes: start and unit) of one variable."""
    attributes = {"name": v.name, "valueReference": str(vr), "description": v.description,
                  "causality": v.causality, "variability": _variability(v)}
    if v.causality == "parameter":
        attributes["initial"] = "exact"
    typed = {}
    if v.start is not None and v.causality in ("parameter", "input"):
        typed["start"] = start_text(v.start)
    if v.unit:
        typed["unit"] = v.unit
    for bound in ("min", "max"):
        if getattr(v, bound) is not None and v.type != "Boolean":
            typed[bound] = start_text(getattr(v, bound))
    return attributes, typed


def _fmi2_variables(root: ET.Element, variables: Sequence[Variable]) -> None:
    model_variables = ET.SubElement(root, "ModelVariables")
    for vr, v in enumerate(variables):
        attributes, typed = _attributes(vr, v)
        element = ET.SubElement(model_variables, "ScalarVariable", attributes)
        ET.SubElement(element, v.type, typed)
    structure = ET.SubElement(root, "ModelStructure")
    outputs = [(vr, v) for vr, v in enumerate(variables) if v.causality == "output"]
    for tag in ("Outputs", "InitialUnknowns"):
        group = ET.SubElement(structure, tag)
        for vr, v in outputs:
            known = dependencies(variables, v, initial=tag == "InitialUnknowns")
            ET.SubElement(group, "Unknown", index=str(vr + 1),
                          dependencies=" ".join(str(i + 1) for i in known))


def _fmi3_variables(root: ET.Element, variables: Sequence[Variable]) -> None:
    model_variables = ET.SubElement(root, "ModelVariables")
    for vr, v in enumerate(variables):
        attributes, typed = _attributes(vr, v)
        if v.causality == "independent":
            attributes["variability"] = "continuous"
        ET.SubElement(model_variables, _FMI3_TYPES[v.type], {**attributes, **typed})
    structure = ET.SubElement(root, "ModelStructure")
    outputs = [(vr, v) for vr, v in enumerate(variables) if v.causality == "output"]
    for tag in ("Output", "InitialUnknown"):
        for vr, v in outputs:
            known = dependencies(variables, v, initial=tag == "InitialUnknown")
            ET.SubElement(structure, tag, valueReference=str(vr),
                          dependencies=" ".join(map(str, known)))


def model_description(variables: Sequence[Variable], *, fmi: int, identifier: str, token: str,
                      model_name: str, description: str, version: str,
                      default_experiment: dict, sources: Sequence[str]) -> bytes:
    """The modelDescription.xml of a native co-simulation FMU (FMI ``fmi`` = 2 or 3).

    Args:
        variables: :func:`~twin.fmu.variables.fmi_table` of the FMU (vr = index).
        identifier: Model identifier (binary name).
        token: GUID (FMI 2.0) or instantiation token (FMI 3.0).
        model_name, description: What the importer shows.
        version: The twin version that built it (``generationTool``, ``version``).
        default_experiment: ``startTime``, ``stopTime``, ``stepSize`` [s].
        sources: The C files in ``sources/`` (FMI 2.0 lists them here).
    """
    root = ET.Element("fmiModelDescription", {
        "fmiVersion": f"{fmi}.0", "modelName": model_name, "description": description,
        "author": "twin", "version": version,
        "generationTool": f"twin {version} (native FMU builder, twin.fmu.native)",
        "variableNamingConvention": "structured",
        ("guid" if fmi == 2 else "instantiationToken"): token,
    })
    if fmi == 2:
        root.set("numberOfEventIndicators", "0")
        cs = ET.SubElement(root, "CoSimulation", {
            "modelIdentifier": identifier, "needsExecutionTool": "false",
            "canHandleVariableCommunicationStepSize": "true", "canInterpolateInputs": "false",
            "maxOutputDerivativeOrder": "0", "canRunAsynchronuously": "false",
            "canBeInstantiatedOnlyOncePerProcess": "false",
            "canNotUseMemoryManagementFunctions": "true", "canGetAndSetFMUstate": "true",
            "canSerializeFMUstate": "true", "providesDirectionalDerivative": "false"})
        files = ET.SubElement(cs, "SourceFiles")
        for name in sources:
            if name.endswith(".c"):
                ET.SubElement(files, "File", name=name)
        _common(root, variables, default_experiment)
        _fmi2_variables(root, variables)
    elif fmi == 3:
        ET.SubElement(root, "CoSimulation", {
            "modelIdentifier": identifier, "needsExecutionTool": "false",
            "canBeInstantiatedOnlyOncePerProcess": "false", "canGetAndSetFMUState": "true",
            "canSerializeFMUState": "true", "providesDirectionalDerivatives": "false",
            "providesAdjointDerivatives": "false",
            "canHandleVariableCommunicationStepSize": "true", "maxOutputDerivativeOrder": "0",
            "hasEventMode": "false", "providesIntermediateUpdate": "false",
            "canReturnEarlyAfterIntermediateUpdate": "false"})
        _common(root, variables, default_experiment)
        _fmi3_variables(root, variables)
    else:
        raise ValueError(f"FMI version must be 2 or 3, not {fmi!r}")
    ET.indent(root, space="  ")
    return ET.tostring(root, encoding="UTF-8", xml_declaration=True) + b"\n"


def build_description(identifier: str, sources: Sequence[str]) -> bytes:
    """``sources/buildDescription.xml`` (FMI 3.0): one C99 source file set, libm."""
    root = ET.Element("fmiBuildDescription", fmiVersion="3.0")
    configuration = ET.SubElement(root, "BuildConfiguration", modelIdentifier=identifier)
    files = ET.SubElement(configuration, "SourceFileSet", language="C99")
    for name in sources:
        if name.endswith(".c"):
            ET.SubElement(files, "SourceFile", name=name)
    ET.SubElement(configuration, "Library", name="m",
                  description="the C math library (sin, cos, sqrt, hypot)")
    ET.indent(root, space="  ")
    return ET.tostring(root, encoding="UTF-8", xml_declaration=True) + b"\n"
