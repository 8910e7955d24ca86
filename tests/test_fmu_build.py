"""Building the FMUs: validation, units, descriptions, start values, CLI (issues 6 and 11)."""

from __future__ import annotations

import re
import zipfile
from pathlib import Path

import numpy as np
import pytest
from fmpy import read_model_description

import twin
from twin.cli import main
from twin.fmu import FmuError, build_optimizer_fmu, validate
from twin.fmu.plant import TransportRoll
from twin.fmu.sources import model_identifier

ROOT = Path(__file__).resolve().parents[1]
PAPER = ROOT / "scenarios" / "paper-15t.toml"
EXPERIMENT = ROOT / "scenarios" / "experiment-2t.toml"


@pytest.fixture(scope="module")
def fmus(built_fmus) -> dict[str, Path]:
    """The paper's optimizer and the plant, FMI 2.0 and 3.0 (built once per run, conftest)."""
    return built_fmus


@pytest.mark.parametrize("key", ["paper2", "paper3", "plant2", "plant3"])
def test_validation_reports_zero_problems(fmus, key):
    """fmpy.validation.validate_fmu finds no problem in either FMI version of either FMU."""
    assert validate(fmus[key]) == []
    version = read_model_description(str(fmus[key])).fmiVersion
    assert version == ("3.0" if key.endswith("3") else "2.0")


@pytest.mark.parametrize("key", ["paper2", "paper3", "plant2", "plant3"])
def test_every_variable_has_a_description_and_a_default_experiment(fmus, key):
    """No variable without a description; the default experiment is declared."""
    md = read_model_description(str(fmus[key]))
    assert all(v.description for v in md.modelVariables)
    assert md.defaultExperiment is not None and md.defaultExperiment.stepSize is not None
    assert md.description


@pytest.mark.parametrize("key", ["paper2", "paper3"])
def test_units_are_declared_with_their_si_base_units(fmus, key):
    """Wrench, acceleration, force and pressure variables carry N, N.m, m/s2, rad/s2, Pa."""
    md = read_model_description(str(fmus[key]))
    unit = {v.name: v.unit for v in md.modelVariables}
    expected = {"wrench_fx": "N", "wrench_mz": "N.m", "accel_y": "m/s2", "alpha_z": "rad/s2",
                "gravity_magnitude": "m/s2", "part_mass": "kg", "supply_pressure": "Pa",
                "clamp_8_force_z": "N", "clamp_3_normal_force": "N", "clamp_1_pressure": "Pa",
                "min_cone_margin": "N", "total_wrench_my": "N.m"}
    assert {n: unit[n] for n in expected} == expected
    base = {u.name: u.baseUnit for u in md.unitDefinitions}
    assert (base["N"].kg, base["N"].m, base["N"].s) == (1, 1, -2)
    assert (base["N.m"].kg, base["N.m"].m, base["N.m"].s) == (1, 2, -2)
    assert (base["Pa"].kg, base["Pa"].m, base["Pa"].s) == (1, -1, -2)
    assert (base["rad/s2"].rad, base["rad/s2"].s) == (1, -2)
    bar = [d for u in md.unitDefinitions if u.name == "Pa" for d in u.displayUnits]
    assert any(d.name == "bar" and d.factor == 1e-5 for d in bar)


@pytest.mark.parametrize("key", ["paper2", "paper3"])
def test_start_values_are_the_scenario_exactly(fmus, key):
    """Parameter and input start values round-trip the scenario's doubles (17 digits)."""
    scenario = twin.load_scenario(PAPER)
    md = read_model_description(str(fmus[key]))
    start = {v.name: v.start for v in md.modelVariables}
    assert float(start["mu"]) == scenario.fixture.mu
    assert float(start["part_mass"]) == scenario.part.mass_kg
    wrench = [float(start[f"wrench_{c}"]) for c in ("fx", "fy", "fz", "mx", "my", "mz")]
    assert wrench == list(scenario.load.wrench)
    assert float(start["gravity_magnitude"]) == twin.units.STANDARD_GRAVITY_MPS2
    assert [float(start[f"gravity_dir_{a}"]) for a in "xyz"] == [0.0, 0.0, 0.0]
    outputs = [v for v in md.modelVariables if v.causality == "output"]
    assert len(outputs) == 5 * scenario.count + 15  # per clamp 5, then 11 real and 4 discrete


