"""``twin demo``: the paper's example end to end, the quickstart's main job.

1. the optimal clamp forces of ``scenarios/paper-15t.toml`` (newton), checked against
   equilibrium; 2. the arm statics: pressure per clamp, the arm limits, the least supply
   pressure; 3. the example under each objective (Eq. 14, capacity-limited, least pressure);
   4. the forward twin at the optimizer's pressures (held? which pads slip?); 5. a Rerun
   recording; 6. the optimizer as a native FMI 2.0 FMU, built, validated by fmpy and simulated
   with a time-varying load, its forces compared with the Python API step by step. Every
   output goes to ``--out`` (``out/quickstart``): the committed files stay as they are.
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

import numpy as np

from . import EXIT_NOT_CONVERGED, EXIT_OK


def add_parser(subparsers) -> None:
    p = subparsers.add_parser(
        "demo", help="the paper's example end to end (forces, pressures, recording, FMU)")
    p.add_argument("scenario", nargs="?", default="scenarios/paper-15t.toml",
                   help="scenario TOML file")
    p.add_argument("--out", default="out/quickstart", metavar="DIR",
                   help="folder of the JSON, the recording, the FMU and its CSV")
    p.add_argument("--rrd", default=None, metavar="PATH.rrd",
                   help="recording (default <out>/<scenario name>.rrd)")
    p.set_defaults(run=run)


class _Steps:
    """Numbered section headings."""

    def __init__(self):
        self.count = 0

    def __call__(self, title: str) -> None:
        self.count += 1
        print(f"\n== {self.count}. {title}")


def run(args: argparse.Namespace) -> int:
    from .. import load_scenario
    from ..arm import statics_summary_lines, statics_table_columns
    from ..comparison import comparison_lines
    from ..forward import hold
    from ..forward.report import hold_lines
    from ..io import write_json
    from ..pipeline import run as run_pipeline
    from ..record import record_solve
    from ..report import clamp_table, outcome_dict, summary_lines

    out = Path(args.out)
    step = _Steps()
    scenario = load_scenario(args.scenario)
    step(f"optimal clamp forces: {scenario.name} ({scenario.description})")
    outcome = run_pipeline(scenario, capacity=True)
    if not outcome.feasible:
        print(f"infeasible load: {outcome.infeasible}")
        return EXIT_NOT_CONVERGED
    result, statics = outcome.result, outcome.statics
    print(clamp_table(scenario, result, extra=statics_table_columns(statics)))
    for line in summary_lines(result):
        print(line)

    step("clamp arms (Pinocchio statics): cylinder pressures and limits")
    parts = [outcome.capacity, *outcome.failures]  # a failed capacity step says why
    for line in statics_summary_lines(statics) + [
            line for part in parts if part is not None for line in part.text_lines()]:
        print(line)
    print(f"wrote {write_json(out / f'{scenario.name}.json', outcome_dict(outcome))}")

    step("force targets the arms can deliver: each objective at the supply pressure")
    for line in comparison_lines(scenario):
        print(line)

    step("forward twin: what the clamps do at the optimizer's pressures (compliance, stick, slip)")
    held = hold(scenario, statics.pressure_Pa, chambers=statics.chamber, arms=outcome.arms,
                targets_N=result.forces_N)
    for line in hold_lines(held):
        print(line)

    step("Rerun recording")
    rrd = Path(args.rrd or out / f"{scenario.name}.rrd")
    print(f"wrote {record_solve(rrd, outcome)}  (open: rerun {rrd})")

    step("FMU (FMI 2.0 co-simulation): build, validate, simulate")
    fmu_ok = _fmu(args.scenario, scenario, out)
    print("\ndone." if result.converged and fmu_ok else "\nfinished with problems (see above).")
    return EXIT_OK if result.converged and fmu_ok else EXIT_NOT_CONVERGED


def _fmu(scenario_path, scenario, out: Path) -> bool:
    from fmpy import simulate_fmu

    from .. import solve
    from ..fmu import build_optimizer_fmu, validate
    from ..fmu.variables import (
        ACCEL_NAMES,
        ALPHA_NAMES,
        CLAMP_FIELDS,
        GRAVITY_NAMES,
        WRENCH_NAMES,
        clamp_output_names,
    )

    t0 = time.perf_counter()
    fmu = build_optimizer_fmu(scenario_path, out / f"{scenario.name}.fmu")
    problems = validate(fmu)
    print(f"built {fmu} in {time.perf_counter() - t0:.1f} s; "
          f"fmpy validation: {len(problems)} problems")
    for problem in problems:
        print(f"  {problem}")
    # a load that grows 20 % and swings sideways over one second, in 10 ms steps
    h, stop = 0.01, 1.0
    times = np.round(np.arange(0.0, stop + h / 2, h), 12)
    base = scenario.wrench_N
    names = list(WRENCH_NAMES)
    # motion inputs stay zero: the wrench carries the whole load here
    motion = [*ACCEL_NAMES, *ALPHA_NAMES, *GRAVITY_NAMES]
    signal = np.zeros(len(times), dtype=[("time", float)] + [(n, float) for n in names + motion])
    signal["time"] = times
    for j, n in enumerate(names):
        sway = 5e3 * np.sin(2 * np.pi * times) if j == 1 else 0.0
        signal[n] = base[j] * (1 + 0.2 * times) + sway
    per_clamp = np.array(clamp_output_names(scenario.count)).reshape(scenario.count, -1)
    force_names = per_clamp[:, [CLAMP_FIELDS.index(f) for f in ("force_x", "force_y", "force_z")]]
    outputs = [*force_names.ravel(), "feasible"]
    t0 = time.perf_counter()
    sim = simulate_fmu(str(fmu), start_time=0.0, stop_time=stop, output_interval=h, input=signal,
                       output=outputs)
    wall = time.perf_counter() - t0
    # fmpy: the row at t_k holds the answer for the inputs at t_(k-1); row 0 for t_0
    problem = scenario.problem()
    worst, previous = 0.0, None
    for k in range(len(sim)):
        w = np.array([signal[n][max(k - 1, 0)] for n in names])
        previous = solve(problem.with_load(w), init=previous, tol=1e-9)
        fmu_forces = np.array([[sim[n][k] for n in row] for row in force_names])
        worst = max(worst, float(np.abs(fmu_forces - previous.forces_N).max()))
    csv = out / f"{scenario.name}-fmu.csv"
    np.savetxt(csv, np.column_stack([sim[n] for n in sim.dtype.names]), delimiter=",",
               header=",".join(sim.dtype.names), comments="")
    print(f"simulated {len(sim)} steps of {h * 1e3:g} ms with fmpy in {wall:.2f} s; all feasible: "
          f"{bool(sim['feasible'].all())}; largest difference from the Python API: {worst:.2e} N")
    print(f"wrote {csv}")
    return not problems and worst < 1e-6 and bool(sim["feasible"].all())
