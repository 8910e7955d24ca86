"""README: the solve tables, the cylinders that hold 15 t, the objectives, the method table."""

from __future__ import annotations

import math
import re

import numpy as np

from ..compare import RESIDUALS, Tolerance
from ..registry import section
from .common import bar, kN, md_table, runs_text, sci, thousands

FLOWS = Tolerance(rel=0.05, residuals=True, why="the flows' iteration counts move with the last "
                  "bits of the floating point, machine to machine")


def _limits(messages: list[str]) -> str:
    return ", ".join(m.split(":", 1)[0] for m in messages) or "ok"


@section("solve-paper-15t", tolerance=RESIDUALS)
def solve_paper(runs) -> str:
    """The paper example per clamp (twin solve scenarios/paper-15t.toml) and its optimum."""
    outcome = runs.outcome("paper-15t")
    result, statics = outcome.result, outcome.statics
    scenario = outcome.scenario
    rows = []
    for i, name in enumerate(scenario.clamp_names):
        rows.append([name, f"{scenario.angles_deg[i]:.2f}", f"{kN(result.normal_forces_N[i]):.3f}",
                     f"{kN(result.tangential_forces_N[i]):.3f}",
                     f"{100 * result.cone_use[i]:.1f}", f"{bar(statics.pressure_Pa[i]):.3f}",
                     f"{bar(statics.reserve_Pa[i]):+.3f}",
                     f"{kN(statics.cylinder_force_N[i]):.3f}", _limits(statics.limit_messages[i])])
    table = md_table(["clamp", "angle [deg]", "normal [kN]", "tangential [kN]", "cone use [%]",
                      "pressure [bar]", "reserve [bar]", "cylinder [kN]", "arm limits"], rows,
                     "|---|---:|---:|---:|---:|---:|---:|---:|---|")
    worst = int(np.argmax(statics.pressure_Pa))
    over = [i for i in range(scenario.count) if statics.limit_messages[i]]
    first = over[0] if over else worst
    message = next((m for m in statics.limit_messages[first] if m.startswith("pressure")), "")
    remedy = re.sub(r" in the clamping chamber| \(cylinder force [^)]*\)", "", message)
    floor = f"1e{math.ceil(math.log10(result.kkt_residual))}"
    text = (
        f"{table}\n"
        f"phi* = {result.objective:.4f} ({result.force_unit}), reached in {result.iterations} "
        f"Newton iterations from the fixture's squeeze with a relative KKT residual below "
        f"{floor}; the total normal force is {kN(result.normal_forces_N.sum()):.1f} kN."
    )
    if message:
        text += (f" Each exceeded limit comes with its remedy, e.g. "
                 f"*{scenario.clamp_names[first]}: {remedy}*.")
    return text


@section("cylinders-for-15t")
def cylinders(runs) -> str:
    """Smallest lever ratio per ISO 15552 bore that holds the paper example at its supply."""
    from ...arm import sizing_table
    from ...arm.parameters import ISO_15552_BORES_M

    outcome = runs.outcome("paper-15t")
    supply = float(np.max(outcome.statics.supply_pressure_Pa))
    peak_Pa, _, _ = sizing_table(outcome.arms, outcome.statics, lever_ratios=(1.0,))
    peak = peak_Pa[:, 0]
    bores = [round(1e3 * b) for b in ISO_15552_BORES_M]
    ratios = {b: p / supply for b, p in zip(bores, peak)}
    shown = [b for b in sorted(bores, reverse=True) if ratios[b] <= 10][:5]
    ratio_holds = all(ratios[b] > 1 for b in bores)
    largest = max(bores)
    per_bore = ", ".join(f"{b} mm at {ratios[b]:.2f}" for b in shown)
    text = (
        f"**Which cylinders hold 15 t at {bar(supply) / 10:.1f} MPa.** Smallest lever ratio per "
        f"ISO 15552 bore for the paper's load (every clamp at most {bar(supply):g} bar and "
        f"within the 10 bar rod-force rating; full table in [docs/arm.md](docs/arm.md)): "
        f"{per_bore}."
    )
    if ratio_holds:
        text += (f" No ISO 15552 cylinder holds it without a lever ({largest} mm at ratio 1 "
                 f"needs {bar(peak[bores.index(largest)]):.1f} bar).")
    return text


