"""The fixture's system package: ``twin fmu ssp S -o fixture.ssp`` (SSP 1.0, issue 25).

Its XML is validated against the SSP 1.0.1 schemas of the Modelica Association's
ssp-standard repository (``tests/data/ssp/``, BSD 2-clause, their LICENSE.txt beside them),
and the project's own master runs it, reading the wiring, the parameter sets and the
experiment from the package: the same time series as ``twin cosim`` given the FMUs.
"""

from __future__ import annotations

import zipfile
from pathlib import Path

import numpy as np
import pytest

from twin.cli import main

ROOT = Path(__file__).resolve().parents[1]
SCHEMAS = ROOT / "tests" / "data" / "ssp"
EXPERIMENT = ROOT / "scenarios" / "experiment-2t.toml"
FAST = {"roll_start": 0.05, "roll_duration": 0.3, "brake_start": 0.1, "brake_duration": 0.2}


def _schema(name: str):
    from lxml import etree

    return etree.XMLSchema(etree.parse(str(SCHEMAS / name)))


@pytest.fixture(scope="module")
def package(tmp_path_factory) -> Path:
    """`twin fmu ssp` of the experiment (built once for the module)."""
    out = tmp_path_factory.mktemp("ssp") / "fixture.ssp"
    assert main(["fmu", "ssp", str(EXPERIMENT), "-o", str(out), "--stop-time", "0.5",
                 "--step", "0.05", "--quiet"]) == 0
    return out


def test_the_package_validates_against_the_ssp_schemas(package):
    """SystemStructure.ssd against SystemStructureDescription.xsd, both parameter sets against
    SystemStructureParameterValues.xsd; the FMUs are in resources/."""
    from lxml import etree

    with zipfile.ZipFile(package) as z:
        names = set(z.namelist())
        ssd = etree.fromstring(z.read("SystemStructure.ssd"))
        ssvs = [etree.fromstring(z.read(f"resources/{n}.ssv")) for n in ("optimizer", "plant")]
    assert {"resources/experiment-2t.fmu", "resources/plant.fmu"} <= names
    schema = _schema("SystemStructureDescription.xsd")
    assert schema.validate(ssd), schema.error_log
    values = _schema("SystemStructureParameterValues.xsd")
    for ssv in ssvs:
        assert values.validate(ssv), values.error_log


def test_the_schemas_catch_a_broken_package(package):
    """The validation can fail: a connection without its required endConnector is refused."""
    from lxml import etree

    with zipfile.ZipFile(package) as z:
        ssd = etree.fromstring(z.read("SystemStructure.ssd"))
    connection = ssd.find(".//{http://ssp-standard.org/SSP1/SystemStructureDescription}"
                          "Connection")
    del connection.attrib["endConnector"]
    assert not _schema("SystemStructureDescription.xsd").validate(ssd)


def test_wiring_and_parameters_are_the_cosims(package, experiment):
    """Plant outputs to optimizer inputs of the same name (gravity, acceleration, angular
    acceleration), the scenario's parameters, the wrench inputs at 0 N."""
    from twin.fmu.ssp import read_ssp
    from twin.fmu.variables import ACCEL_NAMES, ALPHA_NAMES, GRAVITY_NAMES

    system = read_ssp(package)
    try:
        wired = {(s, o, e, i) for s, o, e, i in system.connections}
        assert wired == {("plant", n, "optimizer", n)
                         for n in (*GRAVITY_NAMES, *ACCEL_NAMES, *ALPHA_NAMES)}
        opt = system.parameters["optimizer"]
        assert opt["mu"] == experiment.fixture.mu and opt["part_mass"] == experiment.part.mass_kg
        assert opt["wrench_fz"] == 0.0 and opt["objective_kind"] == 0
        assert opt["compute_pressures"] is True
        assert system.parameters["plant"]["roll_turns"] == 1.0
        assert (system.stop_time, system.step) == (0.5, 0.05)
    finally:
        system.close()


def test_the_master_runs_the_package_as_it_runs_the_fmus(package, tmp_path):
    """run_ssp (the package's wiring and parameters) and run_cosim (the same two FMUs, the
    same values) give the same series, bit for bit; the part's weight is carried."""
    from twin.fmu.cosim import run_cosim
    from twin.fmu.ssp import read_ssp, run_ssp

    result, system = run_ssp(package, plant_values=FAST)
    try:
        values = dict(system.parameters["optimizer"])
        for n in list(values):
            if n.startswith("wrench_"):
                values.pop(n)
        direct = run_cosim(system.components["optimizer"], system.components["plant"], 0.5,
                           0.05, optimizer_values=values,
                           plant_values={**system.parameters["plant"], **FAST})
    finally:
        system.close()
    assert len(result.time_s) == 11
    for name, column in direct.columns.items():
        np.testing.assert_array_equal(result.columns[name], column, err_msg=name)
    assert result.columns["feasible"].all()
    total = np.array([result.columns[f"total_wrench_f{a}"][0] for a in "xyz"])
    assert np.linalg.norm(total) == pytest.approx(2000 * 9.80665, rel=1e-2)  # and the road
    read_ssp(package).close()


def test_cli_writes_and_cosim_runs_the_package(package, tmp_path, capsys):
    """`twin cosim fixture.ssp` runs the package `twin fmu ssp` wrote (exit as for the FMUs)
    and prints the peak pressure in bar against the supply; --plant with a package and a
    target that is not .ssp are refused."""
    out = package
    csv = tmp_path / "run.csv"
    code = main(["cosim", str(out), "-o", str(csv), "--quiet", "--stop-time", "0.2"])
    text = capsys.readouterr().out
    assert code in (0, 1) and csv.is_file()
    assert "peak pressure:" in text and "bar" in text and "supply" in text
    rows = [line for line in csv.read_text().splitlines() if not line.startswith("#")]
    assert len(rows) == 1 + 5  # the header, t = 0 to 0.2 s
    assert main(["cosim", str(out), "--plant", "fmu/plant.fmu", "-o", str(csv)]) == 2
    assert main(["fmu", "ssp", str(EXPERIMENT), "-o", str(tmp_path / "x.zip")]) == 2
