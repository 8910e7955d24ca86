"""Speed of the closed-loop roll: simulated seconds per wall-clock second.

    python benchmarks/roll_speed.py [--turn 360] [--quick]

The paper example's roll (``scenarios/roll-2t.toml``: the 2 t part of Section 5 turned 360 deg
at 10 deg/s, the optimizer re-solved at 100 Hz on the dynamic wrench, eight ISO 6358 valves and
chambers, the forward twin at every 20 Hz sample), on one core. Reported: the wall time of each
stage (the optimizer's re-solves, the integration with the forward checks) and the real-time
factor; in the same run the optimizer alone (``twin.solve`` per load) and the closed loop's
right-hand side and Jacobian per call, compiled (``twin/native/loop.c``, what the roll uses)
against the numpy reference, as baselines, so the numbers compare on a noisy, shared machine.
Aim: at least 10 simulated s per wall s.
``--quick`` (CI): a 30 deg turn, seconds.
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

from tqdm import tqdm

import twin
from twin.docs import timings
from twin.dynamics import roll
from twin.dynamics.roll import prepare_roll

SCENARIO = Path(__file__).resolve().parents[1] / "scenarios" / "roll-2t.toml"
AIM = 10.0


def per_call_us(function, t, y, calls: int) -> float:
    """Mean wall time of function(t, y) [us] over calls calls."""
    start = time.perf_counter()
    for _ in range(calls):
        function(t, y)
    return 1e6 * (time.perf_counter() - start) / calls


def loop_calls(scenario) -> str:
    """The closed loop's rhs and Jacobian per call, compiled and numpy, on a short roll."""
    setup = prepare_roll(scenario, motion={"turn_deg": 30.0})
    loop, t = setup.loop, 0.5 * setup.profile.duration_s
    times = [per_call_us(f, t, setup.y0, calls) for f, calls in (
        (loop.rhs, 20000), (loop.rhs_python, 1000), (loop.jacobian, 5000),
        (loop.jacobian_python, 200))]
    return (f"per call: rhs {times[0]:.2f} us compiled, {times[1]:.1f} us numpy "
            f"({times[1] / times[0]:.0f} x); Jacobian {times[2]:.2f} us compiled, "
            f"{times[3]:.1f} us numpy ({times[3] / times[2]:.0f} x)")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--turn", type=float, default=360.0, help="roll angle [deg]")
    parser.add_argument("--quick", action="store_true", help="a 30 deg turn (CI)")
    timings.add_save_argument(parser)
    args = parser.parse_args()
    turn = 30.0 if args.quick else args.turn
    scenario = twin.load_scenario(SCENARIO)
    problem = scenario.problem()
    start = time.perf_counter()
    for _ in tqdm(range(200), desc="baseline: 200 optimizer solves"):
        twin.solve(problem)
    solve_ms = 1e3 * (time.perf_counter() - start) / 200
    calls = loop_calls(scenario)
    result = roll(scenario, motion={"turn_deg": turn}, progress=True)
    factor = result.realtime_factor
    print(f"roll-2t, {turn:g} deg at {result.peak_rate_deg_per_s:g} deg/s: simulated "
          f"{result.simulated_s:.2f} s in {result.wall_s:.2f} s wall: {factor:.1f} x real time "
          f"({'meets' if factor >= AIM else 'misses'} the aim of {AIM:g}); "
          f"{result.nfev} right-hand sides; {'slips' if result.slipped else 'no slip'}")
    print(f"baseline: one optimizer solve {solve_ms:.3f} ms in the same run; the roll re-solves "
          f"{int(result.simulated_s * result.pneumatics.optimizer_rate_Hz) + 1} times")
    print(f"baseline: the closed loop's {calls}")
    timings.save(args, "roll_speed", {
        "simulated [s]": result.simulated_s, "wall [s]": result.wall_s,
        "real time factor": factor, "optimizer solve [ms]": solve_ms})


if __name__ == "__main__":
    main()
