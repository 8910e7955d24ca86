"""``twin cosim OPTIMIZER.fmu|SYSTEM.ssp``: the plant FMU drives the optimizer FMU (or a system
package's pair, wired and parameterised by the package); time series to CSV."""

from __future__ import annotations

import argparse
import sys
from collections import Counter

import numpy as np

from . import EXIT_BAD_INPUT, EXIT_INFEASIBLE, EXIT_NOT_CONVERGED, EXIT_OK, number_option


def add_parser(subparsers) -> None:
    p = subparsers.add_parser("cosim", help="co-simulate the plant FMU and an optimizer FMU, "
                              "or a system package (twin fmu ssp)")
    p.add_argument("optimizer", metavar="OPTIMIZER.fmu|SYSTEM.ssp",
                   help="optimizer FMU (twin fmu build), or an SSP file (twin fmu ssp) whose "
                        "wiring, parameter sets and default experiment are used")
    p.add_argument("--plant", default=None, metavar="PLANT.fmu",
                   help="plant FMU (default fmu/plant.fmu; an SSP brings its own)")
    p.add_argument("--stop-time", type=number_option, default=None, metavar="S",
                   help="end time [s] (default: the plant's or the SSP's default experiment)")
    p.add_argument("--step", type=number_option, default=None, metavar="S",
                   help="communication step [s] (default 0.01, or the SSP's)")
    p.add_argument("--wrench", type=number_option, nargs=6, default=[0.0] * 6,
                   metavar=("FX", "FY", "FZ", "MX", "MY", "MZ"),
                   help="constant extra wrench w on the optimizer's wrench inputs [N, N*m] "
                        "(default 0: the plant supplies weight and inertia)")
    p.add_argument("--set", action="append", default=[], metavar="NAME=VALUE",
                   help="optimizer parameter, e.g. --set mu=0.3 (repeatable; default: the "
                        "FMU's start values, the scenario's)")
    p.add_argument("--plant-set", action="append", default=[], metavar="NAME=VALUE",
                   help="plant parameter, e.g. --plant-set roll_duration=4 (repeatable; default: "
                        "the plant's start values)")
    p.add_argument("-o", "--output", required=True, metavar="OUT.csv",
                   help="time series (CSV; required)")
    p.add_argument("--rrd", metavar="OUT.rrd", help="also write a Rerun recording (default: none)")
    p.add_argument("--quiet", action="store_true",
                   help="no progress bar (default: a bar on stderr while stepping)")
    p.set_defaults(run=run)


def _pairs(items: list[str], flag: str) -> dict[str, float]:
    from ..fmu import FmuError

    values = {}
    for item in items:
        name, sep, text = item.partition("=")
        try:
            values[name.strip()] = float(text)
        except ValueError:
            sep = ""
        if not sep or not name.strip():
            raise FmuError(f"{flag} {item!r}: expected NAME=NUMBER")
    return values


