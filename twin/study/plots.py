"""One figure per study type (matplotlib, Agg: ``Figure`` objects, no pyplot state).

:func:`plot_study` picks the figure by ``study.type`` and writes a PNG. Forces
are drawn in kN, pressures in bar (gauge), as an engineer reads them; the
table keeps SI.
"""

from __future__ import annotations

from pathlib import Path

import pandas as pd
from matplotlib import rc_context
from matplotlib.figure import Figure

from ..io import save_figure
from .kinds import extension
from .plot_lines import plot_friction, plot_rolling, plot_sweep, plot_tolerance
from .plot_maps import plot_clamp_failure, plot_layout
from .spec import Study

PLOTS = {
    "rolling": plot_rolling,
    "friction": plot_friction,
    "clamp-failure": plot_clamp_failure,
    "tolerance": plot_tolerance,
    "layout": plot_layout,
    "sweep": plot_sweep,
}
"""Figure function per study type."""


def plot_study(study: Study, table: pd.DataFrame, summary: dict, path: str | Path) -> Path:
    """Draw the study type's figure and write it (its type from the suffix, atomically).

    Text is drawn as given (no mathtext): a clamp name or label with ``$`` is not a formula.
    """
    with rc_context({"text.parse_math": False}):
        fig = Figure(figsize=(9, 6.5), layout="constrained")
        kind = extension(study.type)
        draw = PLOTS[study.type] if kind is None else kind.plot
        draw(study, table, summary, fig)
        title = study.file.study.description or study.name
        fig.suptitle(title, fontsize=10)
        return save_figure(fig, path, dpi=110)
