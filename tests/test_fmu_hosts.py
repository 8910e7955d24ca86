"""The native FMUs in hosts without Python or without twin (issue 11, "What it must show").

- ``ecos`` (the C++ engine of the ecospy wheel) under ``env -i``: no Python in the process;
- a fresh virtual environment with fmpy and numpy but not twin;
- libcosimpy (the Open Simulation Platform's libcosim, FMI 2.0) and fmutool's checks;
- the FMU rebuilt from its own ``sources/`` by fmpy (cmake), and copied alone elsewhere.

References: ``twin.solve`` (the Python API) and the Pinocchio statics
(:meth:`twin.arm.FixtureArms.statics`), computed in this process.
"""

from __future__ import annotations

import csv
import json
import os
import re
import shutil
import stat
import subprocess
import sys
import textwrap
import venv
from pathlib import Path

import numpy as np
import pytest

import twin
from twin.arm import FixtureArms
from twin.fmu.variables import WRENCH_NAMES

ROOT = Path(__file__).resolve().parents[1]
PAPER = ROOT / "scenarios" / "paper-15t.toml"
FORCE_NAMES = [f"clamp_{i + 1}_force_{a}" for i in range(8) for a in "xyz"]
PRESSURE_NAMES = [f"clamp_{i + 1}_pressure" for i in range(8)]


@pytest.fixture(scope="module")
def fmus(built_fmus) -> dict:
    return {2: built_fmus["paper2"], 3: built_fmus["paper3"]}


@pytest.fixture(scope="module")
def own_load(paper):
    """The API's answer for the scenario's own load, and the Pinocchio pressures for it."""
    result = twin.solve(paper)
    return result.forces_N, FixtureArms.from_scenario(paper).statics(result.forces_N).pressure_Pa


KINDS = ("paper", "paper-limited", "min-pressure")
RICH = 10e5  # [Pa]: the paper load is held at 10 bar (paper-limited feasible)


def _kind_scenario_text(kind: str) -> str:
    """The paper example with [objective] kind and a 10 bar supply (the FMU's start values)."""
    text = PAPER.read_text().replace("[objective]\n", f'[objective]\nkind = "{kind}"\n')
    return text + f"\n[arm]\nsupply_pressure_Pa = {RICH!r}\n"


@pytest.fixture(scope="module")
def kind_fmus(fmus, tmp_path_factory):
    """FMI 2.0 and 3.0 FMUs whose objective_kind starts at each kind (10 bar)."""
    from twin.fmu import build_optimizer_fmu

    where = tmp_path_factory.mktemp("kinds")
    out = {}
    for kind in KINDS:
        scenario = where / f"paper-{kind}.toml"
        scenario.write_text(_kind_scenario_text(kind))
        for version in (2, 3):
            out[kind, version] = build_optimizer_fmu(scenario, where / f"{kind}-{version}.fmu",
                                                     fmi=version)
    return out


def _api_forces(kind: str):
    """The Python API's forces (N, 3) for the paper load at 10 bar under kind."""
    from twin.pipeline import run

    scenario = twin.load_scenario(PAPER).updated({"arm.supply_pressure_Pa": RICH})
    first = twin.solve(scenario)
    return run(scenario, objective=kind, init=first).result.forces_N


# --- ecos under env -i ---------------------------------------------------------------------

def _ecos(tmp_path: Path) -> Path:
    try:
        import ecospy
    except ImportError:
        pytest.skip("ecospy is not installed (pip install ecospy)")
    binaries = Path(ecospy.__file__).parent / "binaries"
    target = tmp_path / "ecos"
    shutil.copytree(binaries, target)
    for name in ("ecos", "proxyfmu"):
        path = target / name
        path.chmod(path.stat().st_mode | stat.S_IXUSR)
    probe = subprocess.run([str(target / "ecos"), "--version"], capture_output=True, text=True,
                           check=False)
    if probe.returncode != 0 and "libtbb" in probe.stderr:
        pytest.skip("ecos needs libtbb (apt-get install -y libtbb12)")
    return target / "ecos"


