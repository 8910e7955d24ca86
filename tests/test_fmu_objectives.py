"""The native optimizer FMU's objective kinds and capacity outputs (issue 10) against Python.

The FMU's ``objective_kind`` (0 paper, 1 paper-limited, 2 min-pressure) chooses the forces,
``min_supply_pressure`` is the least supply pressure that holds the step's load and
``disturbance_margin`` the worst-direction margin (with ``compute_capacity``). The references
are the Python API at every step of a time-varying load: :func:`twin.pipeline.run` with the
objective, ``capacity=True`` (:func:`twin.objectives.capacity_report`) and ``margin=True``
(:func:`twin.objectives.disturbance_margin`), warm-started row by row as the FMU is. fmpy's
semantics: row k holds the answer for the inputs at t_(k-1) (row 0: t_0).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from fmpy import simulate_fmu

import twin
from twin.arm import FixtureArms
from twin.fmu.host import Slave, reset_fmpy_logger
from twin.fmu.variables import OBJECTIVE_KINDS, STATUS_BAD_INPUT, STATUS_INFEASIBLE, WRENCH_NAMES
from twin.pipeline import run

ROOT = Path(__file__).resolve().parents[1]
H, STOP = 0.01, 0.1
TIMES = np.round(np.arange(0.0, STOP + H / 2, H), 12)
FORCES = [f"clamp_{i + 1}_force_{a}" for i in range(8) for a in "xyz"]
RICH = 10e5  # [Pa]: the paper load is held at 10 bar with 6.8 % to spare (docs/objectives.md)


@pytest.fixture(scope="module")
def fmus(built_fmus) -> dict:
    return {2: built_fmus["paper2"], 3: built_fmus["paper3"]}


def _signal(columns: dict) -> np.ndarray:
    sig = np.zeros(len(TIMES), dtype=[("time", float)] + [(n, float) for n in columns])
    sig["time"] = TIMES
    for name, values in columns.items():
        sig[name] = values
    return sig


def _simulate(fmu, sig, outputs, start_values, logs=None):
    def logger(*args):
        if logs is not None:
            logs.append(args[-1].decode() if isinstance(args[-1], bytes) else str(args[-1]))

    try:
        return simulate_fmu(str(fmu), start_time=0.0, stop_time=STOP, output_interval=H,
                            input=sig, output=outputs, start_values=start_values,
                            debug_logging=True, logger=logger, timeout=120)
    finally:
        reset_fmpy_logger()


def _rows(load: np.ndarray) -> np.ndarray:
    """The wrench each output row was computed from (row k: the input at t_(k-1))."""
    return load[np.maximum(np.arange(len(TIMES)) - 1, 0)]


def _api(scenario, arms, kind: str, rows: np.ndarray) -> list:
    """The Python API per row: outcome with capacity and margin, from the row's Eq. 14 answer
    warm-started from the last row's forces (as the FMU starts its objective)."""
    outcomes, previous = [], None
    for w in rows:
        eq14 = twin.solve(scenario.problem(wrench_N=w), init=previous or "cone")
        outcome = run(scenario, objective=kind, init=eq14, capacity=True, margin=True,
                      wrench_N=w, arms=arms)
        outcomes.append(outcome)
        previous = outcome.result or previous
    return outcomes


@pytest.mark.slow
@pytest.mark.parametrize("version", [2, 3])
@pytest.mark.parametrize("code", [0, 1, 2], ids=OBJECTIVE_KINDS)
def test_every_kind_matches_the_python_api_at_every_step(fmus, paper, version, code):
    """At 10 bar and a load varying by 2 %: the forces equal the Python API's (twin.solve, or
    solve_objective) to 1e-6 of the largest, min_supply_pressure capacity_report's to 1e-6 and
    disturbance_margin the worst-direction margin of disturbance_margin to 1e-6, every step."""
    kind = OBJECTIVE_KINDS[code]
    w0 = np.asarray(paper.load.wrench)
    load = w0 * (1.0 + 0.02 * np.sin(2 * np.pi * 5.0 * TIMES[:, None] + np.arange(6)))
    res = _simulate(fmus[version], _signal(dict(zip(WRENCH_NAMES, load.T))),
                    FORCES + ["min_supply_pressure", "disturbance_margin", "feasible", "status",
                              "objective"],
                    {"objective_kind": code, "supply_pressure": RICH, "compute_capacity": True})
    scenario = paper.updated({"arm.supply_pressure_Pa": RICH})
    outcomes = _api(scenario, FixtureArms.from_scenario(scenario), kind, _rows(load))
    for k, outcome in enumerate(outcomes):
        ref = outcome.result.forces_N
        got = np.array([res[n][k] for n in FORCES]).reshape(8, 3)
        assert np.abs(got - ref).max() <= 1e-6 * np.abs(ref).max(), f"row {k}"
        assert res["objective"][k] == pytest.approx(outcome.result.objective, rel=1e-6)
        assert res["min_supply_pressure"][k] == pytest.approx(
            outcome.capacity.min_supply_pressure_Pa, rel=1e-6), f"row {k}"
        worst = outcome.margin.worst
        assert worst is not None and worst.value > 1e3  # held, with a few kN to spare
        assert res["disturbance_margin"][k] == pytest.approx(worst.value, rel=1e-6), f"row {k}"
    assert res["feasible"].all() and (res["status"] == 0).all()
    assert len({round(float(x), 3) for x in res["min_supply_pressure"]}) > 5  # it varied


