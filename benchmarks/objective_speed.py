"""Speed of the hardware-aware objectives (not a test): medians and ratios measured in one run.

For the paper's example (8 clamps): the compiled core's barrier drivers on fixed capacity rows
(``min_peak``, ``limited``) against the same cone programs in cvxpy + Clarabel (the tests'
reference, tests/objectives_reference.py, without its KKT refinement); the whole objectives
(``solve_objective``: one core call, twin/native/objectives.c, with the arm poses until the
capacity no longer moves) against one cvxpy solve of their last rows; the worst-direction
margin (one core call) and the whole disturbance margin (13 rays and the worst, each settled).
``paper-limited`` runs at a 10 bar supply (at the default 6 bar the paper load exceeds the
arms' capacity). Goal (issue 10): the whole min-pressure and paper-limited solves under 2 ms.

    python benchmarks/objective_speed.py [--repeat 30] [--quick]
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tests"))
sys.path.insert(0, str(ROOT / "benchmarks"))

import objectives_reference
from objectives_reference import reference_min_peak
from solve_speed import median_time

import twin
from twin import timings
from twin.arm import FixtureArms
from twin.arm.capacity import capacity_rows, pressure_rows
from twin.objectives import disturbance_margin, min_pressure_step, solve_objective
from twin.objectives.margin import worst_settled
from twin.objectives.solve import CAPACITY_RESERVE, PEAK_RTOL
from twin.pipeline import run
from twin.solvers import native


def _rows(rows):
    return native.Rows(rows.contact, rows.c, rows.d, rows.e)


def reference_limited(problem, rows, t: float = 0.0):
    """The tests' cone program for Eq. 14 within the rows, Clarabel alone (no refinement)."""
    import cvxpy as cp

    x = cp.Variable((problem.count, problem.size))
    cost, extra = objectives_reference._phi(problem, x)
    program = cp.Problem(cp.Minimize(cost), [
        objectives_reference._equilibrium(problem, x, problem.wrench),
        *objectives_reference._cones(problem, x), *objectives_reference._rows(rows, x, t),
        *extra])
    objectives_reference._solve(program)
    return float(program.value), np.asarray(x.value)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=30)
    parser.add_argument("--quick", action="store_true", help="a few repeats (seconds; CI)")
    timings.add_save_argument(parser)
    args = parser.parse_args()
    repeat, slow = (3, 1) if args.quick else (args.repeat, 5)
    paper = twin.load_scenario(ROOT / "scenarios" / "paper-15t.toml")
    rich = paper.updated({"arm.supply_pressure_Pa": 10e5})
    problem = paper.problem()
    arms, rich_arms = FixtureArms.from_scenario(paper), FixtureArms.from_scenario(rich)

    least = solve_objective(problem, "min-pressure", arms)
    limited = solve_objective(problem, "paper-limited", rich_arms)
    x0 = least.start_x
    peaks = pressure_rows(problem, least.capacity.cmap)
    cap = capacity_rows(problem, limited.capacity.cmap, 1.0 - CAPACITY_RESERVE)
    cap_rows = _rows(cap)

    def min_peak_reference():
        t, _ = reference_min_peak(problem, peaks)
        return reference_limited(problem, peaks, t * (1 + PEAK_RTOL))

    rows = [
        ("min-pressure step (core: min_peak + limited), fixed rows",
         lambda: min_pressure_step(problem, peaks, x0), repeat),
        ("  cvxpy + Clarabel: min t, then Eq. 14 within", min_peak_reference, slow),
        ("limited driver (core), fixed rows", lambda: native.limited(problem, cap_rows, least.x),
         repeat),
        ("  cvxpy + Clarabel: Eq. 14 within the rows", lambda: reference_limited(problem, cap),
         slow),
        ("solve_objective min-pressure (whole: poses, rounds)",
         lambda: solve_objective(problem, "min-pressure", arms), repeat),
        ("solve_objective paper-limited, 10 bar (whole)",
         lambda: solve_objective(problem, "paper-limited", rich_arms), repeat),
    ]
    results = {name: median_time(fn, n) for name, fn, n in rows}
    print(f"paper example (8 clamps), median of repeats; least supply "
          f"{least.capacity.min_supply_pressure_Pa / 1e5:.4f} bar; pose rounds: min-pressure "
          f"{least.message.split(' over ')[1].split(' pose')[0]}, paper-limited "
          f"{limited.message.split(' over ')[1].split(' pose')[0]}; Newton iterations: "
          f"{least.iterations}, {limited.iterations}")
    print(f"{'solve':58s} {'time [ms]':>10s} {'cvxpy / core':>13s}")
    pairs = {rows[0][0]: rows[1][0], rows[2][0]: rows[3][0], rows[4][0]: rows[1][0],
             rows[5][0]: rows[3][0]}
    for name, _, _ in rows:
        ratio = (f"{results[pairs[name]] / results[name]:13.1f}" if name in pairs else "")
        print(f"{name:58s} {1e3 * results[name]:10.3f} {ratio}")
    print("  (the whole solves' ratio: one cvxpy solve of their last rows over the whole solve)")
    outcome = run(rich, arms=rich_arms)
    weight = np.array([1, 1, 1, 1 / 0.7, 1 / 0.7, 1 / 0.7])
    worst_time = median_time(lambda: worst_settled(outcome, weight), max(1, repeat // 3))
    margin_time = median_time(lambda: disturbance_margin(outcome), max(1, repeat // 10))
    print(f"{'worst-direction margin, settled (one core call)':58s} {1e3 * worst_time:10.3f}")
    print(f"{'disturbance margin (13 rays + worst, with arm poses)':58s} "
          f"{1e3 * margin_time:10.3f}")
    drivers = all(results[rows[k][0]] < 2e-3 for k in (0, 2))
    whole = all(results[rows[k][0]] < 2e-3 for k in (4, 5))
    print(f"driver solves under 2 ms: {'yes' if drivers else 'no'}; whole objective solves "
          f"under 2 ms: {'yes' if whole else 'no'}")
    keys = ("min-pressure step [ms]", "cvxpy min-pressure [ms]", "limited driver [ms]",
            "cvxpy limited [ms]", "min-pressure [ms]", "paper-limited [ms]")
    figures = {key: 1e3 * results[rows[k][0]] for k, key in enumerate(keys)}
    figures["worst direction [ms]"], figures["disturbance margin [ms]"] = (1e3 * worst_time,
                                                                           1e3 * margin_time)
    timings.save(args, "objective_speed", figures)


if __name__ == "__main__":
    main()
