r"""The roll angle over time: trapezoidal or S-curve (jerk-limited) motion profiles.

A profile is a chain of segments of constant jerk j (the trapezoid's segments have j = 0 and an
acceleration that jumps between them). On a segment starting at :math:`t_0` with angle, rate
and acceleration :math:`(\theta_0, \omega_0, \alpha_0)`, with :math:`s = t - t_0`:

.. math::

    \alpha = \alpha_0 + j s, \quad \omega = \omega_0 + \alpha_0 s + j s^2 / 2, \quad
    \theta = \theta_0 + \omega_0 s + \alpha_0 s^2 / 2 + j s^3 / 6.

The move: accelerate to the peak rate, cruise, decelerate to rest, so that it turns by the
requested angle. Trapezoid: acceleration a for v/a. S-curve: the acceleration ramps at the jerk
J to a (or less: :math:`\min(a, \sqrt{v J})`, when the rate is reached before the ramp ends),
holds, ramps down (seven segments). When the turn is too short to reach the peak rate, the
rate is lowered (bisection) until the accelerating and decelerating halves fit. The move is
framed by ``settle_s`` at rest before and after. Angles in rad inside.

A :class:`Profile` keeps what was asked and what is reached: the peak rate and acceleration
reached, and which limit decides the move (:attr:`Profile.limited_by`): ``"rate"`` (the peak
rate is reached and held), ``"acceleration"`` (the turn is too short to reach the peak rate at
this acceleration) or ``"jerk"`` (nor the acceleration, at this jerk).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class Profile:
    """Segments of constant jerk: start times (S,), (theta, omega, alpha) at each start (S, 3)
    [rad, rad/s, rad/s^2], jerk (S,) [rad/s^3]; the duration [s]; the peak rate and peak
    acceleration reached [rad/s, rad/s^2] and those asked for (``nominal_*``)."""

    starts_s: np.ndarray
    states: np.ndarray
    jerk: np.ndarray
    duration_s: float
    peak_rate_radps: float
    peak_accel_radps2: float = np.nan
    nominal_rate_radps: float = np.nan
    nominal_accel_radps2: float = np.nan
    jerk_limited: bool = False

    @property
    def rate_lowered(self) -> bool:
        """The peak rate reached is below the one asked for."""
        return bool(self.peak_rate_radps < self.nominal_rate_radps * (1 - 1e-9))

    @property
    def accel_lowered(self) -> bool:
        """The peak acceleration reached is below the one asked for."""
        return bool(self.peak_accel_radps2 < self.nominal_accel_radps2 * (1 - 1e-9))

    @property
    def limited_by(self) -> str:
        """What decides the move: "rate" (reached and held), "acceleration" (the turn too short
        to reach the rate at this acceleration) or "jerk" (nor the acceleration)."""
        if not self.rate_lowered:
            return "rate"
        return "jerk" if self.jerk_limited and self.accel_lowered else "acceleration"

    def at(self, t: float) -> tuple[float, float, float]:
        """(theta, omega, alpha) at one time t [s] (plain floats: the checks' fast path)."""
        from bisect import bisect_right

        t = min(max(float(t), 0.0), self.duration_s)
        starts = self._starts
        k = min(max(bisect_right(starts, t) - 1, 0), len(starts) - 1)
        th, om, al = self._states[k]
        j, s = self._jerk[k], t - starts[k]
        return (th + om * s + al * s * s / 2 + j * s**3 / 6, om + al * s + j * s * s / 2,
                al + j * s)

    def __post_init__(self) -> None:
        object.__setattr__(self, "_starts", [float(x) for x in self.starts_s])
        object.__setattr__(self, "_states", [tuple(float(v) for v in row) for row in self.states])
        object.__setattr__(self, "_jerk", [float(x) for x in self.jerk])

    def __call__(self, t):
        """(theta, omega, alpha) at times t (array) [rad, rad/s, rad/s^2]."""
        t = np.clip(np.asarray(t, dtype=float), 0.0, self.duration_s)
        k = np.clip(np.searchsorted(self.starts_s, t, side="right") - 1, 0, len(self.jerk) - 1)
        s = t - self.starts_s[k]
        th, om, al = self.states[k].T
        j = self.jerk[k]
        return (th + om * s + al * s**2 / 2 + j * s**3 / 6, om + al * s + j * s**2 / 2,
                al + j * s)


def _chain(start_rad: float, pieces) -> tuple[np.ndarray, np.ndarray, np.ndarray, float]:
    """Integrate pieces (duration, alpha at start, jerk) from rest at start_rad."""
    t, state = 0.0, np.array([start_rad, 0.0, 0.0])
    starts, states, jerks = [], [], []
    for duration, alpha, jerk in pieces:
        state = np.array([state[0], state[1], alpha])
        starts.append(t)
        states.append(state.copy())
        jerks.append(jerk)
        s = duration
        state = np.array([
            state[0] + state[1] * s + alpha * s**2 / 2 + jerk * s**3 / 6,
            state[1] + alpha * s + jerk * s**2 / 2,
            alpha + jerk * s,
        ])
        t += duration
    return np.array(starts), np.array(states), np.array(jerks), t, state


def _accelerate(rate: float, accel: float, jerk: float | None):
    """Pieces (duration, alpha0, jerk) from rest to ``rate`` [rad/s]."""
    if jerk is None:
        return [(rate / accel, accel, 0.0)]
    a = min(accel, np.sqrt(rate * jerk))
    ramp = a / jerk
    hold = rate / a - ramp
    return [(ramp, 0.0, jerk), (hold, a, 0.0), (ramp, a, -jerk)]


def _angle(pieces) -> float:
    return float(_chain(0.0, pieces)[4][0])


def build_profile(turn_rad: float, rate: float, accel: float, jerk: float | None,
                  settle_s: float = 0.0, start_rad: float = 0.0) -> Profile:
    """The move by ``turn_rad`` with peak rate ``rate`` [rad/s], acceleration ``accel``
    [rad/s^2] and, for an S-curve, jerk ``jerk`` [rad/s^3] (None: trapezoid)."""
    nominal_rate = rate
    up = _accelerate(rate, accel, jerk)
    if 2 * _angle(up) > turn_rad:  # cannot reach the peak rate: lower it
        lo, hi = 0.0, rate
        for _ in range(80):
            mid = 0.5 * (lo + hi)
            fits = 2 * _angle(_accelerate(mid, accel, jerk)) <= turn_rad
            lo, hi = (mid, hi) if fits else (lo, mid)
        rate = lo
        up = _accelerate(rate, accel, jerk)
    cruise = (turn_rad - 2 * _angle(up)) / rate
    down = [(d, -a, -j) for d, a, j in up]
    pieces = [(settle_s, 0.0, 0.0), *up, (max(cruise, 0.0), 0.0, 0.0), *down, (settle_s, 0.0, 0.0)]
    pieces = [p for p in pieces if p[0] > 0]
    starts, states, jerks, total, _ = _chain(start_rad, pieces)
    reached = accel if jerk is None else min(accel, float(np.sqrt(rate * jerk)))
    return Profile(starts, states, jerks, total, rate, reached, nominal_rate, accel,
                   jerk is not None and reached < accel * (1 - 1e-9))


def profile_from_options(options) -> Profile:
    """The profile of :class:`~twin.dynamics.options.MotionOptions`."""
    return build_profile(
        np.radians(options.turn_deg), np.radians(options.rate_deg_per_s),
        np.radians(options.accel_deg_per_s2),
        np.radians(options.jerk_deg_per_s3) if options.profile == "s-curve" else None,
        options.settle_s, np.radians(options.start_deg),
    )
