r"""The hold setpoints as the dynamic twin's feedforward (``twin roll --objective hold``).

The closed loop (:mod:`twin.dynamics.plant`) takes per clamp a pressure setpoint
:math:`p^*(t)` (the feedforward) and a normal-force target :math:`n^*(t)` (the force loop's
reference). With hold setpoints:

- :math:`p^*(t)`: the constant setpoints, or the schedule interpolated linearly over the roll
  angle :math:`\theta(t)` (periodic over a full turn);
- :math:`n^*(t)`: the normal force the forward twin delivers at those pressures under the
  dynamic load :math:`w(t)` and gravity :math:`\gamma(t)`, every pad sticking (:mod:`.sticking`),
  evaluated every :data:`STRIDE_S` and splined, so the force loop has nothing to correct when
  the plant is the model, and corrects what differs when it is not.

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
    """A ``feedforward(times_s, theta_rad, wrench_N, gravity_mps2) -> Targets`` for
    :func:`twin.dynamics.roll` (its instants (K,), angles, loads (K, 6), gravity (K, 3)).

    ``result``: hold setpoints already solved (:func:`.solve.solve_setpoints`); default: solved
    here with the roll's cases (``[hold] roll = true``) at the roll's own motion.

    Raises:
        InfeasibleLoad: no setpoints within the supply hold the roll (the message says what
            binds and the least supply).
    """
    from ..errors import InfeasibleLoad
    from .solve import solve_setpoints

    if result is None:
        result = solve_setpoints(scenario, schedule=schedule, motion=motion, arms=arms,
                                 roll=True)
    if not result.feasible:
        raise InfeasibleLoad(f"hold setpoints: {result.message}",
                             wrench_N=scenario.wrench_N, unbalanced_wrench_N=np.zeros(6),
                             min_mu=np.nan, mu=scenario.fixture.mu)

    def feedforward(times_s, theta_rad, wrench_N, gravity_mps2):
        from ..dynamics.targets import Targets
        from ..forward import forward_options
        from .stack import base_fixture, stack
        from .sticking import solve_stacked

        times = np.asarray(times_s, dtype=float)
        dt = float(np.diff(times).min()) if len(times) > 1 else STRIDE_S
        step = max(round(STRIDE_S / max(dt, 1e-12)), 1)
        keep = np.unique(np.append(np.arange(0, len(times), step), len(times) - 1))
        p = pressures_at(result, np.asarray(theta_rad)[keep])
        fopts = forward_options(scenario)
        fx = base_fixture(scenario, arms, fopts)
        g = np.asarray(gravity_mps2, dtype=float)[keep]
        st = stack(fx, np.asarray(wrench_N, dtype=float)[keep], g,
                   np.broadcast_to(g[0], g.shape), p, np.broadcast_to(p[0], p.shape))
        press = np.abs(fx.torque_Nm).sum()
        states = solve_stacked(st, fopts.tolerance * max(
            float(np.abs(wrench_N).max()), press, 1.0))
        K, N = len(keep), arms.count
        forces = states.f.reshape(K, N, 3)
        normal = np.einsum("mk,tmk->tm", fx.normals, forces)
        return Targets(times[keep], forces, normal, p, np.zeros((K, N), dtype=bool),
                       np.zeros(K, dtype=int))

    feedforward.result = result
    return feedforward
