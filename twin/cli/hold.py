"""``twin hold SCENARIO.toml``: is the part held at the pressures that are set?

``--pressures-bar P1,P2,...`` gives one gauge pressure per clamp; ``--from-solve`` takes the
optimizer's own (``--objective KIND``) and compares the actual forces with its targets.
Exit codes: 0 held (the verdict ``held``: an equilibrium within ``[forward]
position_tolerance_m``, every joint within travel, the load inside its admissible interval
with ``verdict_margin`` to spare), 3 any other verdict (``moved``, ``end_stop``,
``indeterminate``, ``not_held``; or no optimizer pressures to check), 2 bad input.
"""

from __future__ import annotations

import argparse

from . import EXIT_INFEASIBLE, EXIT_OK

OBJECTIVE_NAMES = ("paper", "paper-limited", "min-pressure")


def add_parser(subparsers) -> None:
    p = subparsers.add_parser(
        "hold", help="is the part held at the set pressures (forward twin)",
        description="The forward twin at the set pressures: the actual forces, stick or slip, "
        "the part's displacement, the arms' travel, the admissible interval [lambda_min, "
        "lambda_max] and the verdict (held, moved, end_stop, indeterminate, not_held). Exit 0 "
        "held, 3 otherwise, 2 bad input.")
    p.add_argument("scenario", help="scenario TOML file (its [forward] table sets "
                   "position_tolerance_m, default 0.002 m, and verdict_margin, default 0.02)")
    source = p.add_mutually_exclusive_group(required=True)
    source.add_argument("--pressures-bar", metavar="P1,P2,...",
                        help="gauge pressure of each clamp [bar], comma-separated, one per "
                        "clamp (no default: this or --from-solve)")
    source.add_argument("--from-solve", action="store_true",
                        help="the optimizer's pressures (twin solve), compared with its targets "
                        "(default: off)")
    p.add_argument("--objective", choices=OBJECTIVE_NAMES, default=None,
                   help="with --from-solve: the optimizer's objective (default: the "
                   "scenario's [objective] kind)")
    p.add_argument("--json", metavar="OUT.json",
                   help="write the result as JSON (verdict, lambda_min, lambda_max, "
                   "joints_at_stop, ...; default: none)")
    p.add_argument("--rrd", metavar="PATH.rrd",
                   help="also write a Rerun recording (default: none)")
    p.set_defaults(run=run)


def parse_pressures_bar(text: str, count: int):
    """``"1.5,2,2.5"`` -> pressures [Pa], one per clamp; ScenarioError naming --pressures-bar
    (plain ASCII decimals only: ``1_0``, ``２.６``, ``inf`` are refused)."""
    import numpy as np

    from ..errors import ScenarioError
    from ..validation import parse_numbers

    bar = np.array(parse_numbers(text, "--pressures-bar", count))
    for i, value in enumerate(bar):
        if value < 0:
            raise ScenarioError("--pressures-bar", f"value {i + 1}: must be >= 0 bar (gauge), "
                                f"got {value:g}")
    return 1e5 * bar


def _from_solve(scenario, objective):
    from ..pipeline import run as run_pipeline

    return run_pipeline(scenario, objective=objective)


def run(args: argparse.Namespace) -> int:
    from .. import load_scenario
    from ..errors import ScenarioError
    from ..forward import hold
    from ..forward.report import hold_lines, hold_table
    from ..io import write_json

    scenario = load_scenario(args.scenario)
    if args.objective and not args.from_solve:
        raise ScenarioError("--objective", "applies to --from-solve only")
    targets = chambers = None
    if args.from_solve:
        outcome = _from_solve(scenario, args.objective)
        if not outcome.feasible:
            print(f"{scenario.name}: the optimizer cannot hold the load, so there are no "
                  f"pressures to check: {outcome.infeasible}")
            return EXIT_INFEASIBLE
        pressures = outcome.statics.pressure_Pa
        chambers, targets = outcome.statics.chamber, outcome.result.forces_N
        print(f"{scenario.name}: the optimizer's pressures ({outcome.objective_kind} objective)")
    else:
        pressures = parse_pressures_bar(args.pressures_bar, scenario.count)
    result = hold(scenario, pressures, chambers=chambers, targets_N=targets)
    print(hold_table(result))
    for line in hold_lines(result):
        print(line)
    if args.json:
        write_json(args.json, result.to_dict())
    if args.rrd:
        from ..record.hold import record_hold

        print(f"recording: {record_hold(args.rrd, result)}")
    return EXIT_OK if result.verdict == "held" else EXIT_INFEASIBLE
