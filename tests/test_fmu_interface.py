"""The native FMUs as importers see them (issue 25, and issue 22 item 11).

- outputs in Initialization Mode, computed lazily from the inputs set so far, against the
  Python API; and in Step Mode right after a set, with no doStep;
- the declared output dependencies against what the outputs do when one input changes;
- exported symbols of a binary rebuilt from ``sources/`` without any visibility flag;
- two twin FMUs loaded ``RTLD_GLOBAL`` in one process;
- the host-facing edges: gravity directions at the ends of the doubles, a log line for each
  change of cause, a warning status at an arm limit, debug-logging categories, refused step
  sizes and communication points, bounds in the model description, mu out of range, a
  corrupted or NaN state, plant parameters that overflow.
"""

from __future__ import annotations

import ctypes
import struct
import subprocess
import sys
import textwrap
import xml.etree.ElementTree as ET
import zipfile
from pathlib import Path

import numpy as np
import pytest
from fmpy import read_model_description
from fmpy.fmi1 import FMICallException

import twin
from twin.fmu.host import Slave
from twin.fmu.motion import gravity_vector, motion_wrench, shell_inertia
from twin.fmu.variables import (
    ACCEL_NAMES,
    ALPHA_NAMES,
    GRAVITY_NAMES,
    STATUS_BAD_INPUT,
    WRENCH_NAMES,
)

FORCES = [f"clamp_{i + 1}_force_{a}" for i in range(8) for a in "xyz"]
H = 0.01


@pytest.fixture(scope="module")
def fmus(built_fmus) -> dict:
    return built_fmus


def _api_forces(paper, wrench, accel=(0, 0, 0), alpha=(0, 0, 0), gravity_dir=(0, 0, 0),
                com=None):
    """twin.solve's forces for the wrench inputs plus the motion load, and that total."""
    part = paper.part
    com = np.asarray(part.center_of_mass_m if com is None else com, dtype=float)
    g = gravity_vector(np.asarray(gravity_dir, dtype=float), twin.units.STANDARD_GRAVITY_MPS2)
    inertia = shell_inertia(part.mass_kg, part.radius_m, part.length_m)
    total = np.asarray(wrench, dtype=float) + motion_wrench(
        part.mass_kg, com, inertia, np.asarray(accel, float), np.asarray(alpha, float), g)
    return twin.solve(paper.problem(wrench_N=total)).forces_N, total


# --- Initialization Mode and Step Mode -------------------------------------------------------

@pytest.mark.parametrize("key", ["paper2", "paper3"])
def test_outputs_in_initialization_mode_are_the_api_answer(fmus, paper, key):
    """Read before exitInitializationMode, after setting gravity, an acceleration and a
    wrench: the forces are the API's for that load (1e-9), not zeros and not the start's."""
    slave = Slave(fmus[key], f"init{key}")
    try:
        slave.enter_initialization(0.0, 10.0)
        wrench = np.array([5e3, -2e3, 1e3, 0.0, 3e3, 0.0])
        accel, g_dir = (0.4, -0.3, 0.2), (0.05, 0.1, -1.0)
        slave.set({**dict(zip(WRENCH_NAMES, wrench)), **dict(zip(ACCEL_NAMES, accel)),
                   **dict(zip(GRAVITY_NAMES, g_dir))})
        forces = np.array(slave.getter(FORCES)()).reshape(8, 3)
        expected, total = _api_forces(paper, wrench, accel=accel, gravity_dir=g_dir)
        assert np.abs(forces - expected).max() <= 1e-9 * np.abs(expected).max()
        totals = slave.getter([f"total_{n}" for n in WRENCH_NAMES])()
        np.testing.assert_allclose(totals, total, rtol=1e-12, atol=1e-9)
        slave.exit_initialization()
        assert np.array_equal(slave.getter(FORCES)(), forces.ravel().tolist())
    finally:
        slave.close()


