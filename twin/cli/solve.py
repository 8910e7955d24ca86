"""``twin solve SCENARIO.toml``: optimal clamp forces and arm pressures (table, JSON, recording)."""

from __future__ import annotations

import argparse

from . import EXIT_INFEASIBLE, EXIT_NOT_CONVERGED, EXIT_OK

METHOD_NAMES = ("newton", "safe-flow", "paper-flow")
START_NAMES = ("closure", "cone", "penalty", "lagrange", "sqp", "ga")
OBJECTIVE_NAMES = ("paper", "paper-limited", "min-pressure", "hold")


def add_parser(subparsers) -> None:
    p = subparsers.add_parser("solve", help="optimal clamp forces and arm pressures for a scenario")
    p.add_argument("scenario", help="scenario TOML file")
    p.add_argument("--method", choices=METHOD_NAMES, default="newton",
                   help="newton: exact, the C core; safe-flow: the paper's flow (Eq. 15) with a "
                   "safe step (thousands of iterations); paper-flow: Eqs. 15 to 17 as printed "
                   "(stops when a step leaves a cone)")
    p.add_argument("--init", choices=START_NAMES, default=None,
                   help="initial-value algorithm (default: closure with force closure, else cone)")
    p.add_argument("--objective", choices=OBJECTIVE_NAMES, default=None,
                   help="what to minimise (default: the scenario's [objective] kind, else paper);"
                        " hold: the pressures that hold in every [hold] case (twin.setpoints)")
    p.add_argument("--schedule", action="store_true",
                   help="with --objective hold: also a pressure schedule over the roll angle")
    p.add_argument("--margin", action="store_true",
                   help="also compute the disturbance margin at the supply pressure")
    p.add_argument("--json", metavar="OUT.json", help="also write the result as JSON")
    p.add_argument("--rrd", metavar="PATH.rrd",
                   help="also write a Rerun recording (3D fixture, iteration plots, log)")
    p.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    from .. import load_scenario
    from ..io import write_json
    from ..pipeline import run as run_pipeline
    from ..report import outcome_dict, outcome_lines

    scenario = load_scenario(args.scenario)
    if args.objective == "hold":  # setpoints against the forward twin (twin/cli/hold_setpoints)
        from .hold_setpoints import run_solve

        return run_solve(args, scenario)
    if args.schedule:
        from ..errors import ScenarioError

        raise ScenarioError("--schedule", "applies to --objective hold only")
    outcome = run_pipeline(scenario, method=args.method, init=args.init,
                           objective=args.objective, capacity=True, margin=args.margin)
    for line in outcome_lines(outcome):
        print(line)
    if args.json:
        write_json(args.json, outcome_dict(outcome))
    if args.rrd:
        from ..record import record_solve

        print(f"recording: {record_solve(args.rrd, outcome)}")
    if not outcome.feasible:
        return EXIT_INFEASIBLE
    return EXIT_OK if outcome.result.converged else EXIT_NOT_CONVERGED
