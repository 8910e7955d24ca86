"""The forward twin: what the clamps do at the pressures that are set.

:func:`hold` takes per-clamp pressures, the load and the scenario and returns the part's small
rigid displacement, every contact force and each pad's stick or slip (Coulomb friction at mu),
each arm's travel (a swing at its end stop is a stiff support), the admissible interval
[lambda_min, lambda_max] of load shares (:mod:`.limits`), and the verdict: held, moved,
end_stop, indeterminate or not_held (:mod:`.verdict`), with the slip mode of the failing side
and the pressure scales that would hold (:class:`HoldResult`). The model: each swing is a
force source at its set pressure until its stop, the wrist springs and the felt give the pads'
compliance (:mod:`twin.arm.compliance`), the clamps close on the supported part and the load
then comes on monotonically. See docs/forward.md.
"""

from .hold import check_pressures, forward_fixture, hold, solve_forward
from .options import ForwardOptions, forward_options
from .result import HoldResult, SlipMode
from .verdict import VERDICTS

__all__ = [
    "VERDICTS",
    "ForwardOptions",
    "HoldResult",
    "SlipMode",
    "check_pressures",
    "forward_fixture",
    "forward_options",
    "hold",
    "solve_forward",
]
