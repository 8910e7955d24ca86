"""Hardware-aware objectives: force targets the arms can deliver (issue 10; docs/objectives.md).

The paper's Eq. 14 optimum is found first and only then checked against the arms; on the
paper's own example three arms then need twice the 6 bar supply. Here the arms' capacity
(:mod:`twin.arm.capacity`: each clamp's rod force affine in its contact force at the arm's
pose, within both chambers' supply and the rod-force rating) enters the problem itself:

================== ==================================================================
``paper``           Eq. 14 alone (:func:`twin.solve`), unchanged
``paper-limited``   Eq. 14 among the forces the arms deliver at the supply pressure
``min-pressure``    the least largest cylinder pressure (Eq. 14 breaks ties): its peak is
                    the least supply pressure that holds the load
================== ==================================================================

Used by :mod:`twin.pipeline`:

- :func:`solve_objective` ``(problem, kind, arms, gravity_mps2=None, init=None) ->
  ForceResult`` (``objective_kind`` set, ``capacity`` a :class:`CapacityReport`); raises
  :class:`~twin.errors.CapacityExceeded` (``report``: a :class:`CapacityShortfall`).
- :func:`capacity_report` ``(outcome)``: per clamp the needed pressure over the supply, the
  least supply pressure that holds the load.
- :func:`disturbance_margin` ``(outcome)``: the largest extra wrench along the 12 signed axes
  and the worst direction, the limiting clamp, the safety factor (:class:`Margin`).

:func:`twin.comparison.comparison_lines` (above the pipeline) gives ``twin demo``'s table of
the paper example under each objective.
"""

from .margin import AXES, DirectionMargin, Margin, disturbance_margin
from .report import CapacityReport, CapacityShortfall
from .solve import (
    KINDS,
    PEAK_RTOL,
    LeastPressure,
    capacity_report,
    least_supply_pressure,
    min_pressure_step,
    solve_objective,
)

__all__ = [
    "AXES",
    "KINDS",
    "PEAK_RTOL",
    "CapacityReport",
    "CapacityShortfall",
    "DirectionMargin",
    "LeastPressure",
    "Margin",
    "capacity_report",
    "disturbance_margin",
    "least_supply_pressure",
    "min_pressure_step",
    "solve_objective",
]
