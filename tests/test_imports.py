"""No import circles among twin's modules (twin.devtools.imports), and the checker itself."""

import subprocess
import sys
import textwrap

from twin.devtools import imports


def test_no_module_of_twin_is_in_an_import_circle():
    """Every circle in twin's import graph is reported; any outside KNOWN_CIRCLES fails."""
    edges = imports.graph()
    found = imports.circles(edges)
    report = [" -> ".join(imports.cycle_path(c, edges)) for c in found]
    unknown = [r for c, r in zip(found, report) if not imports.is_known(c)]
    assert not unknown, "import circles:\n" + "\n".join(report)


def test_no_module_imports_from_a_layer_above_its_own():
    """docs/ARCHITECTURE.md's layers (twin.devtools.imports.LAYERS) hold: nothing imports up."""
    up = imports.upward(imports.graph())
    assert not up, "imports from a lower layer to a higher one (fix them, or the layers):\n" + \
        "\n".join(f"{a} -> {b}" for a, b in up)


def test_the_layers_named_in_the_issue_import_one_way():
    """problem -> closure (the squeeze) and never back; pipeline -> objectives, the comparison
    above both; solvers -> initial and never back."""
    edges = imports.graph()
    reach = _reachable(edges)
    for low, high in [("twin.closure", "twin.problem"), ("twin.closure", "twin.feasibility"),
                      ("twin.problem", "twin.feasibility"), ("twin.objectives", "twin.pipeline"),
                      ("twin.pipeline", "twin.comparison"), ("twin.initial", "twin.solvers"),
                      ("twin.core", "twin.solvers")]:
        assert high not in reach[low], f"{low} reaches {high}"
    assert "twin.closure" in reach["twin.problem"] and "twin.core" in reach["twin.closure"]


def _reachable(edges):
    out = {}
    for start in edges:
        seen, stack = set(), [start]
        while stack:
            for w in edges[stack.pop()]:
                if w not in seen:
                    seen.add(w)
                    stack.append(w)
        out[start] = seen
    return out


def test_the_checker_finds_a_circle_through_a_lazy_import_and_skips_type_checking(tmp_path):
    """A made-up package: a -> b at the top, b -> a inside a function (a circle); c -> a under
    TYPE_CHECKING only (no edge); d imports its own package's __init__ through a sibling."""
    root = tmp_path / "twin"
    (root / "sub").mkdir(parents=True)
    files = {
        "__init__.py": "",
        "a.py": "from . import b\n",
        "b.py": "def later():\n    from .a import thing\n",
        "c.py": textwrap.dedent("""\
            from typing import TYPE_CHECKING
            if TYPE_CHECKING:
                from .a import thing
            """),
        "sub/__init__.py": "from .d import x\n",
        "sub/d.py": "from ..e import y\n",
        "e.py": "import twin.sub\n",
    }
    for name, text in files.items():
        (root / name).write_text(text)
    edges = imports.graph(root)
    assert edges["twin.a"] == {"twin.b"} and edges["twin.b"] == {"twin.a"}
    assert edges["twin.c"] == set()
    assert edges["twin.sub.d"] == {"twin.e"} and edges["twin.e"] == {"twin.sub"}
    found = imports.circles(edges)
    assert ["twin.a", "twin.b"] in found
    assert ["twin.e", "twin.sub", "twin.sub.d"] in found
    assert imports.cycle_path(["twin.a", "twin.b"], edges) == ["twin.a", "twin.b", "twin.a"]


def test_the_command_reports_and_exits_zero_on_known_circles_only():
    run = subprocess.run([sys.executable, "-m", "twin.devtools.imports"], check=False,
                         capture_output=True,
                         text=True)
    assert run.returncode == 0, run.stdout + run.stderr
    assert "0 not known" in run.stdout and "0 upward imports" in run.stdout
