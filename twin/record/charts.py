"""Per-clamp bar charts and the clamp table: the numbers of one load case at a glance.

Bars stand at x = the clamp's number, read from its name (``clamp_7`` at 7, also when another
clamp is lost); a number missing from 1..N (a lost clamp, e.g. a clamp-failure case) gets a
dark grey marker below the axis (``charts/<kind>/lost_<n>``).
``charts/pressure/<clamp>``: one bar per clamp at x = its number, the cylinder's gauge pressure
[bar] in its arm's colour (:func:`~twin.record.colors.pressure_rgb`, red above the supply);
``charts/pressure/supply`` is a grey band from 0 to the supply pressure, so its top edge is the
supply line. ``charts/normal_force/<clamp>``: the normal force [force unit] in the colour of the
clamp's cone use, like its arrow. ``clamps``: a markdown table of every clamp (forces, cone
use, pressure, reserve, the arm's limits). A solve logs them static; a sequence logs one row
per load case (``rec.log`` at each tick: Rerun's bar charts take no columns), and only what
changes (positions and a colour that stays the same are static).
"""

from __future__ import annotations

import re

import numpy as np
import rerun as rr

from ..units import force_scale as unit_scale
from . import colors, paths

BAR_WIDTH = 0.7
SUPPLY_RGBA = [150, 150, 165, 70]
LOST_DEPTH = 0.06
"""A lost clamp's marker reaches this share of the chart's scale below the axis."""


def clamp_numbers(names) -> tuple[list[int], list[int]]:
    """(the number of each clamp, the numbers missing from 1..largest): ``clamp_7`` is 7. Names
    that do not all end in distinct numbers are numbered 1..N in order, with none missing."""
    found = [re.search(r"(\d+)$", str(n)) for n in names]
    numbers = [int(m[1]) for m in found if m]
    if len(numbers) != len(names) or len(set(numbers)) != len(numbers) or min(numbers) < 1:
        return list(range(1, len(names) + 1)), []
    return numbers, sorted(set(range(1, max(numbers) + 1)) - set(numbers))


def _bar(value: float, number: int, rgb, offset: float = 0.0,
         width: float = BAR_WIDTH) -> rr.BarChart:
    """One bar centred on x = number + offset (Rerun's abscissa is a bar's left edge)."""
    return rr.BarChart([value], abscissa=[number + offset - width / 2], widths=[width], color=rgb)


def pressure_bars(pressure_Pa, supply_Pa) -> list[tuple[float, np.ndarray]]:
    """(pressure [bar], RGB against the supply) per clamp; pressures and supply (N,) [Pa]."""
    rgb = colors.pressure_rgb(pressure_Pa, supply_Pa)
    return [(float(p) / 1e5, c) for p, c in zip(pressure_Pa, rgb)]


def force_bars(normal_N, cone_use, unit: str) -> list[tuple[float, np.ndarray]]:
    """(normal force [unit], RGB of its cone use) per clamp."""
    rgb = colors.cone_use_rgb(cone_use)
    return [(float(f) / unit_scale(unit), c) for f, c in zip(normal_N, rgb)]


def log_bars(rec: rr.RecordingStream, kind: str, names: list[str], bars, group: str = "",
             offset: float = 0.0, width: float = BAR_WIDTH) -> None:
    """One bar per clamp under ``charts/<kind>/<clamp>``, static, at x = its number; with
    ``group`` under ``charts/<kind>/<group>/<clamp>``, shifted by ``offset`` (two bars side by
    side per clamp, e.g. the actual and the target force)."""
    numbers, _ = clamp_numbers(names)
    for number, name, (value, rgb) in zip(numbers, names, bars):
        entity = paths.chart(kind, f"{group}/{name}" if group else name)
        rec.log(entity, _bar(value, number, rgb, offset, width), static=True, strict=True)


def log_lost(rec: rr.RecordingStream, kind: str, names: list[str], scale: float) -> list[int]:
    """Static dark grey markers below the axis at the numbers of lost clamps (``scale``: the
    chart's typical height); returns those numbers."""
    _, lost = clamp_numbers(names)
    for number in lost:
        rec.log(paths.chart(kind, f"lost_{number}"),
                _bar(-LOST_DEPTH * scale, number, colors.LOST_RGB), static=True, strict=True)
    return lost


