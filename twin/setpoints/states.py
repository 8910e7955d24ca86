"""The sticking equilibria of stacked cases, as the Python and the compiled solves return them
(:mod:`.sticking`, :mod:`.native`)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class Gains:
    """At each arm's answer: N = d f / d e (M, 3, 3) [N/m], g = d f / d tau at a fixed pad
    (M, 3) [N / (N m)], d P0 / d tau at the touch (M, 3) [m / (N m)]."""

    force_gain: np.ndarray
    torque_gain: np.ndarray
    touch_gain: np.ndarray


@dataclass(frozen=True)
class StickStates:
    """The sticking equilibria of C cases.

    Attributes:
        q: Arm poses, (M, 4); f: forces on the part, (M, 3) [N]; d: the part's displacement
            from the clamped pose per case, (C, 6) [m, rad].
        touch_q, touch_f: The touch state, (M, 4), (M, 3) [N]; touch_m: P^0 (M, 3) [m].
        converged: Per case, (C,); residual_N: the largest scaled residual per case (C,) [N];
            iterations: Newton steps per case (C,).
        gains: The compiled core's gains at the answer (:class:`Gains`), or None.
    """

    q: np.ndarray
    f: np.ndarray
    d: np.ndarray
    touch_q: np.ndarray
    touch_f: np.ndarray
    touch_m: np.ndarray
    converged: np.ndarray
    residual_N: np.ndarray
    iterations: np.ndarray
    gains: object = None