def test_plant_outputs_in_initialization_mode_are_at_the_start_time(fmus):
    """The plant read in Initialization Mode gives its outputs at the start time (1.7 s here:
    mid-roll), so a master that passes them on in initialization solves with gravity."""
    from twin.fmu.plant import TransportRoll

    slave = Slave(fmus["plant2"], "plant-init")
    try:
        slave.enter_initialization(1.7, 10.0)
        names = [*GRAVITY_NAMES, *ACCEL_NAMES, "roll_angle"]
        got = slave.getter(names)()
        k = TransportRoll().kinematics(1.7)
        expected = [*k["gravity_dir"][0], *k["accel"][0], k["roll_angle"][0]]
        np.testing.assert_allclose(got, expected, rtol=1e-12, atol=1e-15)
        assert abs(got[2]) < 1.0  # rolled: not the upright (0, 0, -1)
    finally:
        slave.close()


def test_a_master_passing_the_plant_in_initialization_gets_gravity(fmus, paper):
    """As libcosim does: plant outputs read and set into the optimizer in Initialization
    Mode; the optimizer's t = 0 answer includes the part's weight."""
    plant, optimizer = Slave(fmus["plant2"], "p0"), Slave(fmus["paper2"], "o0")
    try:
        for s in (plant, optimizer):
            s.enter_initialization(0.0, 10.0)
        optimizer.set(dict(zip(WRENCH_NAMES, [0.0] * 6)))
        optimizer.set(dict(zip(GRAVITY_NAMES, plant.getter(list(GRAVITY_NAMES))())))
        forces = np.array(optimizer.getter(FORCES)()).reshape(8, 3)
        expected, total = _api_forces(paper, np.zeros(6), gravity_dir=(0, 0, -1))
        assert total[2] == pytest.approx(paper.part.mass_kg * 9.80665)  # the weight, carried
        assert np.abs(forces - expected).max() <= 1e-9 * np.abs(expected).max()
    finally:
        plant.close()
        optimizer.close()


def _dependencies(fmu) -> dict[str, set[str]]:
    md = read_model_description(str(fmu))
    return {u.variable.name: {d.name for d in (u.dependencies or [])} for u in md.outputs}


@pytest.mark.parametrize("key", ["paper2", "paper3"])
def test_declared_dependencies_match_what_an_input_changes(fmus, key):
    """In Step Mode, set one input and read every output with no doStep: an output the
    declaration says does not depend on that input is unchanged (bit for bit), and the forces
    and wrench totals it says depend on it change."""
    deps = _dependencies(fmus[key])
    md = read_model_description(str(fmus[key]))
    inputs = [v.name for v in md.modelVariables if v.causality == "input"]
    reals = [v.name for v in md.modelVariables
             if v.causality == "output" and v.type in ("Real", "Float64")]
    assert set(deps) >= set(reals) and all(deps[n] <= set(inputs) for n in deps)
    assert deps["total_wrench_fx"] == {"wrench_fx", "accel_x", *GRAVITY_NAMES}
    assert deps["total_wrench_my"] == {"wrench_my", "accel_x", "accel_z", "alpha_y",
                                       *GRAVITY_NAMES}
    assert deps["clamp_1_force_x"] == set(inputs)
    base = {**dict(zip(ACCEL_NAMES, (0.3, -0.2, 0.1))), **dict(zip(ALPHA_NAMES, (0.01, 0.02,
                                                                                -0.03))),
            **dict(zip(GRAVITY_NAMES, (0.1, -0.2, -1.0)))}
    slave = Slave(fmus[key], f"deps{key}")
    try:
        slave.enter_initialization(0.0, 10.0)
        slave.set({"center_of_mass_x": 0.2, "center_of_mass_y": -0.1, "center_of_mass_z": 0.3})
        slave.set(base)
        slave.exit_initialization()
        read = slave.getter(reals)
        before = dict(zip(reals, read()))
        for name in inputs:
            value = float(slave.getter([name])()[0])
            slave.set({name: value + 0.05 + 0.01 * abs(value)})
            after = dict(zip(reals, read()))
            for out in reals:
                if name not in deps[out]:
                    assert after[out] == before[out], (name, out)
                elif out.startswith(("total_", "clamp_1_force")):
                    assert after[out] != before[out], (name, out)
            slave.set({name: value})
            back = dict(zip(reals, read()))  # the same answer, warm-started from another
            scale = max(abs(x) for x in before.values())
            assert all(abs(back[n] - before[n]) <= 1e-8 * scale for n in reals), name
    finally:
        slave.close()


