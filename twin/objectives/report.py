"""What the arms' capacity says about a solve: the parts the JSON and text reports add.

:class:`CapacityReport` (a feasible outcome: each clamp's pressure against its supply, the
least supply pressure that holds the load) and :class:`CapacityShortfall` (the ``report`` of
:class:`~twin.errors.CapacityExceeded`: the least supply pressure and the remedies per
clamp). Both follow :mod:`twin.report`'s protocol: ``json_fields() -> (top-level fields,
per-clamp fields or None)`` and ``text_lines()``. No I/O here.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np

from .pose import PRESSURE_RTOL

if TYPE_CHECKING:
    from ..arm.capacity import CylinderMap

BAR = 1e5  # [Pa]


LEAST_HEADROOM = 4 * PRESSURE_RTOL
"""Share added to a least supply pressure before it is rounded up for print: twice the
capacity reserve ``paper-limited`` keeps (2 x PRESSURE_RTOL), so that paper-limited holds at
the printed supply (measured: at least x (1 + 1e-6) it does not, at x (1 + 1e-5) it does)."""


def bar_up(pressure_Pa: float, digits: int = 4, headroom: float = LEAST_HEADROOM) -> str:
    """A least pressure in bar, raised by ``headroom`` and rounded *up* to ``digits``
    decimals: setting the printed value holds (a value rounded to nearest can fall below the
    boundary it names)."""
    import math

    step = 10.0 ** -digits
    value = pressure_Pa * (1.0 + headroom) / BAR
    if not math.isfinite(value):
        return f"{value}"
    up = math.ceil(value / step - 1e-9) * step  # -1e-9: a value already on the grid stays
    return f"{up:.{digits}f}"


def rating_pressure_Pa(arrays: Any) -> float:
    """The least supply pressure at which some cylinder's rod force reaches its rating [Pa]
    (rated force over eta x area, either stroke): above it a higher supply adds nothing."""
    clamp = arrays.rated_clamp_N / (arrays.efficiency * arrays.clamp_area_m2)
    back = arrays.rated_return_N / (arrays.efficiency * arrays.return_area_m2)
    return float(np.minimum(clamp, back).min())


@dataclass(frozen=True)
class CapacityReport:
    """Each clamp's pressure against its supply, and the least supply that holds the load.

    Attributes:
        names: Clamp names, (N,).
        objective_kind: The objective the forces come from.
        pressure_Pa: Pressure each clamp's forces need (full statics), (N,) [Pa].
        supply_each_Pa: Each arm's supply, (N,) [Pa].
        min_supply_pressure_Pa: The least (common) supply pressure that holds the load with
            these arms: the ``min-pressure`` solution's peak [Pa].
        cmap: The rod-force map the forces were solved with (:mod:`twin.arm.capacity`), or
            None (forces from elsewhere); with it the rows of the solve can be rebuilt.
        t: The rows' t of the solve: ``min-pressure``'s t_final (the peak over the reference
            pressure it was tie-broken at), else None.
        rating_Pa: The supply at which the first cylinder reaches its rod-force rating
            (:func:`rating_pressure_Pa`) [Pa]; a least supply above it is out of reach.
        settled: The least supply was found at arm poses that settled; False: the arms are
            far outside their travel and the number is indicative, not a boundary.
    """

    names: tuple[str, ...]
    objective_kind: str
    pressure_Pa: np.ndarray
    supply_each_Pa: np.ndarray
    min_supply_pressure_Pa: float
    cmap: CylinderMap | None = None
    t: float | None = None
    rating_Pa: float = float("inf")
    settled: bool = True

    @property
    def supply_pressure_Pa(self) -> float:
        """The supply [Pa] (the largest, if the arms' differ)."""
        return float(self.supply_each_Pa.max())

    @property
    def capacity_use(self) -> np.ndarray:
        """Needed pressure over supply per clamp, (N,): above 1 the arm cannot deliver."""
        use: np.ndarray = self.pressure_Pa / self.supply_each_Pa
        return use

    @property
    def holds_at_supply(self) -> bool:
        """Some forces within the supply hold the load (the least supply is below it)."""
        return self.min_supply_pressure_Pa <= min(self.supply_pressure_Pa, self.rating_Pa)

    @property
    def rating_binds(self) -> bool:
        """The least supply is above the cylinders' rod-force rating: no supply holds."""
        return self.min_supply_pressure_Pa > self.rating_Pa

    def json_fields(self) -> tuple[dict[str, Any], list[dict[str, Any]]]:
        top = {
            "supply_pressure_Pa": self.supply_pressure_Pa,
            "min_supply_pressure_Pa": float(self.min_supply_pressure_Pa),
            "holds_at_supply": self.holds_at_supply,
            "rating_pressure_Pa": float(self.rating_Pa),
            "rating_binds": self.rating_binds,
            "min_supply_settled": self.settled,
        }
        return top, [{"capacity_use": float(u)} for u in self.capacity_use]

    def text_lines(self) -> list[str]:
        supply = self.supply_pressure_Pa / BAR
        caveat = ("" if self.settled else
                  "; at arm poses that did not settle: indicative, not a boundary")
        verdict = ("the supply holds it" if self.holds_at_supply
                   else f"the {supply:.3f} bar supply does not")
        if self.rating_binds:
            verdict += (f"; it is above the cylinders' rod-force rating (reached at "
                        f"{self.rating_Pa / BAR:.4f} bar): no supply holds the load with these "
                        "cylinders (larger bores or a higher rating do)")
        over = [n for n, u in zip(self.names, self.capacity_use) if u > 1]
        use = ", ".join(f"{n} {100 * u:.1f}" for n, u in zip(self.names, self.capacity_use))
        lines = [
            (f"capacity: least supply pressure that holds the load "
             f"{bar_up(self.min_supply_pressure_Pa)} bar (min-pressure, rounded up{caveat}); "
             f"{verdict}"),
            f"capacity use (needed pressure / supply) [%]: {use}",
        ]
        if over:
            lines.append(f"  {self.objective_kind} forces above the supply at: {', '.join(over)}")
        return lines


@dataclass(frozen=True)
class CapacityShortfall:
    """Why ``paper-limited`` found no forces: the least supply and the remedies per clamp.

    Attributes:
        names: Clamp names, (N,).
        supply_each_Pa: Each arm's supply, (N,) [Pa].
        min_supply_pressure_Pa: The least supply pressure that holds the load [Pa].
        least_pressure_Pa: Each clamp's pressure at the ``min-pressure`` forces, (N,) [Pa].
        remedies: Clamp name -> the arm limits' messages (with their remedies) at those forces.
        objective_kind: The objective that found no forces.
    """

    names: tuple[str, ...]
    supply_each_Pa: np.ndarray
    min_supply_pressure_Pa: float
    least_pressure_Pa: np.ndarray
    remedies: dict[str, list[str]]
    objective_kind: str = "paper-limited"

    @property
    def supply_pressure_Pa(self) -> float:
        return float(self.supply_each_Pa.max())

    def json_fields(self) -> tuple[dict[str, Any], None]:
        use = self.least_pressure_Pa / self.supply_each_Pa
        return {
            "objective_kind": self.objective_kind,
            "supply_pressure_Pa": self.supply_pressure_Pa,
            "min_supply_pressure_Pa": float(self.min_supply_pressure_Pa),
            "holds_at_supply": False,
            "least_pressure": [
                {"name": n, "pressure_Pa": float(p), "capacity_use": float(u),
                 "remedies": list(self.remedies.get(n, []))}
                for n, p, u in zip(self.names, self.least_pressure_Pa, use)
            ],
        }, None

    def text_lines(self) -> list[str]:
        lines = ["at the least-pressure (min-pressure) forces:"]
        for name in self.names:
            for message in self.remedies.get(name, []):
                lines.append(f"  {name}: {message}")
        return lines


def shortfall_message(min_supply_Pa: float, supply_Pa: float, rating_limited: bool,
                      rating_Pa: float = float("inf"), settled: bool = True) -> str:
    """The one-line account of a ``paper-limited`` load the arms cannot deliver."""
    text = (f"no clamp forces the arms can deliver at the {supply_Pa / BAR:.3f} bar supply hold "
            f"the load: the least supply pressure that holds it is "
            f"{bar_up(min_supply_Pa)} bar (rounded up)")
    if not settled:
        text += (" at arm poses that did not settle (the arms are far outside their travel: "
                 "indicative, not a boundary)")
    if min_supply_Pa > rating_Pa:
        text += (f"; a cylinder's rod-force rating binds (reached at {rating_Pa / BAR:.4f} bar "
                 "supply): above it a higher supply adds no force, so no supply holds the load "
                 "with these cylinders (larger bores or a higher rating do)")
    elif rating_limited and supply_Pa < min_supply_Pa * (1.0 + LEAST_HEADROOM):
        text += (f" (the supply is within paper-limited's capacity reserve of "
                 f"{LEAST_HEADROOM / 2:g} of the least)")
    elif rating_limited:
        text += " (and a cylinder's rod-force rating binds: see the remedies)"
    return text
