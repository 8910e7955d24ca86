"""The paper's numbers as data, their checks, the reproduction and its document."""

from __future__ import annotations

from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np
import pytest

import twin
from twin.cli import main
from twin.holding import least_total_normal_force
from twin.paper import (
    check_tables,
    check_vector,
    corrected_printed_G,
    printed_G,
    printed_magnitudes,
    reproduce,
    single_entry_fixes,
)
from twin.paper.data import (
    TABLE_1,
    TABLE_1_ROWS,
    TABLE_2,
    TABLE_2_ROWS,
    WRENCH_kN,
    format_printed,
    table_vectors,
)
from twin.paper.document import render
from twin.paper.reproduce import EXPERIMENT_FIGURE, FIGURE_FILES

ROOT = Path(__file__).resolve().parents[1]
PAPER = ROOT / "scenarios" / "paper-15t.toml"
EXPERIMENT = ROOT / "scenarios" / "experiment-2t.toml"


@pytest.fixture(scope="module")
def paper():
    return twin.load_scenario(PAPER).problem()


@pytest.fixture(scope="module")
def experiment():
    return twin.load_scenario(EXPERIMENT)


@pytest.fixture(scope="module")
def checks(paper):
    return {c.label: c for c in check_tables(paper)}


@pytest.fixture(scope="module")
def reproduction(tmp_path_factory):
    """One full `twin reproduce` run into a temporary directory (no safe-flow from the tables).

    About 20 s: the tests that use it are marked slow.
    """
    out = tmp_path_factory.mktemp("repro")
    return reproduce(
        twin.load_scenario(PAPER),
        twin.load_scenario(EXPERIMENT),
        out=out,
        progress=False,
        table_safe_flow=False,
    )


@pytest.fixture(scope="module")
def quick():
    """`twin reproduce` with one start (SQP), nothing written: every section, in about 2 s."""
    return reproduce(
        twin.load_scenario(PAPER),
        twin.load_scenario(EXPERIMENT),
        out=None,
        progress=False,
        table_safe_flow=False,
        starts=("sqp",),
    )


# --- the data ----------------------------------------------------------------------
@pytest.mark.parametrize("values, printed", [(TABLE_1, TABLE_1_ROWS), (TABLE_2, TABLE_2_ROWS)])
def test_tables_read_back_to_the_printed_rows(values, printed):
    """Every table row, printed the paper's way, gives back the row as the text has it."""
    for row, text in printed.items():
        assert "".join(format_printed(v) for v in values[row]) == text, row


def test_printed_g_matches_the_paper_frames(paper):
    """The printed magnitudes are |G| of the paper's frames to rounding, with the same zeros."""
    magnitudes = printed_magnitudes()
    assert magnitudes.shape == (6, 24)
    np.testing.assert_array_equal(magnitudes == 0, np.abs(paper.G) < 1e-12)
    assert np.abs(magnitudes - np.abs(paper.G)).max() < 0.0055  # 0.6947 vs 0.7


def test_copy_error_is_only_contact_4_x_moments(paper):
    """Printed and corrected G differ only in column 10's moment rows (contact 4's x), by sign."""
    diff = printed_G(paper) != corrected_printed_G(paper)
    rows, cols = np.nonzero(diff)
    assert set(cols) == {10} and set(rows) <= {3, 4, 5}
    np.testing.assert_allclose(printed_G(paper)[3:, 10], -corrected_printed_G(paper)[3:, 10])


# --- the checks of the printed vectors ------------------------------------------------
def test_geometric_wrench_is_the_sum_of_forces_and_moments(paper, checks):
    """G f of a printed vector equals sum_i (f_i, r_i x f_i) built from the contact frames."""
    f = checks["F1"].x
    forces = paper.to_object_frame(f * 1e3 / paper.scale) / 1e3
    moments = np.cross(paper.frames.positions, forces)
    np.testing.assert_allclose(
        checks["F1"].wrench["geometric"], np.concatenate([forces.sum(0), moments.sum(0)]), atol=1e-9
    )


def test_f1_balances_w_only_under_the_defective_printed_g(checks):
    """F1 balances w to 0.05 under the printed G; without its copy error M_Y is 1.26 off."""
    c = checks["F1"]
    assert np.abs(c.residual("printed")).max() < 0.05
    assert c.residual("corrected")[4] == pytest.approx(1.263, abs=0.01)
    assert c.balances_to_rounding and c.inside_cones


@pytest.mark.parametrize("label", ["F2", "F4", "Fopt4"])
def test_other_balanced_vectors(checks, label):
    """F2, F4 and Fopt4 balance w under the printed G within 0.14 kN (to rounding)."""
    assert np.abs(checks[label].residual("printed")).max() < 0.14
    assert checks[label].balances_to_rounding