def _ecos_columns(path: Path) -> dict[str, np.ndarray]:
    with open(path, newline="") as handle:
        rows = list(csv.reader(handle, skipinitialspace=True))
    names = [n.split("::")[-1].split("[")[0] for n in rows[0]]
    data = np.array([[float(x) for x in row] for row in rows[1:]])
    return dict(zip(names, data.T))


@pytest.mark.slow
@pytest.mark.parametrize("version", [2, 3])
@pytest.mark.parametrize("kind", KINDS[1:])
def test_ecos_runs_every_objective_kind_with_no_python(kind_fmus, tmp_path, version, kind):
    """`env -i ecos simulate` of FMUs starting at objective_kind 1 and 2 (10 bar): exit 0, the
    forces of every row the Python API's (solve_objective) to 1e-6, feasible and status 0."""
    ecos = _ecos(tmp_path)
    fmu = shutil.copy(kind_fmus[kind, version], tmp_path / f"k{version}.fmu")
    done = subprocess.run(["env", "-i", str(ecos), "simulate", "--path", fmu, "--stepSize",
                           "0.01", "--stopTime", "0.1"], cwd=tmp_path, capture_output=True,
                          text=True, timeout=120, check=False)
    assert done.returncode == 0, done.stdout + done.stderr
    columns = _ecos_columns(tmp_path / f"k{version}.csv")
    got = np.stack([columns[n] for n in FORCE_NAMES], axis=1).reshape(-1, 8, 3)
    ref = _api_forces(kind)
    np.testing.assert_allclose(got, np.broadcast_to(ref, got.shape), rtol=0,
                               atol=1e-6 * np.abs(ref).max())
    assert (columns["feasible"] == 1).all() and (columns["status"] == 0).all()
    assert np.all(columns["min_supply_pressure"] > 9e5)


@pytest.mark.slow
@pytest.mark.parametrize("version", [2, 3])
def test_ecos_runs_the_fmu_with_no_python_in_the_process(fmus, own_load, tmp_path, version):
    """`env -i ecos simulate`: exit 0, and the forces of every row equal twin.solve's."""
    ecos = _ecos(tmp_path)
    fmu = shutil.copy(fmus[version], tmp_path / f"paper{version}.fmu")
    done = subprocess.run(["env", "-i", str(ecos), "simulate", "--path", fmu, "--stepSize",
                           "0.01", "--stopTime", "0.2"], cwd=tmp_path, capture_output=True,
                          text=True, timeout=120, check=False)
    assert done.returncode == 0, done.stdout + done.stderr
    columns = _ecos_columns(tmp_path / f"paper{version}.csv")
    forces, pressures = own_load
    assert len(columns["time"]) >= 20
    got = np.stack([columns[n] for n in FORCE_NAMES], axis=1).reshape(-1, 8, 3)
    # ecos writes 6 decimals: 1e-6 N on forces of up to 67 kN (1e-11 relative)
    np.testing.assert_allclose(got, np.broadcast_to(forces, got.shape), rtol=1e-9, atol=2e-6)
    p = np.stack([columns[n] for n in PRESSURE_NAMES], axis=1)
    np.testing.assert_allclose(p, np.broadcast_to(pressures, p.shape), rtol=1e-6)
    assert (columns["feasible"] == 1).all() and (columns["status"] == 0).all()


def test_the_binary_needs_no_python(fmus, tmp_path):
    """The shared library imports nothing from libpython; it exports only FMI functions."""
    import zipfile

    if not shutil.which("nm"):
        pytest.skip("nm (binutils) is not installed")
    for version, fmu in fmus.items():
        with zipfile.ZipFile(fmu) as z:
            name = next(n for n in z.namelist() if n.startswith("binaries/"))
            library = tmp_path / Path(name).name
            library.write_bytes(z.read(name))
        undefined = subprocess.run(["nm", "-D", "--undefined-only", str(library)],
                                   capture_output=True, text=True, check=True).stdout
        assert "Py" not in undefined
        defined = subprocess.run(["nm", "-D", "--defined-only", str(library)],
                                 capture_output=True, text=True, check=True).stdout.split()
        exported = [s for s in defined if s.startswith(("fmi", "twin", "arm", "fmu"))]
        assert exported and all(s.startswith(f"fmi{version}") for s in exported)


