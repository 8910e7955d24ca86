r"""The hold setpoints as the dynamic twin's feedforward (``twin roll --objective hold``).

The closed loop (:mod:`.plant`) takes per clamp a pressure setpoint
:math:`p^*(t)` (the feedforward) and a normal-force target :math:`n^*(t)` (the force loop's
reference). With hold setpoints:

- :math:`p^*(t)`: the constant setpoints, or the schedule interpolated linearly over the roll
  angle :math:`\theta(t)` (periodic over a full turn), read off the arms' gravity as the FMU
  does (:func:`twin.setpoints.fmu.roll_angle`);
- :math:`n^*(t)`: the normal force the forward twin delivers at those pressures under the
  dynamic load :math:`w(t)` and gravity :math:`\gamma(t)`, every pad sticking
  (:mod:`twin.setpoints.sticking`), evaluated every :data:`STRIDE_S` (the clamps closed at
  the roll's first instant) and interpolated to every instant, so the force loop has nothing
  to correct when the plant is the model, and corrects what differs when it is not.

No squeeze: the setpoints hold the roll by themselves.
"""

from __future__ import annotations

import numpy as np

STRIDE_S = 0.1
"""The forward twin's targets every 0.1 s of the roll (then a cubic spline)."""


def pressures_at(result, theta_rad) -> np.ndarray:
    """The setpoints at roll angles ``theta_rad`` (K,), (K, N) [Pa]: constant, or the
    schedule interpolated over the angle (periodic over 360 deg)."""
    theta = np.degrees(np.atleast_1d(np.asarray(theta_rad, dtype=float)))
    if result.schedule_Pa is None:
        return np.broadcast_to(result.pressures_Pa, (len(theta), len(result.names))).copy()
    angles = result.schedule_angles_deg
    span = angles[-1] - angles[0]
    period = 360.0 if span + np.diff(angles).min() >= 360.0 - 1e-9 else None
    return np.stack([np.interp(theta, angles, result.schedule_Pa[:, i], period=period)
                     for i in range(result.schedule_Pa.shape[1])], axis=1)


def roll_feedforward(scenario, arms, motion=None, schedule: bool = False, result=None):
    """A ``feedforward(times_s, wrench_N, gravity_mps2) -> Targets`` for
    :func:`twin.dynamics.roll` (its instants (K,), loads (K, 6), the arms' gravity (K, 3)):
    one row per instant, the roll angle read off the gravity
    (:func:`twin.setpoints.fmu.roll_angle`).

    ``result``: hold setpoints already solved (:func:`twin.setpoints.solve_setpoints`);
    default: solved here with the roll's cases (``[hold] roll = true``) at the roll's own
    motion.

    Raises:
        InfeasibleLoad: no setpoints within the supply hold the roll (the message says what
            binds and the least supply).
    """
    from ..errors import InfeasibleLoad
    from ..forward import forward_options
    from ..setpoints.fmu import roll_angle
    from ..setpoints.solve import solve_setpoints
    from ..setpoints.stack import base_fixture

    if result is None:
        result = solve_setpoints(scenario, schedule=schedule, motion=motion, arms=arms,
                                 roll=True)
    if not result.feasible:
        raise InfeasibleLoad(f"hold setpoints: {result.message}",
                             wrench_N=scenario.wrench_N, unbalanced_wrench_N=np.zeros(6),
                             min_mu=np.nan, mu=scenario.fixture.mu)
    g0 = np.asarray(scenario.load.gravity_mps2, dtype=float)
    fopts = forward_options(scenario)
    fx = base_fixture(scenario, arms, fopts)
    touch = {}  # the clamps close at the roll's first instant: its gravity and pressures

    def feedforward(times_s, wrench_N, gravity_mps2):
        from ..setpoints.stack import stack
        from ..setpoints.sticking import solve_stacked
        from .targets import Targets

        times = np.asarray(times_s, dtype=float)
        w = np.asarray(wrench_N, dtype=float)
        g = np.asarray(gravity_mps2, dtype=float)
        theta = np.array([roll_angle(x, g0) for x in g])
        a0 = (0.0 if result.schedule_angles_deg is None
              else np.radians(result.schedule_angles_deg[0]))
        theta = a0 + np.mod(theta - a0, 2 * np.pi)  # within the schedule's turn
        p = pressures_at(result, theta)
        if not touch:
            touch.update(gravity=g[0].copy(), pressure=p[0].copy())
        dt = float(np.diff(times).min()) if len(times) > 1 else STRIDE_S
        step = max(round(STRIDE_S / max(dt, 1e-12)), 1)
        keep = np.unique(np.append(np.arange(0, len(times), step), len(times) - 1))
        K, N = len(keep), arms.count
        st = stack(fx, w[keep], g[keep], np.broadcast_to(touch["gravity"], (K, 3)), p[keep],
                   np.broadcast_to(touch["pressure"], (K, N)))
        states = solve_stacked(st, fopts.tolerance * max(float(np.abs(w).max()), 1.0))
        coarse = states.f.reshape(K, N, 3)
        forces = np.stack([[np.interp(times, times[keep], coarse[:, i, a]) for a in range(3)]
                           for i in range(N)]).transpose(2, 0, 1)
        normal = np.einsum("mk,tmk->tm", fx.normals, forces)
        return Targets(times, forces, normal, p, np.zeros((len(times), N), dtype=bool),
                       np.zeros(len(times), dtype=int))

    feedforward.result = result
    return feedforward
