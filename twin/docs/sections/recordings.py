"""docs/recordings.md: the committed recordings, their sizes and what they hold."""

from __future__ import annotations

import numpy as np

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
                      "steps (`angle_deg` timeline, in degrees): the fixture turns, forces, "
                      "pressures and arm poses per angle",
    }
    rows = [[f"`{s.file}`", f"`{s.scenario.removesuffix('.toml')}`", what[s.file],
             _size(runs, s.file)] for s in SHIPPED]
    return md_table(["file", "scenario", "what it shows", "size"], rows, "|---|---|---|---:|")


def _shipped(runs, file: str):
    """The outcomes a shipped recording records (computed, not read from the file)."""
    from ...record.shipped import SHIPPED

    item = next(s for s in SHIPPED if s.file == file)
    return runs.shipped(item)


def _over(statics) -> list[tuple[str, float]]:
    return [(n, p) for n, p, s in zip(statics.names, statics.pressure_Pa,
                                      statics.supply_pressure_Pa) if p > s]


def _span(values, spec: str) -> str:
    lo, hi = format(min(values), spec), format(max(values), spec)
    return lo if lo == hi else f"{lo} to {hi}"


@section("recordings-colours")
def recordings_colours(runs) -> str:
    """The one meaning of each colour in every recording (twin.record.colors.MEANINGS)."""
    from ...record.colors import MEANINGS

    rows = [[colour, meaning] for colour, meaning in MEANINGS]
    return (md_table(["colour", "means, in every recording"], rows, "|---|---|") + "\n"
            "Plot lines are the one exception: their colours name the clamps, and each plot's "
            "legend says which.")


@section("rec-paper-15t")
def rec_paper(runs) -> str:
    """The caption of paper-15t.rrd."""
    (outcome,) = _shipped(runs, "paper-15t.rrd")
    r, st = outcome.result, outcome.statics
    over = _over(st)
    supply = float(st.supply_pressure_Pa.max()) / 1e5
    lower = [n for n, g in zip(st.names, _groups(runs, outcome)) if g == "lower"]
    loads = [r.normal_forces_N[list(st.names).index(n)] / 1e3 for n, _ in over]
    mid = [(n, p) for n, p, s in zip(st.names, st.pressure_Pa, st.supply_pressure_Pa)
           if 0.5 * s < p <= s]
    text = (
        f"The verdict: **{_headline(outcome)}**. The paper's 15 t part, drawn with gravity along "
        f"+Z0 (see \"Which way is up\"), the arms posed under it: the clamps "
        f"{', '.join(n.split('_')[1] for n, _ in over)} are under the part and carry "
        f"{_span(loads, '.0f')} kN; their arms are red: their cylinders need "
        f"{_span([p / 1e5 for _, p in over], '.1f')} bar against the {supply:g} bar supply (the "
        "red bars above the grey supply band)."
    )
    if mid:
        text += (" " + ", ".join(f"{n.replace('_', ' ')} needs {p / 1e5:.1f} bar" for n, p in mid)
                 + " (blue); the other arms little (light grey-blue).")
    text += (f" Every force is close to its friction cone ({_span(100 * r.cone_use, '.0f')} % "
             "cone use), so the arrows, the cones and the normal-force bars are orange. The lower "
             f"clamps in the world are {', '.join(lower)}.")
    return text


def _groups(runs, outcome):
    from ...record.paths import groups
    from ...record.world import reference_gravity, up

    return groups(outcome.problem.frames.positions, up(reference_gravity(outcome.scenario)[0]))


def _headline(outcome) -> str:
    from ...record.verdict import verdict

    return verdict("solve", outcome).headline


@section("rec-paper-15t-safe-flow")
def rec_safe_flow(runs) -> str:
    """The caption of paper-15t-safe-flow.rrd."""
    from ...record.shipped import SHIPPED

    item = next(s for s in SHIPPED if s.file == "paper-15t-safe-flow.rrd")
    (outcome,) = _shipped(runs, item.file)
    timeline, tick = item.screenshot_at
    return (f"The same load solved by the paper's gradient flow, shown at {timeline} {tick} (the "
            "time cursor): the cyan arrows are the iterate, the others the optimum; the plots on "
            "the right are the paper's Figures 8a to 8c (the upper and lower clamps' normal "
            f"forces, and the objective in the next tab) over all "
            f"{thousands(outcome.result.iterations)} iterations.")


@section("rec-experiment-2t")
def rec_experiment(runs) -> str:
    """The caption of experiment-2t.rrd."""
    (outcome,) = _shipped(runs, "experiment-2t.rrd")
    r, st = outcome.result, outcome.statics
    order = np.argsort(-r.normal_forces_N)
    top = order[:2]
    supply = float(st.supply_pressure_Pa.max()) / 1e5
    return (
        f"The verdict: **{_headline(outcome)}**. The 2 t part on the same ring, gravity along "
        f"-Z0. The two bottom clamps ({' and '.join(st.names[i].split('_')[1] for i in top)}) "
        f"carry {_span([r.normal_forces_N[i] / 1e3 for i in top], '.1f')} kN each at "
        f"{_span([100 * r.cone_use[i] for i in top], '.0f')} % cone use; their cylinders need "
        f"{_span([st.pressure_Pa[i] / 1e5 for i in top], '.1f')} bar of {supply:g} (blue arms), "
        f"the others at most {max(st.pressure_Pa[i] for i in order[2:]) / 1e5:.1f} bar (light "
        "grey-blue)."
    )


@section("rec-experiment-2t-rolling")
def rec_rolling(runs) -> str:
    """The caption of experiment-2t-rolling.rrd."""
    from ...record.shipped import SHIPPED, angles

    item = next(s for s in SHIPPED if s.rolling_step_deg is not None)
    found = _shipped(runs, item.file)
    timeline, tick = item.screenshot_at
    k = int(np.flatnonzero(np.isclose(angles(item), tick))[0])
    o = found[k]
    i = int(np.argmax(o.result.normal_forces_N))
    return (
        f"The roll at {tick} deg (scrub the `{timeline}` timeline, in degrees): the fixture has "
        f"turned with the part, gravity still points down, {o.statics.names[i]} is now at the "
        f"bottom with {o.result.normal_forces_N[i] / 1e3:.1f} kN and "
        f"{o.statics.pressure_Pa[i] / 1e5:.1f} bar; the plots show every clamp's normal force "
        "and pressure over the whole roll, named by clamp in their legends."
    )


@section("rec-hold-2t")
def rec_hold(runs) -> str:
    """The caption of `twin hold scenarios/experiment-2t.toml --from-solve --rrd ...`."""
    from ...record.verdict import verdict

    result = runs.hold_from_solve("experiment-2t")
    supply = runs.outcome("experiment-2t").statics.supply_pressure_Pa
    stick = [n.split("_")[1] for n, s in zip(result.names, result.states) if s == "stick"]
    slip = [n.split("_")[1] for n, s in zip(result.names, result.states) if s == "slip"]
    return (
        f"The verdict: **{verdict('hold', result, supply).headline}**. The 2 t part at the "
        "optimizer's own pressures (`record_hold(path, twin.hold(...))`): clamps "
        f"{', '.join(stick)} stick, {', '.join(slip)} slip on their cones (magenta pads); the "
        f"part moves by at most {1e3 * result.pad_displacement_m:.2f} mm at a pad."
    )
