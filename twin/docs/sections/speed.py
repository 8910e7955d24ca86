"""README "Speed": every timing from benchmarks/figures.json, as ranges over saved runs."""

from __future__ import annotations

from ..registry import section
from .common import md_table


def _ratio(num: str, den: str):
    return lambda f: f[num] / f[den]


@section("speed")
def speed(runs) -> str:
    """The README's table of speeds (ranges over the saved benchmark runs, machine named)."""
    t = runs.timings

    def s(bench, key, spec=".2f", unit=""):
        return t.span(bench, key).text(spec, unit)

    def d(bench, value, spec=".0f", unit=""):
        return t.derived(bench, value).text(spec, unit)

    newton = runs.solve("paper-15t")
    rows = [
        ["`newton` cold, paper example (`solve_speed.py`)",
         (f"{s('solve_speed', 'newton cold [ms]', '.2f', 'ms')} ({newton.iterations} iterations "
         f"from the squeeze); {s('solve_speed', 'newton cold with construction [ms]', '.2f', 'ms')}"
         " with the problem's construction"),
         (f"Clarabel on an exact SOCP form {s('solve_speed', 'socp clarabel [ms]', '.2f', 'ms')}; "
         f"cvxpy SDP (the tests' reference) {s('solve_speed', 'sdp cvxpy [ms]', '.0f', 'ms')}")],
        ["`newton` warm, from a neighbouring optimum",
         (f"{s('solve_speed', 'newton warm [ms]', '.2f', 'ms')}; the C core's iterations alone "
         f"{s('solve_speed', 'core iterations [ms]', '.3f', 'ms')}"),
         (f"`safe-flow` {s('solve_speed', 'safe-flow [ms]', '.0f', 'ms')}; `paper-flow` "
         f"{s('solve_speed', 'paper-flow [ms]', '.0f', 'ms')} to leaving a cone")],
        ["`newton` cold, rings of N = 128 to 2048 clamps",
         (f"N = 128: {s('solve_speed', 'cold N=128 [ms]', '.2f', 'ms')}, N = 2048: "
         f"{s('solve_speed', 'cold N=2048 [ms]', '.1f', 'ms')} (one iteration "
         f"{s('solve_speed', 'iteration N=128 [ms]', '.3f')} and "
         f"{s('solve_speed', 'iteration N=2048 [ms]', '.2f', 'ms')})"),
         (f"growth exponent of the cold solve in N {s('solve_speed', 'exponent 128..2048')} "
         "(1 = linear; the goal is at most 1.1)")],
        ["objectives (`objective_speed.py`)",
         (f"`min-pressure` {s('objective_speed', 'min-pressure [ms]', '.1f', 'ms')}, "
         f"`paper-limited` {s('objective_speed', 'paper-limited [ms]', '.1f', 'ms')}, whole "
         "solves with the pose rounds"),
         ("cvxpy + Clarabel on the last rows alone: "
         f"{d('objective_speed', _ratio('cvxpy limited [ms]', 'paper-limited [ms]'))} x slower")],
        ["disturbance margin",
         (f"{s('objective_speed', 'worst direction [ms]', '.0f', 'ms')} worst direction; "
         f"{s('objective_speed', 'disturbance margin [ms]', '.0f', 'ms')} for the 12 axes and "
         "the worst"), ""],
        ["full chain per load case (`chain_speed.py`)",
         (f"serial {s('chain_speed', 'serial chain [ms]', '.1f', 'ms')} (arms "
         f"{s('chain_speed', 'serial arms share [%]', '.0f', '%')}); batched "
         f"{s('chain_speed', 'batched chain [cases/s]', ',.0f', 'cases/s')}"),
         (f"serial {s('chain_speed', 'serial [cases/s]', '.0f', 'cases/s')} "
         f"({s('chain_speed', 'batched x serial', '.0f', 'x')})")],
        ["forward twin, 8 clamps (`forward_speed.py`)",
         (f"{s('forward_speed', 'experiment-2t forward 4 bar [ms]', '.1f', 'ms')} (2 t, 4 bar on "
         f"every clamp); {s('forward_speed', 'experiment-2t forward [ms]', '.1f', 'ms')} (2 t) and "
         f"{s('forward_speed', 'paper-15t forward [ms]', '.1f', 'ms')} (15 t) at the optimizer's "
         f"pressures; {s('forward_speed', 'paper-15t forward 4 bar [ms]', '.0f', 'ms')} for a load "
         "that is not held (15 t at 4 bar: the slip mode and the pressure scale)"),
         f"optimizer {s('forward_speed', 'paper-15t optimizer [ms]', '.2f', 'ms')}"],
        ["dynamic twin, roll-2t 360 deg (`roll_speed.py`)",
         (f"{s('roll_speed', 'simulated [s]', '.1f')} simulated s in "
         f"{s('roll_speed', 'wall [s]', '.1f', 's')}: "
         f"{s('roll_speed', 'real time factor', '.1f', 'x')} real time"),
         f"one optimizer solve {s('roll_speed', 'optimizer solve [ms]', '.2f', 'ms')}"],
        ["FMU doStep, warm (`fmu_step.py`)",
         (f"native FMI 2.0 {s('fmu_step', 'doStep native FMI 2.0 [us]', '.1f', 'us')} "
         f"({s('fmu_step', 'doStep native FMI 2.0 + pressures [us]', '.1f', 'us')} with "
         f"pressures), FMI 3.0 {s('fmu_step', 'doStep native FMI 3.0 [us]', '.1f', 'us')}"),
         (f"the Python API's solve {s('fmu_step', 'direct API twin.solve [us]', '.0f', 'us')} "
         f"({d('fmu_step', _ratio('direct API twin.solve [us]', 'doStep native FMI 2.0 [us]'))}"
         " x the doStep); the API with Pinocchio statics "
         f"{d('fmu_step', lambda f: f['direct API + FixtureArms.statics [us]'] / 1e3, '.1f')} ms")],
        ["hold setpoints, 8 clamps (`setpoint_speed.py`)",
         (f"static solve {s('setpoint_speed', 'static setpoint solve [ms]', '.1f', 'ms')}; the "
          f"roll's {d('setpoint_speed', lambda f: f['roll cases'], '.0f')} cases "
          f"{s('setpoint_speed', 'roll setpoint solve [ms]', '.0f', 'ms')}; Monte Carlo "
          f"{s('setpoint_speed', 'monte carlo [samples/s]', ',.0f', 'samples/s')} on one core"),
         (f"one forward solve {s('setpoint_speed', 'forward solve [ms]', '.1f', 'ms')}; the "
          "forward twin once per roll case "
          f"{s('setpoint_speed', 'forward per case [ms]', '.0f', 'ms')}; `twin.hold` per sample "
          f"{s('setpoint_speed', 'hold per sample [samples/s]', ',.0f', 'samples/s')}")],
        ["CLI (`cli_speed.py`)",
         (f"`twin --help` {d('cli_speed', lambda f: 1e3 * f['twin --help [s]'], '.0f', 'ms')}, "
         f"`twin solve paper-15t` {s('cli_speed', 'twin solve paper [s]', '.2f', 's')}, 2048 "
         f"clamps with JSON {s('cli_speed', 'twin solve 2048 clamps json [s]', '.1f', 's')}"),
         f"`python -c 'import numpy'` {s('cli_speed', 'import numpy [s]', '.2f', 's')}"],
        ["rolling study, 10,000 cases (`study_speed.py`)",
         (f"batched {s('study_speed', 'batched [cases/s]', ',.0f', 'cases/s')} (optimizer + arms "
         f"{s('study_speed', 'batched optimizer+arms [cases/s]', ',.0f')}/s)"),
         (f"per-case loop {s('study_speed', 'serial [cases/s]', ',.0f', 'cases/s')}; 2-process "
         f"pool {s('study_speed', 'processes [cases/s]', ',.0f')}/s; Dask (2 workers) "
         f"{s('study_speed', 'dask [cases/s]', ',.0f')}/s")],
    ]
    machines = t.machines(["solve_speed", "objective_speed", "chain_speed", "forward_speed",
                           "roll_speed", "setpoint_speed", "fmu_step", "cli_speed",
                           "study_speed"])
    counts = sorted({len(t.runs(b)) for b in t.data})
    load = t.load()
    head = (
        f"Measured on {' and '.join(machines)}, shared with other jobs: each figure is the range "
        f"over {counts[0] if len(counts) == 1 else f'{counts[0]} to {counts[-1]}'} runs of "
        "`python benchmarks/<script>.py --save` (`benchmarks/figures.json`"
        + (f"; 1-minute load average {load[0]:.1f} to {load[1]:.1f} while they ran" if load
           else "")
        + "), and each script also measures its baselines in the same run (`--quick` runs each "
        "in seconds, as CI does; it saves nothing)."
    )
    table = md_table(["what (`benchmarks/`)", "measured", "baseline in the same run"], rows,
                     "|---|---|---|")
    return (f"{head}\n\n{table}\n"
            "On 2 cores the process pool and Dask gain little over one batched process; they are "
            "there for larger machines and clusters. Timings on a shared machine vary from run "
            "to run (hence the ranges); the ratios within one run are steadier.")
