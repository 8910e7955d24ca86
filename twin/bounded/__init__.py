"""The pad and the part in the optimizer: upper bounds, the patch model's rounds, the window.

Issue 23's integration of :mod:`twin.contact.patch` (the felt patch) and :mod:`twin.wall` (the
thin wall) into the objectives:

- :mod:`.bounds`: the skin's and the wall's bounds as rows on the contact components
  (:class:`PartBounds`, :func:`part_bounds`);
- :mod:`.socp`: Eq. 14 (or the least peak) with those rows, an exact cone program (Clarabel);
- :mod:`.solve`: every objective with the bounds, unchanged when none binds;
  :class:`BoundExceeded` (exit 3) names the bound, the clamp and the relief;
- :mod:`.case`: one load case with ``contact_model = "patch"``'s rounds (e from the patch at
  each normal force) and the report (:class:`PartReport`: JSON ``part``, ``contact_patch``,
  ``radial_deflection_m``);

:mod:`twin.window` (above :mod:`twin.setpoints`, whose load cases and regulator groups it
reads) gives the pressure window per clamp (``twin window``).

Layer: above :mod:`twin.objectives`, below :mod:`twin.pipeline` (which calls
:func:`solve_case` when :func:`needs_bounded`).
"""

from .bounds import FAMILIES, PartBounds, part_bounds
from .case import PartReport, needs_bounded, solve_case, with_bounded_capacity
from .solve import BoundExceeded, solve_hardware, solve_paper

__all__ = [
    "FAMILIES",
    "BoundExceeded",
    "PartBounds",
    "PartReport",
    "needs_bounded",
    "part_bounds",
    "solve_case",
    "solve_hardware",
    "solve_paper",
    "with_bounded_capacity",
]
