"""What each study type concludes from its table, as a JSON-ready dict.

=================  ==================================================================
``rolling``         per clamp: peak normal force and pressure over the roll, and where
``friction``        per part: smallest mu of the grid at which it holds (and every larger
                    mu does), beside the cone-only bound twin.feasibility.smallest_mu
``clamp-failure``   per lost clamp: does the rest hold every load case, worst pressures
``tolerance``       per radius deviation: peak pressure and largest arm deflections
``layout``          the layout search (:mod:`twin.study.layout`)
``sweep``           status counts only
=================  ==================================================================
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from ..feasibility import smallest_mu
from .derived import apply_fixture
from .kinds import extension
from .layout import search_layout
from .spec import Study


def clamp_columns(table: pd.DataFrame, quantity: str) -> list[str]:
    """Per-clamp columns of a quantity (``normal_N`` -> ``clamp_1.normal_N``, ...), clamp order."""
    return [c for c in table.columns if c.endswith(f".{quantity}")]


def quantities(table: pd.DataFrame) -> list[str]:
    """Every per-clamp quantity in the table (``normal_N``, ``pressure_Pa``, ...)."""
    clamps, seen = set(_clamps(table)), []
    for c in table.columns:
        head, _, quantity = c.rpartition(".")
        if head in clamps and quantity not in seen:
            seen.append(quantity)
    return seen


def _clamps(table: pd.DataFrame) -> list[str]:
    return [c[: -len(".normal_N")] for c in clamp_columns(table, "normal_N")]


def column(study: Study, field: str) -> str | None:
    """The table column of the variable with this field, or None."""
    for v in study.variables:
        if v.field == field:
            return v.column
    return None


def floats(series) -> np.ndarray:
    """A table column as a float array, missing values as NaN (for numpy and matplotlib only)."""
    return pd.to_numeric(series, errors="coerce").astype(float).to_numpy()


def _peaks(rows: pd.DataFrame, x: str | None, quantity: str) -> dict:
    out = {}
    for col in clamp_columns(rows, quantity):
        values = floats(rows[col])
        if np.isfinite(values).any():
            k = int(np.nanargmax(values))
            entry = {"max": float(values[k])}
            if x is not None:
                entry[x] = (
                    rows[x].iloc[k].item() if hasattr(rows[x].iloc[k], "item") else rows[x].iloc[k]
                )
            out[col.rsplit(".", 1)[0]] = entry
    return out


def _counts(table: pd.DataFrame) -> dict:
    return {str(k): int(v) for k, v in table["status"].value_counts().items()}


def summarise(study: Study, table: pd.DataFrame, arms: bool) -> dict:
    """The study type's conclusions (see the module doc), JSON-ready."""
    out = {
        "study": study.name,
        "type": study.type,
        "cases": len(table),
        "status": _counts(table),
        "arms": bool(arms),
        "holds_all": bool(table["holds"].astype(bool).all()),
    }
    kind = study.type
    if kind == "rolling":
        x = column(study, "roll_deg")
        out["peak_normal_N"] = _peaks(table, x, "normal_N")
        out["peak_pressure_Pa"] = _peaks(table, x, "pressure_Pa")
    elif kind == "friction":
        out["parts"] = _friction(study, table)
    elif kind == "clamp-failure":
        out["failures"] = _failures(study, table)
    elif kind == "tolerance":
        out["deviations"] = _tolerance(study, table)
    elif kind == "layout":
        out["search"] = search_layout(study, table)
    elif extension(kind) is not None:
        out.update(extension(kind).summarise(study, table))
    return out


def _others(study: Study, exclude: str) -> list[str]:
    return [v.column for v in study.variables if v.column != exclude]


def _groups(study: Study, table: pd.DataFrame, exclude: str):
    others = _others(study, exclude)
    if not others:
        yield {}, table
        return
    for key, rows in table.groupby(others, sort=True):
        key = key if isinstance(key, tuple) else (key,)
        yield dict(zip(others, [k.item() if hasattr(k, "item") else k for k in key])), rows


def _friction(study: Study, table: pd.DataFrame) -> list[dict]:
    mu_col = column(study, "fixture.mu")
    parts = []
    for key, rows in _groups(study, table, mu_col):
        rows = rows.sort_values(mu_col)
        mus, holds = floats(rows[mu_col]), rows["holds"].astype(bool).to_numpy()
        held = [m for i, m in enumerate(mus) if holds[i:].all()]
        fields = {v.field: key[v.column] for v in study.variables if v.column in key}
        scenario = apply_fixture(study.base, fields, study.links)
        parts.append(
            {
                **key,
                "smallest_mu_held_in_grid": float(held[0]) if held else None,
                "smallest_mu_cones": float(smallest_mu(scenario.problem())),
                "peak_normal_N": [float(v) for v in floats(rows["peak_normal_N"])],
                "peak_pressure_Pa": (
                    [float(v) for v in floats(rows["peak_pressure_Pa"])]
                    if "peak_pressure_Pa" in rows
                    else None
                ),
                "mu": [float(m) for m in mus],
            }
        )
    return parts


def _failures(study: Study, table: pd.DataFrame) -> list[dict]:
    col = column(study, "failed_clamp")
    out = []
    for value, rows in table.groupby(col, sort=True):
        entry = {
            "failed_clamp": int(value),
            "holds_all": bool(rows["holds"].astype(bool).all()),
            "status": _counts(rows),
        }
        for q in ("normal_N", "pressure_Pa"):
            peaks = _peaks(rows, None, q)
            if peaks:
                worst = max(peaks, key=lambda c: peaks[c]["max"])
                entry[f"worst_{q}"] = {"clamp": worst, "value": peaks[worst]["max"]}
        out.append(entry)
    return out


def _tolerance(study: Study, table: pd.DataFrame) -> list[dict]:
    x = study.variables[0].column
    out = []
    deflections = [q for q in quantities(table) if "deflection" in q or q.endswith(("_rad", "_m"))]
    for value, rows in table.groupby(x, sort=True):
        entry = {
            x: float(value),
            "holds_all": bool(rows["holds"].astype(bool).all()),
            "peak_normal_N": float(np.nanmax(floats(rows["peak_normal_N"]))),
        }
        if "peak_pressure_Pa" in rows:
            entry["peak_pressure_Pa"] = float(np.nanmax(floats(rows["peak_pressure_Pa"])))
        for q in deflections:
            values = np.concatenate([floats(rows[c]) for c in clamp_columns(rows, q)])
            if np.isfinite(values).any():
                entry[f"max_abs_{q}"] = float(np.nanmax(np.abs(values)))
        out.append(entry)
    return out
