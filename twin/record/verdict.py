"""What a recording says first: its verdict, in one place for every kind of recording.

Each recording opens on a text view, ``Verdict`` (entity ``verdict``, top left above the main
3D view), so the answer is the first thing a viewer reads:

=============  ==============================================================================
solve          ``FORCES FOUND, OVER SUPPLY: clamp_3, clamp_5, clamp_7 need up to 12.26 bar``
               (``within supply``, ``INFEASIBLE LOAD``, ``NOT CONVERGED``)
hold           ``HELD, within supply`` / ``NOT HELD (load factor 0.67), over supply``
roll           ``SLIPS: clamp_1 at t = 1.800 s (36.0 deg)`` / ``NO SLIP``, with the supply
sequence       ``HELD in 73 of 73 cases, within supply`` (and the infeasible ones)
setpoints      ``SETPOINTS HOLD all 145 cases, within supply`` / ``NO SETPOINTS HOLD: ...``
=============  ==============================================================================

"within supply" / "over supply" compare every pressure the recording draws with the supply
(the cylinder pressures of a solve, the set pressures of a hold, the chamber pressures of a
roll). Every recorder takes its words from :func:`verdict` and nowhere else: when the results
grow their own verdicts (``HoldResult.verdict_text``, the roll's lost angle and reached rate),
this module is the one place to switch to them.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import rerun as rr

from . import paths
from .colors import SUPPLY_RTOL, over_supply

LEVELS = ("ok", "warn", "fail")


@dataclass(frozen=True)
class Verdict:
    """The answer of a recording: a headline (short, upper-case key word first), its level
    (``ok``, ``warn``, ``fail``) and the lines that explain it."""

    headline: str
    level: str = "ok"
    details: tuple[str, ...] = field(default_factory=tuple)

    def markdown(self) -> str:
        mark = {"ok": "", "warn": "(!) ", "fail": "(X) "}[self.level]
        lines = [f"## {mark}{self.headline}"] + [f"- {d}" for d in self.details]
        return "\n".join(lines) + "\n"

    def title(self, width: int = 100) -> str:
        """The headline, clipped for a view title."""
        return self.headline if len(self.headline) <= width else self.headline[:width - 3] + "..."


def _worse(*levels: str) -> str:
    return max(levels, key=LEVELS.index)


def supply_words(pressure_Pa, supply_Pa, names) -> tuple[str, str, list[str]]:
    """(``within supply (peak 3.87 of 6 bar)`` / ``AT SUPPLY: clamp_2 reaches the 6 bar supply``
    / ``OVER SUPPLY: clamp_3, clamp_5 need up to 12.26 bar of 6``, level, detail lines) of
    pressures (N,) against their supplies (N,) [Pa]; "at" and "over" to
    :data:`twin.record.colors.SUPPLY_RTOL`, as the red of the arms."""
    p = np.asarray(pressure_Pa, dtype=float)
    s = np.broadcast_to(np.asarray(supply_Pa, dtype=float), p.shape)
    over = list(np.flatnonzero(over_supply(p, s)))
    at = [i for i in range(len(p)) if i not in over and p[i] >= s[i] * (1 - SUPPLY_RTOL)]
    supply = float(np.max(s)) / 1e5
    peak = float(np.nanmax(p)) / 1e5 if np.any(np.isfinite(p)) else 0.0

    def listed(rows) -> str:
        return ", ".join(names[i] for i in rows) if len(rows) <= 3 else \
            f"{len(rows)} of {len(p)} clamps"

    if over:
        worst = max(over, key=lambda i: p[i])
        return (f"OVER SUPPLY: {listed(over)} need{'s' if len(over) == 1 else ''} up to "
                f"{p[worst] / 1e5:.2f} bar of {supply:.3g}"), "warn", [
            f"{len(over)} of {len(p)} clamps need more than the {supply:.3g} bar supply (red): "
            + ", ".join(f"{names[i]} {p[i] / 1e5:.2f} bar" for i in over)]
    if at:
        return (f"AT SUPPLY: {listed(at)} reach{'es' if len(at) == 1 else ''} the {supply:.3g} "
                "bar supply"), "warn", [
            f"{listed(at)} at the {supply:.3g} bar supply: no pressure left to give"]
    return (f"within supply (peak {peak:.2f} of {supply:.3g} bar)", "ok",
            [f"every pressure within the {supply:.3g} bar supply (peak {peak:.2f} bar)"])


def solve_verdict(outcome, gravity_note: str | None = None) -> Verdict:
    """A solve (or an infeasible load) of :func:`twin.record.record_solve`."""
    notes = [gravity_note] if gravity_note else []
    if outcome.result is None:
        return Verdict("INFEASIBLE LOAD: no clamp forces hold it", "fail",
                       (str(outcome.infeasible), *notes))
    r = outcome.result
    head = "FORCES FOUND" if r.converged else "NOT CONVERGED"
    level = "ok" if r.converged else "fail"
    details = [f"{r.method} from the {r.init} start, {r.iterations} iterations: {r.message}"]
    statics = outcome.statics
    if statics is not None:
        words, supply_level, lines = supply_words(statics.pressure_Pa,
                                                  statics.supply_pressure_Pa, statics.names)
        head += f", {words}"
        level = _worse(level, supply_level)
        details += lines
    if notes:
        head += GRAVITY_WORDS
    return Verdict(head, _worse(level, "warn" if notes else "ok"), (*details, *notes))


GRAVITY_WORDS = "; the arms felt another gravity than drawn"
"""Added to a headline when the arm statics used another gravity than the 3D views draw."""


HOLD_LEVELS = {"held": "ok", "moved": "warn", "end_stop": "warn", "indeterminate": "warn",
               "not_held": "fail"}
"""The level of each forward verdict (:attr:`twin.forward.HoldResult.verdict`)."""


def hold_verdict(result, supply_Pa, gravity_note: str | None = None) -> Verdict:
    """A forward check (:class:`twin.forward.HoldResult`) at its set pressures: its own verdict
    (``HoldResult.label`` and ``verdict_text``: held, moved, at an end stop, indeterminate, not
    held) and the set pressures against the supply."""
    notes = [gravity_note] if gravity_note else []
    verdict_name = getattr(result, "verdict", "held" if result.held else "not_held")
    head = getattr(result, "label", "HELD" if result.held else "NOT HELD")
    level = HOLD_LEVELS.get(verdict_name, "warn")
    details = [getattr(result, "verdict_text", result.message)]
    if not result.held and result.load_factor is not None:
        head += f" (load factor {result.load_factor:.3f})"
    if result.pressure_scale_to_hold is not None:
        details.append(f"x{result.pressure_scale_to_hold:.3f} on every pressure would hold")
    if result.slip_mode is not None:
        details.append(f"slip mode: pads {', '.join(result.slip_mode.pads)} slide")
    slipping = [n for n, s in zip(result.names, result.states) if s == "slip"]
    if slipping:
        details.append(f"pads slipping on their cones (magenta): {', '.join(slipping)}")
    words, supply_level, lines = supply_words(result.pressures_Pa, supply_Pa, result.names)
    return Verdict(f"{head}, {words}" + (GRAVITY_WORDS if notes else ""),
                   _worse(level, supply_level, "warn" if notes else "ok"),
                   (*details, *lines, *notes))


def roll_verdict(result, supply_Pa) -> Verdict:
    """A closed-loop roll (:class:`twin.dynamics.RollResult`): its own verdict (slips where and
    when, the angle at which the part is lost), the chamber pressures against the supply, and
    each rate or acceleration that was lowered."""
    if result.slipped:
        head, level = result.verdict_text(), "fail"
    else:
        head, level = f"NO SLIP (least margin {result.min_margin:.2f})", "ok"
    pressure = np.nanmax(np.asarray(result.series["pressure_Pa"], dtype=float), axis=0)
    words, supply_level, lines = supply_words(pressure, supply_Pa, list(result.names))
    lowered = list(getattr(result, "lowered", ()))
    details = [result.lines()[0], *lines, *lowered]
    return Verdict(f"{head}, {words}", _worse(level, supply_level, "warn" if lowered else "ok"),
                   tuple(details))


def sequence_verdict(outcomes, solved, statics, label: str) -> Verdict:
    """A sequence of load cases (``label``: what they run over, e.g. ``"angle"``)."""
    count, ok = len(outcomes), int(np.sum(solved))
    names = list(outcomes[0].scenario.clamp_names)
    head = f"HELD in {ok} of {count} cases" if ok == count else \
        f"{count - ok} of {count} cases INFEASIBLE"
    level = "ok" if ok == count else "fail"
    details = [f"{count} load cases over {label}, {ok} solved"]
    if statics:
        pressure = np.array([s.pressure_Pa for s, k in zip(statics, solved) if k])
        supply = statics[0].supply_pressure_Pa
        if len(pressure):
            peak = np.max(pressure, axis=0)
            words, supply_level, lines = supply_words(peak, supply, names)
            cases = int(np.sum([np.any(over_supply(row, supply)) for row in pressure]))
            head += f", {words}" + (f" (in {cases} cases)" if cases else "")
            level = _worse(level, supply_level)
            details += lines
    return Verdict(head, level, tuple(details))


def setpoints_verdict(result, pressures_Pa, supply_Pa) -> Verdict:
    """A hold setpoint solve (:class:`twin.setpoints.SetpointResult`): held in every case or
    what binds, and the set pressures of every case (C, N) [Pa] against the supply."""
    count = len(result.case_names)
    if result.feasible:
        head, level = f"SETPOINTS HOLD all {count} case{'s' * (count != 1)}", "ok"
    else:
        head, level = "NO SETPOINTS HOLD", "fail"
    peak = np.max(np.atleast_2d(pressures_Pa), axis=0)
    words, supply_level, lines = supply_words(peak, supply_Pa, list(result.names))
    return Verdict(f"{head}, {words}", _worse(level, supply_level), (result.message, *lines))


def verdict(kind: str, *args, **kwargs) -> Verdict:
    """The verdict of a recording of ``kind`` (``solve``, ``hold``, ``roll``, ``sequence``,
    ``setpoints``): the one function every recorder calls."""
    return {"solve": solve_verdict, "hold": hold_verdict, "roll": roll_verdict,
            "sequence": sequence_verdict, "setpoints": setpoints_verdict}[kind](*args, **kwargs)


def log_verdict(rec: rr.RecordingStream, found: Verdict) -> None:
    """Static: the verdict as markdown under ``verdict`` (the first view shows it)."""
    rec.log(paths.VERDICT, rr.TextDocument(found.markdown(), media_type=rr.MediaType.MARKDOWN),
            rr.AnyValues(headline=found.headline, level=found.level), static=True, strict=True)