# --- a fresh virtual environment without twin -----------------------------------------------

SIMULATE = textwrap.dedent("""
    import json, sys
    import numpy as np
    from fmpy import simulate_fmu
    try:
        import twin  # noqa: F401
        sys.exit("twin is importable in the fresh environment")
    except ImportError:
        pass
    fmu, signal, out = sys.argv[1:4]
    sig = np.load(signal)
    names = json.loads(sys.argv[4])
    start_values = json.loads(sys.argv[5]) if len(sys.argv) > 5 else {}
    res = simulate_fmu(fmu, start_time=0.0, stop_time=float(sig["time"][-1]),
                       output_interval=float(sig["time"][1] - sig["time"][0]), input=sig,
                       output=names, start_values=start_values)
    np.save(out, res)
""")


@pytest.fixture(scope="module")
def fresh_python(tmp_path_factory) -> Path:
    """A new virtual environment with fmpy and numpy only (pip from the package index)."""
    where = tmp_path_factory.mktemp("fresh") / "venv"
    venv.create(where, with_pip=True)
    python = where / ("Scripts" if os.name == "nt" else "bin") / "python"
    done = subprocess.run([str(python), "-m", "pip", "install", "-q", "fmpy", "numpy"],
                          capture_output=True, text=True, timeout=600, check=False)
    if done.returncode != 0:
        pytest.skip(f"pip could not install fmpy and numpy: {done.stderr[-500:]}")
    return python


def _simulation_files(folder, times, load):
    """The input signal (time, wrench_*) as signal.npy and the fmpy script in ``folder``;
    returns the script's path."""
    sig = np.zeros(len(times), dtype=[("time", float)] + [(n, float) for n in WRENCH_NAMES])
    sig["time"] = times
    for name, column in zip(WRENCH_NAMES, load.T):
        sig[name] = column
    np.save(folder / "signal.npy", sig)
    script = folder / "simulate.py"
    script.write_text(SIMULATE)
    return script


@pytest.mark.slow
@pytest.mark.parametrize("version", [2, 3])
def test_fresh_environment_without_twin_simulates_the_fmu(fmus, fresh_python, paper, tmp_path,
                                                          version):
    """fmpy in a venv without twin: forces equal twin.solve's to 1e-9 relative and pressures the
    Pinocchio statics' to 1e-6 relative at every step of a time-varying load."""
    h, stop = 0.01, 0.3
    times = np.round(np.arange(0.0, stop + h / 2, h), 12)
    w0 = np.asarray(paper.load.wrench)
    load = w0 * (1.0 + 0.25 * np.sin(2 * np.pi * 3.0 * times[:, None] + np.arange(6)))
    script = _simulation_files(tmp_path, times, load)
    outputs = FORCE_NAMES + PRESSURE_NAMES + ["feasible", "status"]
    done = subprocess.run([str(fresh_python), str(script), str(fmus[version]),
                           str(tmp_path / "signal.npy"), str(tmp_path / "out.npy"),
                           json.dumps(outputs)], cwd=tmp_path, capture_output=True, text=True,
                          timeout=300, check=False,
                          env={k: v for k, v in os.environ.items()
                               if k not in ("PYTHONPATH", "VIRTUAL_ENV")})
    assert done.returncode == 0, done.stderr
    res = np.load(tmp_path / "out.npy")
    problem, arms, previous = paper.problem(), FixtureArms.from_scenario(paper), None
    for k in range(len(times)):
        previous = twin.solve(problem.with_load(load[max(k - 1, 0)]), init=previous or "cone")
        forces = np.array([res[n][k] for n in FORCE_NAMES]).reshape(8, 3)
        scale = np.abs(previous.forces_N).max()
        assert np.abs(forces - previous.forces_N).max() <= 1e-9 * scale, f"row {k}"
        expected = arms.statics(previous.forces_N).pressure_Pa
        got = np.array([res[n][k] for n in PRESSURE_NAMES])
        assert np.abs(got - expected).max() <= 1e-6 * expected.max(), f"row {k}"
    assert res["feasible"].all() and (res["status"] == 0).all()


