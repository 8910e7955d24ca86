"""The import graph of the twin package, and every circle in it.

    python -m twin.devtools.imports            # every circle and upward import; exit 1 on
                                               # one (circles in KNOWN_CIRCLES excepted)
    python -m twin.devtools.imports --graph    # also each module's imports within twin

Each module's imports within ``twin`` are read from its source (``ast``: no module is
imported, nothing runs), wherever they stand: at the top, or inside a function (an import on
first use is an import all the same, only later). Imports under ``if TYPE_CHECKING:`` are
annotations, not dependencies, and are left out. Importing ``twin.a.b`` runs ``twin/a``'s
``__init__`` first, so it is an edge to ``twin.a`` too (unless the importer lives in
``twin.a`` itself). A circle is a strongly connected component of that graph (Tarjan's
algorithm) with more than one module, or a module that imports itself; an upward import goes
from a layer of :data:`LAYERS` to a higher one.

The data flows one way (docs/ARCHITECTURE.md): the problem, the optimizer, the arm statics
and the forward twin, then the consumers; a circle says that two layers know each other.
:data:`KNOWN_CIRCLES` lists the circles known and due to go, so that the check fails on any
new one while they are being removed.
"""

from __future__ import annotations

import argparse
import ast
import sys
from collections.abc import Iterable, Iterator
from pathlib import Path

PACKAGE = "twin"
ROOT = Path(__file__).resolve().parents[1]

LAYERS: tuple[tuple[str, ...], ...] = (
    ("errors", "units", "threads", "io", "validation", "templating", "core", "progress",
     "timings"),
    ("frames", "contact", "grasp", "objective", "arm", "wall"),
    ("closure", "problem"),
    ("scenario", "feasibility", "holding", "initial"),
    ("solvers",),
    ("objectives",),
    ("bounded",),
    ("pipeline",),
    ("report", "comparison", "forward", "motion"),
    ("setpoints", "window"),
    ("dynamics",),
    ("record", "fmu", "study", "paper"),
    ("cli", "devtools", "docs"),
)
"""The layers of docs/ARCHITECTURE.md, lowest first, by top-level module of twin: a module
imports from its own layer or the ones below. A top-level module not listed here is reported
(give it a layer) but fails nothing."""

KNOWN_CIRCLES: tuple[str, ...] = ()
"""Packages whose internal circle is known and due to be removed: a circle all of whose
modules lie inside one of these is reported but does not fail the check. Empty: twin/fmu's
ring (build, native, crosscheck, documentation, models, slave) went with the fmu branch's
merge (its own order: tests/test_fmu_layers.py). Name a package here only while a circle in it
is being removed on another branch, and empty it when that branch lands."""


def module_name(path: Path, root: Path = ROOT) -> str:
    """``twin/solvers/native.py`` -> ``twin.solvers.native``; a package's ``__init__`` is the
    package."""
    parts = list(path.relative_to(root.parent).with_suffix("").parts)
    if parts[-1] == "__init__":
        parts.pop()
    return ".".join(parts)


def modules(root: Path = ROOT) -> dict[str, Path]:
    """Every module of the package: name -> source file (in regular packages only: the build
    script in twin/native, a folder of C sources, is no module of twin)."""
    def packaged(path: Path) -> bool:
        folder = path.parent
        while folder != root.parent:
            if not (folder / "__init__.py").is_file():
                return False
            folder = folder.parent
        return True

    return {module_name(p, root): p for p in sorted(root.rglob("*.py"))
            if "__pycache__" not in p.parts and packaged(p)}


def _is_type_checking(test: ast.expr) -> bool:
    return (isinstance(test, ast.Name) and test.id == "TYPE_CHECKING") or (
        isinstance(test, ast.Attribute) and test.attr == "TYPE_CHECKING")


def _import_nodes(tree: ast.AST) -> Iterator[ast.Import | ast.ImportFrom]:
    """Every import statement, at any depth, except those under ``if TYPE_CHECKING:``."""
    stack = [tree]
    while stack:
        node = stack.pop()
        if isinstance(node, ast.If) and _is_type_checking(node.test):
            stack.extend(node.orelse)
            continue
        if isinstance(node, (ast.Import, ast.ImportFrom)):
            yield node
        stack.extend(ast.iter_child_nodes(node))