def test_scenario_is_bundled_and_identifier_follows_the_file_name(fmus):
    """resources/scenario.toml is the scenario file; the identifier comes from the FMU's name."""
    with zipfile.ZipFile(fmus["paper3"]) as z:
        assert z.read("resources/scenario.toml") == PAPER.read_bytes()
        assert "binaries/x86_64-linux/Paper15tFmi3.so" in z.namelist()
    md = read_model_description(str(fmus["paper2"]))
    assert md.coSimulation.modelIdentifier == "Paper15t"
    assert model_identifier("3-clamp test") == "Fmu3ClampTest"


def test_plant_parameters_start_at_the_model_defaults(fmus):
    """The plant FMU's parameters start at TransportRoll's defaults, with their units."""
    md = read_model_description(str(fmus["plant2"]))
    params = {v.name: v for v in md.modelVariables if v.causality == "parameter"}
    defaults = TransportRoll()
    assert {n: float(v.start) for n, v in params.items()} == {
        n: getattr(defaults, n) for n in params
    }
    assert params["roll_duration"].unit == "s" and params["pitch_amplitude"].unit == "rad"


def test_bad_targets_and_scenarios_are_refused(tmp_path):
    """A target without .fmu, an FMI version other than 2 or 3 and a bad scenario are errors."""
    with pytest.raises(FmuError, match=r"\.fmu"):
        build_optimizer_fmu(PAPER, tmp_path / "paper.zip")
    with pytest.raises(FmuError, match="2 or 3"):
        build_optimizer_fmu(PAPER, tmp_path / "paper.fmu", fmi=1)
    bad = tmp_path / "bad.toml"
    bad.write_text(EXPERIMENT.read_text().replace("mu = 0.4", "mu = -0.4"))
    with pytest.raises(twin.ScenarioError) as info:
        build_optimizer_fmu(bad, tmp_path / "bad.fmu")
    assert info.value.field == "fixture.mu"
    assert not (tmp_path / "bad.fmu").exists()


def test_cli_build_and_validate(tmp_path, capsys):
    """`twin fmu build` exits 0 and writes a valid FMU; a bad scenario exits 2 naming the field."""
    out = tmp_path / "exp.fmu"
    assert main(["fmu", "build", str(EXPERIMENT), "-o", str(out)]) == 0
    assert main(["fmu", "validate", str(out)]) == 0
    assert "0 problem(s)" in capsys.readouterr().out
    bad = tmp_path / "bad.toml"
    bad.write_text(EXPERIMENT.read_text().replace("radius_m = 0.7", "radius_m = -0.7"))
    assert main(["fmu", "build", str(bad), "-o", str(tmp_path / "bad.fmu")]) == 2
    assert "part.radius_m" in capsys.readouterr().err
    assert main(["fmu", "validate", str(tmp_path / "missing.fmu")]) == 2


@pytest.mark.parametrize("name, scenario", [("paper-15t.fmu", PAPER),
                                            ("paper-15t-fmi3.fmu", PAPER),
                                            ("experiment-2t.fmu", EXPERIMENT)])
def test_committed_fmus_bundle_the_current_scenarios(name, scenario):
    """The FMUs shipped in fmu/ hold today's scenario file (rebuild with fmu/build.sh if not)."""
    path = ROOT / "fmu" / name
    if not path.is_file():
        pytest.skip(f"{path} not built (run fmu/build.sh)")
    with zipfile.ZipFile(path) as z:
        assert z.read("resources/scenario.toml") == scenario.read_bytes()
    assert validate(path) == []


@pytest.mark.parametrize("name, key", [("paper-15t.fmu", "paper2"),
                                       ("paper-15t-fmi3.fmu", "paper3"),
                                       ("experiment-2t.fmu", "experiment2"),
                                       ("plant.fmu", "plant2"), ("plant-fmi3.fmu", "plant3")])
