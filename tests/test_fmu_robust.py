"""The native optimizer FMU under bad, extreme and changing inputs, and its FMU states (issue 11).

Driven call by call through :class:`twin.fmu.host.Slave` (fmpy's FMU2Slave /
FMU3Slave): a doStep that returned an error would raise FmuError there. Checks
against ``twin.solve`` and against equilibrium (sum of the forces = the wrench).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import twin
from twin.fmu import build_optimizer_fmu
from twin.fmu.host import Slave
from twin.fmu.variables import STATUS_BAD_INPUT, STATUS_INFEASIBLE, STATUS_OK, WRENCH_NAMES

ROOT = Path(__file__).resolve().parents[1]
FORCES = [f"clamp_{i + 1}_force_{a}" for i in range(8) for a in "xyz"]
H = 0.01


@pytest.fixture(scope="module")
def fmus(built_fmus) -> dict:
    return {2: built_fmus["paper2"], 3: built_fmus["paper3"]}


def _open(path, name: str, values: dict | None = None) -> Slave:
    slave = Slave(path, name)
    slave.enter_initialization(0.0, 1e9)
    slave.set(values or {})
    slave.exit_initialization()
    return slave


class Driver:
    """One instance stepped with a wrench; returns the outputs of interest."""

    def __init__(self, slave: Slave, count: int = 8):
        self.slave, self.t = slave, 0.0
        self.set_w = slave.setter(list(WRENCH_NAMES))
        self.forces = slave.getter([f"clamp_{i + 1}_force_{a}" for i in range(count)
                                    for a in "xyz"])
        self.flags = slave.getter(["feasible"])
        self.ints = slave.getter(["status", "iterations"])
        self.totals = slave.getter([f"total_{n}" for n in WRENCH_NAMES])

    def drain(self) -> int:
        """How many messages were logged since the last drain (they are dropped: a soak test
        must not measure its own log list)."""
        count = len(self.slave.messages)
        self.slave.messages.clear()
        return count

    def step(self, w) -> dict:
        self.set_w([float(x) for x in w])
        self.slave.do_step(self.t, H)
        self.t += H
        status, iterations = self.ints()
        return {"forces": np.array(self.forces()).reshape(-1, 3), "feasible": self.flags()[0],
                "status": status, "iterations": iterations, "total": np.array(self.totals())}


def _rss_kB() -> int:
    for line in Path("/proc/self/status").read_text().splitlines():
        if line.startswith("VmRSS:"):
            return int(line.split()[1])
    pytest.skip("no /proc/self/status")


BAD = [np.nan, np.inf, -np.inf, -1e300, 1e300]


KINDS = {0: {}, 1: {"objective_kind": 1, "supply_pressure": 10e5, "compute_capacity": True},
         2: {"objective_kind": 2, "supply_pressure": 10e5, "compute_capacity": True}}
"""Parameters of each objective_kind in these tests: paper-limited and min-pressure at 10 bar
(where the paper load is held) with the capacity outputs on."""
SOAK = {0: {}, 1: {"objective_kind": 1, "supply_pressure": 10e5},
        2: {"objective_kind": 2, "supply_pressure": 10e5}}
"""The soak's: the margin (about 20 ms a step) is left to the valgrind test's few steps
(tests/test_fmu_hosts.py), which counts the allocations."""


@pytest.mark.slow
@pytest.mark.parametrize("version", [2, 3])
@pytest.mark.parametrize("code", [0, 1, 2], ids=["paper", "paper-limited", "min-pressure"])
def test_100000_steps_of_good_nan_and_absurd_inputs_keep_memory_flat(fmus, paper, version, code):
    """Alternating loads, NaN, inf and 1e300 for 100,000 steps (objective_kind 1 and 2, about
    1 ms a step: 6,000): no error, no growth in RSS, feasible = 0 exactly on the bad steps, the
    last good forces kept, one log line per change."""
    driver = Driver(_open(fmus[version], f"soak{version}", SOAK[code]))
    w0 = np.asarray(paper.load.wrench) * (1.0 if code == 0 else 0.9)
    warm, steps = (10_000, 90_000) if code == 0 else (1_000, 5_000)
    pattern = 40  # steps per cycle: 30 good (varying), 10 bad (one kind per cycle)
    try:
        last = {}

        def run(steps: int, offset: int) -> int:
            changes = 0
            previous_status = None
            for k in range(offset, offset + steps):
                phase, cycle = k % pattern, k // pattern
                w = w0 * (1 + 0.05 * np.sin(0.01 * k + np.arange(6)))
                bad = phase >= 30
                if bad:
                    w = w.copy()
                    w[cycle % 6] = BAD[cycle % len(BAD)]
                out = driver.step(w)
                if bad:
                    assert not out["feasible"] and out["status"] == STATUS_BAD_INPUT
                    if phase == 30:
                        assert np.array_equal(out["forces"], last["good"])
                else:
                    assert out["feasible"] and out["status"] == STATUS_OK
                    last["good"] = out["forces"]
                assert np.isfinite(out["forces"]).all()
                changes += out["status"] != previous_status
                previous_status = out["status"]
                if k % 1000 == 0:
                    last["logged"] = last.get("logged", 0) + driver.drain()
            return changes

        run(warm, 0)  # warm-up: caches, allocator pools
        driver.drain()
        last["logged"], rss_before = 0, _rss_kB()
        changes = run(steps, warm)
        rss_after = _rss_kB()
        assert rss_after - rss_before < 1024, f"RSS grew {rss_after - rss_before} kB"
        logged = last["logged"] + driver.drain()
        assert logged <= changes + 1  # once per change of status, not once per step
        assert logged >= changes // 2
    finally:
        driver.slave.close()


INFEASIBLE_TOML = (ROOT / "tests" / "test_fmu_simulate.py").read_text().split(
    'INFEASIBLE_TOML = """')[1].split('"""')[0]


@pytest.mark.slow
def test_100000_steps_with_infeasible_loads_keep_memory_flat(tmp_path):
    """A fixture without force closure, 100,000 steps in cycles of feasible downward loads,
    infeasible upward ones (status 3) and NaN (status 2): feasible = 0 exactly on the bad steps,
    no error, no growth in RSS, one message per change of status."""
    path = tmp_path / "three-top.toml"
    path.write_text(INFEASIBLE_TOML)
    fmu = build_optimizer_fmu(path, tmp_path / "three-top.fmu")
    driver = Driver(_open(fmu, "infeasible"), count=3)
    expected = {0: STATUS_OK, 1: STATUS_INFEASIBLE, 2: STATUS_BAD_INPUT}

    logged = {"n": 0, "infeasible": 0}

    def run(steps: int, offset: int) -> int:
        changes, previous = 0, None
        for k in range(offset, offset + steps):
            if k % 1000 == 0:
                logged["infeasible"] += sum("infeasible load" in m for _, m in
                                            driver.slave.messages)
                logged["n"] += driver.drain()
            kind = 0 if k % 40 < 30 else (1 if k % 40 < 35 else 2)
            fz = (-5000.0 - k % 97, 5000.0 + k % 89, np.nan)[kind]
            out = driver.step([0, 0, fz, 0, 0, 0])
            assert out["status"] == expected[kind] and out["feasible"] == (kind == 0), k
            if kind == 0:
                assert out["forces"].sum(axis=0)[2] == pytest.approx(fz, abs=1e-6)
            changes += out["status"] != previous
            previous = out["status"]
        return changes

    try:
        run(10_000, 0)
        driver.drain()
        logged["n"], rss = 0, _rss_kB()
        changes = run(90_000, 10_000)
        assert _rss_kB() - rss < 1024
        assert logged["n"] + driver.drain() <= changes + 1
        assert logged["infeasible"] > 0
    finally:
        driver.slave.close()


@pytest.mark.parametrize("version", [2, 3])
def test_extreme_inputs_never_fail_a_step(fmus, version):
    """-1e300, 1e12 N, NaN and inf on every kind of input and parameter: doStep never errs, the
    outputs stay finite, and 1e12 N is solved (equilibrium holds)."""
    slave = _open(fmus[version], f"extreme{version}")
    driver = Driver(slave)
    try:
        out = driver.step([0, 0, -1e12, 0, 0, 0])
        assert out["feasible"]
        np.testing.assert_allclose(out["forces"].sum(axis=0), [0, 0, -1e12], atol=1e-6 * 1e12)
        names = ["accel_x", "alpha_y", "gravity_dir_z", "part_mass", "gravity_magnitude",
                 "center_of_mass_x", "supply_pressure", "tolerance", "mu", "wp", "wi"]
        for name in names:
            for value in (np.nan, np.inf, -1e300, 1e300, 0.0, -1.0):
                slave.set({name: value})
                out = driver.step([0, 0, -147e3, 0, 0, 0])
                assert np.isfinite(out["forces"]).all(), (name, value)
                assert out["feasible"] == (out["status"] in (STATUS_OK, 1))
            slave.set({name: float(slave.variables[name].start)})
        slave.set({"max_iterations": -5})
        assert driver.step([0, 0, -147e3, 0, 0, 0])["status"] == STATUS_BAD_INPUT
        slave.set({"max_iterations": 50})
        assert driver.step([0, 0, -147e3, 0, 0, 0])["status"] == STATUS_OK
    finally:
        slave.close()


@pytest.mark.parametrize("version", [2, 3])
def test_tiny_and_zero_loads_are_squeezed_to_their_optimum(fmus, paper, version):
    """w -> 0: the optimum tends to the squeeze's own optimum; the FMU reaches it in a few
    iterations from cold and holds equilibrium (an invariant of the scale of w)."""
    w0 = np.asarray(paper.load.wrench)
    for scale in (1e-8, 0.0):
        slave = _open(fmus[version], f"tiny{version}", dict(zip(WRENCH_NAMES, w0 * scale)))
        driver = Driver(slave)
        try:
            out = driver.step(w0 * scale)
            status = slave.getter(["status", "iterations"])()
            assert out["feasible"] and status[0] == STATUS_OK and status[1] <= 10
            assert np.abs(out["forces"].sum(axis=0) - w0[:3] * scale).max() < 1e-6
            assert (np.linalg.norm(out["forces"], axis=1) > 100.0).all()  # squeezed, kN level
        finally:
            slave.close()


@pytest.mark.parametrize("version", [2, 3])
def test_mu_and_weights_change_at_run_time(fmus, paper, version):
    """mu, wp and wi set between steps: the forces equal twin.solve's for the new values (1e-9);
    a mu below what the built-in squeeze needs is status 2 with a message naming mu."""
    slave = _open(fmus[version], f"params{version}")
    driver = Driver(slave)
    w = np.asarray(paper.load.wrench)
    try:
        for changes in ({"mu": 0.3}, {"mu": 0.55, "wp": 1.0}, {"wi": 0.3}):
            slave.set(changes)
            out = driver.step(w)
            fields = {"mu": "fixture.mu", "wp": "objective.wp", "wi": "objective.wi"}
            current = {fields[n]: float(slave.getter([n])()[0]) for n in fields}
            expected = twin.solve(paper.updated(current))
            scale = np.abs(expected.forces_N).max()
            assert np.abs(out["forces"] - expected.forces_N).max() <= 1e-9 * scale, changes
            assert out["feasible"]
        slave.set({"mu": 1e-30})
        out = driver.step(w)
        assert not out["feasible"] and out["status"] == STATUS_BAD_INPUT
        assert any("parameter mu" in m and "squeeze" in m for _, m in slave.messages)
        slave.set({"mu": 0.4})
        assert driver.step(w)["feasible"]
    finally:
        slave.close()


@pytest.mark.parametrize("version", [2, 3])
@pytest.mark.parametrize("code", [0, 1, 2], ids=["paper", "paper-limited", "min-pressure"])
def test_fmu_state_round_trips(fmus, paper, version, code):
    """get/set and serialise/deserialise the state: stepping again from a saved state gives the
    same outputs bit for bit (the warm starts, the margin's direction included, are in the
    state), under every objective_kind, and a foreign state is refused."""
    from fmpy.fmi1 import FMICallException

    slave = _open(fmus[version], f"state{version}", KINDS[code])
    driver = Driver(slave)
    capacity = slave.getter(["min_supply_pressure", "disturbance_margin"])
    w0 = np.asarray(paper.load.wrench)
    factors = (1.1, 1.0, 0.9) if code == 0 else (1.03, 1.0, 0.9)
    try:
        driver.step(w0 * 1.02)
        state, t_state = slave.fmu.getFMUState(), driver.t  # a state carries its time
        first, first_capacity = [], []
        for f in factors:
            first.append(driver.step(w0 * f))
            first_capacity.append(capacity())
        slave.fmu.setFMUState(state)
        driver.t = t_state
        again, again_capacity = [], []
        for f in factors:
            again.append(driver.step(w0 * f))
            again_capacity.append(capacity())
        for a, b in zip(first, again):
            assert np.array_equal(a["forces"], b["forces"]) and a["iterations"] == b["iterations"]
            assert a["feasible"] and a["status"] == STATUS_OK
        assert first_capacity == again_capacity
        if code:
            assert all(c[0] > 0 and c[1] > 0 for c in first_capacity)
        blob = slave.fmu.serializeFMUState(state)
        restored = slave.fmu.deserializeFMUState(blob)
        slave.fmu.setFMUState(restored)
        driver.t = t_state
        assert np.array_equal(driver.step(w0 * factors[0])["forces"], first[0]["forces"])
        with pytest.raises(FMICallException):
            slave.fmu.deserializeFMUState(blob[:-8])  # truncated
        tampered = bytes([blob[0] ^ 0xFF]) + blob[1:]
        with pytest.raises(FMICallException):
            slave.fmu.deserializeFMUState(tampered)  # not this FMU's check word
        slave.fmu.freeFMUState(state)
        slave.fmu.freeFMUState(restored)
    finally:
        slave.close()


def test_an_unchanged_step_costs_no_solve(fmus, paper):
    """The same inputs and parameters again: the same outputs and iteration count, no new log."""
    slave = _open(fmus[2], "same")
    driver = Driver(slave)
    try:
        w = np.asarray(paper.load.wrench) * 1.01
        a = driver.step(w)
        count = len(slave.messages)
        b = driver.step(w)
        assert np.array_equal(a["forces"], b["forces"]) and a["iterations"] == b["iterations"]
        assert len(slave.messages) == count
    finally:
        slave.close()


def test_limit_message_is_worded_as_the_arm_statics_word_it(fmus, paper):
    """The FMU's warning quotes the first clause of twin.arm's message for the first arm over
    its limits (the remedies are the Python API's)."""
    from twin.arm import FixtureArms

    slave = _open(fmus[2], "limits")
    try:
        logged = [m for _, m in slave.messages if "bar supply" in m]
    finally:
        slave.close()
    statics = FixtureArms.from_scenario(paper).statics(twin.solve(paper).forces_N)
    first = next(i for i, ok in enumerate(statics.within_limits) if not ok)
    python = statics.limit_messages[first][0]
    assert len(logged) == 1
    name, _, text = logged[0].partition(": ")[2].partition(": ")
    assert name == paper.clamp_names[first] and python.startswith(text)
