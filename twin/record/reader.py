"""Read a recording back into plain Python: what the tests compare against the solver.

``read_rrd(path)`` gives ``{entity: {component: [(times, values), ...]}}`` with
the entity path as logged (no leading ``/``) and the component as Rerun names it
(``"Arrows3D:vectors"``, ``"Scalars:scalars"``, or the bare name of an
``AnyValues`` field such as ``"force_N"``). ``times`` maps timeline name to its
integer tick (sequence value, or nanoseconds for ``duration`` timelines) and is
``{}`` for static rows; ``values`` is a numpy array for numbers (``(n, 3)`` for
vectors, ``(n, 9)`` column-major for 3x3 matrices, see :func:`mat3x3`) and a
list of strings for text. Rows of one component are sorted: static, then by time.
"""

from __future__ import annotations

import shutil
import subprocess
import sys
from collections import defaultdict
from pathlib import Path
from typing import Any

import numpy as np
import pyarrow as pa
from rerun.chunk import RrdReader, StoreEntry

Row = tuple[dict[str, int], Any]


def _cell(column: pa.Array, row: int) -> Any:
    inner = column[row].values
    kind = inner.type
    if pa.types.is_string(kind) or pa.types.is_large_string(kind):
        return inner.to_pylist()
    if pa.types.is_fixed_size_list(kind):
        return inner.flatten().to_numpy(zero_copy_only=False).reshape(-1, kind.list_size)
    if pa.types.is_primitive(kind):
        return inner.to_numpy(zero_copy_only=False)
    return inner.to_pylist()


def read_rrd(path: str | Path, store: StoreEntry | None = None) -> dict[str, dict[str, list[Row]]]:
    """One store of an .rrd file (default: the first recording store, never the blueprint)."""
    out: dict = defaultdict(lambda: defaultdict(list))
    for chunk in RrdReader(path).stream(store=store):
        entity = chunk.entity_path.lstrip("/")
        if entity.startswith("__properties"):
            continue
        batch = chunk.to_record_batch()
        indexes, data = [], []
        for i, field in enumerate(batch.schema):
            meta = field.metadata or {}
            kind = meta.get(b"rerun:kind", b"").decode()
            column = batch.column(i)
            if kind == "index":
                ticks = column if pa.types.is_integer(column.type) else column.cast(pa.int64())
                indexes.append((field.name, ticks.to_pylist()))
            elif kind == "data":
                component = meta.get(b"rerun:component", field.name.encode()).decode()
                data.append((component, column, column.is_valid().to_pylist()))
        for row in range(batch.num_rows):
            times = {name: ticks[row] for name, ticks in indexes}
            for component, column, valid in data:
                if valid[row]:
                    out[entity][component].append((times, _cell(column, row)))
    for components in out.values():
        for rows in components.values():
            rows.sort(key=lambda r: (bool(r[0]), sorted(r[0].items())))
    return {entity: dict(components) for entity, components in out.items()}


def series(data: dict, entity: str, timeline: str, component: str = "Scalars:scalars"):
    """``(ticks (K,) int64, values (K,) float64)`` of a one-scalar-per-row series."""
    rows = [r for r in data[entity][component] if timeline in r[0]]
    return (
        np.array([r[0][timeline] for r in rows], dtype=np.int64),
        np.array([r[1][0] for r in rows], dtype=float),
    )


def mat3x3(flat: np.ndarray) -> np.ndarray:
    """Rerun stores a Mat3x3 column-major: (..., 9) -> row-major (..., 3, 3)."""
    flat = np.asarray(flat)
    return np.swapaxes(flat.reshape(flat.shape[:-1] + (3, 3)), -1, -2)


def _last_value(components: dict, key: str):
    """First value of the last row of a component, None if it was not logged."""
    return components[key][-1][1][0] if key in components else None


def read_blueprint(path: str | Path) -> dict[str, Any]:
    """The last blueprint store of a file: its views (class, origin, name), containers, the time
    panel's timeline and the panels' states (``{"time_panel": "collapsed", ...}``)."""
    stores = RrdReader(path).blueprints()
    if not stores:
        return {"present": False, "views": [], "containers": []}
    data = read_rrd(path, store=stores[-1])
    kinds = {1: "Tabs", 2: "Horizontal", 3: "Vertical", 4: "Grid"}
    views, containers = [], []

    def last(comps, key):
        return comps[key][-1][1][0] if key in comps else None

    for entity, comps in data.items():
        if entity.startswith("view/") and "ViewBlueprint:class_identifier" in comps:
            views.append(
                {
                    "class": last(comps, "ViewBlueprint:class_identifier"),
                    "origin": last(comps, "ViewBlueprint:space_origin"),
                    "name": last(comps, "ViewBlueprint:display_name"),
                }
            )
        elif entity.startswith("container/") and "ContainerBlueprint:container_kind" in comps:
            containers.append(kinds.get(int(last(comps, "ContainerBlueprint:container_kind")), "?"))
    states = {1: "hidden", 2: "collapsed", 3: "expanded"}
    panels = {}
    for panel in ("blueprint_panel", "selection_panel", "time_panel"):
        comps = data.get(panel, {})
        key = next((k for k in comps if k.endswith("Blueprint:state")), None)
        if key is not None:
            panels[panel] = states.get(int(_last_value(comps, key)), "?")
    return {
        "present": True,
        "views": views,
        "containers": containers,
        "timeline": _last_value(data.get("time_panel", {}), "TimePanelBlueprint:timeline"),
        "panels": panels,
    }


def shown_views(path: str | Path) -> list[dict[str, Any]]:
    """The views the file's default blueprint shows when it opens: every view reachable from the
    root container through the active tab of each ``Tabs`` (the others are behind a tab),
    each as ``{"class", "origin", "name"}``."""
    import uuid

    stores = RrdReader(path).blueprints()
    if not stores:
        return []
    data = read_rrd(path, store=stores[-1])

    def last(entity: str, key: str):
        comps = data.get(entity, {})
        return comps[key][-1][1] if key in comps else None

    root = last("viewport", "ViewportBlueprint:root_container")
    if root is None:
        return []
    shown, todo = [], [f"container/{uuid.UUID(bytes=bytes(np.asarray(root[0], np.uint8)))}"]
    while todo:
        entity = todo.pop(0)
        if entity.startswith("view/"):
            shown.append({"class": last(entity, "ViewBlueprint:class_identifier")[0],
                          "origin": last(entity, "ViewBlueprint:space_origin")[0],
                          "name": (last(entity, "ViewBlueprint:display_name") or [""])[0]})
            continue
        contents = [str(c).lstrip("/") for c in last(entity, "ContainerBlueprint:contents") or []]
        if int(last(entity, "ContainerBlueprint:container_kind")[0]) == 1:  # Tabs
            active = last(entity, "ContainerBlueprint:active_tab")
            contents = [str(active[0]).lstrip("/")] if active is not None else contents[:1]
        todo += contents
    return shown


def rerun_cli() -> list[str]:
    """The command that runs the ``rerun`` CLI of this environment."""
    exe = Path(sys.executable).with_name("rerun")
    if exe.exists():
        return [str(exe)]
    found = shutil.which("rerun")
    return [found] if found else [sys.executable, "-m", "rerun"]


def verify(*paths: str | Path) -> tuple[int, str]:
    """``rerun rrd verify PATHS``: (exit code, its output)."""
    done = subprocess.run(
        [*rerun_cli(), "rrd", "verify", *map(str, paths)],
        check=False,
        capture_output=True,
        text=True,
        timeout=120,
    )
    return done.returncode, (done.stdout + done.stderr).strip()
