"""`twin reproduce`: run the paper's study, check its numbers, write the document and figures.

:func:`reproduce` is the one entry point: the illustrative example of Section 4
(:mod:`.example`), the checks of Tables 1 and 2 (:mod:`.checks`, on the paper's layout
only), the 2 t experiment of Section 5 (:mod:`.experiment`), the figures (:mod:`.figures`)
and the Markdown document (:mod:`.document`, its wording in templates).
"""

from __future__ import annotations

import os
from dataclasses import dataclass, field, replace
from pathlib import Path

from .. import solve
from ..io import atomic_write_text
from .checks import VectorCheck, check_tables
from .document import render
from .example import STARTS, StartComparison, compare_starts
from .experiment import ExperimentComparison, compare_experiment
from .figures import iteration_figure

FIGURE_FILES = {
    "penalty": ("paper_fig08_penalty.png", "Figure 8 analogue: penalty-function start"),
    "lagrange": ("paper_fig09_lagrange.png", "Figure 9 analogue: Lagrange-multiplier start"),
    "sqp": ("paper_fig10_sqp.png", "Figure 10 analogue: SQP start"),
    "ga": ("paper_fig11_ga.png", "Figure 11 analogue: genetic-algorithm start"),
    "cone": ("paper_start_cone.png", "For reference: the core's max-margin cone start"),
}
EXPERIMENT_FIGURE = (
    "paper_fig15_experiment.png",
    "Figure 15 analogue: the 2 t part, penalty start",
)


@dataclass
class Reproduction:
    """What `twin reproduce` computed and wrote.

    Attributes:
        example: The illustrative example (Section 4): every start and the solves from it.
        checks: Checks of F1..F4 and Fopt1..Fopt4 (empty off the paper's layout).
        phi_star_half_mu: phi* of the same problem at mu / 2 [objective unit].
        experiment: The 2 t comparison, or None.
        figures: PNG files written.
        document: The Markdown file written (None if not written).
    """

    example: StartComparison
    checks: list[VectorCheck]
    phi_star_half_mu: float
    experiment: ExperimentComparison | None
    figures: list[Path] = field(default_factory=list)
    document: Path | None = None


def _figures(result: Reproduction, figures_dir: Path, doc_dir: Path) -> tuple[dict, str | None]:
    example = result.example
    links = {}
    for name in example.starts:
        file, title = FIGURE_FILES.get(name, (f"paper_start_{name}.png", f"start {name}"))
        runs = {
            m: example.runs[name, m].result
            for m in ("safe-flow", "newton", "paper-flow")
            if (name, m) in example.runs
        }
        path = iteration_figure(example.problem, runs, example.optimum, title, figures_dir / file)
        result.figures.append(path)
        links[title] = os.path.relpath(path, doc_dir).replace(os.sep, "/")
    experiment_link = None
    if result.experiment is not None:
        exp = result.experiment
        file, title = EXPERIMENT_FIGURE
        marks = {
            "paper Fnopt": exp.normal_sets_N["paper Fnopt"],
            "measured Fn": exp.normal_sets_N["measured Fn"],
        }
        path = iteration_figure(
            exp.optimum.problem, exp.results, exp.optimum, title, figures_dir / file, marks=marks
        )
        result.figures.append(path)
        experiment_link = os.path.relpath(path, doc_dir).replace(os.sep, "/")
    return links, experiment_link


DOCUMENT = "paper-reproduction.md"
"""The document's file name in its folder (``docs/`` for the committed one)."""
DEFAULT_OUT = Path("out") / "reproduce"
"""``twin reproduce`` writes here unless told ``--out docs/`` (so the checkout stays clean)."""


def reproduce(
    scenario,
    experiment=None,
    out: str | Path | None = DEFAULT_OUT,
    progress: bool = True,
    command: str = "twin reproduce",
    table_safe_flow: bool = True,
    starts=STARTS,
    timings="benchmarks",
    figures_dir: str | Path | None = None,
) -> Reproduction:
    """Run everything and write the document and figures.

    Args:
        scenario: The Section 4 scenario (paper-15t); the paper checks run only on its layout.
        experiment: The Section 5 scenario (experiment-2t), or None to skip it.
        out: Folder to write ``paper-reproduction.md`` and ``figures/*.png`` into (``docs``
            for the committed ones), or None to write nothing.
        progress: Show a progress bar (tqdm, on stderr).
        command: The command line named in the document.
        table_safe_flow: Also run safe-flow from the paper's Table 1 vectors (about 1 s each).
        starts: The initial-value algorithms to compare (default: the paper's four and
            ``cone``); fewer make a quick run.
        timings: The benchmarks' saved figures the document quotes for the flows' times
            (a :class:`twin.timings.Timings`; ``"benchmarks"`` reads
            ``benchmarks/figures.json``; None quotes no time).
        figures_dir: Folder of the PNG figures (default ``out/figures``).
    """
    example = compare_starts(
        scenario, starts=starts, progress=progress, table_safe_flow=table_safe_flow
    )
    problem = example.problem
    checks = check_tables(problem) if example.paper_layout else []
    half = solve(replace(problem, mu=problem.mu / 2), method="newton").objective
    comparison = compare_experiment(experiment) if experiment is not None else None
    result = Reproduction(example, checks, half, comparison)
    if out is None:
        return result
    figures = Path(out) / "figures" if figures_dir is None else Path(figures_dir)
    text = document_text(result, figures, Path(out), command, timings)
    result.document = atomic_write_text(Path(out) / DOCUMENT, text)
    return result


def document_text(result: Reproduction, figures_dir: Path, doc_dir: Path,
                  command: str = "twin reproduce", timings="benchmarks") -> str:
    """Write the figures into ``figures_dir`` and return the document's text, its links
    relative to ``doc_dir`` (the document's folder)."""
    if timings == "benchmarks":
        from ..timings import Timings

        timings = Timings()
    links, experiment_link = _figures(result, Path(figures_dir), Path(doc_dir))
    return render(result, links, experiment_link, command, timings)