@pytest.mark.slow
@pytest.mark.parametrize("version", [2, 3])
@pytest.mark.parametrize("code", [1, 2], ids=KINDS[1:])
def test_fresh_environment_runs_every_objective_kind(fmus, fresh_python, paper, tmp_path,
                                                     version, code):
    """fmpy in a venv without twin, objective_kind 1 and 2 at 10 bar with compute_capacity, a
    time-varying load: forces equal the Python API's to 1e-6 of the largest and
    min_supply_pressure capacity_report's to 1e-6, at every step."""
    from twin.pipeline import run

    h, stop = 0.01, 0.1
    times = np.round(np.arange(0.0, stop + h / 2, h), 12)
    w0 = np.asarray(paper.load.wrench)
    load = w0 * (1.0 + 0.02 * np.sin(2 * np.pi * 4.0 * times[:, None] + np.arange(6)))
    script = _simulation_files(tmp_path, times, load)
    outputs = FORCE_NAMES + ["min_supply_pressure", "disturbance_margin", "feasible", "status"]
    values = {"objective_kind": code, "supply_pressure": RICH, "compute_capacity": True}
    done = subprocess.run([str(fresh_python), str(script), str(fmus[version]),
                           str(tmp_path / "signal.npy"), str(tmp_path / "out.npy"),
                           json.dumps(outputs), json.dumps(values)], cwd=tmp_path,
                          capture_output=True, text=True, timeout=300, check=False,
                          env={k: v for k, v in os.environ.items()
                               if k not in ("PYTHONPATH", "VIRTUAL_ENV")})
    assert done.returncode == 0, done.stderr
    res = np.load(tmp_path / "out.npy")
    scenario = paper.updated({"arm.supply_pressure_Pa": RICH})
    arms, previous = FixtureArms.from_scenario(scenario), None
    for k in range(len(times)):
        w = load[max(k - 1, 0)]
        eq14 = twin.solve(scenario.problem(wrench_N=w), init=previous or "cone")
        outcome = run(scenario, objective=KINDS[code], init=eq14, capacity=True, wrench_N=w,
                      arms=arms)
        previous = outcome.result
        forces = np.array([res[n][k] for n in FORCE_NAMES]).reshape(8, 3)
        ref = outcome.result.forces_N
        assert np.abs(forces - ref).max() <= 1e-6 * np.abs(ref).max(), f"row {k}"
        assert res["min_supply_pressure"][k] == pytest.approx(
            outcome.capacity.min_supply_pressure_Pa, rel=1e-6), f"row {k}"
    assert res["feasible"].all() and (res["status"] == 0).all()
    assert (res["disturbance_margin"] > 1e3).all()


# --- libcosim and fmutool ----------------------------------------------------------------------

