"""Speed of the full chain (optimizer + all arms) per load case, and of the batch paths.

    python benchmarks/chain_speed.py [--cases 2000] [--serial 40] [--quick]

Load cases: the paper example's wrench w scaled per component by 1 + 0.1 N(0, 1)
(seeded). Measured in one run, so the ratios compare like with like on this
(noisy, shared) machine:

- serial chain: ``twin.solve`` (Newton from the fixture's squeeze) + ``arms.statics``
  (Pinocchio) per case, and each stage's share;
- batched arms: ``arms.statics_batch`` (numpy) on the same forces, cases per
  second and the speed-up over the per-case arm statics; one case (B = 1)
  through the same path;
- batched chain: ``newton_batch`` from ``closure_start`` + ``statics_batch``,
  cases per second, and its ratio to the serial chain.

``--quick`` (100 cases, 10 serial) runs in seconds, for CI.
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

import numpy as np
from tqdm import tqdm

import twin
from twin import timings
from twin.arm import FixtureArms
from twin.initial.cone import closure_start
from twin.solvers.newton import newton_batch

SCENARIO = Path(__file__).resolve().parents[1] / "scenarios" / "paper-15t.toml"


def _best(fn, repeats: int = 3) -> float:
    """The fastest of ``repeats`` calls of fn() [s] (no warm-up call)."""
    return float(timings.times_ms(fn, repeats, warm_up=False).min()) / 1e3


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--cases", type=int, default=2000, help="batch size B (default 2000)")
    parser.add_argument("--serial", type=int, default=40, help="cases run one by one (default 40)")
    parser.add_argument("--quick", action="store_true", help="100 cases, 10 serial (for CI)")
    timings.add_save_argument(parser)
    args = parser.parse_args()
    if args.quick:
        args.cases, args.serial = 100, 10

    scenario = twin.load_scenario(SCENARIO)
    arms = FixtureArms.from_scenario(scenario)
    problem = scenario.problem()
    rng = np.random.default_rng(0)
    wrenches_N = scenario.wrench_N * (1 + 0.1 * rng.standard_normal((args.cases, 6)))

    # serial chain, stage by stage
    solve_s, arms_s, forces = [], [], []
    for w in tqdm(wrenches_N[: args.serial], desc="serial chain", unit="case"):
        start = time.perf_counter()
        result = twin.solve(problem.with_load(w))
        mid = time.perf_counter()
        arms.statics(result.forces_N)
        end = time.perf_counter()
        solve_s.append(mid - start)
        arms_s.append(end - mid)
        forces.append(result.forces_N)
    solve_ms, arms_ms = 1e3 * np.median(solve_s), 1e3 * np.median(arms_s)
    chain_ms = solve_ms + arms_ms

    # batched arms on the same serial forces, tiled to B cases
    batch_forces = np.resize(np.array(forces), (args.cases, arms.count, 3))
    arms_batch_s = _best(lambda: arms.statics_batch(batch_forces))
    arms_rate = args.cases / arms_batch_s

    # one case through the vectorised path (what an FMU step or a recorder would call)
    one = batch_forces[:1]
    single_ms = 1e3 * _best(lambda: [arms.statics_batch(one) for _ in range(50)]) / 50

    # batched chain: Newton on all loads at once from closure starts, then the arms
    squeeze = problem.squeeze
    W = wrenches_N / problem.scale

    def chain_batch():
        X0 = closure_start(problem, W, squeeze)
        X, _, kkt, _, _ = newton_batch(problem, W, X0)
        out = arms.statics_batch(problem.to_object_frame(X))
        return kkt, out

    opt_batch_s = _best(lambda: newton_batch(problem, W, closure_start(problem, W, squeeze)), 2)
    chain_batch_s = _best(chain_batch, repeats=2)
    kkt, _ = chain_batch()
    chain_rate = args.cases / chain_batch_s

    print(
        f"paper-15t, {arms.count} clamps; serial: median of {args.serial} cases; "
        f"batch: B = {args.cases} cases"
    )
    print(
        f"serial chain per load case: {chain_ms:.3f} ms "
        f"(optimizer {solve_ms:.3f} ms = {100 * solve_ms / chain_ms:.0f} %, "
        f"arms {arms_ms:.3f} ms = {100 * arms_ms / chain_ms:.0f} %)"
    )
    print(f"serial chain: {1e3 / chain_ms:.0f} cases/s")
    print(
        f"batched arms (numpy): {arms_rate:.0f} cases/s = {1e3 * arms_batch_s / args.cases:.4f} ms "
        f"per case, {arms_ms / (1e3 * arms_batch_s / args.cases):.0f} x the per-case arms"
    )
    print(
        f"one case through statics_batch (B = 1): {single_ms:.3f} ms, "
        f"{arms_ms / single_ms:.1f} x faster than the per-case Pinocchio statics"
    )
    print(
        f"batched chain (newton_batch + statics_batch): {chain_rate:.0f} cases/s "
        f"(optimizer {100 * opt_batch_s / chain_batch_s:.0f} % of it), "
        f"{chain_rate * chain_ms / 1e3:.0f} x the serial chain; "
        f"converged {int((kkt < 1e-9).sum())} of {args.cases}"
    )
    timings.save(args, "chain_speed", {
        "serial chain [ms]": chain_ms, "serial arms share [%]": 100 * arms_ms / chain_ms,
        "serial [cases/s]": 1e3 / chain_ms, "batched chain [cases/s]": chain_rate,
        "batched x serial": chain_rate * chain_ms / 1e3})


if __name__ == "__main__":
    main()
