"""``twin roll SCENARIO.toml``: the closed-loop roll with inertia, pneumatics and force control.

Exit codes: 0 no pad slips over the roll, 3 a pad slips or the part is lost (or the optimizer
finds no force for the dynamic load), 2 bad input (a field named with its range). ``--csv``
writes the series (time_s, angle_deg, per clamp target_N, normal_N, pressure_Pa, cone_use),
``--json`` the verdict (with the rate and acceleration reached, what limits the roll, the lost
angle, the setpoints over the supply), ``--rrd`` a Rerun recording.
"""

from __future__ import annotations

import argparse

from . import EXIT_INFEASIBLE, EXIT_OK, number_option


def add_parser(subparsers) -> None:
    p = subparsers.add_parser(
        "roll", help="roll the part closed loop: does a pad slip?",
        description="The closed-loop roll: the drive profile, the optimizer re-solved on the "
        "dynamic wrench, per clamp valve, chamber, piston and force control, the forward twin's "
        "slip check. Exit 0 no pad slips, 3 a pad slips or the part is lost, 2 bad input. "
        "Options not given take the scenario's [motion] values (their defaults: s-curve, 360 "
        "deg, 6 deg/s, 6 deg/s^2).")
    p.add_argument("scenario", help="scenario TOML file (part mass and gravity needed)")
    p.add_argument("--rate", type=number_option, metavar="DEG_PER_S",
                   help="peak roll rate [deg/s], 0.01 to 720 (default: the scenario's "
                   "[motion] rate_deg_per_s, else 6); lowered, and said so, when the turn is "
                   "too short to reach it")
    p.add_argument("--accel", type=number_option, metavar="DEG_PER_S2",
                   help="peak angular acceleration [deg/s^2], 0.01 to 1e5 (default: the "
                   "scenario's [motion] accel_deg_per_s2, else 6)")
    p.add_argument("--profile", choices=("trapezoid", "s-curve"), default=None,
                   help="motion profile: trapezoid (acceleration steps) or s-curve "
                   "(jerk-limited, [motion] jerk_deg_per_s3) (default: the scenario's [motion] "
                   "profile, else s-curve)")
    p.add_argument("--turn", type=number_option, metavar="DEG",
                   help="roll angle [deg], up to 3600 (default: the scenario's [motion] "
                   "turn_deg, else 360)")
    p.add_argument("--objective", default=None,
                   choices=("paper", "paper-limited", "min-pressure", "hold"),
                   help="the controller's setpoints: the optimizer re-solved (default: the "
                   "scenario's [pneumatics] objective, else its [objective] kind), or hold: the "
                   "hold setpoints as the feedforward, no squeeze (twin.setpoints)")
    p.add_argument("--schedule", action="store_true",
                   help="with --objective hold: the pressure schedule over the roll angle "
                   "(default: constant setpoints)")
    p.add_argument("--csv", metavar="OUT.csv", help="write the time series (default: none)")
    p.add_argument("--json", metavar="OUT.json", help="write the verdict (default: none)")
    p.add_argument("--rrd", metavar="PATH.rrd",
                   help="also write a Rerun recording (default: none)")
    p.add_argument("--figure", metavar="PNG",
                   help="also draw target against delivered forces (default: none)")
    p.add_argument("--no-progress", action="store_true",
                   help="no progress bar (default: a bar over simulated seconds)")
    p.set_defaults(run=run)


def csv_text(columns: dict) -> str:
    """CSV of equal-length columns (the header carries the units), written by the csv module:
    a column named after a clamp with a comma or a quote in its name is quoted, not split."""
    import csv
    import io

    names = list(columns)
    out = io.StringIO()
    writer = csv.writer(out, lineterminator="\n")
    writer.writerow(names)
    writer.writerows([f"{v:.9g}" for v in row] for row in zip(*(columns[n] for n in names)))
    return out.getvalue()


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
        from ..dynamics.feedforward import roll_feedforward
        from ..errors import ScenarioError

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
        from matplotlib.figure import Figure

        from ..dynamics.plots import plot_roll
        from ..io import save_figure

        fig = Figure(figsize=(9, 7.5), layout="constrained")
        plot_roll(result, fig)
        save_figure(fig, args.figure, dpi=110)
        print(f"figure: {args.figure}")
    if args.rrd:
        from ..record.roll import record_roll

        print(f"recording: {record_roll(args.rrd, result)}")
    return EXIT_INFEASIBLE if result.slipped or result.lost else EXIT_OK