@pytest.mark.slow
def test_libcosim_couples_the_native_plant_and_optimizer(built_fmus, experiment):
    """libcosim (FMI 2.0): the plant drives the optimizer; forces balance the delivered load."""
    pytest.importorskip("libcosimpy")
    from libcosimpy.CosimExecution import CosimExecution
    from libcosimpy.CosimObserver import CosimObserver
    from libcosimpy.CosimSlave import CosimLocalSlave

    execution = CosimExecution.from_step_size(step_size=int(1e7))  # 10 ms
    plant = execution.add_local_slave(local_slave=CosimLocalSlave(
        fmu_path=str(built_fmus["plant2"]), instance_name="plant"))
    optimizer = execution.add_local_slave(local_slave=CosimLocalSlave(
        fmu_path=str(built_fmus["experiment2"]), instance_name="optimizer"))
    refs = [{v.name.decode(): v.reference for v in execution.slave_variables(slave_index=s)}
            for s in (plant, optimizer)]
    for name in [f"{q}_{a}" for q in ("gravity_dir", "accel", "alpha") for a in "xyz"]:
        execution.connect_real_variables(plant, refs[0][name], optimizer, refs[1][name])
    execution.real_initial_value(plant, refs[0]["roll_start"], 0.0)
    execution.real_initial_value(plant, refs[0]["roll_duration"], 0.5)
    observer = CosimObserver.create_last_value()
    execution.add_observer(observer=observer)
    assert execution.simulate_until(target_time=int(4e8))  # 0.4 s, mid-roll
    names = FORCE_NAMES + [f"total_wrench_f{a}" for a in "xyz"] + ["gravity_dir_y"]
    values = dict(zip(names, observer.last_real_values(
        slave_index=optimizer, variable_references=[refs[1][n] for n in names])))
    forces = np.array([values[n] for n in FORCE_NAMES]).reshape(8, 3)
    total = np.array([values[f"total_wrench_f{a}"] for a in "xyz"])
    np.testing.assert_allclose(forces.sum(axis=0), total, atol=1e-6 * np.abs(total).max())
    assert abs(values["gravity_dir_y"]) > 0.1  # the ring has rolled: gravity turned
    feasible = observer.last_boolean_values(slave_index=optimizer,
                                            variable_references=[refs[1]["feasible"]])
    assert feasible == [True]


@pytest.mark.parametrize("key", ["paper2", "paper3", "plant2", "plant3"])
def test_fmutool_check_finds_nothing(built_fmus, key):
    """fmu-manipulation-toolbox's conformity and semantic checks pass."""
    tool = shutil.which("fmutool") or str(Path(sys.executable).parent / "fmutool")
    if not Path(tool).exists():
        pytest.skip("fmutool is not installed (pip install fmu-manipulation-toolbox)")
    done = subprocess.run([tool, "-input", str(built_fmus[key]), "-check"],
                          capture_output=True, text=True, timeout=120, check=False)
    text = done.stdout + done.stderr
    assert done.returncode == 0, text
    assert "seems to be compliant" in text and "No semantic error" in text, text


# --- from its own sources, and copied alone ----------------------------------------------------

def _run(fmu, sig, outputs):
    from fmpy import simulate_fmu

    return simulate_fmu(str(fmu), start_time=0.0, stop_time=float(sig["time"][-1]),
                        output_interval=0.01, input=sig, output=outputs)


def _wrench_signal(paper):
    times = np.round(np.arange(0.0, 0.105, 0.01), 12)
    sig = np.zeros(len(times), dtype=[("time", float), ("wrench_fz", float)])
    sig["time"], sig["wrench_fz"] = times, paper.load.wrench[2] * (1 + 0.3 * times)
    return sig


@pytest.mark.slow
@pytest.mark.parametrize("version", [2, 3])
def test_the_fmu_rebuilt_from_its_sources_gives_the_same_outputs(fmus, paper, tmp_path, version):
    """fmpy.build.build_platform_binary (cmake) on sources/ gives the same outputs (1e-12)."""
    from fmpy import extract
    from fmpy.build import build_platform_binary

    if not shutil.which("cmake") and not (Path(sys.executable).parent / "cmake").exists():
        pytest.skip("cmake is not installed")
    unzipped = Path(extract(str(fmus[version]), unzipdir=str(tmp_path / "fmu")))
    shutil.rmtree(unzipped / "binaries")
    os.environ["PATH"] = f"{Path(sys.executable).parent}{os.pathsep}{os.environ['PATH']}"
    (tmp_path / "build").mkdir()
    build_platform_binary(unzipped, build_dir=tmp_path / "build")
    assert len(list((unzipped / "binaries").rglob("*.so"))) == 1
    outputs = FORCE_NAMES + PRESSURE_NAMES + ["objective"]
    sig = _wrench_signal(paper)
    rebuilt, original = _run(unzipped, sig, outputs), _run(fmus[version], sig, outputs)
    for name in outputs:
        np.testing.assert_allclose(rebuilt[name], original[name], rtol=1e-12, atol=1e-9)


