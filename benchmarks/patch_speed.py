"""Speed of the pad and the part in the optimizer (issue 23), as ratios against the point-model
solve of the same scenario in the same run.

    python benchmarks/patch_speed.py [--repeats 30] [--quick] [--save]

- the paper example (paper-15t) solved with ``contact_model = "patch"``: the rounds of solve
  and look-up of e(f_n) until e settles (:func:`twin.bounded.solve_case`), the PatchTable
  already built (it is built once per pad type and process; its first build is timed apart).
  Aim: <= 5 ms. Baseline: the same call with ``contact_model = "point"``;
- the bounded ``paper`` solve on experiment-2t with a 4 mm wall and a deflection bound that
  binds (Newton, then the cone program with the bounds), against the same wall unbounded;
- ``twin window`` on experiment-2t (one load case, eight cone programs and their pose rounds).

Timings are medians on a shared machine: read the ratios. ``--quick`` (CI): 3 repeats.
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

import numpy as np

from twin import timings
from twin.bounded import solve_case
from twin.bounded.case import _TABLES
from twin.scenario import load_scenario

SCENARIOS = Path(__file__).resolve().parents[1] / "scenarios"
PATCH_AIM_MS = 5.0




def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=30)
    parser.add_argument("--quick", action="store_true", help="3 repeats (CI)")
    timings.add_save_argument(parser)
    args = parser.parse_args()
    repeats = 3 if args.quick else args.repeats

    paper = load_scenario(SCENARIOS / "paper-15t.toml")
    patch = paper.updated({"fixture.contact_model": "patch"})
    point = timings.times_ms(lambda: solve_case(paper), repeats)
    _TABLES.clear()
    start = time.perf_counter()
    _, _, report = solve_case(patch)
    cold = 1e3 * (time.perf_counter() - start)
    warm = timings.times_ms(lambda: solve_case(patch), repeats)
    rounds = report.patch_rounds
    base = float(np.median(point))
    print(f"paper-15t, {repeats} repeats (medians)")
    print(f"  point model (baseline): {base:.3f} ms")
    print(f"  patch model, {rounds} rounds: {np.median(warm):.3f} ms "
          f"({np.median(warm) / base:.1f} x the point model; "
          f"{'meets' if np.median(warm) <= PATCH_AIM_MS else 'misses'} the {PATCH_AIM_MS:g} ms "
          f"aim); first call with the PatchTable's build {cold:.1f} ms")

    thin = load_scenario(SCENARIOS / "experiment-2t.toml").updated(
        {"part.wall_thickness_m": 0.004})
    _, _, free_report = solve_case(thin)  # the influence matrices computed and cached
    bound = thin.updated(
        {"part.max_radial_deflection_m": 0.8 * free_report.max_radial_deflection_m})
    unbounded = timings.times_ms(lambda: solve_case(thin), repeats)
    bounded = timings.times_ms(lambda: solve_case(bound), repeats)
    print("experiment-2t, 4 mm aluminium wall (the influence matrices cached)")
    print(f"  paper, no bound binds: {np.median(unbounded):.3f} ms")
    print(f"  paper, the deflection bound binds (Newton, then Clarabel): "
          f"{np.median(bounded):.3f} ms ({np.median(bounded) / np.median(unbounded):.1f} x)")

    from twin.arm import FixtureArms
    from twin.window import pressure_window

    experiment = load_scenario(SCENARIOS / "experiment-2t.toml")
    arms = FixtureArms.from_scenario(experiment)
    window = timings.times_ms(lambda: pressure_window(experiment, arms), max(1, repeats // 3))
    print(f"  twin window, experiment-2t (8 clamps, 1 case): {np.median(window):.1f} ms "
          f"({np.median(window) / base:.0f} x the point solve)")
    timings.save(args, "patch_speed", {
        "point solve [ms]": base, "patch solve [ms]": float(np.median(warm)),
        "patch / point": float(np.median(warm) / base), "patch rounds": float(rounds),
        "patch first call [ms]": cold, "bounded paper [ms]": float(np.median(bounded)),
        "bounded / unbounded": float(np.median(bounded) / np.median(unbounded)),
        "window [ms]": float(np.median(window))})


if __name__ == "__main__":
    main()
