"""Cost of one optimizer FMU doStep (paper example, warm-started): native C against the API.

    python benchmarks/fmu_step.py [--steps 2000] [--repeats 3] [--quick]

A 1 kHz co-simulation: the paper's wrench w with a 1 % vibration at 5 Hz on
every component (h = 1 ms, a whole number of periods, so every step solves a new
load and the sequence repeats smoothly). Everything is measured in one run,
round robin, so the ratios compare like with like on a shared machine:

- ``doStep`` alone, median over the steps (the wrench inputs set before each call,
  outside the timing): the native FMU (FMI 2.0 and 3.0, this machine's binary as the build
  makes it), without and with pressures (``compute_pressures``);
- a whole FMU step through fmpy (set 6 inputs, doStep, get every real output), per step;
- the direct API: ``twin.solve(problem.with_load(w), init=previous, tol=1e-9,
  max_iter=50)``, and with ``FixtureArms.statics`` (Pinocchio) for the pressures.

Aim: the native doStep under 20 us warm (the retired pythonfmu FMU's was about 140 us); the
ratios are against the direct API's warm solve in the same run.
``--quick`` (CI): 200 steps, one round.
"""

from __future__ import annotations

import argparse
import statistics
import tempfile
import time
from pathlib import Path

import numpy as np

import twin
from twin import timings
from twin.arm import FixtureArms
from twin.fmu import build_optimizer_fmu
from twin.fmu.host import Slave
from twin.fmu.variables import WRENCH_NAMES

SCENARIO = Path(__file__).resolve().parents[1] / "scenarios" / "paper-15t.toml"
H = 1e-3


def loads(scenario, n: int) -> np.ndarray:
    t = np.arange(n) * H
    periods = max(1, round(5.0 * n * H))
    return np.asarray(scenario.load.wrench) * (
        1 + 0.01 * np.sin(2 * np.pi * periods / (n * H) * t[:, None] + np.arange(6)))


def fmu_runner(slave: Slave, wrenches: np.ndarray):
    """Two timers on one instance: doStep alone (median) and the whole fmpy step (mean)."""
    set_w = slave.setter(list(WRENCH_NAMES))
    get = slave.getter(slave.outputs("real"))
    rows = [list(w) for w in wrenches]
    clock = [0.0]
    step = slave.fmu.doStep

    def do_step_only() -> float:
        samples = []
        for w in rows:
            set_w(w)
            start = time.perf_counter_ns()
            step(clock[0], H)
            samples.append(time.perf_counter_ns() - start)
            clock[0] += H
        return statistics.median(samples) * 1e-9

    def whole_step() -> float:
        start = time.perf_counter()
        for w in rows:
            set_w(w)
            slave.do_step(clock[0], H)
            get()
            clock[0] += H
        return (time.perf_counter() - start) / len(rows)

    return do_step_only, whole_step


def direct_runner(problem, wrenches: np.ndarray, arms=None):
    state = {"previous": twin.solve(problem.with_load(wrenches[-1]), tol=1e-9)}
    iterations: list[int] = []

    def run() -> float:
        previous = state["previous"]
        start = time.perf_counter()
        for w in wrenches:
            previous = twin.solve(problem.with_load(w), init=previous, tol=1e-9, max_iter=50)
            iterations.append(previous.iterations)
            if arms is not None:
                arms.statics(previous.forces_N)
        state["previous"] = previous
        return (time.perf_counter() - start) / len(wrenches)

    return run, iterations


def open_slave(path: Path, name: str, pressures: bool) -> Slave:
    slave = Slave(path, name)
    slave.enter_initialization(0.0, 1e9)
    slave.set({"compute_pressures": pressures})
    slave.exit_initialization()
    return slave


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--steps", type=int, default=2000, help="steps per round (default 2000)")
    parser.add_argument("--repeats", type=int, default=3, help="rounds, best kept (default 3)")
    parser.add_argument("--quick", action="store_true", help="200 steps, one round (CI)")
    timings.add_save_argument(parser)
    args = parser.parse_args()
    n, reps = (200, 1) if args.quick else (args.steps, args.repeats)

    scenario = twin.load_scenario(SCENARIO)
    problem = scenario.problem()
    wrenches = loads(scenario, n)
    arms = FixtureArms.from_scenario(scenario)
    direct, iterations = direct_runner(problem, wrenches)
    direct_arms, _ = direct_runner(problem, wrenches, arms)
    cases: dict[str, object] = {"direct API twin.solve": direct,
                                "direct API + FixtureArms.statics": direct_arms}
    slaves = []
    with tempfile.TemporaryDirectory() as tmp:
        for fmi in (2, 3):
            path = build_optimizer_fmu(SCENARIO, Path(tmp) / f"bench-{fmi}.fmu", fmi=fmi)
            for pressures in (False, True):
                label = f"native FMI {fmi}.0{' + pressures' if pressures else ''}"
                slave = open_slave(path, f"native{fmi}{pressures}", pressures)
                slaves.append(slave)
                only, whole = fmu_runner(slave, wrenches)
                cases[f"doStep {label}"] = only
                cases[f"fmpy step {label}"] = whole
        for run in cases.values():
            run()  # warm-up round
        best = {name: np.inf for name in cases}
        for _ in range(reps):  # round robin: drifts in the machine's load hit every case alike
            for name, run in cases.items():
                best[name] = min(best[name], run())
        statuses = [s.getter(["status"])()[0] for s in slaves]
        for slave in slaves:
            slave.close()

    print(f"paper example, {scenario.count} clamps, {n} steps of {H * 1e3:g} ms, best of {reps}"
          f" rounds; Newton iterations per step (API): mean {np.mean(iterations):.2f}, "
          f"max {max(iterations)}; last FMU statuses {statuses}")
    base = best["direct API twin.solve"]
    print(f"{'case':44} {'us per step':>12} {'vs the API solve':>20}")
    for name, seconds in best.items():
        print(f"{name:44} {seconds * 1e6:12.2f} {seconds / base:20.3f}")
    native = best["doStep native FMI 2.0"]
    print(f"native doStep (FMI 2.0, warm, median): {native * 1e6:.1f} us, "
          f"{'under' if native < 20e-6 else 'OVER'} the 20 us aim; the API {base * 1e6:.0f} us "
          f"({base / native:.0f} x); with pressures "
          f"{best['doStep native FMI 2.0 + pressures'] * 1e6:.1f}"
          f" us against {best['direct API + FixtureArms.statics'] * 1e6:.0f} us for the API "
          f"with Pinocchio statics")
    timings.save(args, "fmu_step", {f"{name} [us]": 1e6 * seconds for name, seconds in
                                    best.items()})


if __name__ == "__main__":
    main()
