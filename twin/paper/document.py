"""The reproduction document: the numbers of its tables, computed here; its words, in templates.

:func:`render` fills in ``twin/data/templates/paper/reproduction.md.j2`` (which includes
``findings``, ``example``, ``checks`` and ``experiment``). The functions below give each
template its numbers in display units (kN, kN m, ms), unformatted: the templates choose
the digits (:mod:`twin.templating`). No I/O.
"""

from __future__ import annotations

import numpy as np

from ..templating import render as render_template
from . import findings
from .checks import ROUNDING_SLACK, ROWS, VectorCheck, entry_names, single_entry_fixes
from .data import (
    EXPERIMENT_ITERATIONS_ABOUT,
    EXPERIMENT_TIME_S,
    FLOW_ITERATIONS_ABOUT,
    FLOW_TIME_S,
    MU,
    OBJECTIVE_ABOUT,
    START_ALGORITHMS,
    TABLE_1,
    TABLE_2,
    TOLERANCE,
    MEASURED_FN_kN,
    SIMULATED_FNOPT_kN,
    WRENCH_kN,
    table_vectors,
)
from .example import MARGIN_SHARES, StartComparison
from .experiment import ExperimentComparison
from .printed_g import printed_G

TEMPLATE = "paper/reproduction.md.j2"


def _kN(example: StartComparison, x) -> np.ndarray:
    """Objective-unit components as kN, flat (entry order of the tables)."""
    return np.asarray(x).ravel() * example.problem.scale / 1e3


def _columns_table(columns: list[dict], count: int) -> dict:
    """Columns ``{"name", "source", "x_kN"}`` and the same values row by row, per table entry."""
    values = np.column_stack([c["x_kN"] for c in columns])
    return {"columns": columns, "rows": list(zip(entry_names(count), values.tolist()))}


def table_1(example: StartComparison) -> dict:
    """The starts beside the paper's F1..F4, and what each start algorithm reported."""
    paper = table_vectors(TABLE_1) if example.paper_layout else None
    columns = []
    for j, name in enumerate((*START_ALGORITHMS, "cone")):
        if name not in example.starts:
            continue
        if paper is not None and name != "cone":
            columns.append({"name": f"F{j + 1}", "source": "paper", "x_kN": paper[j].ravel()})
        x = example.starts[name].x
        columns.append({"name": name, "source": "twin", "x_kN": _kN(example, x)})
    starts = []
    for name, start in example.starts.items():
        raw = start.raw if start.raw is not None else start.x
        starts.append(
            {
                "name": name,
                "raw_norm_kN": float(np.linalg.norm(_kN(example, raw))),
                "norm_kN": float(np.linalg.norm(_kN(example, start.x))),
                "margin": start.margin,
                "iterations": start.iterations,
                "wall_time_s": start.wall_time_s,
                "message": start.message,
            }
        )
    return {**_columns_table(columns, example.problem.count), "starts": starts}


def table_2(example: StartComparison) -> dict:
    """Where paper-flow stops beside the paper's Fopt1..Fopt4, and the optimum x*."""
    paper = table_vectors(TABLE_2) if example.paper_layout else None
    columns = []
    for j, name in enumerate(START_ALGORITHMS):
        if (name, "paper-flow") not in example.runs:
            continue
        if paper is not None:
            columns.append({"name": f"Fopt{j + 1}", "source": "paper", "x_kN": paper[j].ravel()})
        end = example.runs[name, "paper-flow"].result.x
        columns.append({"name": name, "source": "paper-flow", "x_kN": _kN(example, end)})
    columns.append({"name": "x*", "source": "optimum", "x_kN": _kN(example, example.optimum.x)})
    spread = max(
        (
            float(np.abs(r.result.x - example.optimum.x).max())
            for (s, m), r in example.runs.items()
            if m in ("safe-flow", "newton")
        ),
        default=0.0,
    )
    return {**_columns_table(columns, example.problem.count), "spread": spread}


def iterations(example: StartComparison) -> list[dict]:
    """Per run: the run (iteration counts, times), phi - phi* at its end, the paper's time."""
    paper = {(name, "paper-flow"): time_s for name, time_s in FLOW_TIME_S.items()}
    return [
        {
            "run": run,
            "gap_end": run.result.objective - example.phi_star,
            "paper_time_s": paper.get(key),
        }
        for key, run in example.runs.items()
    ]


def paper_flow(example: StartComparison) -> dict:
    """paper-flow from starts pulled further inside, and from the paper's own Table 1 vectors."""
    scale = example.problem.scale
    margins = [
        {"name": name, "runs": [example.margin_runs[name, s].result for s in MARGIN_SHARES]}
        for name in dict.fromkeys(n for n, _ in example.margin_runs)
    ]
    tables = []
    for label, start in example.table_starts.items():
        j = int(label[1:]) - 1
        f = table_vectors(TABLE_1)[j] * 1e3 / scale
        fopt = table_vectors(TABLE_2)[j] * 1e3 / scale
        pf = example.table_runs[label, "paper-flow"]
        tables.append(
            {
                "label": label,
                "projection": float(np.abs(start.x - f).max()),
                "paper_flow": pf,
                "to_fopt": float(np.abs(pf.result.x - fopt).max()),
                "safe_flow": example.table_runs.get((label, "safe-flow")),
            }
        )
    return {
        "shares": MARGIN_SHARES,
        "smallest_margin_kN": float(example.optimum.cone_margins_N.min()) / 1e3,
        "margins": margins,
        "tables": tables,
    }