@section("solve-experiment-2t")
def solve_experiment(runs) -> str:
    """The 2 t experiment's normal forces and pressures per clamp."""
    outcome = runs.outcome("experiment-2t")
    result, statics = outcome.result, outcome.statics
    n = outcome.scenario.count
    within = all(not m for m in statics.limit_messages)
    head = (f"The 2 t experiment (`twin solve scenarios/experiment-2t.toml`, gravity along -Z0): "
            f"{'all arms within limits' if within else 'arms outside their limits'}, peak "
            f"{bar(statics.pressure_Pa.max()):.2f} bar.")
    rows = [["normal [kN]", *(f"{kN(v):.3f}" for v in result.normal_forces_N)],
            ["pressure [bar]", *(f"{bar(v):.3f}" for v in statics.pressure_Pa)]]
    table = md_table(["clamp", *(str(i + 1) for i in range(n))], rows,
                     "|---|" + "---:|" * n)
    return f"{head}\n\n{table}"


RICH_SUPPLY_PA = 10e5
"""The second supply of the objectives table [Pa]."""


def _objective_rows(runs):
    """(label, supply [Pa], outcome) of the objectives table."""
    rich = (("arm.supply_pressure_Pa", RICH_SUPPLY_PA),)
    supply = float(np.max(runs.outcome("paper-15t").statics.supply_pressure_Pa))
    return [
        ("`paper` (Eq. 14)", supply, runs.outcome("paper-15t")),
        ("`paper-limited`", supply, runs.outcome("paper-15t", objective="paper-limited")),
        ("`paper-limited`", RICH_SUPPLY_PA,
         runs.outcome("paper-15t", objective="paper-limited", updates=rich, margin=True)),
        ("`min-pressure`", supply,
         runs.outcome("paper-15t", objective="min-pressure", margin=True)),
    ]


@section("objectives")
def objectives(runs) -> str:
    """The paper example under each objective, the least supply, the disturbance margin."""
    rows = []
    least = runs.outcome("paper-15t").capacity.min_supply_pressure_Pa
    for label, supply_Pa, o in _objective_rows(runs):
        supply = bar(supply_Pa)
        if not o.feasible:
            rows.append([label, f"{supply:g}", f"exits 3: needs {bar(least):.2f} bar", "-", "-",
                         "-"])
            continue
        peak = bar(o.statics.pressure_Pa.max())
        over = int(np.sum(o.statics.pressure_Pa > o.statics.supply_pressure_Pa))
        cell = f"{peak:.3f}"
        if label.startswith("`min-pressure`"):
            cell += f" (least supply {bar(o.capacity.min_supply_pressure_Pa):.4f})"
        rows.append([label, f"{supply:g}", cell, f"{kN(o.result.normal_forces_N.sum()):.2f}",
                     f"{o.result.objective:.4g}", str(over)])
    table = md_table(["objective", "supply [bar]", "peak pressure [bar]", "total normal [kN]",
                      "phi [kN]", "clamps over supply"], rows, "|---|---:|---:|---:|---:|---:|")
    paper, _, rich, lowest = (o for _, _, o in _objective_rows(runs))
    drop = 1 - lowest.statics.pressure_Pa.max() / paper.statics.pressure_Pa.max()
    remedy = _remedy(runs, least, float(np.max(paper.statics.supply_pressure_Pa)))
    worst = rich.margin.worst
    axis = min((a for a in rich.margin.axes if a.unit == "N"), key=lambda a: a.value)
    text = (
        f"{table}\n"
        f"`min-pressure` lowers the paper example's peak by {100 * drop:.1f} %: **the least "
        f"supply pressure that holds 15 t with these arms is {bar(least):.2f} bar**, so no force "
        f"distribution holds it at {bar(paper.statics.supply_pressure_Pa.max()):g} bar"
        + (f"; the remedy per clamp is {remedy}" if remedy else "")
        + f". At {bar(rich.statics.supply_pressure_Pa.max()):g} bar the disturbance margin is "
        f"{kN(worst.value):.2f} kN in the worst direction ({kN(axis.value):.2f} kN along "
        f"{axis.direction.split()[0]}, {axis.limiting_clamp.replace('_', ' ')} limiting) and "
        f"the safety factor on the load is {rich.margin.safety_factor:.3f} "
        f"({lowest.margin.safety_factor:.3f} at {bar(lowest.statics.supply_pressure_Pa.max()):g}"
        " bar)."
    )
    return text


