"""``twin record``: regenerate the committed Rerun recordings, or render their screenshots.

``twin record`` writes ``recordings/*.rrd`` from the shipped scenarios;
``twin record --screenshots docs/figures/`` renders each of them (as they are in ``--out``) in
the real viewer, headless, to ``docs/figures/rec_<name>.png``.
"""

from __future__ import annotations

import argparse

from . import EXIT_NOT_CONVERGED, EXIT_OK


def add_parser(subparsers) -> None:
    from ..record.shipped import SHIPPED

    p = subparsers.add_parser(
        "record", help="regenerate the Rerun recordings of the shipped scenarios (recordings/*.rrd)"
    )
    p.add_argument(
        "--out",
        default="recordings",
        metavar="DIR",
        help="folder of the .rrd files (default: recordings)",
    )
    p.add_argument(
        "--scenarios",
        default="scenarios",
        metavar="DIR",
        help="folder of the shipped scenario files (default: scenarios)",
    )
    p.add_argument(
        "--only",
        action="append",
        choices=[s.file for s in SHIPPED],
        metavar="FILE",
        help="only this recording (repeatable); one of: " + ", ".join(s.file for s in SHIPPED),
    )
    p.add_argument(
        "--screenshots",
        metavar="DIR",
        help="instead of regenerating, render the recordings in --out with the Rerun viewer "
        "(headless, 1600x900; needs Vulkan: mesa-vulkan-drivers without a GPU) to "
        "DIR/rec_<name>.png",
    )
    p.set_defaults(run=run)


def _render(args, items) -> int:
    from pathlib import Path

    from ..errors import ScenarioError
    from ..record.shipped import render

    missing = [i.file for i in items if not (Path(args.out) / i.file).is_file()]
    if missing:  # main prints it on stderr, exit 2
        raise ScenarioError("--out", f"no {', '.join(missing)} in {args.out} (run twin record)")
    for path in render(items, Path(args.out), Path(args.screenshots)):
        print(f"{path}: {path.stat().st_size / 1024:.0f} KiB")
    return EXIT_OK


def run(args: argparse.Namespace) -> int:
    from pathlib import Path

    from tqdm import tqdm

    from ..record.shipped import SHIPPED, regenerate

    items = [s for s in SHIPPED if not args.only or s.file in args.only]
    if args.screenshots:
        return _render(args, items)
    scenarios = Path(args.scenarios)
    if not scenarios.is_dir():
        from ..errors import ScenarioError

        raise ScenarioError("--scenarios", f"no folder {scenarios} (run from the project root)")
    converged = True
    with tqdm(items, unit="recording", desc="twin record") as bar:
        for item in bar:
            bar.set_postfix_str(item.file)
            path, outcomes = regenerate(item, scenarios, Path(args.out))
            solved = [o.result for o in outcomes if o.feasible]
            converged &= all(r.converged for r in solved)
            bar.write(
                f"{path}: {path.stat().st_size / 2**20:.2f} MiB, {len(outcomes)} load case(s), "
                f"{len(outcomes) - len(solved)} infeasible, "
                f"{sum(r.iterations for r in solved)} solver iterations"
            )
    return EXIT_OK if converged else EXIT_NOT_CONVERGED
