"""Shared pieces of the study figures: labels, units (kN, bar), per-clamp lines, the supply line."""

from __future__ import annotations

import numpy as np
import pandas as pd

from .spec import Study
from .summary import clamp_columns, floats

KN, BAR = 1e3, 1e5
"""Figures draw forces in kN and pressures in bar (gauge); the table keeps SI."""


def axis_label(study: Study, col: str) -> str:
    """The variable's ``label`` (with its unit) for a column, else the column name."""
    for v in study.variables:
        if v.column == col:
            return v.label or col
    return col


def nice(column: str) -> str:
    """``peak_pressure_Pa`` -> ``peak pressure``."""
    words = column.split("_")
    return " ".join(words[:-1] if words[-1] in ("N", "Pa", "m", "rad", "Nm") else words)


def no_data(ax, text: str) -> None:
    ax.text(0.5, 0.5, text, ha="center", va="center", transform=ax.transAxes, color="0.4")
    ax.set_xticks([]), ax.set_yticks([])


def per_clamp(ax, table, x, quantity, scale, ylabel):
    cols = clamp_columns(table, quantity)
    if not cols:
        no_data(ax, f"no {quantity} in the table ([run] arms = false)")
        return
    if not np.isfinite(np.concatenate([floats(table[c]) for c in cols])).any():
        no_data(ax, f"no case has a value of {quantity} (none is feasible)")
        return
    xs = floats(table[x])
    for c in cols:
        ax.plot(xs, floats(table[c]) / scale, lw=1.2, label=c.rsplit(".", 1)[0])
    peak = np.nanmax(np.stack([floats(table[c]) for c in cols]), axis=0) / scale
    ax.plot(xs, peak, color="k", lw=2.2, ls="--", label="peak")
    ax.set_ylabel(ylabel)
    ax.grid(alpha=0.3)


def supply_bar(table: pd.DataFrame) -> float | None:
    cols = clamp_columns(table, "supply_pressure_Pa")
    if cols:
        return float(np.nanmax(floats(table[cols[0]]))) / BAR
    p, r = clamp_columns(table, "pressure_Pa"), clamp_columns(table, "reserve_Pa")
    if p and r:
        supply = floats(table[p[0]]) + floats(table[r[0]])
        if np.isfinite(supply).any():
            return float(np.nanmedian(supply)) / BAR
    return None
