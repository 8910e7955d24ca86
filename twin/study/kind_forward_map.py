"""Study type ``forward-map``: held or slipping over a pressure scale and the friction coefficient.

The optimizer's pressures are those of the study's **base** scenario (its mu, its load): what
the shop sets. Each case scales them by ``forward.pressure_scale`` (typically 0.5 to 1.5) and
checks them with the forward twin (:func:`twin.hold`) at its own ``fixture.mu`` (the friction
the pads actually have) and load. The map gives each combination's verdict (held, moved,
end_stop, indeterminate, not_held) and, when not held for lack or excess of pressure, which
side fails: under-pressure (lambda_max < 1, the load wins) and over-pressure (lambda_min > 1,
the pressures push the part out: the swings' circumferential push grows with the pressure)
are coloured apart.

Summary: per mu the range of pressure scales of the grid that are held, the scales that fail
by under- and by over-pressure, and whether the optimizer's own point (scale 1, the base mu)
is held.
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from ..errors import TwinError
from ..forward.columns import design_pressures, hold_columns
from .summary import column, floats

SCALE, MU = "forward.pressure_scale", "fixture.mu"


def evaluate(group):
    """Forward checks of the group's cases at the scaled design pressures."""
    from ..arm import FixtureArms
    from ..forward import forward_options, hold

    design = design_pressures(group.base)
    results = []
    arms = FixtureArms.from_scenario(group.fixture)
    scale = forward_options(group.fixture).pressure_scale
    with group.stages("forward"):
        for k in range(len(group.cases)):
            if design is None:
                results.append("the optimizer cannot hold the base scenario's load")
                continue
            pressures, chambers = design
            gravity = None if group.gravity_mps2 is None else group.gravity_mps2[k]
            try:
                results.append(hold(group.fixture, scale * pressures, chambers=chambers,
                                    wrench_N=group.wrenches_N[k], gravity_mps2=gravity, arms=arms))
            except TwinError as exc:
                results.append(str(exc))
    return hold_columns(group.cases, group.inputs, results, group.clamp_names)


CLASSES = (
    ("over-pressure: no force state balances the load", "#7b5ea7"),
    ("under-pressure: the load wins", "#d9534f"),
    ("no equilibrium reached (statically admissible)", "#f4a6a6"),
    ("at an end stop", "#8c6d46"),
    ("indeterminate: within the verdict margin", "#f7e08c"),
    ("moved beyond the position tolerance", "#f0ad4e"),
    ("held", "#5cb85c"),
)
"""The map's classes (index = the value drawn) and colours."""


def _class(verdict: str, side: str) -> float:
    if side == "over-pressure":
        return 0.0
    if side == "under-pressure":
        return 1.0
    return float({"not_held": 2, "end_stop": 3, "indeterminate": 4, "moved": 5,
                  "held": 6}.get(verdict, np.nan))


def _grid(study, table):
    sc, mu = column(study, SCALE), column(study, MU)
    scales = np.unique(floats(table[sc]))
    mus = np.unique(floats(table[mu]))
    cls = np.full((len(mus), len(scales)), np.nan)
    factor = np.full_like(cls, np.nan)
    for _, row in table.iterrows():
        i = int(np.searchsorted(mus, float(row[mu])))
        j = int(np.searchsorted(scales, float(row[sc])))
        cls[i, j] = _class(str(row["verdict"]), str(row["failing_side"]))
        value = row["lambda_max"]
        factor[i, j] = np.nan if value is None or pd.isna(value) else float(value)
    return scales, mus, cls, factor


def summarise(study, table) -> dict:
    scales, mus, cls, _ = _grid(study, table)
    per_mu = []
    for i, mu in enumerate(mus):
        ok = [float(s) for j, s in enumerate(scales) if cls[i, j] == 6.0]
        under = [float(s) for j, s in enumerate(scales) if cls[i, j] == 1.0]
        over = [float(s) for j, s in enumerate(scales) if cls[i, j] == 0.0]
        per_mu.append({"mu": float(mu), "least_scale_held": ok[0] if ok else None,
                       "largest_scale_held": ok[-1] if ok else None, "scales_held": ok,
                       "scales_under_pressure": under, "scales_over_pressure": over})
    base_mu = float(study.base.fixture.mu)
    design = next((e for e in per_mu if np.isclose(e["mu"], base_mu)), None)
    return {"forward_map": per_mu, "design_mu": base_mu,
            "design_held": None if design is None else 1.0 in design["scales_held"]}


def plot(study, table, summary, fig):
    from matplotlib.colors import BoundaryNorm, ListedColormap
    from matplotlib.patches import Patch

    scales, mus, cls, factor = _grid(study, table)
    ax = fig.subplots()
    colours = [c for _, c in CLASSES]
    ax.pcolormesh(scales, mus, cls, cmap=ListedColormap(colours),
                  norm=BoundaryNorm(np.arange(len(CLASSES) + 1) - 0.5, len(CLASSES)),
                  shading="nearest")
    if np.isfinite(factor).sum() > 3 and len(scales) > 1 and len(mus) > 1:
        lines = ax.contour(scales, mus, factor, levels=[1.0, 1.25, 1.5], colors="k",
                           linewidths=0.8)
        ax.clabel(lines, fmt=lambda v: f"lambda_max {v:g}", fontsize=7)
    ax.plot([1.0], [summary["design_mu"]], "w*", markersize=14, markeredgecolor="k")
    present = {int(v) for v in cls[np.isfinite(cls)].ravel()}
    handles = [Patch(facecolor=c, edgecolor="0.4", label=label)
               for k, (label, c) in enumerate(CLASSES) if k in present]
    handles.append(plt_star())
    ax.legend(handles=handles, loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=7,
              frameon=False)
    ax.set_xlabel("pressure scale on the optimizer's pressures [-]")
    ax.set_ylabel("friction coefficient mu [-]")
    ax.set_title("forward twin verdicts; held: an equilibrium within the position tolerance,\n"
                 "every joint within travel, the load inside [lambda_min, lambda_max] with the "
                 "verdict margin", fontsize=8)


def plt_star():
    from matplotlib.lines import Line2D

    return Line2D([], [], marker="*", color="w", markeredgecolor="k", markersize=12,
                  linestyle="", label="the optimizer's pressures at the design mu")


def _ranges(values: list[float]) -> str:
    return f"x{values[0]:.3g} to x{values[-1]:.3g}" if values else "none"


def lines(summary) -> list[str]:
    out = []
    for e in summary.get("forward_map", []):
        lo, hi = e["least_scale_held"], e["largest_scale_held"]
        held = (f"held at pressure scales x{lo:.3g} to x{hi:.3g} ({len(e['scales_held'])} grid "
                "points)" if lo is not None else "not held at any scale")
        under = e.get("scales_under_pressure", [])
        over = e.get("scales_over_pressure", [])
        out.append(f"mu = {e['mu']:.3g}: {held}; under-pressure {_ranges(under)}, "
                   f"over-pressure {_ranges(over)}")
    if summary.get("design_held") is not None:
        out.append(f"the optimizer's pressures at the design mu {summary['design_mu']:g}: "
                   + ("held" if summary["design_held"] else "NOT held"))
    return out
