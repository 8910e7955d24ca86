"""Load cases per second of a 10,000-case rolling study: serial vs batched vs process pool vs Dask.

    python benchmarks/study_speed.py [--cases 10000] [--serial-cases 10000] [--workers 2] [--quick]

The study: the 2 t part of scenarios/experiment-2t.toml rolled through 0..360 deg
about X0 (gravity turning in the object frame), one load case per angle.

* serial: the baseline a user would write, per case a cold ``twin.solve`` (the fixture's own
  start) and ``FixtureArms.statics`` (Pinocchio), results collected in a list;
* batched: ``twin.study.run_study`` in this process (closure starts, ``newton_batch``,
  ``statics_batch``, results store on disk, Parquet + CSV);
* processes: the same over a process pool (``--workers``);
* dask: the same on a ``distributed.LocalCluster`` of ``--workers`` processes (started
  before the clock; its start-up time is printed apart).

twin.arm is imported before the clock starts, in this process and in every worker
(``twin.study.warmup``). ``--quick`` runs 200 cases (seconds, for CI). Every rate is
measured in this run, so the ratios compare like with like on this machine
(2 cores, shared: expect noise of 10 to 30 %). Stage shares: optimizer, arms, table
building, I/O (store and final table), case generation; for the parallel runs the
stages are summed over workers, so their shares are of worker time.
"""

from __future__ import annotations

import argparse
import tempfile
import time
from pathlib import Path

import numpy as np

import twin
from twin import timings
from twin.arm import FixtureArms
from twin.pipeline import rolling_loads
from twin.study import run_study, study_from_dict
from twin.study.warmup import warm

ROOT = Path(__file__).resolve().parents[1]


def rolling_study(cases: int):
    return study_from_dict(
        {
            "study": {"name": "rolling-bench", "type": "rolling", "scenario": "experiment-2t.toml"},
            "variables": [
                {"field": "roll_deg", "grid": {"start": 0.0, "stop": 360.0, "num": cases}}
            ],
            "run": {"chunk_size": 1000},
        },
        ROOT / "scenarios",
    )


def serial_baseline(study, cases: int) -> dict:
    """Per case: twin.solve (cold) + arms.statics; seconds per stage."""
    scenario = study.base
    problem = scenario.problem()
    arms = FixtureArms.from_scenario(scenario)
    loads = rolling_loads(scenario, np.linspace(0.0, 360.0, cases))
    seconds = {"optimizer": 0.0, "arms": 0.0}
    rows = []
    t0 = time.perf_counter()
    for w, g in loads:
        t = time.perf_counter()
        result = twin.solve(problem.with_load(w))
        seconds["optimizer"] += time.perf_counter() - t
        t = time.perf_counter()
        pressure = arms.statics(result.forces_N, g).pressure_Pa
        seconds["arms"] += time.perf_counter() - t
        rows.append((result.normal_forces_N, pressure))
    seconds["wall"] = time.perf_counter() - t0
    return seconds


def shares(seconds: dict) -> str:
    stages = ("optimizer", "arms", "table", "io", "cases")
    total = sum(seconds.get(k, 0.0) for k in stages) or 1.0
    return ", ".join(
        f"{k} {100 * seconds.get(k, 0.0) / total:.0f} %" for k in stages if k in seconds
    )


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--cases", type=int, default=10_000)
    parser.add_argument(
        "--serial-cases",
        type=int,
        default=None,
        help="cases for the serial baseline (default: all; its rate is per case either way)",
    )
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--quick", action="store_true", help="200 cases, for CI (seconds)")
    timings.add_save_argument(parser)
    args = parser.parse_args()
    if args.quick:
        args.cases = args.serial_cases = 200
    study = rolling_study(args.cases)
    warm()  # import twin.arm before any clock starts
    print(f"rolling study: {args.cases} load cases on one fixture (8 clamps), with the arms")
    rows = []

    n_serial = args.serial_cases or args.cases
    s = serial_baseline(study, n_serial)
    serial_rate = n_serial / s["wall"]
    rows.append(
        (
            "serial (twin.solve + arms.statics per case)",
            n_serial,
            s["wall"],
            serial_rate,
            n_serial / (s["optimizer"] + s["arms"]),
            shares(s),
        )
    )

    def timed(label, **kwargs):
        with tempfile.TemporaryDirectory() as tmp:
            run = run_study(study, Path(tmp) / "out", **kwargs)
        sec = run.stage_seconds
        compute = sec.get("optimizer", 0.0) + sec.get("arms", 0.0)
        rows.append(
            (
                label,
                run.computed_cases,
                sec["wall"],
                run.cases_per_second,
                run.computed_cases / compute,
                shares(sec),
            )
        )
        return run

    batched = timed("batched (run_study, 1 process)")
    timed(f"process pool ({args.workers} workers)", workers=args.workers)
    from distributed import LocalCluster

    t = time.perf_counter()
    with LocalCluster(
        n_workers=args.workers, threads_per_worker=1, processes=True, dashboard_address=None
    ) as cluster:
        startup = time.perf_counter() - t
        timed(f"dask LocalCluster ({args.workers} workers)", scheduler=cluster.scheduler_address)
    print(f"(dask LocalCluster start-up, not counted: {startup:.2f} s)")

    print(
        f"\n{'run':48s} {'cases':>6s} {'wall [s]':>9s} {'cases/s':>9s} {'x serial':>9s} "
        f"{'opt+arms cases/s':>17s}  stage shares"
    )
    for label, n, wall, rate, compute_rate, share in rows:
        print(
            f"{label:48s} {n:6d} {wall:9.2f} {rate:9.0f} {rate / serial_rate:9.1f} "
            f"{compute_rate:17.0f}  {share}"
        )
    b = batched.stage_seconds
    per_case_us = 1e6 * (b["optimizer"] + b.get("arms", 0.0)) / batched.computed_cases
    print(
        f"\nbatched optimizer + arms: {per_case_us:.0f} us per case "
        f"({batched.computed_cases / (b['optimizer'] + b.get('arms', 0.0)):.0f} cases/s; "
        "aim >= 1000 cases/s)"
    )
    keys = ("serial", "batched", "processes", "dask")
    figures = {f"{key} [cases/s]": rate for key, (_, _, _, rate, _, _) in zip(keys, rows)}
    figures |= {f"{key} wall [s]": wall for key, (_, _, wall, _, _, _) in zip(keys, rows)}
    figures["batched optimizer+arms [cases/s]"] = rows[1][4]
    timings.save(args, "study_speed", figures)


if __name__ == "__main__":
    main()