def test_plant_outputs_depend_on_no_input(fmus):
    """The plant has no inputs: FMI 2.0 outputs list none, FMI 3.0 only the time."""
    assert all(d == set() for d in _dependencies(fmus["plant2"]).values())
    assert all(d == {"time"} for d in _dependencies(fmus["plant3"]).values())


# --- symbols -----------------------------------------------------------------------------------

def _rebuild(fmu: Path, where: Path, flags: tuple[str, ...] = ()) -> Path:
    """Compile the FMU's listed source files the way the docs say (cc -shared -fPIC, no
    visibility flag): the model description's SourceFiles / buildDescription.xml."""
    from twin.fmu.compiler import find_compiler
    from twin.fmu.sources import fmi_headers_dir

    with zipfile.ZipFile(fmu) as z:
        z.extractall(where)
    md = ET.parse(where / "modelDescription.xml").getroot()
    names = [f.get("name") for f in md.iter("File")]
    if not names:
        names = [f.get("name") for f in
                 ET.parse(where / "sources" / "buildDescription.xml").getroot()
                 .iter("SourceFile")]
    out = where / "rebuilt.so"
    subprocess.run([*find_compiler(), "-shared", "-fPIC", "-O1", *flags,
                    f"-I{where / 'sources'}", f"-I{fmi_headers_dir()}",
                    *[str(where / "sources" / n) for n in names], "-o", str(out), "-lm"],
                   check=True, capture_output=True)
    return out


@pytest.mark.parametrize("key", ["paper2", "paper3", "plant2"])
def test_a_binary_rebuilt_from_sources_exports_only_fmi(fmus, tmp_path, key):
    """Rebuilt from sources/ with no -fvisibility flag: nm -D lists only fmi2* / fmi3*
    (FMU_INTERNAL and the hidden wrappers of the core are in the C itself)."""
    library = _rebuild(fmus[key], tmp_path)
    done = subprocess.run(["nm", "-D", "--defined-only", str(library)], capture_output=True,
                          text=True, check=True)
    names = [line.split()[-1] for line in done.stdout.splitlines() if line.strip()]
    prefix = "fmi3" if key.endswith("3") else "fmi2"
    assert names and all(n.startswith(prefix) for n in names), [n for n in names
                                                                if not n.startswith(prefix)]


GLOBAL = textwrap.dedent("""
    import ctypes, sys, zipfile, tempfile, os
    from fmpy import simulate_fmu, extract, read_model_description
    paths = sys.argv[1:]
    results = []
    for path in paths:  # load both binaries RTLD_GLOBAL first, as some hosts do
        where = extract(path)
        so = [os.path.join(r, f) for r, _, fs in os.walk(os.path.join(where, "binaries"))
              for f in fs if f.endswith(".so")][0]
        ctypes.CDLL(so, mode=ctypes.RTLD_GLOBAL)
        results.append(where)
    for path, where in zip(paths, results):
        md = read_model_description(path)
        out = [v.name for v in md.modelVariables if v.name == "clamp_1_normal_force"]
        res = simulate_fmu(where, model_description=md, stop_time=0.05, output_interval=0.01,
                           output=out)
        print("RESULT", repr(float(res[out[0]][-1])))
""")


