"""The timeline of a sequence of load cases (Rerun has integer and duration timelines only).

=========== ============================ =====================================
name given  Rerun timeline               values
=========== ============================ =====================================
``time``    ``time``, duration           seconds (stored as ns)
``angle``   ``angle_deg``, sequence      whole degrees (``angle_mdeg``, milli-degrees,
                                         when an angle is not a whole degree; the
                                         exact angle is in the log entries)
other       the same name, sequence      integers (a load-case number, a step)
=========== ============================ =====================================

Values must be finite and strictly increasing (after rounding to ticks).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import rerun as rr

from ..errors import RecordingInputError


@dataclass(frozen=True)
class SequenceTimeline:
    """Timeline ``name`` (as stored) with one tick per load case; ``values`` as given."""

    given: str
    name: str
    values: np.ndarray
    ticks: np.ndarray | None  # integer ticks of a sequence timeline, None for a duration

    def column(self, mask: np.ndarray | None = None) -> rr.TimeColumn:
        """The index column for the load cases selected by ``mask`` (all by default)."""
        keep = slice(None) if mask is None else np.asarray(mask, dtype=bool)
        if self.ticks is None:
            return rr.TimeColumn(self.name, duration=self.values[keep])
        return rr.TimeColumn(self.name, sequence=self.ticks[keep])

    def set_time(self, rec: rr.RecordingStream, k: int) -> None:
        """Put ``rec``'s time cursor on load case k (for data Rerun takes no columns of)."""
        if self.ticks is None:
            rec.set_time(self.name, duration=float(self.values[k]))
        else:
            rec.set_time(self.name, sequence=int(self.ticks[k]))

    def step_label(self, k: int) -> str:
        unit = {"time": " s", "angle": " deg"}.get(self.given, "")
        return f"{self.given} = {self.values[k]:g}{unit}"


def sequence_timeline(name: str, values, count: int) -> SequenceTimeline:
    """Validate ``values`` (one per load case, ``count`` of them) for timeline ``name``."""
    if not isinstance(name, str) or not name or name == "iteration":
        raise RecordingInputError(
            "timeline_name", f"must be 'time', 'angle' or a step name, not {name!r}"
        )
    try:
        v = np.asarray(values, dtype=float).reshape(-1)
    except (TypeError, ValueError):
        raise RecordingInputError("timeline_values", "must be numbers") from None
    if len(v) != count:
        raise RecordingInputError("timeline_values", f"has {len(v)} values for {count} load cases")
    if count == 0:
        raise RecordingInputError("results", "a sequence needs at least one load case")
    if not np.all(np.isfinite(v)):
        raise RecordingInputError("timeline_values", "holds NaN or inf")
    if name == "time":
        ticks, stored = None, "time"
        check = v
    elif name == "angle":
        whole = np.all(np.abs(v - np.rint(v)) < 1e-9)
        ticks = np.rint(v if whole else v * 1000.0).astype(np.int64)
        stored = "angle_deg" if whole else "angle_mdeg"
        check = ticks
    else:
        if not np.all(v == np.rint(v)):
            raise RecordingInputError(
                "timeline_values",
                f"a {name!r} timeline counts steps and needs integers; "
                "use 'time' [s] or 'angle' [deg] for other values",
            )
        ticks, stored = v.astype(np.int64), name
        check = ticks
    if np.any(np.diff(check) <= 0):
        k = int(np.argmax(np.diff(check) <= 0))
        raise RecordingInputError(
            "timeline_values",
            f"must increase strictly (value {k + 1} = {v[k + 1]:g} follows {v[k]:g}"
            + (", closer than 0.001 deg" if name == "angle" and v[k + 1] > v[k] else "")
            + ")",
        )
    return SequenceTimeline(name, stored, v, ticks)