def test_the_fmu_works_copied_alone_to_another_directory(fmus, paper, tmp_path, monkeypatch):
    """Nothing outside the .fmu is needed: a lone copy elsewhere gives the same outputs."""
    alone = tmp_path / "elsewhere" / "x.fmu"
    alone.parent.mkdir()
    shutil.copy(fmus[2], alone)
    monkeypatch.chdir(tmp_path)
    outputs = FORCE_NAMES + ["objective"]
    sig = _wrench_signal(paper)
    copy, original = _run(alone, sig, outputs), _run(fmus[2], sig, outputs)
    for name in outputs:
        np.testing.assert_array_equal(copy[name], original[name])


# --- a C master, and valgrind ---------------------------------------------------------------

C_MASTER = r"""
#include <dlfcn.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include "fmi2Functions.h"
static void logger(fmi2ComponentEnvironment e, fmi2String n, fmi2Status s, fmi2String c,
                   fmi2String m, ...) { (void)e; (void)n; (void)s; (void)c; (void)m; }
#define LOAD(T, name) T *name = (T *)dlsym(h, #name)
int main(int argc, char **argv) {
    void *h = dlopen(argv[1], RTLD_NOW);
    LOAD(fmi2InstantiateTYPE, fmi2Instantiate); LOAD(fmi2DoStepTYPE, fmi2DoStep);
    LOAD(fmi2EnterInitializationModeTYPE, fmi2EnterInitializationMode);
    LOAD(fmi2ExitInitializationModeTYPE, fmi2ExitInitializationMode);
    LOAD(fmi2SetRealTYPE, fmi2SetReal); LOAD(fmi2GetRealTYPE, fmi2GetReal);
    LOAD(fmi2GetFMUstateTYPE, fmi2GetFMUstate); LOAD(fmi2SetFMUstateTYPE, fmi2SetFMUstate);
    LOAD(fmi2FreeFMUstateTYPE, fmi2FreeFMUstate); LOAD(fmi2FreeInstanceTYPE, fmi2FreeInstance);
    LOAD(fmi2SetIntegerTYPE, fmi2SetInteger); LOAD(fmi2SetBooleanTYPE, fmi2SetBoolean);
    fmi2CallbackFunctions cb = {logger, calloc, free, NULL, NULL};
    fmi2Component c = fmi2Instantiate("master", fmi2CoSimulation, argv[2], "", &cb, 0, 1);
    unsigned vr[6], out = (unsigned)atoi(argv[4]);
    int steps = atoi(argv[5]), k, i, bad = 0;
    double w0[6] = {10e3, 50e3, -147e3, 2e3, -8e3, 5e3}, t = 0.0, t_state = 0.0, f = 0.0;
    fmi2FMUstate state = NULL;
    for (i = 0; i < 6; i++) vr[i] = (unsigned)atoi(argv[3]) + (unsigned)i;
    if (argc > 10) { /* objective_kind, compute_capacity = true, supply_pressure */
        unsigned kvr = (unsigned)atoi(argv[6]), cvr = (unsigned)atoi(argv[8]);
        unsigned svr = (unsigned)atoi(argv[9]);
        fmi2Integer kind = atoi(argv[7]);
        fmi2Boolean on = fmi2True;
        fmi2Real supply = atof(argv[10]);
        if (!c || fmi2SetInteger(c, &kvr, 1, &kind) > fmi2Warning
            || fmi2SetBoolean(c, &cvr, 1, &on) > fmi2Warning
            || fmi2SetReal(c, &svr, 1, &supply) > fmi2Warning) return 3;
    }
    if (!c || fmi2EnterInitializationMode(c) > fmi2Warning
        || fmi2ExitInitializationMode(c) > fmi2Warning) return 2;
    fmi2GetFMUstate(c, &state);
    for (k = 0; k < steps; k++) {
        double w[6];
        for (i = 0; i < 6; i++) w[i] = w0[i] * (1 + 0.2 * sin(0.1 * k + i));
        if (k % 7 == 3) w[k % 6] = NAN;
        if (k % 11 == 5) w[2] = -1e300;
        fmi2SetReal(c, vr, 6, w);
        bad |= fmi2DoStep(c, t, 1e-3, 1) > fmi2Warning;
        t += 1e-3;
        if (k % 50 == 49) { /* roll back: the time too */
            fmi2SetFMUstate(c, state); t = t_state;
            fmi2GetFMUstate(c, &state); t_state = t;
        }
        fmi2GetReal(c, &out, 1, &f);
        bad |= !isfinite(f);
    }
    fmi2FreeFMUstate(c, &state);
    fmi2FreeInstance(c);
    dlclose(h);
    printf("%.17g\n", f);
    return bad;
}
"""


