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

OBJECTIVE_NAMES = ("paper", "paper-limited", "min-pressure", "hold")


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
                   "scenario's [objective] kind); hold: the hold setpoints (twin.setpoints)")
    p.add_argument("--json", metavar="OUT.json",
                   help="write the result as JSON (verdict, lambda_min, lambda_max, "
                   "joints_at_stop, ...; default: none)")
    p.add_argument("--rrd", metavar="PATH.rrd",
                   help="also write a Rerun recording (default: none)")
    from .hold_setpoints import add_monte_carlo_arguments

    add_monte_carlo_arguments(p)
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
    from .hold_setpoints import check_monte_carlo_arguments

    check_monte_carlo_arguments(args)
    targets = chambers = held = None
    label = "the set pressures"
    if args.from_solve and args.objective == "hold":  # the hold setpoints (twin.setpoints)
        from .hold_setpoints import setpoints

        held = setpoints(scenario)
        if held.pressures_Pa is None:
            print(f"{scenario.name}: no hold setpoints: {held.message}")
            return EXIT_INFEASIBLE
        pressures, label = held.pressures_Pa, "hold setpoints"
        print(f"{scenario.name}: the hold setpoints ({held.message})")
        from ..setpoints import with_tolerance  # checked at the tolerance they are for

        scenario = with_tolerance(scenario, held.position_tolerance_m)
    elif args.from_solve:
        outcome = _from_solve(scenario, args.objective)
        if not outcome.feasible:
            print(f"{scenario.name}: the optimizer cannot hold the load, so there are no "
                  f"pressures to check: {outcome.infeasible}")
            return EXIT_INFEASIBLE
        pressures = outcome.statics.pressure_Pa
        chambers, targets = outcome.statics.chamber, outcome.result.forces_N
        label = f"{outcome.objective_kind} optimizer"
        print(f"{scenario.name}: the optimizer's pressures ({outcome.objective_kind} objective)")
    else:
        pressures = parse_pressures_bar(args.pressures_bar, scenario.count)
    result = hold(scenario, pressures, chambers=chambers, targets_N=targets)
    print(hold_table(result))
    for line in hold_lines(result):
        print(line)
    data = result.to_dict()
    if held is not None:  # the setpoint solve's own fields (objective_kind "hold", cases, ...)
        data["setpoints"] = held.to_dict()
    runs = []
    if args.monte_carlo:
        from .hold_setpoints import monte_carlo_json, run_monte_carlo

        runs = run_monte_carlo(args, scenario, pressures, label)
        data["monte_carlo"] = monte_carlo_json(runs[0])
        if len(runs) > 1:
            data["monte_carlo_beside"] = [monte_carlo_json(r) for r in runs[1:]]
    if args.json:
        write_json(args.json, data)
    if args.rrd and held is not None:  # the setpoint solve's recording, with the Monte Carlo
        from ..record.setpoints import record_setpoints

        print(f"recording: {record_setpoints(args.rrd, held, runs)}")
    elif args.rrd:
        from ..record.hold import record_hold

        print(f"recording: {record_hold(args.rrd, result)}")
    return EXIT_OK if result.verdict == "held" else EXIT_INFEASIBLE
