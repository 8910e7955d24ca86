"""The roll's motion: the ``[motion]`` table (:mod:`.options`), the angle profile over time
(:mod:`.profile`) and the Newton-Euler wrench it puts on the part (:mod:`.wrench`).

Below both the hold setpoints (:mod:`twin.setpoints`, robust over the roll) and the dynamic twin
(:mod:`twin.dynamics`, which rolls on them), so each reads the same motion.
"""

from .options import MotionOptions, motion_options
from .profile import Profile, build_profile, profile_from_options

__all__ = ["MotionOptions", "Profile", "build_profile", "motion_options", "profile_from_options"]
