"""Pressure setpoints that hold: optimized against the compliant fixture (docs/setpoints.md).

The engineer sets pressures, not force vectors. :func:`solve_setpoints` returns the pressures
(one per clamp, or per regulator group; optionally a schedule over the roll angle) such that,
in every case of the scenario's ``[hold]`` table (the static load, the roll, the part's mass
and centre of mass, the least friction, the regulators' error), the forward twin holds the
part with every pad sticking at most 1 / ``friction_safety`` of its friction cone and every pad
within ``position_tolerance_m``, at the least peak pressure (ties: the least total).
:func:`monte_carlo` gives the holding probability of any pressures under the ``[hold]``
uncertainties.

Modules, one idea each: :mod:`.options` (``[hold]``), :mod:`.cases`, :mod:`.groups`,
:mod:`.stack` and :mod:`.sticking` (the forward twin with every pad sticking, batched),
:mod:`.model` (the linear stick model), :mod:`.program` (the cone program), :mod:`.solve`
(the re-linearisation), :mod:`.result`.
"""

from .options import HoldOptions, HoldSpec, hold_options, hold_spec, with_tolerance
from .result import Compliance, SetpointResult
from .solve import solve_setpoints

__all__ = [
    "Compliance",
    "HoldOptions",
    "HoldSpec",
    "SetpointResult",
    "hold_options",
    "hold_spec",
    "solve_setpoints",
    "with_tolerance",
]