def test_two_twin_fmus_loaded_rtld_global_in_one_process(fmus, tmp_path):
    """The paper's and the experiment's optimizer FMUs, both dlopen'ed RTLD_GLOBAL before
    use: each instantiates against its own token and gives its own answer (before the
    internal symbols were hidden, the second bound to the first's fmu_token and failed)."""
    script = tmp_path / "global.py"
    script.write_text(GLOBAL)
    done = subprocess.run([sys.executable, str(script), str(fmus["paper2"]),
                           str(fmus["experiment2"])], capture_output=True, text=True,
                          timeout=300, check=False)
    assert done.returncode == 0, done.stderr[-2000:]
    got = [float(line.split()[1]) for line in done.stdout.splitlines()
           if line.startswith("RESULT ")]
    alone = []
    for key in ("paper2", "experiment2"):
        from fmpy import simulate_fmu

        from twin.fmu.host import reset_fmpy_logger

        try:
            res = simulate_fmu(str(fmus[key]), stop_time=0.05, output_interval=0.01,
                               output=["clamp_1_normal_force"])
        finally:
            reset_fmpy_logger()
        alone.append(float(res["clamp_1_normal_force"][-1]))
    assert got == alone and got[0] != got[1]


# --- edges -------------------------------------------------------------------------------------

def _open(fmu, name, values=None) -> Slave:
    slave = Slave(fmu, name)
    slave.enter_initialization(0.0, 1e9)
    slave.set(values or {})
    slave.exit_initialization()
    return slave


def _raw_step(slave: Slave, t: float, h: float) -> int:
    """doStep's own status (fmpy raises on errors only; this returns warnings too)."""
    if slave.version == 2:
        return int(slave.fmu.fmi2DoStep(slave.fmu.component, t, h, 1))
    flag = ctypes.c_bool()
    last = ctypes.c_double()
    return int(slave.fmu.fmi3DoStep(slave.fmu.component, t, h, True, ctypes.byref(flag),
                                    ctypes.byref(flag), ctypes.byref(flag), ctypes.byref(last)))


@pytest.mark.parametrize("key", ["paper2", "paper3"])
def test_gravity_directions_at_the_ends_of_the_doubles(fmus, paper, key):
    """(0, 1e308, -1e308) is the direction (0, 1, -1) and (0, 0, -5e-324) is straight down:
    the same forces as the plain vectors, no NaN and no silent 'no gravity'."""
    slave = _open(fmus[key], f"g{key}", dict(zip(WRENCH_NAMES, [0.0] * 6)))
    forces = slave.getter(FORCES)
    try:
        answers = {}
        for direction in [(0, 1e308, -1e308), (0, 1, -1), (0, 0, -5e-324), (0, 0, -1),
                          (0, 0, 0)]:
            slave.set(dict(zip(GRAVITY_NAMES, map(float, direction))))
            answers[direction] = np.array(forces())
            assert np.isfinite(answers[direction]).all()
        np.testing.assert_array_equal(answers[(0, 1e308, -1e308)], answers[(0, 1, -1)])
        np.testing.assert_array_equal(answers[(0, 0, -5e-324)], answers[(0, 0, -1)])
        assert not np.array_equal(answers[(0, 0, -1)], answers[(0, 0, 0)])
        expected, _ = _api_forces(paper, np.zeros(6), gravity_dir=(0, 1e308, -1e308))
        assert np.abs(answers[(0, 1e308, -1e308)].reshape(8, 3) - expected).max() <= (
            1e-9 * np.abs(expected).max())
    finally:
        slave.close()


def test_every_change_of_cause_within_a_status_is_logged(fmus):
    """Status 2 from a NaN wrench, then from a NaN acceleration, then from mu = 0: three
    warnings, though the status never changes; the same cause again logs nothing."""
    slave = _open(fmus["paper2"], "causes")
    t = 0.0
    try:
        slave.messages.clear()
        for values in ({"wrench_fx": np.nan}, {"wrench_fx": np.nan}, {"wrench_fx": 0.0,
                       "accel_x": np.nan}, {"accel_x": 0.0, "mu": 0.0}, {"mu": 0.0}):
            slave.set(values)
            slave.do_step(t, H)
            t += H
            assert slave.getter(["status"])()[0] == STATUS_BAD_INPUT
        texts = [m for level, m in slave.messages if level == "WARNING"]
        assert len(texts) == 3, texts
        assert "wrench_fx = nan" in texts[0] and "accel_x = nan" in texts[1]
        assert "parameter mu" in texts[2]
    finally:
        slave.close()


