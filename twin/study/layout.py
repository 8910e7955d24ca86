r"""Layout search: the clamp angles that minimise the worst value of a column over a load set.

A layout study varies layout parameters (clamp angles, linked so that a
parameter moves a mirror-symmetric group of clamps) and, for each layout, a set
of load cases (``search.load_cases``, e.g. roll angles). For a layout p,

.. math:: J(p) = \max_{\text{load cases } c} \ \text{objective}(p, c),

e.g. the peak cylinder pressure over all clamps and load cases. A layout counts
only if it holds every load case and no two clamps are closer than
``search.min_gap_deg``. The grid of the study gives the grid optimum; with
``refine = "nelder-mead"`` :func:`scipy.optimize.minimize` (Nelder-Mead, bounded
by the grid's extent) continues from it, each evaluation solving the layout's
load set as one batch.
"""

from __future__ import annotations

import numpy as np
import pandas as pd
from scipy.optimize import minimize

from ..errors import ScenarioError
from ..validation import parse_field_path
from .cases import Chunk
from .derived import apply_fixture
from .spec import Study
from .worker import solve_chunk


def min_gap_deg(angles_deg) -> float:
    """Smallest angle between two clamps on the ring [deg]."""
    a = np.sort(np.mod(np.asarray(angles_deg, dtype=float), 360.0))
    gaps = np.diff(np.concatenate([a, [a[0] + 360.0]]))
    return float(gaps.min())


def _parameters(study: Study):
    load = set(study.file.search.load_cases)
    return [v for v in study.variables if v.column not in load]


def _gap_of(study: Study, point: dict[str, float]) -> float:
    fields = {v.field: point[v.column] for v in _parameters(study)}
    try:
        scenario = apply_fixture(study.base, fields, study.links)
    except ScenarioError:
        return 0.0
    return min_gap_deg(scenario.angles_deg)


def layout_scores(study: Study, table: pd.DataFrame) -> pd.DataFrame:
    """Per grid layout: worst objective over its load cases, whether it holds them all, its gap."""
    search = study.file.search
    if search.objective not in table.columns:
        known = ", ".join(c for c in table.columns if c.startswith(("peak_", "total_", "max_")))
        raise ScenarioError(
            "search.objective",
            f"{search.objective!r} is not a column of the result "
            f"table (known summary columns: {known})",
        )
    columns = [v.column for v in _parameters(study)]
    data = table[columns + [search.objective, "holds"]].copy()
    data[search.objective] = data[search.objective].astype("Float64").astype(float)
    grouped = data.groupby(columns, sort=True)
    scores = pd.DataFrame(
        {
            "worst": grouped[search.objective].max(),
            "holds_all": grouped["holds"].all().astype(bool),
        }
    ).reset_index()
    scores["min_gap_deg"] = [_gap_of(study, row) for row in scores[columns].to_dict("records")]
    scores["valid"] = scores["holds_all"] & (scores["min_gap_deg"] >= search.min_gap_deg)
    return scores


def evaluate_layout(study: Study, point: dict[str, float], load_values: list[tuple]) -> float:
    """J(p) for one layout p: the worst objective over the load set (inf if it does not hold)."""
    search = study.file.search
    if _gap_of(study, point) < search.min_gap_deg:
        return np.inf
    fields = tuple(v.field for v in study.variables)
    columns = tuple(v.column for v in study.variables)
    load_cols = [c for c in columns if c in search.load_cases]
    values = []
    for load in load_values:
        row = dict(point, **dict(zip(load_cols, load)))
        values.append(tuple(row[c] for c in columns))
    chunk = Chunk(
        study.base,
        fields,
        columns,
        study.links,
        tuple(range(len(values))),
        tuple(values),
        study.file.solver,
        study.file.run.arms,
    )
    rows, _ = solve_chunk(chunk)
    if not rows["holds"].astype(bool).all():
        return np.inf
    return float(rows[search.objective].astype(float).max())