def run(args: argparse.Namespace) -> int:
    from fmpy import read_model_description

    from ..fmu import FmuError
    from ..fmu.cosim import bundled_scenario, record_cosim, run_cosim, write_csv

    system = None
    if str(args.optimizer).endswith(".ssp"):
        from ..fmu.ssp import run_ssp

        if args.plant is not None:
            raise FmuError(f"--plant {args.plant}: {args.optimizer} is a system package, it "
                           "brings its own plant")
        result, system = run_ssp(
            args.optimizer, args.stop_time, args.step, progress=not args.quiet,
            optimizer_values=_pairs(args.set, "--set"),
            plant_values=_pairs(args.plant_set, "--plant-set"),
            wrench=None if args.wrench == [0.0] * 6 else args.wrench)
        optimizer, plant = system.components["optimizer"], system.components["plant"]
        stop, step = float(result.time_s[-1]), float(result.time_s[1] - result.time_s[0])
    else:
        plant = args.plant or "fmu/plant.fmu"
        optimizer = args.optimizer
        stop, step = args.stop_time, args.step if args.step is not None else 0.01
        if stop is None:
            try:
                stop = float(read_model_description(plant).defaultExperiment.stopTime)
            except Exception as exc:
                raise FmuError(f"{plant}: cannot read its default experiment ({exc}); "
                               "give --stop-time") from exc
        result = run_cosim(optimizer, plant, stop, step,
                           optimizer_values=_pairs(args.set, "--set"),
                           plant_values=_pairs(args.plant_set, "--plant-set"),
                           wrench=args.wrench, progress=not args.quiet)
    try:
        header = (f"twin cosim {args.optimizer}"
                  + (f" --plant {plant}" if system is None else "")
                  + f" --stop-time {stop:g} --step {step:g}\n"
                  "row k: the plant at t_k and the optimizer's answer for it")
        write_csv(result, args.output, header)
        _summary(result, stop, step)
        for instance, level, text in dict.fromkeys(result.messages):
            if level != "OK":
                print(f"{instance} [{level}] {text}", file=sys.stderr)
        print(f"wrote {args.output} ({len(result.time_s)} rows)")
        if args.rrd and record_cosim(result, bundled_scenario(optimizer), args.rrd):
            print(f"wrote {args.rrd} (Rerun recording on the time timeline)")
    finally:
        if system is not None:
            system.close()
    status = Counter(result.columns["status"].tolist())
    if status.get(3):
        return EXIT_INFEASIBLE
    if status.get(2) or status.get(4):
        return EXIT_BAD_INPUT
    return EXIT_NOT_CONVERGED if status.get(1) else EXIT_OK


def _summary(result, stop: float, step: float) -> None:
    c = result.columns
    rows = len(result.time_s)
    per_step = 1e3 * result.wall_time_s / max(result.steps, 1)
    print(f"cosim: {result.steps} steps of {step:g} s to {stop:g} s in {result.wall_time_s:.2f} s "
          f"wall ({per_step:.3f} ms per step, plant and optimizer)")
    print(f"connected: {', '.join(result.connected) or 'nothing'}")
    counts = ", ".join(f"{k}: {n}" for k, n in sorted(Counter(c["status"].tolist()).items()))
    print(f"feasible rows: {int(c['feasible'].sum())} of {rows}; status counts {counts}")
    clamps = sorted({n.split("_")[1] for n in c if n.startswith("clamp_")}, key=int)
    normal = [float(np.max(c[f"clamp_{i}_normal_force"])) for i in clamps]
    print("peak normal force [N]: " + ", ".join(f"{i}: {f:.6g}" for i, f in zip(clamps, normal)))
    print(pressure_summary(result))
    k = int(np.argmin(c["min_cone_margin"]))
    print(f"smallest cone margin: {float(c['min_cone_margin'][k]):.6g} N at t = "
          f"{result.time_s[k]:.6g} s")


def pressure_summary(result) -> str:
    """The peak pressure in bar, against the supply, naming each clamp whose peak is above it
    (with its peak and when)."""
    c = result.columns
    if not np.any(c["max_pressure"] > 0):
        return "pressures: 0 bar throughout (compute_pressures false)"
    k = int(np.argmax(c["max_pressure"]))
    peak = float(c["max_pressure"][k])
    supply = result.supply_pressure_Pa
    text = f"peak pressure: {peak / 1e5:.2f} bar at t = {result.time_s[k]:.6g} s"
    if supply is None:
        return text
    clamps = sorted({n.split("_")[1] for n in c if n.startswith("clamp_")}, key=int)
    over = []
    for i in clamps:
        series = c[f"clamp_{i}_pressure"]
        j = int(np.argmax(series))
        if series[j] > supply:
            over.append(f"clamp_{i} {series[j] / 1e5:.2f} bar at t = {result.time_s[j]:.6g} s")
    if not over:
        return text + f", within the {supply / 1e5:.2f} bar supply"
    return (text + f", OVER the {supply / 1e5:.2f} bar supply: the arms cannot deliver these "
            f"forces there; above it: " + "; ".join(over))