def checks(problem, vectors: list[VectorCheck], phi_star: float, phi_star_half: float) -> dict:
    """Equilibrium, the single-entry fixes, cones and phi of every printed vector."""
    G = printed_G(problem)
    unbalanced = []
    for c in vectors:
        if c.balances_to_rounding:
            continue
        flipped = c.w.copy()
        flipped[3] = -flipped[3]
        unbalanced.append(
            {
                "check": c,
                "mx_flipped_ratio": float(
                    np.max(np.abs(c.wrench["printed"] - flipped) / c.rounding_bound)
                ),
                "fixes": single_entry_fixes(G, c.x, c.w, count=2),
            }
        )
    by_label = {c.label: c for c in vectors}
    claims = [
        {"start": name, "claim": claim, "check": by_label[f"Fopt{j + 1}"]}
        for j, (name, claim) in enumerate(OBJECTIVE_ABOUT.items())
    ]
    return {
        "rows": ROWS,
        "vectors": vectors,
        "w": WRENCH_kN,
        "w_mx_flipped": -WRENCH_kN[3],
        "mu": MU,
        "half_mu": MU / 2,
        "slack": ROUNDING_SLACK,
        "rounding_bound": vectors[0].rounding_bound,
        "unbalanced": unbalanced,
        "claims": claims,
        "claimed_values": sorted(set(OBJECTIVE_ABOUT.values())),
        "phi_star": phi_star,
        "phi_star_half": phi_star_half,
    }


def experiment(comparison: ExperimentComparison, figure: str | None) -> dict:
    """Table 3 beside the twin's optimum, what each set of normal forces holds, Figure 15."""
    problem = comparison.optimum.problem
    weight = float(np.linalg.norm(problem.wrench_N[:3])) / 1e3
    opt = comparison.optimum.normal_forces_N / 1e3

    def forces(measured, fnopt, twin) -> dict:
        return {
            "measured": measured,
            "fnopt": fnopt,
            "twin": twin,
            "twin_minus_fnopt": twin - fnopt,
            "measured_minus_twin": measured - twin,
        }

    clamps = [
        {
            "name": problem.names[i],
            "angle_deg": comparison.scenario.angles_deg[i],
            "upper": bool(problem.frames.positions[i, 2] > 0),
            **forces(MEASURED_FN_kN[i], SIMULATED_FNOPT_kN[i], opt[i]),
        }
        for i in range(problem.count)
    ]
    total = forces(MEASURED_FN_kN.sum(), SIMULATED_FNOPT_kN.sum(), opt.sum())
    holding = [
        {
            "label": label,
            "sum_kN": float(comparison.normal_sets_N[label].sum()) / 1e3,
            "share": check.factor,
            "weight_kN": check.factor * weight,
            "mu_needed": comparison.holding_mu[label],
        }
        for label, check in comparison.holding.items()
    ]
    pairs = [
        (problem.names[i], problem.names[j])
        for i in range(problem.count)
        for j in range(i + 1, problem.count)
        if abs(opt[i] - opt[j]) < 1e-6
    ]
    return {
        "scenario": comparison.scenario,
        "problem": problem,
        "force_kN": problem.wrench_N[:3] / 1e3,
        "moment_kNm": problem.wrench_N[3:] / 1e3,
        "weight_kN": weight,
        "clamps": clamps,
        "total": total,
        "least_total_kN": comparison.least_total_N / 1e3,
        "holding": holding,
        "results": comparison.results,
        "measured_kN": MEASURED_FN_kN,
        "symmetric_pairs": pairs,
        "figure": figure,
        "paper_iterations": EXPERIMENT_ITERATIONS_ABOUT,
        "paper_time_s": EXPERIMENT_TIME_S,
    }


def timing_context(timings) -> dict | None:
    """The flows' times as the benchmarks measured them (``benchmarks/figures.json``, a
    :class:`twin.timings.Timings`): ranges over the saved runs with the machine, never one
    run's own time; None when no run is saved."""
    from ..timings import MissingFigure

    if timings is None:
        return None
    try:
        safe = timings.span("solve_speed", "safe-flow [ms]")
        newton = timings.span("solve_speed", "newton cold [ms]")
        paper = timings.span("solve_speed", "paper-flow [ms]")
    except MissingFigure:
        return None
    return {"safe_flow": safe.text(".0f", "ms"), "newton": newton.text(".2f", "ms"),
            "paper_flow": paper.text(".0f", "ms"),
            "runs": f"{safe.runs} run" + ("" if safe.runs == 1 else "s"), "machine": safe.machine}


def render(result, figure_links: dict[str, str], experiment_link: str | None, command: str,
           timings=None) -> str:
    """The whole document as Markdown (``result``: a :class:`~.reproduce.Reproduction`;
    ``timings``: the benchmarks' saved figures, quoted as ranges, or None for no times)."""
    example = result.example
    problem = example.problem
    found = {"example": findings.example_findings(example), "checks": None, "experiment": None}
    context = {
        "command": command,
        "problem": problem,
        "w_kN": problem.wrench_N / 1e3,
        "unit": problem.force_unit,
        "example": example,
        "table_1": table_1(example),
        "table_2": table_2(example),
        "iterations": iterations(example),
        "tolerance": TOLERANCE,
        "flow_iterations_about": FLOW_ITERATIONS_ABOUT,
        "figures": figure_links,
        "paper_flow": paper_flow(example),
        "checks": None,
        "experiment": None,
        "findings": found,
        "timings": timing_context(timings),
    }
    if result.checks:
        found["checks"] = findings.checks_findings(result.checks, example, result.phi_star_half_mu)
        context["checks"] = checks(
            problem, result.checks, example.phi_star, result.phi_star_half_mu
        )
    if result.experiment is not None:
        found["experiment"] = findings.experiment_findings(result.experiment)
        context["experiment"] = experiment(result.experiment, experiment_link)
    return render_template(TEMPLATE, **context).rstrip("\n") + "\n"
