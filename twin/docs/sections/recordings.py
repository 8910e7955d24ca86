"""docs/recordings.md: the committed recordings, their sizes and what they hold."""

from __future__ import annotations

from ..registry import section
from .common import md_table, thousands


def _size(runs, file: str) -> str:
    """The recording's size [MiB]: the one just written into the target tree, else the
    committed one."""
    for folder in (runs.out / "recordings", runs.root / "recordings"):
        path = folder / file
        if path.is_file():
            return f"{path.stat().st_size / 2**20:.1f} MiB"
    return "-"


@section("recordings-table")
def recordings_table(runs) -> str:
    """The table of the committed recordings (recordings/*.rrd)."""
    from ...record.shipped import SHIPPED

    newton = runs.solve("paper-15t")
    safe = runs.solve("paper-15t", method="safe-flow")
    experiment = runs.solve("experiment-2t")
    rolling = next(s for s in SHIPPED if s.rolling_step_deg is not None)
    what = {
        "paper-15t.rrd": f"newton from the closure start ({newton.iterations} iterations), arms "
                         "and pressures",
        "paper-15t-safe-flow.rrd": f"the paper's gradient flow (safeguarded step), all "
                                   f"{thousands(safe.iterations + 1)} iterates: Figures 8 to 11, "
                                   "live",
        "experiment-2t.rrd": f"newton ({experiment.iterations} iterations), arms and pressures",
        rolling.file: f"the ring rolls the part 0 to 360 deg in {rolling.rolling_step_deg:g} deg "
                      "steps (`roll_deg` timeline): the fixture turns, forces, pressures and arm "
                      "poses per angle",
    }
    rows = [[f"`{s.file}`", f"`{s.scenario.removesuffix('.toml')}`", what[s.file],
             _size(runs, s.file)] for s in SHIPPED]
    return md_table(["file", "scenario", "what it shows", "size"], rows, "|---|---|---|---:|")