@pytest.mark.parametrize("key", ["paper2", "paper3"])
def test_an_arm_limit_makes_dostep_return_a_warning(fmus, paper, key):
    """The paper load needs 12.2 bar against the 6 bar supply: status 0 (the forces are
    right), pressures_within_limits false, and doStep returns a warning, not OK; a third of
    the load at 20 bar is within every limit and returns OK."""
    slave = _open(fmus[key], f"limit{key}")
    try:
        assert _raw_step(slave, 0.0, H) == 1  # fmi2Warning / fmi3Warning
        assert slave.getter(["status"])()[0] == 0
        assert slave.getter(["pressures_within_limits"])() == [False]
        slave.set({"supply_pressure": 20e5,
                   **dict(zip(WRENCH_NAMES, np.asarray(paper.load.wrench) / 3))})
        assert _raw_step(slave, H, H) == 0
        assert slave.getter(["pressures_within_limits"])() == [True]
    finally:
        slave.close()


@pytest.mark.parametrize("key", ["paper2", "paper3"])
def test_debug_logging_categories_are_honoured(fmus, key):
    """setDebugLogging with [logStatusError] logs errors only: a warning step is silent, a
    refused step is logged; with no categories and off, nothing; an unknown category is an
    error naming the known ones."""
    slave = _open(fmus[key], f"log{key}")
    try:
        slave.messages.clear()
        slave.fmu.setDebugLogging(True, ["logStatusError"])
        slave.set({"wrench_fx": np.nan})
        slave.do_step(0.0, H)  # status 2: a warning
        assert slave.messages == []
        with pytest.raises(FMICallException):
            slave.fmu.doStep(0.5, H)  # not the current time: an error, logged
        assert len(slave.messages) == 1 and slave.messages[0][0] == "ERROR"
        slave.fmu.setDebugLogging(False, [])
        with pytest.raises(FMICallException):
            slave.fmu.doStep(0.5, H)
        assert len(slave.messages) == 1
        slave.fmu.setDebugLogging(True, [])
        with pytest.raises(FMICallException):
            slave.fmu.setDebugLogging(True, ["logEverything"])
        assert "logEvents, logStatusWarning, logStatusError" in slave.messages[-1][1]
        slave.set({"wrench_fx": 0.0})
        slave.do_step(H, H)  # feasible again: an event, logged with everything on
        assert any("feasible again" in m for _, m in slave.messages)
    finally:
        slave.close()


@pytest.mark.parametrize("key", ["paper2", "paper3", "plant2"])
def test_step_sizes_and_communication_points_are_checked(fmus, key):
    """h = 0, h < 0, a NaN h and a communication point other than the current time: Error with
    a message naming the rule; the instance then steps on from where it was."""
    slave = _open(fmus[key], f"step{key}")
    try:
        slave.do_step(0.0, H)
        for t, h, text in [(H, 0.0, "step size"), (H, -H, "step size"), (H, np.nan, "step size"),
                           (0.0, H, "current time"), (2 * H, H, "current time")]:
            with pytest.raises(FMICallException):
                slave.fmu.doStep(t, h)
            assert text in slave.messages[-1][1] and slave.messages[-1][0] == "ERROR"
        slave.do_step(H, H)  # still usable
        slave.do_step(2 * H + 1e-15, H)  # a running sum's rounding is the current time
    finally:
        slave.close()


@pytest.mark.parametrize("key", ["paper2", "paper3"])
def test_bounds_are_declared(fmus, key):
    """min/max: mu in (0, 3], objective_kind 0..3 (3: hold), part_mass >= 0, max_iterations
    >= 1, ..."""
    md = read_model_description(str(fmus[key]))
    v = {x.name: x for x in md.modelVariables}

    def bounds(name):
        x = v[name]
        return (None if x.min is None else float(x.min), None if x.max is None else float(x.max))

    assert bounds("mu") == (2.2250738585072014e-308, 3.0)
    assert bounds("objective_kind") == (0.0, 3.0)
    assert bounds("part_mass") == (0.0, None) and bounds("gravity_magnitude") == (0.0, None)
    assert bounds("max_iterations") == (1.0, None)
    assert bounds("supply_pressure")[0] > 0 and bounds("tolerance")[0] > 0
    assert bounds("status") == (0.0, 4.0)
    assert bounds("wrench_fx") == (None, None)


