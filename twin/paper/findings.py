"""The conclusions of the reproduction document, computed from the results (no I/O).

Each function returns the numbers behind one group of findings (``None`` for a finding
that does not apply); their wording is ``twin/data/templates/paper/findings.md.j2``.
Lists of values (iteration counts, gaps) are given whole: the template prints their span.
"""

from __future__ import annotations

import numpy as np

from .checks import ROUNDING_SLACK, VectorCheck, single_entry_fixes
from .data import (
    FLOW_ITERATIONS_ABOUT,
    FLOW_TIME_S,
    MU,
    OBJECTIVE_ABOUT,
    TABLE_2,
    TOLERANCE,
    table_vectors,
)
from .example import StartComparison
from .experiment import ExperimentComparison
from .printed_g import printed_G

EXACT_STARTS = ("penalty", "lagrange", "sqp")
"""The start algorithms that solve Eq. 5 exactly (the GA only approximately)."""


def _runs(example: StartComparison, method: str, table: bool = False) -> list:
    runs = example.table_runs if table else example.runs
    return [r.result for (s, m), r in runs.items() if m == method]


def example_findings(example: StartComparison) -> dict:
    """The starts, the flows and Newton's method."""
    phi_star = example.phi_star
    ends = [
        r.result.objective for (s, m), r in example.runs.items() if m in ("safe-flow", "newton")
    ]
    found = {
        "phi_star": phi_star,
        "starts": len(example.starts),
        "worst_relative_gap": max(abs(f - phi_star) / phi_star for f in ends),
        "eq5": None,
        "paper_flow": None,
        "safe_flow": None,
    }
    raws = {n: s.raw for n, s in example.starts.items() if s.raw is not None}
    exact = [n for n in EXACT_STARTS if n in raws]
    if exact:
        ref = raws[exact[0]]
        norm = float(np.linalg.norm(ref))
        ga = float(np.linalg.norm(raws["ga"])) if "ga" in raws else None
        found["eq5"] = {
            "names": exact,
            "norm": norm,
            "spread": max(float(np.abs(raws[n] - ref).max()) for n in exact),
            "ga_norm": ga,
            "ga_above_pct": None if ga is None else 100 * (ga / norm - 1),
        }
    left = _runs(example, "paper-flow")
    if left and all(r.status == "left-cone" for r in left):
        own = _runs(example, "paper-flow", table=True)
        found["paper_flow"] = {
            "steps": [r.iterations + 1 for r in left],
            "gaps": [r.objective - phi_star for r in left],
            "table_steps": [r.iterations + 1 for r in own],
            "table_objectives": [r.objective for r in own],
            "paper_iterations": FLOW_ITERATIONS_ABOUT,
        }
    safe = [r for (s, m), r in example.runs.items() if m == "safe-flow"]
    if safe:
        newton = _runs(example, "newton")
        found["safe_flow"] = {
            "tolerance": TOLERANCE,
            "paper_tol_iterations": [r.paper_tol_iteration for r in safe],
            "gaps_at_paper_tol": [r.gap_at_paper_tol for r in safe],
            "optimum_iterations": [r.optimum_iteration for r in safe],
            "newton_iterations": [r.iterations for r in newton],
            "paper_iterations": FLOW_ITERATIONS_ABOUT,
            "paper_times_s": list(FLOW_TIME_S.values()),
        }
    return found


def checks_findings(
    vectors: list[VectorCheck], example: StartComparison, phi_star_half: float
) -> dict:
    """The paper's printed vectors and numbers."""
    by = {c.label: c for c in vectors}
    flip = np.array([1, 1, 1, -1, 1, 1])
    mx = {
        c.label: float(np.max(np.abs(c.wrench["printed"] - c.w * flip) / c.rounding_bound))
        for c in vectors
        if not c.balances_to_rounding
    }
    mx = {label: ratio for label, ratio in mx.items() if ratio <= ROUNDING_SLACK}
    G = printed_G(example.problem)
    typos = [
        {"label": c.label, "fixes": single_entry_fixes(G, c.x, c.w, count=2)}
        for c in vectors
        if not (c.balances_to_rounding or c.label in mx)
    ]
    outside = [
        {"check": c, "tangential_ratio": float(c.cone_use.max()) * MU}  # |f_t| / f_z
        for c in vectors
        if not c.inside_cones
    ]
    exact = [s for n, s in example.starts.items() if n in EXACT_STARTS]
    table_1 = None
    if exact:
        norms = [by[f"F{j + 1}"].norm for j in range(4)]
        least = float(np.linalg.norm(exact[0].raw)) * example.problem.scale / 1e3
        table_1 = {"norms": norms, "least": least, "ratios": [n / least for n in norms]}
    fopt = table_vectors(TABLE_2) * 1e3 / example.problem.scale
    return {
        "balanced": [c.label for c in vectors if c.balances_to_rounding],
        "f1": by["F1"],
        "mx": None
        if not mx
        else {
            "labels": list(mx),
            "ratios": list(mx.values()),
            "mx": [by[label].wrench["printed"][3] for label in mx],
            "w_mx": by[next(iter(mx))].w[3],
            "w_mx_flipped": -by[next(iter(mx))].w[3],
        },
        "typos": typos,
        "outside": outside,
        "mu": MU,
        "half_mu": MU / 2,
        "table_1": table_1,
        "fopt_distances": [float(np.abs(f - example.optimum.x).max()) for f in fopt],
        "fopt_phis": [by[f"Fopt{j + 1}"].phi for j in range(4)],
        "phi_star": example.phi_star,
        "phi_star_half": phi_star_half,
        "claims": sorted(set(OBJECTIVE_ABOUT.values())),
        "near_claim": [
            c for c in vectors if c.label.startswith("Fopt") and np.isfinite(c.phi_half_mu)
        ],
    }


def experiment_findings(comparison: ExperimentComparison) -> dict:
    """The 2 t experiment."""
    problem = comparison.optimum.problem
    opt = comparison.optimum.normal_forces_N / 1e3
    lower = problem.frames.positions[:, 2] <= 0
    big = np.argsort(opt)[::-1][:2]
    fnopt = comparison.normal_sets_N["paper Fnopt"] / 1e3
    top = int(np.argmax(fnopt))
    return {
        "twin_total_kN": opt.sum(),
        "twin_lower_kN": opt[lower].sum(),
        "largest": [(problem.names[i], opt[i]) for i in big],
        "fnopt_total_kN": fnopt.sum(),
        "fnopt_largest": (problem.names[top], fnopt[top], "lower" if lower[top] else "upper"),
        "weight_kN": float(np.linalg.norm(problem.wrench_N[:3])) / 1e3,
        "mu": problem.mu,
        "least_total_kN": comparison.least_total_N / 1e3,
        "sets": {
            label: {
                "sum_kN": float(n.sum()) / 1e3,
                "share": comparison.holding[label].factor,
                "mu_needed": comparison.holding_mu[label],
            }
            for label, n in comparison.normal_sets_N.items()
        },
    }
