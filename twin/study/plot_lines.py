"""Line figures: a quantity against one study variable (rolling, friction, tolerance, sweep)."""

from __future__ import annotations

import numpy as np

from .plot_style import BAR, KN, axis_label, nice, no_data, per_clamp, supply_bar
from .summary import clamp_columns, column, floats


def plot_rolling(study, table, summary, fig):
    x = column(study, "roll_deg")
    axes = fig.subplots(2, 1, sharex=True)
    per_clamp(axes[0], table, x, "normal_N", KN, "normal force [kN]")
    per_clamp(axes[1], table, x, "pressure_Pa", BAR, "cylinder pressure [bar]")
    supply = supply_bar(table)
    if supply is not None:
        axes[1].axhline(supply, color="r", lw=1, label=f"supply {supply:.1f} bar")
    axes[0].legend(ncol=5, fontsize=7, loc="upper right")
    axes[1].set_xlabel(axis_label(study, x))
    axes[1].set_xticks(np.arange(0, 361, 45))


def plot_friction(study, table, summary, fig):
    mu = column(study, "fixture.mu")
    axes = fig.subplots(1, 2)
    has_p = "peak_pressure_Pa" in table
    for part in summary.get("parts", []):
        key = {
            v.column: part[v.column] for v in study.variables if v.column != mu and v.column in part
        }
        name = (
            ", ".join(f"{axis_label(study, k)} = {v:g}" for k, v in key.items()) or study.base.name
        )
        held = part["smallest_mu_held_in_grid"]
        verdict = (
            f"holds from mu = {held:g}"
            if held is not None
            else "does not hold at any mu of the grid"
        )
        verdict += f" (cones alone: mu > {part['smallest_mu_cones']:.1g})"
        (line,) = axes[0].plot(
            part["mu"], np.array(part["peak_normal_N"]) / KN, marker="o", label=f"{name}: {verdict}"
        )
        if has_p and part["peak_pressure_Pa"] is not None:
            axes[1].plot(
                part["mu"],
                np.array(part["peak_pressure_Pa"]) / BAR,
                marker="o",
                color=line.get_color(),
                label=name,
            )
        if held is not None and held > min(part["mu"]):
            for ax in axes:
                ax.axvline(held, color=line.get_color(), ls=":", lw=1.2)
    axes[0].set_ylabel("peak normal force [kN]")
    axes[0].legend(fontsize=7)
    if has_p:
        axes[1].set_ylabel("peak cylinder pressure [bar]")
        supply = supply_bar(table)
        if supply is not None:
            axes[1].axhline(supply, color="r", lw=1, label=f"supply {supply:.1f} bar")
        axes[1].legend(fontsize=7)
    else:
        no_data(axes[1], "no pressures ([run] arms = false)")
    for ax in axes:
        ax.set_xlabel(axis_label(study, mu))
        ax.grid(alpha=0.3)


DEFLECTIONS = (
    ("swing_rad", "swing joint [deg]", np.degrees(1.0)),
    ("adapt_rad", "adapt joint [deg]", np.degrees(1.0)),
    ("tilt_rad", "tilt joint [deg]", np.degrees(1.0)),
    ("felt_m", "felt (< 0: compressed) [mm]", 1e3),
)
"""Arm deflections drawn by the tolerance figure: column, label, factor from SI."""


def _x_values(study, table, x):
    """The x column and its label; lengths in mm."""
    text = axis_label(study, x)
    if x.endswith("_m"):
        return floats(table[x]) * 1e3, text.replace("[m]", "[mm]")
    return floats(table[x]), text


def plot_tolerance(study, table, summary, fig):
    x = study.variables[0].column
    others = [v.column for v in study.variables[1:]]
    shown = [
        d
        for d in DEFLECTIONS
        if clamp_columns(table, d[0])
        and np.nanmax(np.abs(np.stack([floats(table[c]) for c in clamp_columns(table, d[0])])))
        > 1e-9
    ]
    peak = "peak_pressure_Pa" if "peak_pressure_Pa" in table else "peak_normal_N"
    axes = np.atleast_1d(fig.subplots(1 + len(shown), 1, sharex=True))
    groups = list(table.groupby(others, sort=True)) if others else [((), table)]
    styles = ["-", "--", ":", "-."]
    names = {"-": "solid", "--": "dashed", ":": "dotted", "-.": "dash-dot"}
    legend_title = []
    for g, (key, rows) in enumerate(groups):
        rows = rows.sort_values(x)
        key = key if isinstance(key, tuple) else (key,)
        name = ", ".join(f"{axis_label(study, o)} = {k:g}" for o, k in zip(others, key))
        legend_title.append(f"{names[styles[g % 4]]}: {name}")
        xs, xlabel = _x_values(study, rows, x)
        scale = BAR if peak.endswith("Pa") else KN
        axes[0].plot(
            xs,
            floats(rows[peak]) / scale,
            marker="o",
            ms=3,
            ls=styles[g % 4],
            color="k",
            label=name or None,
        )
        for ax, (quantity, _, factor) in zip(axes[1:], shown):
            for c, col in enumerate(clamp_columns(rows, quantity)):
                ax.plot(
                    xs,
                    floats(rows[col]) * factor,
                    ls=styles[g % 4],
                    color=f"C{c}",
                    label=col.rsplit(".", 1)[0] if g == 0 else None,
                )
    axes[0].set_ylabel(f"{nice(peak)} [{'bar' if peak.endswith('Pa') else 'kN'}]")
    if others:
        axes[0].legend(fontsize=7)
    for ax, (_, label, _) in zip(axes[1:], shown):
        ax.set_ylabel(label, fontsize=8)
    if shown:
        axes[1].legend(
            fontsize=6, ncol=4, title="; ".join(legend_title) if others else None, title_fontsize=6
        )
    for ax in axes:
        ax.grid(alpha=0.3)
    axes[-1].set_xlabel(xlabel)


def plot_sweep(study, table, summary, fig):
    x = study.variables[0].column
    ax = fig.subplots()
    per_clamp(ax, table.sort_values(x), x, "normal_N", KN, "normal force [kN]")
    ax.set_xlabel(axis_label(study, x))
    ax.legend(ncol=4, fontsize=7)
