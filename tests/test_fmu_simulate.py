"""The native optimizer FMU under fmpy.simulate_fmu: the Python API's answers, robust steps.

fmpy's co-simulation semantics: the row at t_k holds the outputs after
doStep(t_{k-1}, h), computed from the inputs at t_{k-1}; row 0 is the state after
initialization (inputs at t_0). The references below follow that. They are
``twin.solve`` at its own (tighter) tolerance and the Pinocchio per-case arm statics,
independent of the FMU's C code (issues 6 and 11).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from fmpy import simulate_fmu

import twin
from twin.fmu import build_optimizer_fmu
from twin.fmu.host import reset_fmpy_logger
from twin.fmu.variables import WRENCH_NAMES

ROOT = Path(__file__).resolve().parents[1]
PAPER = ROOT / "scenarios" / "paper-15t.toml"
EXPERIMENT = ROOT / "scenarios" / "experiment-2t.toml"
H, STOP = 0.01, 0.15
TIMES = np.round(np.arange(0.0, STOP + H / 2, H), 12)
TOL, MAX_ITER = 1e-9, 50  # the FMU's default tolerance and iteration cap


@pytest.fixture(scope="module")
def built(built_fmus) -> dict:
    """Optimizer FMUs: paper example FMI 2.0 and 3.0, 2 t experiment FMI 2.0 (conftest)."""
    return {2: built_fmus["paper2"], 3: built_fmus["paper3"], "2t": built_fmus["experiment2"]}


def _signal(columns: dict[str, np.ndarray]) -> np.ndarray:
    sig = np.zeros(len(TIMES), dtype=[("time", float)] + [(n, float) for n in columns])
    sig["time"] = TIMES
    for name, values in columns.items():
        sig[name] = values
    return sig


def _simulate(fmu, sig, outputs, logs=None, **kwargs):
    def logger(*args):  # FMI 2: (component, instance, status, category, message); FMI 3: 4 args
        if logs is not None:
            logs.append(args[-1].decode() if isinstance(args[-1], bytes) else str(args[-1]))

    try:
        return simulate_fmu(str(fmu), start_time=0.0, stop_time=STOP, output_interval=H,
                            input=sig, output=outputs, debug_logging=True, logger=logger,
                            timeout=60, **kwargs)
    finally:
        reset_fmpy_logger()  # fmpy keeps the last FMI 2 logger process-wide


def _force_names(count: int) -> list[str]:
    return [f"clamp_{i + 1}_{f}" for i in range(count)
            for f in ("force_x", "force_y", "force_z", "normal_force", "pressure")]


def _reference(scenario, wrenches: np.ndarray) -> list:
    """The API (its default tolerance 1e-11), warm-started from row to row, per row's input."""
    problem = scenario.problem()
    results, previous = [], None
    for w in wrenches:
        previous = twin.solve(problem.with_load(w), init=previous or "cone")
        results.append(previous)
    return results


def _wrench_rows(sig) -> np.ndarray:
    """The wrench each output row was computed from (row k: the input at t_{k-1})."""
    w = np.column_stack([sig[n] for n in WRENCH_NAMES])
    return w[np.maximum(np.arange(len(TIMES)) - 1, 0)]


@pytest.mark.parametrize("version", [2, 3])
def test_time_varying_wrench_matches_the_api_at_every_step(built, version):
    """Forces, normal forces, objective and iterations equal twin.solve's at every step (1e-9)."""
    scenario = twin.load_scenario(PAPER)
    w0 = np.asarray(scenario.load.wrench)
    phase = np.arange(6)[None, :]
    columns = w0 * (1.0 + 0.2 * np.sin(2 * np.pi * 4.0 * TIMES[:, None] + phase))
    sig = _signal(dict(zip(WRENCH_NAMES, columns.T)))
    names = _force_names(8)
    res = _simulate(built[version], sig, names + ["objective", "iterations", "feasible", "status",
                                                   "min_cone_margin",
                                                   *[f"total_{n}" for n in WRENCH_NAMES]])
    assert len(res) == len(TIMES) and np.isclose(res["time"][-1], STOP)
    rows = _wrench_rows(sig)
    refs = _reference(scenario, rows)
    scale = max(np.abs(r.forces_N).max() for r in refs)
    for k, ref in enumerate(refs):
        got = np.array([res[n][k] for n in names]).reshape(8, 5)
        assert np.abs(got[:, :3] - ref.forces_N).max() <= 1e-9 * scale, f"row {k}"
        assert np.abs(got[:, 3] - ref.normal_forces_N).max() <= 1e-9 * scale, f"row {k}"
        assert res["objective"][k] == pytest.approx(ref.objective, rel=1e-9)
        assert res["min_cone_margin"][k] == pytest.approx(ref.cone_margins_N.min(), rel=1e-9)
        np.testing.assert_allclose([res[f"total_{n}"][k] for n in WRENCH_NAMES], rows[k], rtol=0,
                                   atol=1e-9 * np.abs(rows).max())
    assert res["feasible"].all() and (res["status"] == 0).all()
    assert res["iterations"][0] <= MAX_ITER and res["iterations"][2:].max() <= 8  # warm: a few
    assert len({round(float(x), 6) for x in res["clamp_1_force_z"]}) > 5  # the input did vary


