"""The docs generator (twin docs): regions, the comparison with a tolerance, the saved timings,
and the committed docs against a fresh run (slow), which a hand-edited number fails."""

from __future__ import annotations

import json
import shutil

import pytest

from twin import timings
from twin.cli import main
from twin.docs import compare, regions, registry
from twin.docs import generator as generate

# --- regions ---------------------------------------------------------------------------------


def _doc(*parts: str) -> str:
    return "# Title\n\nhand-written text 1.5 kN\n\n" + "\n".join(parts) + "\nthe end\n"


def test_fill_replaces_only_the_named_regions_and_keeps_the_markers():
    text = _doc(regions.wrap("a", "old a 1"), "between", regions.wrap("b", "old b 2"))
    filled = regions.fill(text, {"a": "new a 3\n\n| x |\n"})
    assert regions.bodies(filled) == {"a": "new a 3\n\n| x |\n", "b": "old b 2\n"}
    assert filled.startswith("# Title\n\nhand-written text 1.5 kN\n\n")
    assert "between" in filled and filled.endswith("the end\n")
    assert regions.fill(filled, {"a": "new a 3\n\n| x |"}) == filled  # idempotent


@pytest.mark.parametrize("broken, reason", [
    ("<!-- twin-docs a: x -->\nbody\n", "no end marker"),
    ("body\n<!-- /twin-docs a -->\n", "without its start"),
    (("<!-- twin-docs a: x -->\n<!-- twin-docs b: x -->\n<!-- /twin-docs b -->\n"
     "<!-- /twin-docs a -->\n"), "before another region"),
    ("<!-- twin-docs a: x -->\n<!-- /twin-docs b -->\n", "its own marker"),
    (regions.wrap("a", "1") + regions.wrap("a", "2"), "more than once"),
])
def test_a_broken_region_is_an_error_naming_the_file(broken, reason):
    with pytest.raises(regions.RegionError, match=reason) as caught:
        regions.find(broken, "docs/x.md")
    assert "docs/x.md" in str(caught.value)


def test_reflow_wraps_prose_but_not_tables_code_or_commands():
    long = "word " * 40 + "`twin check-forces scenarios/experiment-2t.toml --normal-forces-kN 1,2`"
    table = "| a | b |\n|---|---|\n| " + "x " * 80 + "|"
    text = regions.reflow(f"{long}\n\n{table}\n\n```bash\n{'y ' * 80}\n```\n- {long}\n")
    lines = text.splitlines()
    assert all(len(line) <= 100 for line in lines if not line.startswith(("|", "y", "  `")))
    assert "`twin check-forces scenarios/experiment-2t.toml --normal-forces-kN 1,2`" in text
    assert table in text and f"{'y ' * 80}" in text
    assert any(line.startswith("  ") for line in lines)  # a list item's continuation


# --- the comparison --------------------------------------------------------------------------

def test_numbers_are_read_as_the_docs_print_them():
    words, numbers = compare.split("13,240 iterations, clamp_3 at -6.202 bar, KKT 6.4e-14 (x50)")
    assert numbers == ["13,240", "-6.202", "6.4e-14"]
    assert compare.value("13,240") == 13240 and compare.last_unit("6.4e-14") == pytest.approx(1e-15)
    assert compare.last_unit("2.73") == pytest.approx(0.01) and compare.last_unit("7") == 1
    assert "clamp_3" in words[1]


def test_the_default_tolerance_fails_a_number_edited_by_one_digit():
    fresh = "peak 2.733 bar at 13,660 iterations"
    assert compare.differences(fresh, fresh) == []
    (found,) = compare.differences("peak 2.734 bar at 13,660 iterations", fresh)
    assert (found.committed, found.fresh) == ("2.734", "2.733") and "peak" in found.context
    assert compare.differences("peak 2.733 bar at 13,600 iterations", fresh)


def test_a_stated_tolerance_lets_a_number_move_within_it_only():
    loose = compare.Tolerance(rel=0.05)
    assert not compare.differences("13,240 iterations", "13,660 iterations", loose)
    assert compare.differences("11,760 iterations", "13,660 iterations", loose)
    one_digit = compare.Tolerance(units=1)
    assert not compare.differences("2.74", "2.73", one_digit)
    assert compare.differences("2.75", "2.73", one_digit)


def test_changed_words_are_a_difference_too():
    (found,) = compare.differences("leaves clamp_8's cone at 215", "leaves clamp_6's cone at 215")
    assert "clamp_8" in found.committed and "clamp_6" in found.fresh


# --- the benchmarks' saved figures -----------------------------------------------------------

class _Args:
    save, quick = True, False


def test_saved_runs_are_quoted_as_ranges_with_the_machine(tmp_path, capsys):
    path = tmp_path / "figures.json"
    for value in (0.31, 0.23, 0.27):
        timings.save(_Args(), "solve_speed", {"newton cold [ms]": value}, path)
    quick = _Args()
    quick.quick = True
    timings.save(quick, "solve_speed", {"newton cold [ms]": 99.0}, path)  # never saved
    assert "not saved" in capsys.readouterr().out
    data = json.loads(path.read_text())
    assert len(data["solve_speed"]) == 3 and data["solve_speed"][0]["machine"] == timings.machine()
    span = timings.Timings(path).span("solve_speed", "newton cold [ms]")
    assert (span.low, span.high, span.runs) == (0.23, 0.31, 3)
    assert span.text(".2f", "ms") == "0.23 to 0.31 ms"
    ratio = timings.Timings(path).derived("solve_speed", lambda f: 2 * f["newton cold [ms]"])
    assert ratio.text(".2f") == "0.46 to 0.62"
    with pytest.raises(timings.MissingFigure, match="--save"):
        timings.Timings(path).span("roll_speed", "wall [s]")