@pytest.fixture(scope="module")
def c_master(fmus, tmp_path_factory):
    """A plain C co-simulation master (dlopen, FMI 2.0 calls) and the unzipped paper FMU."""
    import zipfile

    from fmpy import read_model_description

    from twin.fmu.compiler import find_compiler
    from twin.fmu.sources import fmi_headers_dir

    where = tmp_path_factory.mktemp("cmaster")
    (where / "master.c").write_text(C_MASTER)
    subprocess.run([*find_compiler(), "-std=c99", "-O1", "-g", f"-I{fmi_headers_dir()}",
                    str(where / "master.c"), "-o", str(where / "master"), "-ldl", "-lm"],
                   check=True)
    with zipfile.ZipFile(fmus[2]) as z:
        z.extractall(where / "fmu")
    md = read_model_description(str(fmus[2]))
    vr = {v.name: v.valueReference for v in md.modelVariables}
    library = next((where / "fmu" / "binaries").rglob("*.so"))
    return [str(where / "master"), str(library), md.guid, str(vr["wrench_fx"]),
            str(vr["clamp_3_normal_force"])], [str(vr["objective_kind"]), "2",
                                                str(vr["compute_capacity"]),
                                                str(vr["supply_pressure"]), "1e6"]


@pytest.mark.parametrize("kind", ["paper", "min-pressure with the capacity outputs"])
def test_a_c_master_runs_the_fmu_without_python(c_master, kind):
    """`env -i` C master: 300 steps (min-pressure with its margin at 10 bar: 30) of loads, NaN
    and -1e300, state rollbacks: no error, finite."""
    master, extra = c_master
    steps, extra = ("300", []) if kind == "paper" else ("30", extra)
    done = subprocess.run(["env", "-i", *master, steps, *extra], capture_output=True,
                          text=True, timeout=120, check=False)
    assert done.returncode == 0, done.stdout + done.stderr
    assert float(done.stdout) > 1e3  # clamp 3's normal force, in N


@pytest.mark.slow
@pytest.mark.parametrize("kind", ["paper", "min-pressure with the capacity outputs"])
def test_valgrind_finds_no_error_no_leak_and_no_allocation_per_step(c_master, kind):
    """Under valgrind: no invalid access, nothing leaked, and as many heap allocations for 400
    steps as for 40 (min-pressure with its margin at 10 bar, about 20 ms a step natively: 24
    and 8; nothing is allocated inside a step, state rollbacks included)."""
    if not shutil.which("valgrind"):
        pytest.skip("valgrind is not installed (apt-get install -y valgrind)")
    master, extra = c_master
    counts, extra = ((400, 40), []) if kind == "paper" else ((24, 8), extra)

    def allocations(steps: int) -> int:
        done = subprocess.run(["valgrind", "--leak-check=full", "--error-exitcode=9",
                               *master, str(steps), *extra], capture_output=True, text=True,
                              timeout=900, check=False)
        assert done.returncode == 0, done.stderr[-2000:]
        assert "All heap blocks were freed" in done.stderr
        counts = re.search(r"total heap usage: ([\d,]+) allocs", done.stderr).group(1)
        return int(counts.replace(",", ""))

    assert allocations(counts[0]) == allocations(counts[1])
