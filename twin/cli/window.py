"""``twin window SCENARIO.toml``: per clamp, the least pressure that holds and the greatest
that the skin, the wall and the arm allow, over the scenario's load cases (:mod:`twin.window`).

Exit 0 when every clamp's (and regulator group's) window is non-empty, 3 when one is empty or
a case cannot be held within the part's bounds (the bound, the clamp and the relief named),
2 on bad input.
"""

from __future__ import annotations

import argparse

from . import EXIT_INFEASIBLE, EXIT_OK


def add_parser(subparsers) -> None:
    p = subparsers.add_parser(
        "window", help="the pressure window per clamp: what holds, what the skin, wall and "
        "arm allow",
        description="Per clamp: low = its pressure at the min-pressure answer with the part's "
        "bounds (the least peak that holds), high = the largest pressure of that clamp over "
        "the forces that hold the load within every bound (skin, felt, wall) and every arm's "
        "rating; over the scenario's load cases (its load, and its [hold] cases).")
    p.add_argument("scenario", help="scenario TOML file")
    p.add_argument("--json", metavar="OUT.json", help="also write the window as JSON")
    p.add_argument("--rrd", metavar="PATH.rrd",
                   help="also write a Rerun recording (the window as bars per clamp)")
    p.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    from .. import load_scenario
    from ..io import write_json
    from ..window import pressure_window

    scenario = load_scenario(args.scenario)
    window = pressure_window(scenario)
    print(f"{scenario.name}: pressure window per clamp over {len(window.cases)} load "
          f"case{'s' if len(window.cases) != 1 else ''} ({', '.join(window.cases[:4])}"
          f"{', ...' if len(window.cases) > 4 else ''}); gauge pressures")
    for line in window.lines():
        print(line)
    empty = window.empty
    if args.json:
        write_json(args.json, {"scenario": scenario.name, **window.json()})
    if args.rrd:
        from ..record.part import record_window

        print(f"recording: {record_window(args.rrd, scenario, window)}")
    if empty:
        print(f"empty window: {', '.join(empty)} (the least pressure that holds is above the "
              "greatest the skin, the wall and the arm allow)")
        return EXIT_INFEASIBLE
    return EXIT_OK