@pytest.mark.parametrize("label", ["F3", "Fopt3"])
def test_f3_balances_w_only_with_mx_minus_2(checks, label):
    """F3 and Fopt3: G f - w is -4 kN m in M_X and rounding elsewhere, i.e. they carry M_X = -2."""
    r = checks[label].residual("printed")
    assert r[3] == pytest.approx(-4.0, abs=0.03)
    assert np.abs(np.delete(r, 3)).max() < 0.05
    assert not checks[label].balances_to_rounding


@pytest.mark.parametrize(
    "label, entries, values",
    [
        ("Fopt1", {"f5z", "f6z"}, {"f5z": 84.59, "f6z": 8.55}),
        ("Fopt2", {"f7z", "f8z"}, {"f7z": 60.87, "f8z": 12.21}),
    ],
)
def test_single_typos_of_fopt1_and_fopt2(paper, checks, label, entries, values):
    """Fopt1 balances only with f6z = 8.55 (or f5z = 84.59), Fopt2 with f7z = 60.87 (or f8z)."""
    c = checks[label]
    fixes = single_entry_fixes(printed_G(paper), c.x, c.w, count=2)
    assert {f.entry for f in fixes} == entries
    for fix in fixes:
        assert fix.corrected == pytest.approx(values[fix.entry], abs=0.01)
        assert fix.residual_after < 0.25 and fix.residual_before > 3.9


def test_fopt4_contact_4_is_outside_its_cone(checks):
    """Fopt4's contact 4 has |f_t| / f_z = 8.4, 21 times what mu = 0.4 allows; phi is infinite."""
    c = checks["Fopt4"]
    assert c.worst_contact == 4
    assert c.cone_use[3] * 0.4 == pytest.approx(8.39, abs=0.01)
    assert c.phi == np.inf


def test_other_reading_of_table_1_f6z_unbalances_f2(paper):
    """Reading Table 1's f6z row as 26.75, 1.59 leaves F2 50 kN off along contact 6's normal."""
    x = table_vectors(TABLE_1)[1].copy()
    x[5, 0] = 1.59
    c = check_vector(paper, "F2'", x)
    normal6 = printed_G(paper)[:3, 15]  # contact 6's normal column, as printed (0, -0.3, 0.95)
    np.testing.assert_allclose(c.residual("printed")[:3], -50.0 * normal6, atol=0.05)
    assert c.cone_use[5] > 10


def test_reported_objectives_are_below_every_feasible_phi(quick, checks):
    """'About 320' and 'about 350' lie below phi*; every feasible printed vector has phi >= phi*."""
    phi_star = quick.example.phi_star
    assert phi_star == pytest.approx(469.6046, abs=1e-3)
    for c in checks.values():
        if c.inside_cones:
            assert c.phi > phi_star
    assert 350 < phi_star
    # at mu/2 the optimum and Fopt3 come close to the paper's 320
    assert quick.phi_star_half_mu <= checks["Fopt3"].phi_half_mu == pytest.approx(320.37, abs=0.01)


# --- the reproduction -----------------------------------------------------------------------
@pytest.mark.slow
def test_every_start_reaches_the_same_optimum(reproduction):
    """From every start safe-flow and newton reach the same objective to 1e-6 relative."""
    study = reproduction.example
    assert set(study.starts) == {"penalty", "lagrange", "sqp", "ga", "cone"}
    for name in study.starts:
        for method in ("safe-flow", "newton"):
            run = study.runs[name, method]
            assert run.result.converged, (name, method)
            assert run.result.objective == pytest.approx(study.phi_star, rel=1e-6)


@pytest.mark.slow
def test_paper_flow_stops_honestly(reproduction):
    """paper-flow never reports convergence it did not reach: its end is inside every cone."""
    study = reproduction.example
    for name in study.starts:
        result = study.runs[name, "paper-flow"].result
        assert result.status in ("converged", "left-cone", "max-iterations")
        assert result.inside_cones
        assert result.objective >= study.phi_star


def test_iteration_counts_read_the_history(quick):
    """The counted iteration is the first one meeting each test, and no earlier one does."""
    study = quick.example
    run = study.runs["sqp", "safe-flow"]
    phi = np.asarray(run.result.history.objective)
    k = run.optimum_iteration
    assert phi[k] - study.phi_star <= 1e-6 * study.phi_star < phi[k - 1] - study.phi_star
    j = run.paper_tol_iteration
    assert abs(phi[j] - phi[j - 1]) < 1e-3 and np.all(np.abs(np.diff(phi[:j])) >= 1e-3)


@pytest.mark.slow
def test_figures_are_written(reproduction):
    """Six PNG figures are written, each readable and not blank."""
    assert len(reproduction.figures) == 6
    for path in reproduction.figures:
        assert path.stat().st_size > 10_000
        image = plt.imread(path)
        assert image.ndim == 3 and image.std() > 0.01


