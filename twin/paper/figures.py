"""Analogues of the paper's Figures 8 to 11 and 15 (matplotlib, Agg backend, PNG).

Each figure has the paper's three panels for one start: (a) phi per iteration,
(b) the normal force of the upper clamps (Z0 > 0, the odd ones on the paper's
ring) and (c) of the lower clamps, per iteration. ``safe-flow`` is drawn solid,
``newton`` dotted and ``paper-flow`` dashed, ending in a cross at its last iterate
before it steps out of a cone. The optimum is marked: phi* as a grey line in (a), each clamp's
optimal normal force as a star at the right edge in (b) and (c). Iterations are on a
log axis (iteration + 1), since the flows take 10^4 iterations and Newton 10.
"""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np
from matplotlib.lines import Line2D

from ..problem import ForceProblem
from ..solvers import ForceResult

STYLES = {"safe-flow": "-", "newton": ":", "paper-flow": "--"}


def upper_lower(problem: ForceProblem) -> tuple[np.ndarray, np.ndarray]:
    """Indices of the upper (Z0 > 0) and lower clamps."""
    z = problem.frames.positions[:, 2]
    return np.flatnonzero(z > 0), np.flatnonzero(z <= 0)


def iteration_figure(
    problem: ForceProblem,
    results: dict[str, ForceResult],
    optimum: ForceResult,
    title: str,
    path: str | Path,
    marks: dict[str, np.ndarray] | None = None,
) -> Path:
    """Write one three-panel figure; returns its path.

    Args:
        problem: The problem (clamp names, positions, units).
        results: Solves from one start, by method name.
        optimum: The reference optimum (phi*, normal forces).
        title: Figure title.
        path: PNG file to write.
        marks: Extra normal forces to mark at the right edge, by label, each (N,) [N]
            (e.g. the paper's Fnopt and the measured Fn).
    """
    unit, scale = problem.force_unit, problem.scale
    upper, lower = upper_lower(problem)
    fig, axes = plt.subplots(1, 3, figsize=(15, 4.6), constrained_layout=True)
    colors = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    last = 1
    for method, result in results.items():
        phi = np.asarray(result.history.objective)
        k = np.arange(1, len(phi) + 1)
        last = max(last, len(phi))
        axes[0].plot(k, phi, STYLES.get(method, "-"), color="k", lw=1.2, label=method)
        if result.status == "left-cone":
            axes[0].plot(k[-1], phi[-1], "x", color="crimson", ms=9, mew=2)
        normals = np.asarray(result.history.x)[..., 0] * scale / 1e3
        for ax, group in ((axes[1], upper), (axes[2], lower)):
            for n, i in enumerate(group):
                ax.plot(
                    k, normals[:, i], STYLES.get(method, "-"), color=colors[n % len(colors)], lw=1.2
                )
                if result.status == "left-cone":
                    ax.plot(k[-1], normals[-1, i], "x", color="crimson", ms=7, mew=1.5)
    axes[0].axhline(
        optimum.objective,
        color="grey",
        lw=2,
        alpha=0.6,
        label=f"optimum phi* = {optimum.objective:.4f} {unit}",
    )
    axes[0].set_ylabel(f"objective phi (Eq. 14, evaluated in {unit})")
    axes[0].set_title("(a) objective")
    edge = last * 1.3
    axes[0].legend(fontsize=7, loc="best")
    for ax, group, name in (
        (axes[1], upper, "(b) upper clamps (Z0 > 0)"),
        (axes[2], lower, "(c) lower clamps (Z0 < 0)"),
    ):
        handles = []
        for n, i in enumerate(group):
            color = colors[n % len(colors)]
            ax.plot(edge, optimum.normal_forces_N[i] / 1e3, "*", color=color, ms=13, mec="k")
            handles.append(Line2D([], [], color=color, lw=2, label=problem.names[i]))
            for m, values in enumerate((marks or {}).values()):
                ax.plot(
                    edge * (1.5 + 0.5 * m), values[i] / 1e3, "^s"[m % 2], color=color, ms=8, mec="k"
                )
        handles.append(
            Line2D([], [], ls="", marker="*", ms=11, color="w", mec="k", label="optimum")
        )
        for m, label in enumerate(marks or {}):
            handles.append(
                Line2D([], [], ls="", marker="^s"[m % 2], ms=8, color="w", mec="k", label=label)
            )
        ax.legend(handles=handles, fontsize=7, loc="best")
        ax.set_ylabel("normal force [kN]")
        ax.set_title(name)
    for ax in axes:
        ax.set_xscale("log")
        ax.set_xlabel("iteration + 1")
        ax.grid(True, which="both", alpha=0.3)
    fig.suptitle(
        title + "   (solid: safe-flow, dotted: newton, dashed: paper-flow, "
        "x: its last iterate before it left a cone)",
        fontsize=10,
    )
    from ..io import save_figure

    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    try:
        save_figure(fig, path, dpi=110)  # atomic: a figure is replaced only by a complete one
    finally:
        plt.close(fig)
    return path