def search_layout(study: Study, table: pd.DataFrame) -> dict:
    """Grid optimum and (optionally) the Nelder-Mead refinement, as a JSON-ready dict."""
    search = study.file.search
    params = _parameters(study)
    columns = [v.column for v in params]
    scores = layout_scores(study, table)
    valid = scores[scores["valid"]]
    summary = {
        "objective": search.objective,
        "parameters": columns,
        "layouts": len(scores),
        "valid_layouts": len(valid),
    }
    if valid.empty:
        summary["message"] = (
            "no layout of the grid holds every load case with the required clamp gap"
        )
        return summary
    best = valid.loc[valid["worst"].idxmin()]
    summary["grid_best"] = {**{c: float(best[c]) for c in columns}, "worst": float(best["worst"])}
    load_cols = [v.column for v in study.variables if v.column in search.load_cases]
    mask = np.logical_and.reduce([table[c] == best[c] for c in columns])
    load_values = list(table.loc[mask, load_cols].itertuples(index=False, name=None))
    base_point = {}
    for v in params:
        try:
            base_point[v.column] = float(eval_field(study.base, v.field))
        except (KeyError, IndexError, TypeError, ValueError, ScenarioError):
            base_point = None
            break
    if base_point is not None:
        summary["base_layout"] = {
            **base_point,
            "worst": evaluate_layout(study, base_point, load_values),
        }
    if search.candidates:
        summary["candidates"] = [
            {
                **{c: float(p[c]) for c in columns},
                "worst": evaluate_layout(study, dict(p), load_values),
            }
            for p in search.candidates
        ]
    if search.refine == "nelder-mead" and all(table[c].dtype.kind == "f" for c in columns):
        summary.update(_refine(study, valid, columns, load_values))
    return summary


def _starts(valid: pd.DataFrame, count: int) -> pd.DataFrame:
    """The best grid layouts with distinct worst values (a layout's mirror twin scores the same)."""
    ranked = valid.sort_values("worst")
    distinct = ranked.loc[~ranked["worst"].round(9).duplicated()]
    return distinct.head(count)


def _refine(
    study: Study, valid: pd.DataFrame, columns: list[str], load_values: list[tuple]
) -> dict:
    """Bounded Nelder-Mead from the best few grid layouts, the simplex one grid step wide."""
    search = study.file.search
    params = _parameters(study)
    bounds = [(float(valid[c].min()), float(valid[c].max())) for c in columns]
    steps = np.array(
        [
            v.grid.step or (v.grid.stop - v.grid.start) / max(v.grid.num - 1, 1)
            if v.grid is not None
            else 0.05 * (hi - lo)
            for v, (lo, hi) in zip(params, bounds)
        ]
    )
    starts = _starts(valid, search.starts)
    budget = max(search.max_evaluations // len(starts), len(columns) + 2)
    history, best = [], None
    penalty = 1e3 * float(valid["worst"].min())

    def objective(p):
        value = evaluate_layout(study, dict(zip(columns, map(float, p))), load_values)
        history.append([*map(float, p), value])
        return value if np.isfinite(value) else penalty

    for _, start in starts.iterrows():
        x0 = np.array([float(start[c]) for c in columns])
        simplex = np.vstack([x0, x0 + np.diag(steps)])
        res = minimize(
            objective,
            x0,
            method="Nelder-Mead",
            bounds=bounds,
            options={"maxfev": budget, "initial_simplex": simplex, "xatol": 0.01, "fatol": 1.0},
        )
        if best is None or res.fun < best.fun:
            best = res
    refined = {
        **dict(zip(columns, map(float, best.x))),
        "worst": float(best.fun),
        "evaluations": len(history),
        "starts": len(starts),
        "message": str(best.message),
    }
    return {"refined": refined, "refine_history": history}


def eval_field(scenario, field: str):
    """The value of a dotted field of a scenario (``fixture.clamps[0].angle_deg``)."""
    node = scenario.model_dump()
    for piece in parse_field_path(field):
        node = node[piece]
    return node
