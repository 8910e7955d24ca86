"""Speed of the force solvers (not a test): medians and ratios measured in one run.

Prints, for the paper's example (8 clamps): newton cold (``twin.solve`` on a fresh problem
object: its squeeze, the start and the iterations, one call of the C core; and with the
problem's construction too, ``twin.solve(scenario.problem())``), warm (from the optimum of a
neighbouring load), the compiled iterations alone, the flows, and the baselines in the same
run: the independent SDP (cvxpy + Clarabel, the tests' reference) and Clarabel directly on an
exact SOCP form of the same objective. Then, on rings of 16 clamps 0.1 m apart along X0 (pads
0.27 m apart on a ring), for N = 128 ... 2048: one Newton iteration of the C core, the cold
solve and the growth exponent of the cold solve in N. Goals: issue 24's cold solve under
0.2 ms and with its construction under 0.3 ms, each also as a share of Clarabel's time in the
same run (the goals over Clarabel's 1.4 ms on the issue's machine: robust to a loaded one);
issue 15's 2048 cold under 30 ms and exponent at most 1.1.

    python benchmarks/solve_speed.py [--quick] [--repeat 30]

``--quick`` (CI) runs a few cases in seconds: the paper rows without the flows, N = 128 and 256.
"""

from __future__ import annotations

import argparse
import statistics
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tests"))

from reference import reference_solve, socp_solve

import twin
from twin import timings
from twin.contact import contact_model
from twin.frames import ring_frames
from twin.problem import ForceProblem
from twin.solvers import native

CLARABEL_MS = 1.4
"""Clarabel on the paper's SOCP on the machine of issue 24's goals [ms]."""
GOALS = {
    "paper cold [ms]": (0.2, "issue 24"),
    "paper cold / Clarabel": (0.2 / CLARABEL_MS, "issue 24, scaled"),
    "paper cold built [ms]": (0.3, "issue 24"),
    "paper cold built / Clarabel": (0.3 / CLARABEL_MS, "issue 24, scaled"),
    "2048 cold [ms]": (30.0, "issue 15"),
    "exponent 128..2048": (1.1, "issue 15"),
}


def median_time(fn, repeat: int) -> float:
    """Median wall time of fn() over ``repeat`` calls, after one call that warms caches [s]."""
    return float(np.median(timings.times_ms(fn, repeat))) / 1e3


def median_fresh(make, solve, repeat: int) -> float:
    """Median time of solve(problem) over ``repeat`` problems from make(), built off the clock."""
    solve(make())
    problems = [make() for _ in range(repeat)]
    times = []
    for problem in problems:
        t0 = time.perf_counter()
        solve(problem)
        times.append(time.perf_counter() - t0)
    return statistics.median(times)


def ring_problem(count: int) -> ForceProblem:
    """count clamps on rings of 16, 0.1 m apart along X0, holding a 15 t part and a disturbance."""
    per_ring = min(count, 16)
    rings = count // per_ring
    angles = (np.tile(np.arange(per_ring) * 360.0 / per_ring + 7.0, rings)
              + np.repeat(np.arange(rings) * 11.0, per_ring))
    axial = np.repeat((np.arange(rings) - (rings - 1) / 2) * 0.1, per_ring)
    frames = ring_frames(angles, np.full(count, 0.7), axial)
    w = np.array([10e3, 50e3, 147e3, 2e3, -8e3, 5e3])
    return ForceProblem(frames, contact_model("point"), 0.4, 2.0, 0.1, w, "kN")


def iteration_time(problem: ForceProblem, x0: np.ndarray, iterations: int, repeat: int) -> float:
    """One Newton iteration of the C core: (T(iterations) - T(0)) / iterations [s]."""
    w = problem.wrench[None]

    def run(k):
        return lambda: native.newton(problem, w, x0[None], tol=0.0, max_iter=k)

    return (median_time(run(iterations), repeat) - median_time(run(0), repeat)) / iterations


