"""Map figures: lost clamp x clamp (clamp failure) and the layout parameters (layout search)."""

from __future__ import annotations

import matplotlib
import numpy as np

from .plot_style import BAR, KN, axis_label, nice, no_data
from .summary import clamp_columns, column, floats


def plot_clamp_failure(study, table, summary, fig):
    col = column(study, "failed_clamp")
    quantity, scale, unit = (
        ("pressure_Pa", BAR, "bar")
        if clamp_columns(table, "pressure_Pa")
        else ("normal_N", KN, "kN")
    )
    clamps = [c.rsplit(".", 1)[0] for c in clamp_columns(table, quantity)]
    failed = sorted(table[col].unique())
    grid = np.full((len(failed), len(clamps)), np.nan)
    held = []
    for i, value in enumerate(failed):
        rows = table[table[col] == value]
        held.append(bool(rows["holds"].astype(bool).all()))
        for j, c in enumerate(clamps):
            values = floats(rows[f"{c}.{quantity}"])
            if np.isfinite(values).any():
                grid[i, j] = np.nanmax(values) / scale
    ax = fig.subplots()
    cmap = matplotlib.colormaps["viridis"].with_extremes(bad="0.85")
    image = ax.imshow(np.ma.masked_invalid(grid), cmap=cmap, aspect="auto")
    for i in range(len(failed)):
        for j in range(len(clamps)):
            text = "lost" if np.isnan(grid[i, j]) else f"{grid[i, j]:.1f}"
            ax.text(
                j,
                i,
                text,
                ha="center",
                va="center",
                fontsize=7,
                color="k" if np.isnan(grid[i, j]) or grid[i, j] > np.nanmean(grid) else "w",
            )
    ax.set_xticks(range(len(clamps)), clamps, rotation=45, fontsize=8)
    ax.set_yticks(
        range(len(failed)),
        [
            ("none lost" if v == 0 else f"clamp_{v} lost") + ("" if h else "  FAILS")
            for v, h in zip(failed, held)
        ],
        fontsize=8,
    )
    fig.colorbar(image, ax=ax, label=f"worst {quantity.split('_')[0]} over the load cases [{unit}]")


def plot_layout(study, table, summary, fig):
    search = summary.get("search", {})
    params = search.get("parameters", [])
    ax = fig.subplots()
    if len(params) != 2 or "grid_best" not in search:
        no_data(ax, search.get("message", "layout plot needs two layout parameters"))
        return
    from .layout import layout_scores

    scores = layout_scores(study, table)
    a, b = params
    pivot = scores.assign(value=np.where(scores["valid"], scores["worst"], np.nan)).pivot(
        index=b, columns=a, values="value"
    )
    scale, unit = (BAR, "bar") if search["objective"].endswith("_Pa") else (KN, "kN")
    mesh = ax.pcolormesh(
        pivot.columns,
        pivot.index,
        np.ma.masked_invalid(pivot.to_numpy() / scale),
        shading="nearest",
        cmap="viridis_r",
    )
    fig.colorbar(
        mesh, ax=ax, label=f"worst {nice(search['objective'])} over the load cases [{unit}]"
    )
    marks = [
        ("grid_best", "o", "w", "grid best"),
        ("refined", "*", "r", "Nelder-Mead"),
        ("base_layout", "x", "k", "base layout"),
    ]
    for key, marker, color, name in marks:
        if key in search:
            p = search[key]
            ax.plot(
                p[a],
                p[b],
                marker=marker,
                color=color,
                mec="k",
                ms=11,
                ls="none",
                label=f"{name}: {p['worst'] / scale:.2f} {unit}",
            )
    for p in search.get("candidates", []):
        ax.plot(
            p[a],
            p[b],
            marker="D",
            mfc="none",
            color="m",
            ms=9,
            ls="none",
            label=f"candidate ({p[a]:g}, {p[b]:g}): {p['worst'] / scale:.2f} {unit}",
        )
    ax.set_title(
        f"white: clamps closer than {study.file.search.min_gap_deg:g} deg, or a load case not held",
        fontsize=8,
    )
    ax.set_xlabel(axis_label(study, a))
    ax.set_ylabel(axis_label(study, b))
    fig.legend(fontsize=8, loc="outside lower center", ncol=3)
