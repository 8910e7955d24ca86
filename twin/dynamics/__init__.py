"""The dynamic twin: rolling with inertia, pneumatics per clamp and force control, closed loop.

:func:`roll` simulates the part turning about X0 on a motion profile with its Newton-Euler wrench
(:mod:`twin.motion`), the optimizer re-solved at its rate on that wrench
(:mod:`.targets`), per clamp an ISO 6358 valve, a polytropic chamber and a piston with Coulomb and
viscous friction (:mod:`.pneumatics`), a PI force controller with feedforward (:mod:`.plant`),
and the forces the fixture delivers from the forward twin's stick regime (:mod:`.stick`), slip
checked at 200 Hz or more with the full forward solve near a cone; it returns a
:class:`RollResult` (the rate and acceleration reached, what limits the roll, the first slip,
the angle at which the part is lost, setpoints over the supply). See docs/dynamics.md.
"""

from ..motion import MotionOptions, motion_options
from .options import PneumaticOptions, pneumatic_options
from .result import RollResult
from .roll import roll

__all__ = [
    "MotionOptions",
    "PneumaticOptions",
    "RollResult",
    "motion_options",
    "pneumatic_options",
    "roll",
]
