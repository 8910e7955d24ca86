"""The hold setpoints on the command line: ``twin solve --objective hold``, the setpoints for
``twin hold --from-solve --objective hold``, ``twin hold --monte-carlo N`` (any objective).

Not a verb of its own: :mod:`.solve`, :mod:`.hold` and :mod:`.roll` call in here.
"""

from __future__ import annotations

import argparse

from . import EXIT_INFEASIBLE, EXIT_OK


def add_monte_carlo_arguments(p) -> None:
    """``--monte-carlo N [--workers W | --scheduler ADDR] [--seed S] [--table OUT.parquet]``."""
    p.add_argument("--monte-carlo", type=int, metavar="N", default=None,
                   help="holding probability over N samples of the [hold] uncertainties")
    where = p.add_mutually_exclusive_group()
    where.add_argument("--workers", type=int, default=1, metavar="W",
                       help="with --monte-carlo: processes (default 1)")
    where.add_argument("--scheduler", metavar="ADDR", default=None,
                       help="with --monte-carlo: a Dask scheduler address, or 'local'")
    p.add_argument("--seed", type=int, default=0, help="with --monte-carlo: the seed (default 0)")
    p.add_argument("--table", metavar="OUT.parquet", default=None,
                   help="with --monte-carlo: the failed samples and the worst, as Parquet")
    p.add_argument("--beside", metavar="KIND", default=None,
                   choices=("paper", "paper-limited", "min-pressure"),
                   help="with --monte-carlo: also the optimizer's pressures of objective KIND "
                        "on the same samples")


def check_monte_carlo_arguments(args) -> None:
    from ..errors import ScenarioError

    n = getattr(args, "monte_carlo", None)
    if n is None:
        for flag, default in (("workers", 1), ("scheduler", None), ("table", None),
                              ("beside", None)):
            if getattr(args, flag, default) != default:
                raise ScenarioError(f"--{flag}", "applies to --monte-carlo only")
        return
    if n < 1:
        raise ScenarioError("--monte-carlo", f"needs at least one sample (got {n})")
    if args.workers < 1:
        raise ScenarioError("--workers", f"must be at least 1 (got {args.workers})")


def setpoints(scenario, schedule: bool = False, progress: bool = False):
    """The hold setpoints (:func:`twin.setpoints.solve_setpoints`)."""
    from ..setpoints import solve_setpoints

    return solve_setpoints(scenario, schedule=schedule)


def run_solve(args: argparse.Namespace, scenario) -> int:
    """``twin solve S --objective hold [--schedule] [--json] [--rrd]``: exit 0 held, 3 not."""
    from ..bounded.bounds import refuse_bounds
    from ..io import write_json

    refuse_bounds(scenario, "objective hold (the pressure setpoints)")
    result = setpoints(scenario, schedule=args.schedule)
    for line in result.lines():
        print(line)
    if args.json:
        write_json(args.json, result.to_dict())
    if args.rrd:
        from ..record.setpoints import record_setpoints

        print(f"recording: {record_setpoints(args.rrd, result)}")
    return EXIT_OK if result.feasible else EXIT_INFEASIBLE


def run_monte_carlo(args, scenario, pressures_Pa, label: str) -> list:
    """The Monte Carlo of the pressures (and ``--beside``'s on the same samples): prints, writes
    the table, returns the runs (:class:`~twin.setpoints.montecarlo.MonteCarloResult`; the
    first is the pressures')."""
    from ..setpoints.montecarlo import monte_carlo

    runs = [(label, pressures_Pa)]
    if args.beside:
        from ..pipeline import run as run_pipeline

        outcome = run_pipeline(scenario, objective=args.beside)
        if outcome.feasible:
            runs.append((f"{args.beside} optimizer", outcome.statics.pressure_Pa))
        else:
            print(f"{scenario.name}: the {args.beside} optimizer finds no pressures to compare")
    out = []
    for name, p in runs:
        result = monte_carlo(scenario, p, args.monte_carlo, seed=args.seed, workers=args.workers,
                             scheduler=args.scheduler, progress=True, label=name)
        for line in result.lines():
            print(line)
        if args.table and name == label:
            print(f"failed samples: {result.write_failed(args.table)}")
        out.append(result)
    return out


def monte_carlo_json(run) -> dict:
    """The ``monte_carlo`` object of a run, with which pressures it sampled."""
    d = run.to_dict()
    d["pressures"] = run.label
    return d
