"""Speed of the closed-loop roll: simulated seconds per wall-clock second.

    python benchmarks/roll_speed.py [--turn 360] [--quick]

The paper example's roll (``scenarios/roll-2t.toml``: the 2 t part of Section 5 turned 360 deg
at 10 deg/s, the optimizer re-solved at 100 Hz on the dynamic wrench, eight ISO 6358 valves and
chambers, the slip check at the default rate, at least 200 Hz: the forward twin's linear stick
regime with the full solve near a cone), on one core. Reported: the real-time factor (wall and
process CPU time: the machine is shared), the checks and full forward solves; in the same run
the same roll with the slip check at 20 Hz (one per controller cycle, ten times fewer), the
optimizer alone (``twin.solve`` per load) and the closed loop's right-hand side and Jacobian
per call, compiled (``twin/native/loop.c``, what the roll uses) against the numpy reference,
as baselines, so the numbers compare on a noisy, shared machine. Aim: at least 5 simulated s
per s with the checks at 200 Hz.
``--quick`` (CI): a 30 deg turn, seconds.
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

from tqdm import tqdm

import twin
from twin import timings
from twin.dynamics import roll
from twin.dynamics.roll import prepare_roll

SCENARIO = Path(__file__).resolve().parents[1] / "scenarios" / "roll-2t.toml"
AIM = 5.0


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
    runs = []
    for check in (None, 20.0):
        cpu = time.process_time()
        result = roll(scenario, motion={"turn_deg": turn}, progress=True,
                      pneumatics=None if check is None else {"check_Hz": check})
        runs.append((result, time.process_time() - cpu))
    for k, (result, cpu) in enumerate(runs):
        factor = result.realtime_factor
        what = "" if k == 0 else "baseline, "
        print(f"{what}roll-2t, {turn:g} deg at {result.peak_rate_deg_per_s:g} deg/s, slip check "
              f"at {result.check_Hz:g} Hz ({result.checks} checks, {result.full_solves} full "
              f"forward solves, {result.fallbacks} near a cone): simulated "
              f"{result.simulated_s:.2f} s in {result.wall_s:.2f} s wall ({cpu:.2f} s CPU): "
              f"{factor:.1f} x real time ({result.simulated_s / cpu:.1f} x per CPU s)"
              + ("" if k else f" ({'meets' if factor >= AIM else 'misses'} the aim of "
                               f"{AIM:g})")
              + f"; {result.nfev} right-hand sides; {'slips' if result.slipped else 'no slip'}")
    (fine, fine_cpu), (coarse, coarse_cpu) = runs
    print(f"ratio: {fine.check_Hz / coarse.check_Hz:.0f} x the checks for "
          f"{fine_cpu / coarse_cpu:.2f} x the CPU time")
    print(f"baseline: one optimizer solve {solve_ms:.3f} ms in the same run; the roll re-solves "
          f"{int(result.simulated_s * result.pneumatics.optimizer_rate_Hz) + 1} times")
    print(f"baseline: the closed loop's {calls}")
    timings.save(args, "roll_speed", {
        "simulated [s]": result.simulated_s, "wall [s]": result.wall_s,
        "real time factor": factor, "optimizer solve [ms]": solve_ms})


if __name__ == "__main__":
    main()