def imports_of(name: str, path: Path, known: dict[str, Path]) -> set[str]:
    """The package's modules that module ``name`` (source ``path``) imports at run time."""
    package = name if path.name == "__init__.py" else name.rpartition(".")[0]
    targets: set[str] = set()
    for node in _import_nodes(ast.parse(path.read_text(), str(path))):
        if isinstance(node, ast.Import):
            names = [alias.name for alias in node.names]
        else:
            if node.level:
                base = package.split(".")
                base = base[:len(base) - node.level + 1]
                stem = ".".join(base + ([node.module] if node.module else []))
            else:
                stem = node.module or ""
            # from pkg import sub: the submodule when there is one, else the module pkg itself
            names = [f"{stem}.{alias.name}" if f"{stem}.{alias.name}" in known else stem
                     for alias in node.names]
        # a name that is no module of the source tree (the compiled twin._core) is no edge
        targets.update(t for t in names if t in known)
    # importing twin.a.b runs twin.a's __init__ first (unless the importer is inside twin.a)
    for target in list(targets):
        parts = target.split(".")
        for depth in range(1, len(parts)):
            parent = ".".join(parts[:depth])
            if parent in known and not (name == parent or name.startswith(parent + ".")):
                targets.add(parent)
    return targets


def graph(root: Path = ROOT) -> dict[str, set[str]]:
    """module -> the package's modules it imports at run time."""
    known = modules(root)
    return {name: imports_of(name, path, known) for name, path in known.items()}


def circles(edges: dict[str, set[str]]) -> list[list[str]]:
    """The strongly connected components with more than one module (Tarjan), each sorted,
    largest first."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    on_stack: set[str] = set()
    stack: list[str] = []
    found: list[list[str]] = []
    counter = 0

    def connect(v: str) -> None:
        nonlocal counter
        index[v] = low[v] = counter
        counter += 1
        stack.append(v)
        on_stack.add(v)
        for w in sorted(edges.get(v, ())):
            if w not in index:
                connect(w)
                low[v] = min(low[v], low[w])
            elif w in on_stack:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            component = []
            while True:
                w = stack.pop()
                on_stack.discard(w)
                component.append(w)
                if w == v:
                    break
            if len(component) > 1 or v in edges.get(v, ()):
                found.append(sorted(component))

    limit = sys.getrecursionlimit()
    sys.setrecursionlimit(max(limit, 10 * len(edges) + 100))
    try:
        for v in sorted(edges):
            if v not in index:
                connect(v)
    finally:
        sys.setrecursionlimit(limit)
    return sorted(found, key=lambda c: (-len(c), c))


def cycle_path(component: Iterable[str], edges: dict[str, set[str]]) -> list[str]:
    """One closed path through a circle's modules, for the message (a -> b -> ... -> a)."""
    members = set(component)
    start = min(members)
    previous: dict[str, str] = {}  # breadth first from start, back to start
    frontier = [start]
    while frontier:
        following = []
        for v in frontier:
            for w in sorted(edges[v] & members):
                if w == start:
                    path = [v]
                    while path[-1] != start:
                        path.append(previous[path[-1]])
                    return [*reversed(path), start]
                if w not in previous:
                    previous[w] = v
                    following.append(w)
        frontier = following
    return sorted(members)


def layer_of(module: str) -> int | None:
    """The layer of a module of twin (its top-level module's), or None if it has none; the
    package ``twin`` itself is layer 0."""
    parts = module.split(".")
    if len(parts) == 1:
        return 0
    for depth, names in enumerate(LAYERS):
        if parts[1] in names:
            return depth
    return None


def upward(edges: dict[str, set[str]]) -> list[tuple[str, str]]:
    """Every import from a lower layer to a higher one (both layered), sorted."""
    found = []
    for a, targets in edges.items():
        la = layer_of(a)
        for b in targets:
            lb = layer_of(b)
            if la is not None and lb is not None and lb > la:
                found.append((a, b))
    return sorted(found)


def is_known(component: Iterable[str]) -> bool:
    """True when every module of the circle lies inside one package of :data:`KNOWN_CIRCLES`."""
    return any(all(m == p or m.startswith(p + ".") for m in component) for p in KNOWN_CIRCLES)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--graph", action="store_true", help="print every module's imports")
    args = parser.parse_args(argv)
    edges = graph()
    if args.graph:
        for name in sorted(edges):
            print(f"{name}: {', '.join(sorted(edges[name])) or '-'}")
    found = circles(edges)
    new = [c for c in found if not is_known(c)]
    for component in found:
        label = "known, to be removed" if is_known(component) else "CIRCLE"
        print(f"{label}: {len(component)} modules: {' -> '.join(cycle_path(component, edges))}")
        print(f"    {', '.join(component)}")
    up = upward(edges)
    for a, b in up:
        print(f"UPWARD: {a} (layer {layer_of(a)}) imports {b} (layer {layer_of(b)})")
    for name in sorted({m.split(".")[1] for m in edges if "." in m and layer_of(m) is None}):
        print(f"note: twin.{name} has no layer in twin.devtools.imports.LAYERS")
    print(f"{len(edges)} modules, {sum(map(len, edges.values()))} imports within {PACKAGE}; "
          f"{len(found)} circles ({len(new)} not known), {len(up)} upward imports")
    return 1 if new or up else 0


if __name__ == "__main__":
    sys.exit(main())
