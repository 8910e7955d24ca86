"""Speed of the hold setpoints: the static solve, the roll's solve, the Monte Carlo.

    python benchmarks/setpoint_speed.py [--repeats 10] [--samples 2000] [--quick]

Each against a baseline in the same run (a shared machine's timings are noisy; the ratios are
what carries over):

- **static** setpoint solve, 8 clamps, one case (experiment-2t; aim <= 10 ms), against one
  forward solve of the forward twin at the answer (``twin.forward.solve_forward``);
- **roll** setpoint solve, 8 clamps, the roll's 72 angles (hold-2t: 145 cases with the
  Newton-Euler vertices; aim <= 100 ms), against the forward twin solved once per case at the
  answer (what checking the answer case by case costs);
- **Monte Carlo** on one core (aim >= 1,000 forward samples per second), against
  ``twin.hold`` per sample on the same samples.

``--quick`` (CI): 3 repeats, 200 samples.
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

import numpy as np

import twin
from twin.arm import FixtureArms
from twin.arm.compliance import actuator_torque_Nm
from twin.forward import forward_fixture, forward_options, hold, solve_forward
from twin.setpoints import solve_setpoints
from twin.setpoints.montecarlo import ChunkJob, _arms, _full, draw_samples, evaluate_chunk
from twin.setpoints.options import hold_spec

SCENARIOS = Path(__file__).resolve().parents[1] / "scenarios"
AIMS = {"static": 10.0, "roll": 100.0}  # ms
AIM_SAMPLES_PER_S = 1000.0


def _times(fn, repeats: int) -> np.ndarray:
    fn()  # warm-up
    out = []
    for _ in range(repeats):
        start = time.perf_counter()
        fn()
        out.append(time.perf_counter() - start)
    return 1e3 * np.array(out)


def _forward(scenario, arms, pressures, wrench=None, gravity=None):
    options = forward_options(scenario)
    fx = forward_fixture(scenario, arms, actuator_torque_Nm(arms.arrays, pressures), wrench,
                         gravity, options)
    return lambda: solve_forward(fx, options)


def _verdict(ms: float, aim: float) -> str:
    return f"{'meets' if ms <= aim else 'misses'} the {aim:g} ms aim"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=10)
    parser.add_argument("--samples", type=int, default=2000)
    parser.add_argument("--quick", action="store_true", help="3 repeats, 200 samples (CI)")
    args = parser.parse_args()
    repeats, samples = (3, 200) if args.quick else (args.repeats, args.samples)

    static = twin.load_scenario(SCENARIOS / "experiment-2t.toml")
    arms = FixtureArms.from_scenario(static)
    answer = solve_setpoints(static, arms=arms)
    solve_ms = _times(lambda: solve_setpoints(static, arms=arms), repeats)
    one_ms = _times(_forward(static, arms, answer.pressures_Pa), repeats)
    print(f"static setpoint solve, 8 clamps, 1 case, {repeats} repeats (median): "
          f"{np.median(solve_ms):.1f} ms ({_verdict(np.median(solve_ms), AIMS['static'])}); "
          f"one forward solve {np.median(one_ms):.2f} ms: the solve costs "
          f"{np.median(solve_ms) / np.median(one_ms):.1f} forward solves "
          f"({answer.rounds} re-linearisations)")

    rolled = twin.load_scenario(SCENARIOS / "hold-2t.toml")
    arms2 = FixtureArms.from_scenario(rolled)
    answer = solve_setpoints(rolled, arms=arms2)
    cases = answer.extra["setup"].cases
    roll_ms = _times(lambda: solve_setpoints(rolled, arms=arms2), max(repeats // 2, 1))
    per_case = [_forward(rolled, arms2, answer.pressures_Pa, cases.wrench_N[k],
                         cases.gravity_mps2[k]) for k in range(cases.count)]
    start = time.perf_counter()
    for fn in per_case:
        fn()
    naive_ms = 1e3 * (time.perf_counter() - start)
    angles = len(cases.roll_angles_deg)
    print(f"roll setpoint solve, 8 clamps, {angles} angles ({cases.count} cases): "
          f"{np.median(roll_ms):.0f} ms ({_verdict(np.median(roll_ms), AIMS['roll'])}); the "
          f"forward twin once per case at the answer {naive_ms:.0f} ms: ratio "
          f"{np.median(roll_ms) / naive_ms:.2f} ({answer.rounds} re-linearisations)")

    spec = hold_spec(rolled, arms2)
    table = draw_samples(rolled, spec, samples, seed=0)
    job = ChunkJob(rolled, answer.pressures_Pa, table, spec.position_tolerance_m, 0.02)
    start = time.perf_counter()
    out = evaluate_chunk(job)
    batched_s = time.perf_counter() - start
    fast = int((out["path"] == "stick").sum())
    few = min(20, samples)
    arms_mc = _arms(rolled)
    start = time.perf_counter()
    for k in range(few):
        _full(rolled, arms_mc, answer.pressures_Pa, table.iloc[k], spec.position_tolerance_m)
    per_sample_s = (time.perf_counter() - start) / few
    rate = samples / batched_s
    print(f"Monte Carlo, one core: {samples} samples in {batched_s:.2f} s = {rate:.0f} samples/s "
          f"({'meets' if rate >= AIM_SAMPLES_PER_S else 'misses'} the "
          f"{AIM_SAMPLES_PER_S:g}/s aim; {fast} on the batched stick path); twin.hold per "
          f"sample {1e3 * per_sample_s:.1f} ms = {1 / per_sample_s:.0f} samples/s: "
          f"{rate * per_sample_s:.1f} x faster")
    h = hold(rolled, answer.pressures_Pa, arms=arms2)
    assert h.held  # the answer holds in the forward twin


if __name__ == "__main__":
    main()
