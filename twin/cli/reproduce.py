"""``twin reproduce``: the paper's study and the checks of its numbers, as a document and PNGs."""

from __future__ import annotations

import argparse

from . import EXIT_NOT_CONVERGED, EXIT_OK


def add_parser(subparsers) -> None:
    p = subparsers.add_parser(
        "reproduce",
        help="rerun the paper's study, check its numbers, write paper-reproduction.md",
        description=(
            "Runs the four initial-value algorithms of Section 4 (and the cone start), then "
            "paper-flow, safe-flow and newton from each; checks the paper's Tables 1 to 3; "
            "writes the Markdown document and the PNG figures (to out/reproduce unless told "
            "--out docs/)."
        ),
    )
    p.add_argument(
        "scenario",
        nargs="?",
        default="scenarios/paper-15t.toml",
        help="Section 4 scenario (default: scenarios/paper-15t.toml)",
    )
    p.add_argument(
        "--experiment",
        default="scenarios/experiment-2t.toml",
        help="Section 5 scenario (default: scenarios/experiment-2t.toml)",
    )
    p.add_argument("--no-experiment", action="store_true", help="skip the 2 t experiment")
    p.add_argument("--out", default="out/reproduce", metavar="DIR",
                   help="folder of paper-reproduction.md and figures/*.png; `--out docs/` "
                   "rewrites the committed ones (as `twin docs` does)")
    p.add_argument("--figures-dir", metavar="DIR",
                   help="folder of the PNG figures (default: <out>/figures)")
    p.add_argument("--no-progress", action="store_true", help="no progress bar")
    p.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    from pathlib import Path

    from .. import load_scenario
    from ..paper.reproduce import reproduce

    scenario = load_scenario(args.scenario)
    experiment = None if args.no_experiment else load_scenario(args.experiment)
    command = "twin reproduce" + (
        "" if args.scenario == "scenarios/paper-15t.toml" else f" {args.scenario}"
    )
    result = reproduce(
        scenario,
        experiment,
        out=args.out,
        figures_dir=args.figures_dir,
        progress=not args.no_progress,
        command=command,
    )
    example = result.example
    unit = example.problem.force_unit
    print(f"{scenario.name}: phi* = {example.phi_star:.6f} {unit} (evaluated in {unit})")
    for (start, method), run_ in example.runs.items():
        r = run_.result
        print(
            f"  {start:>8} {method:<10} {r.status:<10} {r.iterations:>6} iterations  "
            f"phi = {r.objective:.6f} {unit}  {1e3 * r.wall_time_s:8.1f} ms"
        )
    if result.experiment is not None:
        h = result.experiment.holding
        print(
            f"{result.experiment.scenario.name}: share of the load held at mu = "
            f"{result.experiment.optimum.problem.mu:g}: "
            + ", ".join(f"{label} {100 * c.factor:.1f} %" for label, c in h.items())
        )
    print(f"wrote {result.document} and {len(result.figures)} figures in "
          f"{args.figures_dir or Path(args.out) / 'figures'}")
    converged = all(r.result.converged for (s, m), r in example.runs.items() if m != "paper-flow")
    return EXIT_OK if converged else EXIT_NOT_CONVERGED