def log_bar_sequence(rec, line, kind: str, names: list[str], per_case) -> None:
    """Bars over a sequence: ``per_case`` (K) holds the bars of each load case, or None (no
    bars there). Positions static, the colour static unless it changes, the value per tick."""
    count = len(per_case)
    numbers, _ = clamp_numbers(names)
    for i, name in enumerate(names):
        entity = paths.chart(kind, name)
        rgb = [None if bars is None else tuple(int(c) for c in bars[i][1]) for bars in per_case]
        fixed = len(set(rgb) - {None}) <= 1
        colour = next((c for c in rgb if c is not None), (128, 128, 128))
        static = [  # all of a bar but its value (and its colour if that changes)
            batch for batch in _bar(0.0, numbers[i], colour).as_component_batches()
            if not str(batch.component_descriptor().component).endswith(
                ("values",) if fixed else ("values", "color"))
        ]
        rec.log(entity, static, static=True, strict=True)
        for k in range(count):
            line.set_time(rec, k)
            bars = per_case[k]
            value = np.empty(0) if bars is None else np.array([bars[i][0]])
            fields = {"values": value}
            if not fixed and bars is not None:
                fields["color"] = rgb[k]
            rec.log(entity, rr.BarChart.from_fields(**fields), strict=True)
    rec.reset_time()


def log_supply(rec: rr.RecordingStream, names, supply_Pa) -> None:
    """Static grey band from 0 to the supply [bar] across all clamps (its top: the supply
    line), and a lost clamp's marker below it."""
    supply = float(np.max(supply_Pa)) / 1e5
    numbers, _ = clamp_numbers(names)
    low, high = min(numbers), max(numbers)
    rec.log(
        paths.chart("pressure", "supply"),
        rr.BarChart([supply], abscissa=[low - BAR_WIDTH / 2], widths=[high - low + BAR_WIDTH],
                    color=SUPPLY_RGBA),
        static=True,
        strict=True,
    )
    log_lost(rec, "pressure", names, supply)


def clamp_details(result, statics) -> dict[str, np.ndarray]:
    """Per-clamp numbers for the selection panel (on each label), SI: name -> (N,)."""
    out = {
        "normal_force_N": result.normal_forces_N,
        "tangential_force_N": result.tangential_forces_N,
        "cone_use": result.cone_use,
    }
    if statics is not None:
        out.update(
            pressure_Pa=statics.pressure_Pa,
            supply_pressure_Pa=statics.supply_pressure_Pa,
            reserve_Pa=statics.reserve_Pa,
            cylinder_force_N=statics.cylinder_force_N,
        )
    return {k: np.asarray(v, dtype=float) for k, v in out.items()}


def clamp_table(scenario, result, statics, cone_use=None, extra=None) -> str:
    """Markdown table, one row per clamp: angle, forces, cone use, pressure, reserve, limits.

    ``result`` has ``normal_forces_N``, ``tangential_forces_N`` and ``cone_use`` (N,) (a
    ForceResult, a HoldResult); ``extra`` (header -> N cells) adds columns after cone use.
    """
    unit = scenario.force_unit
    s = unit_scale(unit)
    use = result.cone_use if cone_use is None else cone_use
    extra = extra or {}
    head = f"| clamp | angle [deg] | Fn [{unit}] | Ft [{unit}] | cone use |"
    head += "".join(f" {h} |" for h in extra)
    rule = "|---|---:|---:|---:|---:|" + "---:|" * len(extra)
    if statics is not None:
        head += " p [bar] | supply [bar] | reserve [bar] | chamber | arm limits |"
        rule += "---:|---:|---:|---|---|"
    rows = [head, rule]
    for i, name in enumerate(scenario.clamp_names):
        row = (
            f"| {name} | {scenario.angles_deg[i]:.2f} | {result.normal_forces_N[i] / s:.3f} | "
            f"{result.tangential_forces_N[i] / s:.3f} | {100 * use[i]:.1f} % |"
        ) + "".join(f" {cells[i]} |" for cells in extra.values())
        if statics is not None:
            limits = ", ".join(m.split(":", 1)[0] for m in statics.limit_messages[i]) or "ok"
            row += (
                f" {statics.pressure_Pa[i] / 1e5:.2f} | {statics.supply_pressure_Pa[i] / 1e5:.2f} |"
                f" {statics.reserve_Pa[i] / 1e5:+.2f} | {statics.chamber[i]} | {limits} |"
            )
        rows.append(row)
    return "\n".join(rows) + "\n"


def log_table(rec: rr.RecordingStream, text: str) -> None:
    """The clamp table, static."""
    rec.log(paths.CLAMPS, rr.TextDocument(text, media_type=rr.MediaType.MARKDOWN), static=True,
            strict=True)


def log_table_sequence(rec: rr.RecordingStream, line, texts: list[str]) -> None:
    """One clamp table per load case (markdown, the media type static)."""
    rec.log(paths.CLAMPS, rr.TextDocument.from_fields(media_type=rr.MediaType.MARKDOWN),
            static=True, strict=True)
    for k, text in enumerate(texts):
        line.set_time(rec, k)
        rec.log(paths.CLAMPS, rr.TextDocument.from_fields(text=text), strict=True)
    rec.reset_time()