def test_committed_fmus_are_native_and_current(built_fmus, name, key):
    """fmu/*.fmu are native and built from today's sources, constants and variables: their
    content-derived token equals a fresh build's (if not: sh fmu/build.sh)."""
    path = ROOT / "fmu" / name
    if not path.is_file():
        pytest.skip(f"{path} not built (run fmu/build.sh)")
    root, cs = _attributes(path)
    fresh = _attributes(built_fmus[key])[0]
    token = "guid" if "guid" in root else "instantiationToken"
    assert cs["needsExecutionTool"] == "false"
    assert root[token] == fresh[token], f"{name} is stale: rebuild with sh fmu/build.sh"


def test_unit_exponents_match_the_definitions():
    """Every declared unit's base exponents are dimensionally right (N = kg m s^-2, ...)."""
    from twin.fmu.variables import UNITS

    def product(*units):
        total = {}
        for u, power in units:
            for k, v in UNITS[u].items():
                total[k] = total.get(k, 0) + power * v
        return {k: v for k, v in total.items() if v}

    assert product(("N", 1), ("m", 1)) == UNITS["N.m"]
    assert product(("N", 1), ("m", -2)) == UNITS["Pa"]
    assert product(("kg", 1), ("m/s2", 1)) == UNITS["N"]
    assert product(("rad/s", 1), ("Hz", 1)) == UNITS["rad/s2"]
    assert np.isclose(dict(twin.fmu.variables.DISPLAY_UNITS["rad"])["deg"], 57.29577951308232)


# --- the native FMU (issue 11) ---------------------------------------------------------------

def _attributes(fmu) -> tuple[dict, dict]:
    import xml.etree.ElementTree as ET

    with zipfile.ZipFile(fmu) as z:
        root = ET.fromstring(z.read("modelDescription.xml"))
    return root.attrib, root.find("CoSimulation").attrib


@pytest.mark.parametrize("key", ["paper2", "paper3", "plant2", "plant3"])
def test_native_model_description_promises_what_importers_expect(fmus, key):
    """needsExecutionTool false, state get/set and serialisation, twin's version, a GUID."""
    from twin.fmu.sources import twin_version

    root, cs = _attributes(fmus[key])
    state = "canGetAndSetFMUState" if key.endswith("3") else "canGetAndSetFMUstate"
    assert cs["needsExecutionTool"] == "false" and cs[state] == "true"
    assert cs[state.replace("GetAndSet", "Serialize")] == "true"
    assert cs["canHandleVariableCommunicationStepSize"] == "true"
    assert f"twin {twin_version()}" in root["generationTool"] and root["version"] == twin_version()
    token = root["guid" if key.endswith("2") else "instantiationToken"]
    assert re.fullmatch(r"\{[0-9a-f]{8}-[0-9a-f]{4}-[0-9a-f]{4}-[0-9a-f]{4}-[0-9a-f]{12}\}", token)


def test_the_token_is_derived_from_the_content(fmus, tmp_path):
    """Building again gives the same GUID; another mu, or the other FMI version, another one."""
    again = build_optimizer_fmu(PAPER, tmp_path / "paper-15t.fmu")
    assert _attributes(again)[0]["guid"] == _attributes(fmus["paper2"])[0]["guid"]
    changed = tmp_path / "changed.toml"
    changed.write_text(PAPER.read_text().replace("mu = 0.4", "mu = 0.41"))
    other = build_optimizer_fmu(changed, tmp_path / "paper-15t-b.fmu")
    assert _attributes(other)[0]["guid"] != _attributes(fmus["paper2"])[0]["guid"]
    assert (_attributes(fmus["paper3"])[0]["instantiationToken"]
            != _attributes(fmus["paper2"])[0]["guid"])


@pytest.mark.parametrize("key", ["paper2", "paper3"])
def test_sources_binary_and_documentation_are_shipped(fmus, key):
    """sources/ holds every file the build lists (buildDescription.xml for FMI 3.0), the binary
    is for this platform, and documentation/ has the page, the plot and the cross-check files."""
    from fmpy import read_model_description

    from twin.fmu.compiler import host_platform

    md = read_model_description(str(fmus[key]))
    identifier = md.coSimulation.modelIdentifier
    listed = md.buildConfigurations[0].sourceFileSets[0].sourceFiles
    with zipfile.ZipFile(fmus[key]) as z:
        names = set(z.namelist())
        page = z.read("documentation/index.html").decode()
        png = z.read("documentation/result.png")
    assert listed and all(f"sources/{n}" in names for n in listed)
    assert {"sources/twin_core.h", "sources/arm.h", "sources/twin_fmu_generated.h"} <= names
    assert ("sources/buildDescription.xml" in names) == key.endswith("3")
    assert f"binaries/{host_platform().folder(int(key[-1]))}/{identifier}.so" in names
    assert {n.split("/")[1] for n in names if n.startswith("binaries/")} == {
        host_platform().folder(int(key[-1]))}  # the default: this machine's platform only
    assert png.startswith(b"\x89PNG")
    assert all(v.name in page for v in md.modelVariables) and "result.png" in page
    for suffix in ("_in.csv", "_ref.csv", "_ref.opt"):
        assert f"documentation/cross-check/{identifier}{suffix}" in names
    assert "documentation/cross-check/ReadMe.txt" in names


