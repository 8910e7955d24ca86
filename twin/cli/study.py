"""``twin study STUDY.toml``: run a what-if study; table (Parquet, CSV), summary, figure.

Resumable: rerunning with the same ``--out`` computes only the cases not yet
stored. ``--workers N`` runs N processes; ``--scheduler ADDRESS`` runs on a Dask
distributed scheduler (``local`` starts a LocalCluster of ``--workers`` workers).
Exit codes: 0 done (infeasible cases are results, not errors), 2 bad input.
"""

from __future__ import annotations

import argparse
from pathlib import Path

from . import EXIT_OK


def add_parser(subparsers) -> None:
    p = subparsers.add_parser(
        "study", help="run a what-if study (parameter sweep) from a study TOML"
    )
    p.add_argument(
        "study", metavar="STUDY.toml", help="study file (see studies/ and docs/studies.md)"
    )
    p.add_argument("--out", metavar="DIR", help="results directory (default: results/<study name>)")
    p.add_argument(
        "--workers",
        type=int,
        default=1,
        metavar="N",
        help="worker processes (default 1: serial in this process)",
    )
    p.add_argument(
        "--scheduler",
        metavar="ADDRESS",
        help="Dask scheduler address (tcp://host:8786), or 'local' for a LocalCluster",
    )
    p.add_argument(
        "--chunk-size", type=int, metavar="CASES", help="cases per task (default: the study's)"
    )
    p.add_argument("--restart", action="store_true", help="discard stored results and start over")
    p.add_argument(
        "--figure", metavar="PNG", help="also write the figure here (e.g. docs/figures/...)"
    )
    p.add_argument("--no-progress", action="store_true", help="no progress bar")
    p.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    from ..errors import ScenarioError
    from ..io import Output, check_output
    from ..study import load_study, run_study
    from ..study.report import finish, inside, summary_lines

    if args.workers < 1:
        raise ScenarioError("--workers", f"must be at least 1 (got {args.workers})")
    if args.chunk_size is not None and args.chunk_size < 1:
        raise ScenarioError("--chunk-size", f"must be at least 1 (got {args.chunk_size})")
    study = load_study(args.study)
    out = Path(args.out) if args.out else inside(Path("results"), study.name)
    if not args.out:
        check_output(Output("--out", str(out), "folder"))  # the default: results/<name>
    result = run_study(
        study,
        out,
        workers=args.workers,
        scheduler=args.scheduler,
        chunk_size=args.chunk_size,
        restart=args.restart,
        progress=not args.no_progress,
    )
    summary = finish(result, args.figure)
    for line in summary_lines(result, summary):
        print(line)
    print(
        f"table: {out / 'results.parquet'} and {out / 'results.csv'} "
        f"({len(result.table.columns)} columns)"
    )
    return EXIT_OK