def test_paper_limited_over_capacity_is_infeasible_and_logged_once(fmus, paper):
    """paper-limited at the default 6 bar: the paper load (needs 9.37 bar) is status 3 with
    feasible = 0 and one message naming the least supply pressure; a 0.5 x load is held, and
    0.7 x again not. min_supply_pressure is reported on every row, equal to the Python API's
    (CapacityExceeded's, or capacity_report's)."""
    w0 = np.asarray(paper.load.wrench)
    scale = np.where(TIMES < 0.035, 1.0, np.where(TIMES < 0.065, 0.5, 0.7))
    load = w0 * scale[:, None]
    logs: list[str] = []
    res = _simulate(fmus[2], _signal(dict(zip(WRENCH_NAMES, load.T))),
                    FORCES + ["min_supply_pressure", "feasible", "status"],
                    {"objective_kind": 1}, logs)
    outcomes = _api(paper, FixtureArms.from_scenario(paper), "paper-limited", _rows(load))
    held = np.array([o.feasible for o in outcomes])
    assert held.any() and not held.all()
    assert (res["feasible"] == held).all()
    assert (res["status"][~held] == STATUS_INFEASIBLE).all() and (res["status"][held] == 0).all()
    for k, outcome in enumerate(outcomes):
        least = (outcome.capacity.min_supply_pressure_Pa if outcome.feasible
                 else outcome.infeasible.min_supply_pressure_Pa)
        assert res["min_supply_pressure"][k] == pytest.approx(least, rel=1e-6), f"row {k}"
        if outcome.feasible:
            got = np.array([res[n][k] for n in FORCES]).reshape(8, 3)
            ref = outcome.result.forces_N
            assert np.abs(got - ref).max() <= 1e-6 * np.abs(ref).max(), f"row {k}"
    messages = [m for m in logs if "no clamp forces the arms can deliver" in m]
    changes = int((np.diff(held.astype(int)) < 0).sum()) + int(not held[0])
    assert len(messages) == changes == 2  # once per change into status 3, not once per step
    assert "least supply pressure that holds it is 9.366" in messages[0]
    assert any("feasible again" in m for m in logs)


def test_bad_objective_kind_names_itself(fmus):
    """objective_kind = 4 (3 is hold, twin.setpoints): status 2 on every step and a message
    naming the parameter."""
    slave = Slave(fmus[2], "kind")
    try:
        slave.enter_initialization(0.0, 1e9)
        slave.set({"objective_kind": 4})
        slave.exit_initialization()
        slave.do_step(0.0, H)
        status, = slave.getter(["status"])()
        assert status == STATUS_BAD_INPUT
        assert any("parameter objective_kind must be 0 (paper), 1 (paper-limited), 2 "
                   "(min-pressure) or 3 (hold)" in m for _, m in slave.messages)
        slave.set({"objective_kind": 2})
        slave.do_step(H, H)
        assert slave.getter(["status"])()[0] == 0
    finally:
        slave.close()


@pytest.mark.parametrize("code", [1, 2], ids=OBJECTIVE_KINDS[1:])
def test_a_kind_changed_at_run_time_gives_the_api_answer(fmus, paper, code):
    """Switching objective_kind between steps: the next step is the new objective's answer."""
    kind = OBJECTIVE_KINDS[code]
    scenario = paper.updated({"arm.supply_pressure_Pa": RICH})
    slave = Slave(fmus[3], "switch")
    try:
        slave.enter_initialization(0.0, 1e9)
        slave.set({"supply_pressure": RICH})
        slave.exit_initialization()
        forces = slave.getter(FORCES)
        slave.do_step(0.0, H)
        paper_forces = np.array(forces()).reshape(8, 3)
        slave.set({"objective_kind": code})
        slave.do_step(H, H)
        got = np.array(forces()).reshape(8, 3)
        first = twin.solve(scenario)
        ref = run(scenario, objective=kind, init=first).result.forces_N
        assert np.abs(got - ref).max() <= 1e-6 * np.abs(ref).max()
        assert np.abs(paper_forces - first.forces_N).max() <= 1e-8 * np.abs(ref).max()
    finally:
        slave.close()


def test_the_scenarios_kind_is_the_start_value_and_is_cross_checked(paper, tmp_path):
    """An FMU built from a scenario with [objective] kind = "min-pressure" starts at
    objective_kind 2 (compute_capacity false); its build-time cross-check compared its forces and
    min_supply_pressure with solve_objective's, and the reference CSV has that column."""
    import zipfile

    from fmpy import read_model_description

    from twin.fmu import build_optimizer_fmu

    text = (ROOT / "scenarios" / "paper-15t.toml").read_text()
    scenario = tmp_path / "least.toml"
    scenario.write_text(text.replace("[objective]\n", '[objective]\nkind = "min-pressure"\n'))
    fmu = build_optimizer_fmu(scenario, tmp_path / "least.fmu")
    start = {v.name: v.start for v in read_model_description(str(fmu)).modelVariables}
    assert int(start["objective_kind"]) == 2 and start["compute_capacity"] in ("false", False)
    with zipfile.ZipFile(fmu) as z:
        ref = z.read("documentation/cross-check/Least_ref.csv").decode().splitlines()
        readme = z.read("documentation/cross-check/ReadMe.txt").decode()
    header = ref[0].split(",")
    assert "min_supply_pressure" in header
    least = np.array([float(row.split(",")[header.index("min_supply_pressure")])
                      for row in ref[1:]])
    assert np.all((least > 8e5) & (least < 1.1e6))  # about the paper load's 9.37 bar
    assert "min_supply_pressure" in readme