@pytest.mark.parametrize("key", ["paper2", "paper3", "plant2", "plant3"])
def test_cross_check_files_pass_fmpys_validate_test_fmu(fmus, key, tmp_path):
    """The cross-check layout of the Modelica Association: fmpy's validate_test_fmu finds nothing,
    and the FMU re-simulated on <Model>_in.csv reproduces <Model>_ref.csv."""
    from fmpy import simulate_fmu
    from fmpy.cross_check.validate_vendor_repo import validate_test_fmu
    from fmpy.util import read_csv, read_ref_opt_file

    from twin.fmu.crosscheck import export_cross_check

    model_dir, = export_cross_check(fmus[key], tmp_path)  # one platform: this machine's
    assert validate_test_fmu(str(model_dir)) == []
    name = model_dir.name
    opts = read_ref_opt_file(str(model_dir / f"{name}_ref.opt"))
    ref = read_csv(str(model_dir / f"{name}_ref.csv"))
    inputs = model_dir / f"{name}_in.csv"
    res = simulate_fmu(str(model_dir / f"{name}.fmu"), stop_time=opts["StopTime"],
                       output_interval=opts["StepSize"],
                       input=read_csv(str(inputs)) if inputs.exists() else None,
                       output=list(ref.dtype.names[1:]))
    for column in ref.dtype.names[1:]:
        scale = max(np.abs(ref[column]).max(), 1e-12)
        assert np.abs(res[column] - ref[column]).max() <= 1e-7 * scale, column


def test_the_vendor_repository_layout_passes_validate_vendor_repo(tmp_path):
    """The committed FMUs laid out as the FMI Cross-Check repository expects (one folder per
    platform each carries): `python -m fmpy.cross_check.validate_vendor_repo DIR` exits 0
    with 0 problems, having validated the FMI 2.0 ones (it reads 1.0 and 2.0 only); a
    reference CSV naming a variable the FMU lacks makes it fail."""
    import subprocess
    import sys

    from twin.fmu.crosscheck import export_cross_check

    shipped = [ROOT / "fmu" / n for n in ("paper-15t.fmu", "plant.fmu", "paper-15t-fmi3.fmu")]
    if not all(p.is_file() for p in shipped):
        pytest.skip("fmu/ is not built (run fmu/build.sh)")
    dirs = [d for fmu in shipped for d in export_cross_check(fmu, tmp_path)]
    assert {d.parts[-4] for d in dirs} >= {"linux64", "win64", "darwin64", "x86_64-windows"}
    for d in dirs:
        assert all(f.stat().st_size <= 1e6 for f in d.iterdir() if f.suffix != ".fmu")
    command = [sys.executable, "-m", "fmpy.cross_check.validate_vendor_repo", str(tmp_path)]
    done = subprocess.run(command, capture_output=True, text=True, timeout=600, check=False)
    assert done.returncode == 0, done.stdout[-3000:]
    assert "0 problems found" in done.stdout
    validated = int(re.search(r"Validated (\d+) FMUs", done.stdout).group(1))
    assert validated == len(dirs) == 13  # counted: 4 + 4 FMI 2.0 folders, 5 FMI 3.0
    ref = next(d for d in dirs if d.parts[-4] == "linux64" and d.name == "Paper15t")
    csv = ref / "Paper15t_ref.csv"
    csv.write_text(csv.read_text().replace("clamp_1_force_x", "no_such_variable", 1))
    broken = subprocess.run(command, capture_output=True, text=True, timeout=600, check=False)
    assert broken.returncode == 1 and "no_such_variable" in broken.stdout