def test_untouched_inputs_solve_the_scenarios_own_load(built):
    """No input given: the start values (wrench 0, gravity down, 2 t) give twin.solve's answer."""
    scenario = twin.load_scenario(EXPERIMENT)
    names = [f"clamp_{i + 1}_force_{a}" for i in range(8) for a in "xyz"]
    res = simulate_fmu(str(built["2t"]), start_time=0.0, stop_time=0.02, output_interval=0.01,
                       output=names + ["total_wrench_fz", "feasible"])
    expected = twin.solve(scenario, tol=TOL, max_iter=MAX_ITER)
    assert res["total_wrench_fz"][0] == pytest.approx(scenario.wrench_N[2], rel=1e-15)
    for k in range(len(res)):
        got = np.array([res[n][k] for n in names]).reshape(8, 3)
        assert np.abs(got - expected.forces_N).max() <= 1e-9 * np.abs(expected.forces_N).max()
    assert res["feasible"].all()


@pytest.mark.parametrize("version", [2, 3])
def test_pressures_match_the_arm_statics_at_every_step(built, version):
    """Each clamp's pressure (C arm statics) equals the Pinocchio statics for the API's forces
    to 1e-6 relative at every step (measured: about 1e-9, from the forces' own tolerance)."""
    from twin.arm import FixtureArms

    scenario = twin.load_scenario(PAPER)
    w0 = np.asarray(scenario.load.wrench)
    columns = w0 * (1.0 + 0.1 * np.cos(2 * np.pi * 3.0 * TIMES[:, None] + np.arange(6)))
    sig = _signal(dict(zip(WRENCH_NAMES, columns.T)))
    names = [f"clamp_{i + 1}_pressure" for i in range(8)]
    res = _simulate(built[version], sig, names + ["max_pressure", "pressures_within_limits"])
    arms = FixtureArms.from_scenario(scenario)
    for k, ref in enumerate(_reference(scenario, _wrench_rows(sig))):
        expected = arms.statics(ref.forces_N).pressure_Pa  # no gravity input: the scenario's
        got = np.array([res[n][k] for n in names])
        assert np.abs(got - expected).max() <= 1e-6 * np.abs(expected).max(), f"row {k}"
        assert res["max_pressure"][k] == pytest.approx(expected.max(), rel=1e-6)
    assert not res["pressures_within_limits"].any()  # 15 t needs more than 6 bar somewhere


def test_motion_inputs_give_weight_and_inertia(built):
    """Gravity, a and alpha inputs: sum f = m (a - g), sum r x f = I alpha, and the API agrees."""
    scenario = twin.load_scenario(EXPERIMENT)
    m, R, L = scenario.part.mass_kg, scenario.part.radius_m, scenario.part.length_m
    inertia = np.diag([m * R**2, m * (R**2 / 2 + L**2 / 12), m * (R**2 / 2 + L**2 / 12)])
    angle = 2 * np.pi * TIMES / STOP  # gravity turns once about X0
    gdir = np.column_stack([0.1 + 0 * angle, np.sin(angle), -np.cos(angle)])
    accel = np.column_stack([0.5 * np.sin(9 * TIMES), 0.3 + 0 * TIMES, np.cos(7 * TIMES)])
    alpha = np.column_stack([2.0 * np.sin(5 * TIMES), 0.4 + 0 * TIMES, -0.2 + 0 * TIMES])
    cols = {f"wrench_{c}": np.zeros(len(TIMES)) for c in ("fx", "fy", "fz", "mx", "my", "mz")}
    cols.update({f"gravity_dir_{a}": gdir[:, i] for i, a in enumerate("xyz")})
    cols.update({f"accel_{a}": accel[:, i] for i, a in enumerate("xyz")})
    cols.update({f"alpha_{a}": alpha[:, i] for i, a in enumerate("xyz")})
    names = [f"clamp_{i + 1}_force_{a}" for i in range(8) for a in "xyz"]
    res = _simulate(built["2t"], _signal(cols), names + ["feasible"])
    positions = scenario.frames().positions
    g0 = twin.units.STANDARD_GRAVITY_MPS2
    problem = scenario.problem()
    for k in range(len(TIMES)):
        j = max(k - 1, 0)
        g = g0 * gdir[j] / np.linalg.norm(gdir[j])
        f = np.array([res[n][k] for n in names]).reshape(8, 3)
        np.testing.assert_allclose(f.sum(axis=0), m * (accel[j] - g), rtol=0, atol=1e-5 * m * g0)
        np.testing.assert_allclose(np.cross(positions, f).sum(axis=0), inertia @ alpha[j],
                                   rtol=0, atol=1e-5 * m * g0 * R)
        w = np.concatenate([m * (accel[j] - g), inertia @ alpha[j]])
        cold = twin.solve(problem.with_load(w), tol=TOL)
        np.testing.assert_allclose(f, cold.forces_N, rtol=0, atol=1e-6 * np.abs(f).max())
    assert res["feasible"].all()