@pytest.mark.slow
def test_document_links_figures_and_reports_the_checks(reproduction):
    """The document links every figure by a working relative path and states phi* and the checks."""
    doc = reproduction.document
    text = doc.read_text()
    assert f"{reproduction.example.phi_star:.4f} kN" in text
    for path in reproduction.figures:
        link = path.relative_to(doc.parent).as_posix()
        assert f"]({link})" in text
    for heading in (
        "Table 1 analogue",
        "Table 2 analogue",
        "Checks of the paper's printed numbers",
        "The 2 t experiment",
    ):
        assert heading in text
    assert str(WRENCH_kN[2]) in text


@pytest.mark.slow
def test_reproduce_cli_on_another_layout(tmp_path, capsys):
    """`twin reproduce` on the 2 t layout (not the paper's) skips the paper checks, exits 0."""
    code = main(["reproduce", str(EXPERIMENT), "--no-experiment", "--no-progress", "--out",
                 str(tmp_path)])
    assert code == 0
    text = (tmp_path / "paper-reproduction.md").read_text()
    assert "Checks of the paper's printed numbers" not in text and "(paper)" not in text
    assert "phi* =" in capsys.readouterr().out
    assert len(list((tmp_path / "figures").glob("paper_*.png"))) == 5


# --- the document (templates) -----------------------------------------------------------
def links(result) -> tuple[dict, str | None]:
    """The figure links the document would get, without drawing the figures."""
    figures = {FIGURE_FILES[n][1]: f"figures/{FIGURE_FILES[n][0]}" for n in result.example.starts}
    experiment = None if result.experiment is None else f"figures/{EXPERIMENT_FIGURE[0]}"
    return figures, experiment


def markdown_tables(text: str) -> list[list[str]]:
    """Every Markdown table of the text, as its lines."""
    tables, current = [], []
    for line in text.splitlines() + [""]:
        if line.startswith("|"):
            current.append(line)
        elif current:
            tables.append(current)
            current = []
    return tables


def cells(line: str) -> int:
    """Cells of a table line; an escaped '\\|' is inside a cell."""
    return line.replace("\\|", "").count("|") - 1


def test_document_states_every_section_with_its_numbers(quick, experiment):
    """Every section renders; numbers sit in their rows; tables are well formed; one end newline."""
    figures, figure15 = links(quick)
    text = render(quick, figures, figure15, "twin reproduce")
    for heading in (
        "## What is reproduced and what is not",
        "## Table 1 analogue: the starts",
        "## Table 2 analogue: where the flows end",
        "## Iterations",
        "## Figures 8 to 11 analogues",
        "## How far the flow as written gets",
        "## Checks of the paper's printed numbers",
        "### Equilibrium: G f - w for every printed vector",
        "### What would balance the unbalanced vectors",
        "### Cones and objective of every printed vector",
        "### The reported objective values",
        "## The 2 t experiment (Section 5, Table 3, Figure 15)",
    ):
        assert f"\n{heading}\n" in text, heading
    assert f"phi* = {quick.example.phi_star:.4f} kN" in text
    rows = {line.split(" | ")[0]: line for line in text.splitlines() if line.startswith("| ")}
    equilibrium = text.split("### Equilibrium")[1].split("###")[0].splitlines()
    for c in quick.checks:
        row = next(line for line in equilibrium if line.startswith(f"| {c.label} | "))
        assert f" {c.rounding_ratio('printed'):.1f} | " in row
        assert row.endswith("| yes |" if c.balances_to_rounding else "| **no** |")
    # the least total normal force, from the holding program directly
    least, _ = least_total_normal_force(experiment.problem())
    assert f"can hold w at all is {least / 1e3:.3f} kN." in text
    assert "| sum |  |  | 16.957 | 15.162 |" in rows["| sum"]
    for title, link in figures.items():
        assert f"![{title}]({link})" in text
    for table in markdown_tables(text):
        assert len({cells(line) for line in table}) == 1, table[0]
        assert set(table[1]) <= set("|:- "), table[1]
    assert "\n\n\n" not in text and text.endswith(".png)\n")


def test_document_off_the_paper_layout():
    """On another layout there are no paper columns or checks, and no experiment section."""
    result = reproduce(
        twin.load_scenario(EXPERIMENT), None, out=None, progress=False, starts=("sqp",)
    )
    text = render(result, *links(result), "twin reproduce scenarios/experiment-2t.toml")
    assert "(paper)" not in text and "Checks of the paper's printed numbers" not in text
    assert "## The 2 t experiment" not in text and "From the paper's own Table 1" not in text
    assert "| entry [kN] | sqp (twin) |" in text
    assert "Generated by `twin reproduce scenarios/experiment-2t.toml`" in text
