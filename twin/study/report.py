"""After a run: summary.json, the study type's figure, recordings, and the lines the CLI prints."""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np

from ..errors import ScenarioError
from ..io import atomic_write_text, dumps_json_indented
from ..templating import render
from .kinds import extension
from .plots import plot_study
from .record import record_cases
from .runner import StudyRun
from .summary import summarise


def _json_default(value):
    if isinstance(value, np.generic):
        return value.item()
    return str(value)


def inside(out: Path, relative: str | Path, field: str = "study.name") -> Path:
    """``out / relative``, refused unless it stays inside ``out`` (a study writes nowhere else).

    Raises:
        ScenarioError: naming ``field``, the path that would leave ``out``.
    """
    path = Path(out) / relative
    root = Path(os.path.abspath(out))
    if not Path(os.path.abspath(path)).is_relative_to(root):
        raise ScenarioError(field, f"would write {path}, outside the results folder {out}")
    return path


def finish(run: StudyRun, figure: str | Path | None = None) -> dict:
    """Write ``OUT/summary.json``, ``OUT/<name>.png`` (and ``figure`` if given) and recordings.

    Returns:
        The summary dict, with ``files`` listing what was written.
    """
    summary = summarise(run.study, run.table, run.arms)
    out = run.out
    files = []
    if out is not None:
        own = inside(out, f"{run.study.name}.png")
        files.append(plot_study(run.study, run.table, summary, own))
        files += record_cases(run.study, run.table, inside(out, "recordings"))
    if figure is not None:
        files.append(plot_study(run.study, run.table, summary, figure))
    summary["files"] = [str(f) for f in files]
    summary["stage_seconds"] = {k: round(v, 4) for k, v in run.stage_seconds.items()}
    if out is not None:
        atomic_write_text(inside(out, "summary.json"),
                          dumps_json_indented(summary, default=_json_default))
    return summary


STAGES = ("cases", "optimizer", "arms", "table", "io")
"""Stages of :attr:`StudyRun.stage_seconds` the summary reports, in order (then ``wall``)."""
LINES_TEMPLATE = "study/summary.txt.j2"


def _display(key: str) -> tuple[str, float]:
    """Display unit and its scale from SI: bar for ``*_Pa`` (pressures), else kN."""
    return ("bar", 1e5) if key.endswith("_Pa") else ("kN", 1e3)


def _layouts(summary: dict) -> list[dict]:
    search = summary.get("search")
    if not search or "grid_best" not in search:
        return []
    _, scale = _display(search["objective"])
    entries = [(k, search[k]) for k in ("base_layout", "grid_best", "refined") if k in search]
    entries += [("candidate", p) for p in search.get("candidates", [])]
    return [
        {
            "key": key,
            "where": [(c, p[c]) for c in search["parameters"]],
            "worst": p["worst"] / scale,
        }
        for key, p in entries
    ]


def _failures(summary: dict) -> list[dict]:
    out = []
    for entry in summary.get("failures", []):
        key = "worst_pressure_Pa" if "worst_pressure_Pa" in entry else "worst_normal_N"
        worst = entry.get(key)
        unit, scale = _display(key)
        out.append(
            {
                "failed_clamp": entry["failed_clamp"],
                "holds": entry["holds_all"],
                "worst": None if not worst else {**worst, "value": worst["value"] / scale},
                "unit": unit,
            }
        )
    return out


def _peaks(summary: dict) -> dict:
    """Per quantity (``normal``, ``pressure``): the clamp with the highest peak, or None."""
    out = {}
    for key in ("peak_normal_N", "peak_pressure_Pa"):
        peaks = summary.get(key) or {}
        out[key.split("_")[1]] = None
        if peaks:
            clamp = max(peaks, key=lambda c: peaks[c]["max"])
            out[key.split("_")[1]] = {
                "clamp": clamp,
                "value": peaks[clamp]["max"] / _display(key)[1],
                "roll_deg": peaks[clamp].get("roll_deg"),
            }
    return out


def _deviations(summary: dict) -> list[dict]:
    out = []
    for entry in summary.get("deviations", []):
        x = next(iter(entry))
        pressure = entry.get("peak_pressure_Pa")
        swing = entry.get("max_abs_swing_rad")
        out.append(
            {
                "variable": x,
                "deviation_mm": 1e3 * entry[x],
                "peak_normal_kN": entry["peak_normal_N"] / 1e3,
                "peak_pressure_bar": None if pressure is None else pressure / 1e5,
                "swing_deg": None if swing is None else float(np.degrees(swing)),
            }
        )
    return out


def summary_lines(run: StudyRun, summary: dict) -> list[str]:
    """Plain-words account of a run, every number with its unit (``study/summary.txt.j2``)."""
    seconds = run.stage_seconds
    parts = [
        {
            "fields": [(k, v) for k, v in part.items() if "." in k],
            "held": part["smallest_mu_held_in_grid"],
            "cones": part["smallest_mu_cones"],
        }
        for part in summary.get("parts", [])
    ]
    search = summary.get("search") or {}
    kind = extension(run.study.type)
    text = render(
        LINES_TEMPLATE,
        run=run,
        summary=summary,
        wall_s=seconds.get("wall", 0),
        stages=[(k, seconds[k]) for k in (*STAGES, *sorted(set(seconds) - {*STAGES, "wall"}))
                if k in seconds],
        layouts=_layouts(summary),
        objective=search.get("objective"),
        objective_unit=_display(search.get("objective", ""))[0],
        parts=parts,
        failures=_failures(summary),
        peaks=_peaks(summary),
        deviations=_deviations(summary),
        extension_lines=kind.lines(summary) if kind is not None else [],
    )
    return text.splitlines()
