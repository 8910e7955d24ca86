"""The forward check's verdict: held, moved, end_stop, indeterminate or not_held, and why.

**Held means held**: an equilibrium is found, every joint is within its travel, the largest
pad displacement is within ``[forward] position_tolerance_m``, and the load share 1 lies inside
the admissible interval [lambda_min, lambda_max] (:mod:`.limits`) with at least
``[forward] verdict_margin`` to spare. Otherwise the first failing state names the verdict:

============== =============================================================================
not_held       the load is outside [lambda_min, lambda_max] (the load wins: under-pressure;
               or the pressures push the part out: over-pressure), or no equilibrium is found
               although the load is well inside it (the loading path does not reach one)
end_stop       a swing sits at its end stop, or a joint needs travel beyond its bound (also
               when no equilibrium is found with a swing at its stop)
indeterminate  within verdict_margin of a limit (the verdict depends on second-order
               modelling), with or without an equilibrium
moved          an equilibrium beyond the position tolerance (by slip or by the arms' own
               compliance)
held           none of the above
============== =============================================================================

Pure logic on numbers (:class:`Evidence`); no I/O.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

VERDICTS = ("held", "moved", "end_stop", "indeterminate", "not_held")
LABELS = {"held": "HELD", "moved": "MOVED", "end_stop": "AT AN END STOP",
          "indeterminate": "INDETERMINATE", "not_held": "NOT HELD"}
"""What ``twin hold`` prints for each verdict."""


def share_text(value: float | None) -> str:
    """A load share, inf spelled out."""
    if value is None:
        return "none"
    if np.isinf(value):
        return "+inf" if value > 0 else "-inf"
    return f"{value:.4g}"


def interval_text(low: float | None, high: float | None) -> str:
    return f"[{share_text(low)}, {share_text(high)}]"


@dataclass(frozen=True)
class Evidence:
    """What the verdict is decided on.

    Attributes:
        equilibrium: The forward solve found an equilibrium.
        interval_known: The limit analysis ran and decided.
        lambda_min, lambda_max: The admissible interval (None: empty or not known).
        margin: verdict_margin [-].
        at_stop: "clamp swing" of each swing at its stop at the equilibrium.
        beyond: "clamp joint" of each joint beyond its travel (stop not modelled).
        stops_at_failure: Swings at their stop when the last load step failed.
        displacement_m: Largest displacement of the part at a pad [m], at ``moved_pad``.
        tolerance_m: position_tolerance_m [m].
        largest_slip_m: Largest slip of a pad [m], at ``slip_pad``.
        fraction: Share of the support's release reached when no equilibrium was found [-].
        lifted: Clamps that do not press on the part at their pressure (the touch normal
            force is not positive: the arm's weight lifts the pad off).
        stops_seen: Swings that reached a stop on the way but are not at one in the end.
    """

    equilibrium: bool
    interval_known: bool
    lambda_min: float | None
    lambda_max: float | None
    margin: float
    at_stop: tuple[str, ...]
    beyond: tuple[str, ...]
    stops_at_failure: tuple[str, ...]
    displacement_m: float
    moved_pad: str
    tolerance_m: float
    largest_slip_m: float
    slip_pad: str
    fraction: float = 1.0
    lifted: tuple[str, ...] = ()
    stops_seen: tuple[str, ...] = ()

    @property
    def empty(self) -> bool:
        return self.interval_known and (self.lambda_min is None or self.lambda_max is None)

    @property
    def under_pressure(self) -> bool:
        return (self.interval_known and self.lambda_max is not None
                and self.lambda_max < 1.0)

    @property
    def over_pressure(self) -> bool:
        return (self.interval_known and self.lambda_min is not None
                and self.lambda_min > 1.0)

    @property
    def knife_edge(self) -> bool:
        """Share 1 inside the interval but within the margin of one end."""
        if not self.interval_known or self.empty or self.under_pressure or self.over_pressure:
            return False
        assert self.lambda_min is not None and self.lambda_max is not None
        return (self.lambda_max < 1.0 + self.margin) or (self.lambda_min > 1.0 - self.margin)

    @property
    def moved_by(self) -> str:
        """'slip' when the largest slip is at least half the largest displacement, else
        'compliance' (the arms' own deflection)."""
        return "slip" if self.largest_slip_m >= 0.5 * self.displacement_m else "compliance"


@dataclass(frozen=True)
class Verdict:
    """The verdict (one of VERDICTS), every reason found (the first names the verdict), and
    the side of the interval that fails ("under-pressure", "over-pressure" or None)."""

    verdict: str
    reasons: tuple[str, ...]
    failing_side: str | None

    @property
    def label(self) -> str:
        return LABELS[self.verdict]

    @property
    def text(self) -> str:
        """One line: the label and the first reason."""
        return f"{self.label}: {self.reasons[0]}"


def _names(items: tuple[str, ...]) -> str:
    return ", ".join(items)


def decide(e: Evidence) -> Verdict:
    """The verdict of the evidence (module doc)."""
    reasons: list[tuple[str, str]] = []

    def add(kind: str, text: str) -> None:
        reasons.append((kind, text))

    interval = interval_text(e.lambda_min, e.lambda_max)
    side = None
    if e.lifted:
        add("not_held", f"{_names(e.lifted)} do not press on the part at these "
                        "pressures (the arm's weight beats the cylinder: the pad lifts off)")
    if e.empty:
        add("not_held", "no force state at these pressures is statically "
                        "admissible for any share of the load")
    elif e.under_pressure:
        side = "under-pressure"
        add("not_held", f"the load wins: the pressures hold at most "
                        f"{100 * (e.lambda_max or 0.0):.1f} % of it (lambda_max = "
                        f"{share_text(e.lambda_max)} < 1)")
    elif e.over_pressure:
        side = "over-pressure"
        add("not_held", f"no force state balances the load: the pressures push "
                        f"the part out (lambda_min = {share_text(e.lambda_min)} > 1: every "
                        f"admissible state carries at least {100 * (e.lambda_min or 0.0):.1f} "
                        "% of the load)")
    margin = f"{100 * e.margin:g} %"
    if not e.equilibrium:
        where = f" (beyond {100 * e.fraction:.1f} % of the support's release)"
        if e.stops_at_failure:
            add("end_stop", f"{_names(e.stops_at_failure)} at the stop: no "
                            "equilibrium holds with the swing there (the pad can no longer "
                            f"follow the part){where}")
        elif e.knife_edge:
            add("indeterminate", f"no equilibrium found, within {margin} of the "
                            f"limit (lambda in {interval}){where}")
        if e.stops_seen and not e.stops_at_failure:
            add("end_stop", f"{_names(e.stops_seen)} reached the stop on the way "
                            "and no equilibrium was found beyond (the pad could no longer follow "
                            f"the part){where}")
        if not e.stops_at_failure and not e.knife_edge and not side and not e.empty:
            add("not_held", "no equilibrium along the loading path (clamps "
                            "closed, then the load)" + (
                                f", although statically admissible states balance the load "
                                f"(lambda in {interval})" if e.interval_known else "") + where)
    else:
        if e.at_stop:
            add("end_stop", f"{_names(e.at_stop)} at the stop (the stop takes the "
                            "cylinder's torque beyond what the pad carries)")
        if e.beyond:
            add("end_stop", f"beyond travel: {_names(e.beyond)} (the arm cannot "
                            "realise this state; those stops are not modelled)")
        if e.knife_edge:
            add("indeterminate", f"within {margin} of the limit (lambda in "
                            f"{interval}): the verdict depends on second-order modelling")
        if e.displacement_m > e.tolerance_m:
            how = (f"by slip ({1e3 * e.largest_slip_m:.2f} mm at {e.slip_pad})"
                   if e.moved_by == "slip" else
                   f"by the arms' own compliance (largest slip {1e3 * e.largest_slip_m:.2f} mm)")
            add("moved", f"moved {1e3 * e.displacement_m:.2f} mm at {e.moved_pad}, "
                            f"beyond the {1e3 * e.tolerance_m:g} mm position tolerance, {how}")
    if not reasons:
        checked = (f"; lambda in {interval}, {margin} margin or more" if e.interval_known
                   else "; no limit analysis")
        add("held", f"equilibrium within {1e3 * e.tolerance_m:g} mm (largest "
                        f"{1e3 * e.displacement_m:.2f} mm at {e.moved_pad}), every joint within "
                        f"travel{checked}")
    order = {name: k for k, name in enumerate(("not_held", "end_stop", "indeterminate",
                                                "moved", "held"))}
    first = min(reasons, key=lambda r: order[r[0]])
    ranked = [first] + [r for r in reasons if r is not first]
    return Verdict(first[0], tuple(text for _, text in ranked), side)