def test_no_c_compiler_is_a_clear_error(tmp_path, monkeypatch):
    """Without a compiler the native build fails with a message saying what to do; no file left."""
    from twin.errors import CompilerError
    from twin.fmu import compiler

    monkeypatch.setenv("PATH", str(tmp_path))
    monkeypatch.delenv("CC", raising=False)
    monkeypatch.setattr(compiler.sysconfig, "get_config_var", lambda name: None)
    monkeypatch.setattr(compiler, "zig_command", lambda: None)
    with pytest.raises(CompilerError, match="no C compiler found.*pip install ziglang"):
        build_optimizer_fmu(EXPERIMENT, tmp_path / "exp.fmu")
    assert not (tmp_path / "exp.fmu").exists()
    monkeypatch.setenv("CC", "definitely-not-a-compiler")
    with pytest.raises(CompilerError):
        compiler.find_compiler()


def test_cli_cross_check_and_info(fmus, tmp_path, capsys):
    """`twin fmu cross-check` lays out the files and finds 0 problems; `twin fmu info` lists the
    variables with their units; a missing FMU is exit 2."""
    assert main(["fmu", "cross-check", str(fmus["paper3"]), "-o", str(tmp_path)]) == 0
    out = capsys.readouterr().out
    assert "validate_test_fmu: 0 problem(s)" in out and "fmus/3.0/cs/x86_64-linux" in out
    assert main(["fmu", "info", str(fmus["paper2"])]) == 0
    assert "clamp_8_pressure" in capsys.readouterr().out
    assert main(["fmu", "cross-check", str(tmp_path / "none.fmu"), "-o", str(tmp_path)]) == 2


def test_a_failed_build_leaves_the_old_fmu_and_names_an_unwritable_target(fmus, tmp_path,
                                                                           monkeypatch):
    """A build refused by validation leaves the FMU already at the target byte for byte; a
    directory as the target is an error naming it (exit 2 from the CLI)."""
    target = tmp_path / "paper-15t.fmu"
    target.write_bytes(fmus["paper2"].read_bytes())
    before = target.read_bytes()
    monkeypatch.setattr("twin.fmu.build.validate", lambda path: ["an injected problem"])
    with pytest.raises(FmuError, match="injected"):
        build_optimizer_fmu(PAPER, target)
    assert target.read_bytes() == before
    monkeypatch.undo()
    (tmp_path / "folder.fmu").mkdir()
    assert main(["fmu", "build", str(PAPER), "-o", str(tmp_path / "folder.fmu")]) == 2


def test_build_defaults_to_out_and_shows_progress(tmp_path, monkeypatch, capsys):
    """Without -o the build goes to out/fmu/<name>.fmu (the shipped fmu/ stays untouched), with
    a progress line per stage on stderr; --quiet prints none."""
    monkeypatch.chdir(tmp_path)
    assert main(["fmu", "build", str(EXPERIMENT)]) == 0
    err = capsys.readouterr().err
    assert (tmp_path / "out" / "fmu" / "experiment-2t.fmu").is_file()
    assert "compiling Experiment2t for linux64" in err and "cross-checking" in err
    assert main(["fmu", "plant", "--quiet"]) == 0
    assert capsys.readouterr().err == ""
    assert (tmp_path / "out" / "fmu" / "plant.fmu").is_file()
    assert main(["fmu", "build", str(EXPERIMENT), "--platforms", "linux64,beos"]) == 2
    assert "beos" in capsys.readouterr().err


@pytest.mark.parametrize("verb", ["validate", "info"])
def test_validate_and_info_refuse_what_is_not_an_fmu(tmp_path, capsys, verb):
    """A text file, an empty zip and a folder: exit 2 naming the file and why, no traceback."""
    import zipfile as zf

    text = tmp_path / "notes.fmu"
    text.write_text("not a zip")
    empty = tmp_path / "empty.fmu"
    with zf.ZipFile(empty, "w"):
        pass
    for path, why in ((text, "not a zip"), (empty, "without modelDescription.xml"),
                      (tmp_path, "not a file")):
        assert main(["fmu", verb, str(path)]) == 2
        out = capsys.readouterr()
        said = out.out + out.err
        assert str(path) in said and why in said and "Traceback" not in said
