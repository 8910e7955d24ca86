"""twin/fmu/ has one import direction (issue 24): model description -> sources -> build ->
checks -> documentation, then the builder, the master and the system package on top.

Every import among its modules, those inside functions included, goes from a module to one
listed before it in ``ORDER``; so there is no circle, and a new import against the
direction fails here naming the pair.
"""

from __future__ import annotations

import ast
from pathlib import Path

import twin.fmu

FMU = Path(twin.fmu.__file__).parent
ORDER = ["variables", "plant", "motion", "description", "ctable", "cfixture", "sources",
         "compiler", "native", "host", "crosscheck", "platforms", "documentation", "models",
         "build", "cosim", "ssp"]
"""The layers, lowest first (``__init__`` re-exports from the top)."""


def _imports(path: Path) -> set[str]:
    """The twin.fmu modules ``path`` imports, at any depth of its code."""
    found = set()
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.ImportFrom):
            if node.level == 1:  # from .x import ... / from . import x
                names = [node.module] if node.module else [a.name for a in node.names]
            elif node.level == 0 and (node.module or "").startswith("twin.fmu."):
                names = [node.module.split(".")[2]]
            elif node.level == 2 and (node.module or "").startswith("fmu."):
                names = [node.module.split(".")[1]]
            else:
                continue
            found.update(n.split(".")[0] for n in names)
        elif isinstance(node, ast.Import):
            found.update(a.name.split(".")[2] for a in node.names
                         if a.name.startswith("twin.fmu."))
    return found


def test_every_module_is_in_a_layer():
    modules = {p.stem for p in FMU.glob("*.py")} - {"__init__"}
    assert modules == set(ORDER), f"add {sorted(modules - set(ORDER))} to ORDER"


def test_imports_go_one_way():
    """No module imports one above it (so no circle among them)."""
    rank = {name: i for i, name in enumerate(ORDER)}
    against = []
    for name in ORDER:
        for target in _imports(FMU / f"{name}.py"):
            if target in rank and rank[target] >= rank[name]:
                against.append(f"{name} imports {target}")
    assert not against, against


def test_the_pythonfmu_backend_is_gone():
    """No module, test or dependency of the retired backend is left."""
    import importlib.metadata

    for gone in ("bindings", "templates", "patch", "core", "pressures", "slave"):
        assert not (FMU / f"{gone}.py").exists(), gone
    for path in FMU.glob("*.py"):
        assert "pythonfmu" not in path.read_text().replace("pythonfmu backend", ""), path
    try:
        requires = importlib.metadata.requires("twin") or []
    except importlib.metadata.PackageNotFoundError:
        requires = []
    assert not [r for r in requires if r.startswith("pythonfmu")]
