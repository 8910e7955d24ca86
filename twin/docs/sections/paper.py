"""The paper's reproduction: the whole docs/paper-reproduction.md, and the README's summary."""

from __future__ import annotations

import numpy as np

from ..compare import RESIDUALS
from ..registry import document, section


@document("docs/paper-reproduction.md", name="paper-reproduction", tolerance=RESIDUALS)
def paper_reproduction(runs) -> str:
    """docs/paper-reproduction.md and its figures (what `twin reproduce --out docs/` writes)."""
    from ...paper.reproduce import document_text

    docs = runs.out / "docs"
    return document_text(runs.reproduction(), docs / "figures", docs, "twin reproduce",
                         runs.timings)


@section("reproduce-summary")
def reproduce_summary(runs) -> str:
    """The README's short list of what is reproduced and what is not."""
    from ...paper.findings import example_findings

    result = runs.reproduction()
    found = example_findings(result.example)
    flow = found["paper_flow"]
    exp = result.experiment
    problem = exp.optimum.problem
    weight = float(np.linalg.norm(problem.wrench_N[:3]))
    fnopt = float(exp.normal_sets_N["paper Fnopt"].sum())
    measured = exp.holding["measured Fn"].factor
    forces = ",".join(f"{v / 1e3:.3f}" for v in exp.normal_sets_N["measured Fn"])
    return (
        "- **Reproduced:** the setup (the printed G matches the reconstructed frames, including "
        f"a copy error in it), one optimum phi* = {found['phi_star']:.4f} kN from every start.\n"
        f"- **Not reproduced, and why:** Eqs. 15 to 17 as printed step out of a friction cone "
        f"within {max(flow['steps'])} steps from every start (at most "
        f"{max(flow['table_steps'])} steps from the paper's own Table 1), so \"about "
        f"{flow['paper_iterations']} iterations\" is not what the printed method does; the four "
        "Table 2 vectors differ although the optimum is unique (early stops; one is outside its "
        "cone); the reported objective values (~320, ~350) lie below phi* (~320 matches phi at "
        f"mu/2: {result.phi_star_half_mu:.1f} kN); the 2 t experiment's simulated forces "
        f"({fnopt / 1e3:.2f} kN in total) cannot hold the {weight / 1e3:.1f} kN weight at "
        f"mu = {problem.mu:g}, whose smallest sufficient total is {exp.least_total_N / 1e3:.2f} "
        "kN.\n"
        f"  `twin check-forces scenarios/experiment-2t.toml --normal-forces-kN {forces}`\n"
        f"  says what share of the weight the measured forces hold ({100 * measured:.1f} %)."
    )