def paper_rows(args) -> dict[str, float]:
    scenario = twin.load_scenario(ROOT / "scenarios" / "paper-15t.toml")
    problem = scenario.problem()
    optimum = twin.solve(problem)
    neighbour = problem.with_load(problem.wrench_N * 1.02)
    start = twin.initial.initial_force(problem, twin.initial.default_start(problem))
    repeat = args.repeat
    rows = [
        ("newton, cold (fresh problem: squeeze, start, iterations)",
         lambda r: median_fresh(scenario.problem, twin.solve, r), repeat),
        ("newton, cold with the problem's construction",
         lambda r: median_time(lambda: twin.solve(scenario.problem()), r), repeat),
        ("newton, warm (from a neighbouring optimum)",
         lambda r: median_time(lambda: twin.solve(neighbour, init=optimum), r), repeat),
        ("  the C core's iterations alone (same start)",
         lambda r: median_time(lambda: native.newton(problem, problem.wrench[None],
                                                     start.x[None]), r), repeat),
    ]
    if not args.quick:
        rows += [
            ("safe-flow", lambda r: median_time(lambda: twin.solve(problem, method="safe-flow"), r),
             3),
            ("paper-flow (stops on leaving a cone)",
             lambda r: median_time(lambda: twin.solve(problem, method="paper-flow"), r), repeat),
        ]
    rows += [
        ("SDP: cvxpy + Clarabel (tests' reference)",
         lambda r: median_time(lambda: reference_solve(problem), r), 2 if args.quick else 5),
        ("SOCP: Clarabel directly, same objective",
         lambda r: median_time(lambda: socp_solve(problem), r), repeat),
    ]
    print(f"paper example (8 clamps), median of repeats; phi* = {optimum.objective:.6f} "
          f"(kN units), {optimum.iterations} iterations from the {optimum.init} start")
    print(f"{'':58s} {'time [ms]':>10s} {'/ SOCP':>8s}")
    times = {name: measure(r) for name, measure, r in rows}
    socp = times[rows[-1][0]]
    for name, _, _ in rows:
        print(f"{name:58s} {1e3 * times[name]:10.3f} {times[name] / socp:8.2f}")
    keys = ("newton cold [ms]", "newton cold with construction [ms]", "newton warm [ms]",
            "core iterations [ms]")
    found = {key: 1e3 * times[rows[k][0]] for k, key in enumerate(keys)}
    cold, built = times[rows[0][0]], times[rows[1][0]]
    found |= {"paper cold [ms]": 1e3 * cold, "paper cold / Clarabel": cold / socp,
              "paper cold built [ms]": 1e3 * built, "paper cold built / Clarabel": built / socp}
    found["sdp cvxpy [ms]"], found["socp clarabel [ms]"] = (1e3 * times[rows[-2][0]],
                                                           1e3 * socp)
    if not args.quick:
        found["safe-flow [ms]"], found["paper-flow [ms]"] = (1e3 * times[rows[4][0]],
                                                            1e3 * times[rows[5][0]])
    return found


def scaling_rows(args) -> dict[str, float]:
    sizes = [128, 256] if args.quick else [128, 256, 512, 1024, 2048]
    print("\nrings of 16 clamps, 0.1 m apart: one C Newton iteration and the cold solve "
          "(fresh problem, built off the clock)")
    print(f"{'N':>6s} {'iterations':>10s} {'1 iteration [ms]':>17s} {'cold [ms]':>10s} "
          f"{'cold / N [us]':>14s} {'KKT':>8s}")
    cold_times, steps = [], {}
    for count in sizes:
        repeat = max(7, min(args.repeat, 2000 // count))
        problem = ring_problem(count)
        result = twin.solve(problem)
        step = iteration_time(problem, result.start_x, result.iterations, repeat)
        cold = median_fresh(lambda c=count: ring_problem(c), twin.solve, repeat)
        cold_times.append(cold)
        steps[count] = step
        print(f"{count:6d} {result.iterations:10d} {1e3 * step:17.3f} {1e3 * cold:10.3f} "
              f"{1e6 * cold / count:14.2f} {result.kkt_residual:8.1e}")
    exponent = np.polyfit(np.log(sizes), np.log(cold_times), 1)[0]
    print(f"growth exponent of the cold solve in N over {sizes[0]}..{sizes[-1]}: {exponent:.2f} "
          "(1 = linear)")
    found = {f"exponent {sizes[0]}..{sizes[-1]}": exponent}
    for count, cold in zip(sizes, cold_times):
        found[f"cold N={count} [ms]"] = 1e3 * cold
        found[f"iteration N={count} [ms]"] = 1e3 * steps[count]
    if sizes[-1] == 2048:
        found["2048 cold [ms]"] = 1e3 * cold_times[-1]
    return found


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="a few cases, seconds (CI)")
    parser.add_argument("--repeat", type=int, default=None, help="repeats per timing")
    timings.add_save_argument(parser)
    args = parser.parse_args()
    if args.repeat is None:
        args.repeat = 10 if args.quick else 30
    found = paper_rows(args) | scaling_rows(args)
    print("\ngoals")
    for name, (goal, source) in GOALS.items():
        if name in found:
            verdict = "met" if found[name] <= goal else "NOT met"
            print(f"  {name:28s} {found[name]:9.3f}  goal <= {goal:.3g} ({source}): {verdict}")
    timings.save(args, "solve_speed", found)


if __name__ == "__main__":
    main()