def _remedy(runs, least_Pa: float, supply_Pa: float) -> str:
    """``a 200 mm bore or a lever ratio of 3.9``: the smallest ISO bore that holds the load at
    the supply (the supply study) and the lever ratio that scales the least supply down to it
    (pressure goes as 1 / lever ratio)."""
    from .studies import _supply

    lever = _lever_ratio(runs.scenario("paper-15t"))
    bores = [s for s in _supply(runs) if s["least"] <= supply_Pa * (1 + 1e-9)]
    bore = f"a {bores[0]['bore_mm']} mm bore" if bores else "a larger bore"
    return f"{bore} or a lever ratio of {lever * least_Pa / supply_Pa:.1f}"


def _lever_ratio(scenario) -> float:
    from ...arm import FixtureArms

    return float(max(p.lever_ratio for p in FixtureArms.from_scenario(scenario).parameters))


@section("objectives-speed")
def objectives_speed(runs) -> str:
    """The objectives' solve times (benchmarks/objective_speed.py) and the independent check."""
    t = runs.timings
    least, limited = t.span("objective_speed", "min-pressure [ms]"), t.span(
        "objective_speed", "paper-limited [ms]")
    both = type(least)(min(least.low, limited.low), max(least.high, limited.high),
                       least.runs, least.machine)
    return (f"Both solves, pose rounds included, take {both.text('.1f', 'ms')} for 8 clamps in "
            f"the C core ({runs_text(both.runs)} of `benchmarks/objective_speed.py` on "
            f"{both.machine}); they agree with an independent cone program (cvxpy + clarabel) to "
            "1e-6 (`tests/test_objectives.py`).")


@section("method-table", tolerance=FLOWS)
def method_table(runs) -> str:
    """The three methods on the paper example: iterations, the flows' ends."""
    newton = runs.solve("paper-15t")
    safe = runs.solve("paper-15t", method="safe-flow")
    paper = runs.solve("paper-15t", method="paper-flow")
    exit_ = re.search(r"cone of (\w+) at iteration (\d+)", paper.message)
    where = (f"leaves {exit_[1]}'s cone at step {exit_[2]}" if exit_ else paper.message)
    steps = _paper_flow_steps(runs)
    gap = re.search(r"<= ([\d.e+-]+) \|phi\|", safe.message)
    time = runs.timings.span("solve_speed", "safe-flow [ms]")
    kkt = sci(newton.kkt_residual, 0)
    rows = [
        ["`newton` (default)", ("Newton's method on the block structure in the C99 core "
         "(`twin/native`, compiled at `pip install`; no run-time compilation, no BLAS): cost "
         "linear in N, the 9N^2-column vec(P) never formed; the inverse Hessian factored in each "
         "cone's eigen-coordinates and the KKT step solved by a Householder QR, stopping at "
         "phi's rounding floor next to a cone boundary"),
         f"{newton.iterations} iterations, KKT {kkt}"],
        ["`safe-flow`", ("the paper's flow direction (Eq. 15), with a Barzilai-Borwein step cut "
         "to stay inside every cone and halved until phi decreases"),
         (f"{thousands(safe.iterations)} iterations from the squeeze to a gap of "
         f"{sci(float(gap[1])) if gap else '1e-9'} phi ({time.text('.0f', 'ms')} over "
         f"{runs_text(time.runs)} on {time.machine})")],
        ["`paper-flow`", ("Eqs. 15 to 17 as written, with the paper's literal A and A+ at N <= 64; "
         "stops, not converged, when a step leaves a cone"),
         f"{where} from the squeeze (step {steps} from the paper's four starts)"],
    ]
    return md_table(["method", "what", "paper example"], rows, "|---|---|---|")


def _paper_flow_steps(runs) -> str:
    """``1 to 6``: the step on which paper-flow leaves a cone from the paper's four starts."""
    example = runs.reproduction().example
    steps = [run.result.iterations + 1 for (start, method), run in example.runs.items()
             if method == "paper-flow" and start != "cone"]
    lo, hi = min(steps), max(steps)
    return f"{lo}" if lo == hi else f"{lo} to {hi}"


@section("python-api")
def python_api(runs) -> str:
    """The Python API's example with today's optimum in its comments."""
    from ...templating import render

    return render("docs/python_api.md.j2", result=runs.solve("paper-15t"))
