"""``twin roll SCENARIO.toml``: the closed-loop roll with inertia, pneumatics and force control.

Exit codes: 0 no pad slips over the roll, 3 a pad slips (or the optimizer finds no force for the
dynamic load), 2 bad input. ``--csv`` writes the series (time_s, angle_deg, per clamp target_N,
normal_N, pressure_Pa, cone_use), ``--json`` the verdict, ``--rrd`` a Rerun recording.
"""

from __future__ import annotations

import argparse

from . import EXIT_INFEASIBLE, EXIT_OK


def add_parser(subparsers) -> None:
    p = subparsers.add_parser("roll", help="roll the part closed loop: does a pad slip?")
    p.add_argument("scenario", help="scenario TOML file (part mass and gravity needed)")
    p.add_argument("--rate", type=float, metavar="DEG_PER_S", help="peak roll rate [deg/s]")
    p.add_argument("--accel", type=float, metavar="DEG_PER_S2",
                   help="peak angular acceleration [deg/s^2]")
    p.add_argument("--profile", choices=("trapezoid", "s-curve"), default=None)
    p.add_argument("--turn", type=float, metavar="DEG", help="roll angle [deg]")
    p.add_argument("--objective", default=None,
                   choices=("paper", "paper-limited", "min-pressure", "hold"),
                   help="the controller's setpoints: the optimizer re-solved (default the "
                        "scenario's), or hold: the hold setpoints as feedforward, no squeeze")
    p.add_argument("--schedule", action="store_true",
                   help="with --objective hold: the pressure schedule over the roll angle")
    p.add_argument("--csv", metavar="OUT.csv", help="write the time series")
    p.add_argument("--json", metavar="OUT.json", help="write the verdict")
    p.add_argument("--rrd", metavar="PATH.rrd", help="also write a Rerun recording")
    p.add_argument("--figure", metavar="PNG", help="also draw target against delivered forces")
    p.add_argument("--no-progress", action="store_true", help="no progress bar")
    p.set_defaults(run=run)


def csv_text(columns: dict) -> str:
    """CSV of equal-length columns (the header carries the units)."""
    names = list(columns)
    rows = zip(*(columns[n] for n in names))
    return "\n".join([",".join(names)] + [",".join(f"{v:.9g}" for v in row) for row in rows]) + "\n"


def run(args: argparse.Namespace) -> int:
    from .. import load_scenario
    from ..dynamics import roll
    from ..io import atomic_write_text, write_json

    scenario = load_scenario(args.scenario)
    motion = {"rate_deg_per_s": args.rate, "accel_deg_per_s2": args.accel,
              "profile": args.profile, "turn_deg": args.turn}
    pneumatics, feedforward = {"objective": args.objective}, None
    if args.schedule:  # the hold schedule as feedforward (twin.setpoints)
        from ..arm import FixtureArms
        from ..errors import ScenarioError
        from ..setpoints.feedforward import roll_feedforward

        if (args.objective or scenario.pneumatics.get("objective")) != "hold":
            raise ScenarioError("--schedule", "applies to --objective hold only")
        feedforward = roll_feedforward(scenario, FixtureArms.from_scenario(scenario),
                                       motion=motion, schedule=True)
    result = roll(scenario, motion=motion, pneumatics=pneumatics, feedforward=feedforward,
                  progress=not args.no_progress)
    for line in result.lines():
        print(line)
    if args.csv:
        atomic_write_text(args.csv, csv_text(result.csv_columns()))
        print(f"series: {args.csv}")
    if args.json:
        write_json(args.json, result.to_dict())
    if args.figure:
        from pathlib import Path

        from matplotlib.figure import Figure

        from ..dynamics.plots import plot_roll

        fig = Figure(figsize=(9, 7.5), layout="constrained")
        plot_roll(result, fig)
        Path(args.figure).parent.mkdir(parents=True, exist_ok=True)
        fig.savefig(args.figure, dpi=110)
        print(f"figure: {args.figure}")
    if args.rrd:
        from ..record.roll import record_roll

        print(f"recording: {record_roll(args.rrd, result)}")
    return EXIT_INFEASIBLE if result.slipped else EXIT_OK