@pytest.mark.parametrize("mu", [1e20, 1e300, 3.0000001])
def test_mu_out_of_range_is_refused(fmus, mu):
    """mu above 3 (the scenario's bound) is status 2 naming mu and the range (no 'infeasible',
    no 'converged in 0 iterations'); mu = 3 itself solves."""
    slave = _open(fmus["paper2"], "mu")
    try:
        slave.set({"mu": mu})
        slave.do_step(0.0, H)
        assert slave.getter(["status"])()[0] == STATUS_BAD_INPUT
        assert slave.getter(["feasible"])() == [False]
        assert any("parameter mu" in m and "out of range" in m and "at most 3" in m
                   for _, m in slave.messages)
        slave.set({"mu": 3.0})
        slave.do_step(H, H)
        assert slave.getter(["status"])()[0] == 0
    finally:
        slave.close()


def _fnv1a64(data: bytes) -> int:
    h = 14695981039346656037
    for b in data:
        h = ((h ^ b) * 1099511628211) % 2**64
    return h


@pytest.mark.parametrize("key", ["paper2", "paper3"])
def test_corrupted_and_nan_states_are_refused(fmus, key):
    """A serialized state with its last 8 bytes flipped (right size, right check word) fails
    its checksum; a NaN body with a correct checksum fails the state's own checks; both are
    Error with a message, and the instance steps on unharmed."""
    slave = _open(fmus[key], f"state{key}")
    v3 = slave.version == 3
    get = slave.fmu.getFMUState if v3 else slave.fmu.getFMUstate
    serialize = slave.fmu.serializeFMUState if v3 else slave.fmu.serializeFMUstate
    deserialize = slave.fmu.deserializeFMUState if v3 else slave.fmu.deSerializeFMUstate
    try:
        slave.do_step(0.0, H)
        blob = bytes(serialize(get()))
        flipped = blob[:-8] + bytes(b ^ 0xFF for b in blob[-8:])
        with pytest.raises(FMICallException):
            deserialize(flipped)
        assert "checksum" in slave.messages[-1][1]
        body = np.full((len(blob) - 12) // 8, np.nan).tobytes()
        body += b"\0" * (len(blob) - 12 - len(body))
        nan = blob[:4] + struct.pack("<Q", _fnv1a64(body)) + body
        with pytest.raises(FMICallException):
            deserialize(nan)
        assert "never makes" in slave.messages[-1][1]
        slave.do_step(H, H)
        assert slave.getter(["status"])()[0] == 0
    finally:
        slave.close()


@pytest.mark.parametrize("key", ["plant2", "plant3"])
@pytest.mark.parametrize("name, value", [("heave_frequency", 1e300), ("pitch_amplitude", 1e300),
                                         ("pitch_amplitude", -1e300),
                                         ("pitch_frequency", -1e300)])
def test_plant_parameters_that_overflow_are_refused(fmus, key, name, value):
    """A motion whose acceleration bound overflows: a warning naming the parameter, the last
    finite outputs kept (no NaN with OK); a sound value again steps on."""
    slave = _open(fmus[key], f"plant{key}")
    outputs = [n for n, x in slave.variables.items() if x.causality == "output"]
    try:
        slave.do_step(0.0, H)
        before = slave.getter(outputs)()
        slave.set({name: value})
        assert _raw_step(slave, H, H) == 1
        after = slave.getter(outputs)()
        assert np.isfinite(after).all() and after == before
        assert any(name in m and "overflows" in m for _, m in slave.messages)
        slave.set({name: float(slave.variables[name].start)})
        assert _raw_step(slave, 2 * H, H) == 0
    finally:
        slave.close()