@pytest.mark.parametrize("version", [2, 3])
def test_nan_input_gives_infeasible_and_the_run_goes_on(built, version):
    """A NaN wrench input: feasible = 0, status 2, finite outputs, a logged message; then
    recovery."""
    scenario = twin.load_scenario(PAPER)
    w0 = np.asarray(scenario.load.wrench)
    columns = np.tile(w0, (len(TIMES), 1)) * (1 + 0.05 * TIMES[:, None])
    bad = (TIMES > 0.04) & (TIMES < 0.08)
    columns[bad, 0] = np.nan
    sig = _signal(dict(zip(WRENCH_NAMES, columns.T)))
    logs: list[str] = []
    names = _force_names(8)
    res = _simulate(built[version], sig, names + ["feasible", "status", "objective"], logs)
    assert np.isclose(res["time"][-1], STOP)
    source = np.maximum(np.arange(len(TIMES)) - 1, 0)  # row k: the input at t_{k-1}
    near = bad | np.roll(bad, 1) | np.roll(bad, -1)  # fmpy's interpolation spreads a NaN
    rows_bad, rows_good = bad[source], ~near[source]
    assert not res["feasible"][rows_bad].any() and (res["status"][rows_bad] == 2).all()
    assert res["feasible"][rows_good].all() and (res["status"][rows_good] == 0).all()
    assert (res["feasible"] == (res["status"] == 0)).all()
    for n in names + ["objective"]:
        assert np.isfinite(res[n]).all()
    first_bad = int(np.argmax(rows_bad))  # outputs hold the last feasible values
    assert res["clamp_1_force_z"][first_bad] == res["clamp_1_force_z"][first_bad - 1]
    assert any("non-finite input: wrench_fx = nan" in m for m in logs)
    assert any("feasible again" in m for m in logs)


INFEASIBLE_TOML = """
name = "three-top"
description = "three clamps on the upper half only: nothing pushes the part up"
force_unit = "kN"
[part]
radius_m = 0.7
mass_kg = 500.0
length_m = 1.0
[fixture]
mu = 0.4
[[fixture.clamps]]
angle_deg = 60.0
[[fixture.clamps]]
angle_deg = 90.0
[[fixture.clamps]]
angle_deg = 120.0
[load]
wrench = [0.0, 0.0, -5000.0, 0.0, 0.0, 0.0]
"""


@pytest.mark.parametrize("version", [2, 3])
def test_infeasible_load_gives_infeasible_and_the_run_goes_on(tmp_path, version):
    """An upward w on clamps that can only push down: feasible = 0, status 3, a message;
    recovery."""
    scenario_path = tmp_path / "three-top.toml"
    scenario_path.write_text(INFEASIBLE_TOML)
    fmu = build_optimizer_fmu(scenario_path, tmp_path / f"three-top-{version}.fmu", fmi=version)
    fz = np.where((TIMES > 0.03) & (TIMES < 0.07), 5000.0, -5000.0 - 1e4 * TIMES)
    sig = _signal({"wrench_fz": fz})
    logs: list[str] = []
    names = _force_names(3)
    res = _simulate(fmu, sig, names + ["feasible", "status"], logs)
    assert np.isclose(res["time"][-1], STOP)
    up = fz[np.maximum(np.arange(len(TIMES)) - 1, 0)] > 0
    assert not res["feasible"][up].any() and (res["status"][up] == 3).all()
    assert res["feasible"][~up].all()
    assert all(np.isfinite(res[n]).all() for n in names)
    assert any("infeasible load" in m for m in logs)
    with pytest.raises(twin.InfeasibleLoad):  # the API agrees that the load cannot be held
        twin.solve(twin.load_scenario(scenario_path).problem(np.array([0, 0, 5000.0, 0, 0, 0])))


def test_bad_parameter_names_itself_and_the_run_goes_on(built):
    """mu = -0.4 set as a start value: status 2 on every row, a message naming mu, no NaN."""
    sig = _signal({"wrench_fx": 1e4 + 1e4 * TIMES})
    logs: list[str] = []
    res = _simulate(built[2], sig, ["clamp_1_force_z", "feasible", "status"], logs,
                    start_values={"mu": -0.4})
    assert np.isclose(res["time"][-1], STOP)
    assert (res["status"] == 2).all() and not res["feasible"].any()
    assert np.isfinite(res["clamp_1_force_z"]).all()
    assert any("parameter mu: must be > 0" in m for m in logs)