def test_only_the_last_runs_per_machine_are_kept(tmp_path):
    path = tmp_path / "figures.json"
    for k in range(timings.KEEP + 3):
        timings.save(_Args(), "b", {"t [s]": float(k)}, path)
    runs = json.loads(path.read_text())["b"]
    assert [r["figures"]["t [s]"] for r in runs] == list(map(float, range(3, timings.KEEP + 3)))


# --- generation on a small tree --------------------------------------------------------------

@pytest.fixture
def toy(tmp_path, monkeypatch):
    """A project tree with one region, and a registry holding one section that counts its
    calls (so a run computes each section once)."""
    calls = []

    def make(runs):
        calls.append(runs.root)
        return "answer 42.0 kN\n"

    monkeypatch.setattr(generate, "SECTION_MODULES", ())
    monkeypatch.setattr(registry, "SECTIONS", {})
    monkeypatch.setattr(generate, "SECTIONS", registry.SECTIONS)
    registry.section("toy")(make)
    root = tmp_path / "root"
    (root / "docs").mkdir(parents=True)
    (root / "README.md").write_text(_doc(regions.wrap("toy", "answer 41.0 kN")))
    (root / "docs" / "other.md").write_text("# no regions\n")
    return root, calls


def test_generate_fills_the_regions_in_place_or_into_another_tree(toy, tmp_path):
    root, calls = toy
    out = tmp_path / "out"
    done = generate.generate(root, out, progress=False)
    assert regions.bodies((out / "README.md").read_text())["toy"] == "answer 42.0 kN\n"
    assert "41.0" in (root / "README.md").read_text()  # the source tree is left alone
    (found,) = generate.compare_trees(root, out)
    assert (found.committed, found.fresh) == ("41.0", "42.0") and "README.md [toy]" in found.where
    generate.generate(root, progress=False)
    assert generate.check(root, progress=False) == [] and len(calls) == 3
    assert out / "README.md" in done.written


def test_a_region_without_a_section_is_an_error(toy):
    root, _ = toy
    (root / "docs" / "other.md").write_text(regions.wrap("nobody", "x"))
    with pytest.raises(generate.GeneratorError, match="'nobody' has no section"):
        generate.generate(root, progress=False)


def test_twin_docs_check_exits_1_listing_the_difference(toy, capsys):
    root, _ = toy
    assert main(["docs", "--root", str(root), "--check", "--quiet"]) == 1
    assert "'41.0' where a fresh run says '42.0'" in capsys.readouterr().out
    assert main(["docs", "--root", str(root), "--quiet"]) == 0
    assert main(["docs", "--root", str(root), "--check", "--quiet"]) == 0


def test_every_region_in_the_docs_has_a_section_and_every_section_a_place(root):
    files = generate.markdown_files(root)
    placed = generate.placements(files)
    names = {n for found in placed.values() for n in found}
    for name, item in generate.load_sections().items():
        assert item.document is not None or name in names, f"section {name} is placed nowhere"
        assert item.summary, f"section {name} has no docstring"


# --- the committed docs against a fresh run --------------------------------------------------

@pytest.mark.slow
def test_the_committed_docs_quote_todays_runs(root, tmp_path):
    """`twin docs` into a temporary tree: every number of every region and document of the
    committed README.md and docs/*.md within its section's tolerance; then the same check on a
    copy with one number edited by hand fails, naming it."""
    fresh = tmp_path / "fresh"
    generate.generate(root, fresh, progress=False)
    found = generate.compare_trees(root, fresh)
    assert not found, "run `twin docs`:\n" + "\n".join(map(str, found))

    edited = tmp_path / "edited"
    (edited / "docs").mkdir(parents=True)
    for rel in generate.markdown_files(root):
        shutil.copy(root / rel, edited / rel)
    readme = (edited / "README.md").read_text()
    body = regions.bodies(readme)["objectives"]
    assert "| 12.262 |" in body
    (edited / "README.md").write_text(regions.fill(
        readme, {"objectives": body.replace("| 12.262 |", "| 12.263 |", 1)}))
    (difference,) = generate.compare_trees(edited, fresh)
    assert difference.committed == "12.263" and difference.fresh == "12.262"
    assert difference.where == "README.md [objectives]"


def test_residuals_match_within_a_factor_of_ten_only_where_stated():
    assert not compare.differences("KKT 6.4e-14", "KKT 2.1e-14", compare.RESIDUALS)
    assert compare.differences("KKT 6.4e-14", "KKT 2.1e-12", compare.RESIDUALS)
    assert compare.differences("KKT 6.4e-14", "KKT 2.1e-14")
    assert compare.differences("phi 469.6046", "phi 469.6047", compare.RESIDUALS)
