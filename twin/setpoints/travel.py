"""The arms' travel at the sticking equilibria: every joint within its limits.

At each case's sticking equilibrium the arms' actual pose (the pose on the part's nominal
surface plus the swing rotation that takes up the part's normal motion at the pad,
:func:`twin.forward.system.travel`) against ``swing_limits_rad``, ``adapt_limits_rad``,
``tilt_limits_rad`` and the felt's ``felt_max_compression_m``. Setpoints whose equilibrium
needs a joint beyond its travel are not held (the forward twin would put that swing at its end
stop, where it is no longer a force source).
"""

from __future__ import annotations

import numpy as np

from ..arm.geometry import JOINT_NAMES
from ..forward.system import ForwardState, linearise, travel
from .sticking import Stacked, StickStates, take


def beyond_travel(st: Stacked, states: StickStates) -> np.ndarray:
    """Joints beyond their travel per case and clamp, (C, N, 4) bool."""
    fx, C, N = st.fixture, st.cases, st.count
    shifted = states.touch_m + np.einsum("mkj,mj->mk", fx.B, np.repeat(states.d, N, axis=0))
    sub = take(fx, np.arange(fx.count), touch_m=shifted)
    state = ForwardState(states.q, states.f, np.zeros((fx.count, 2)), np.zeros(6))
    return travel(sub, state, linearise(sub, state)).beyond.reshape(C, N, 4)


def travel_words(beyond: np.ndarray, names, case_names) -> list[str]:
    """"case: clamp joint" of each joint beyond its travel (the first case's, then counts)."""
    out = []
    for c in np.flatnonzero(beyond.any(axis=(1, 2))):
        joints = [f"{names[i]} {JOINT_NAMES[j]}" for i, j in zip(*np.nonzero(beyond[c]))]
        out.append(f"{case_names[c]}: {', '.join(joints)}")
    return out
