r"""The wrench the clamps must exert on a rolling part: Newton-Euler, in the object frame.

The ring turns the part by theta about X0 (through the object origin), so in the object frame
(which turns with the part) :math:`\omega = \dot\theta e_x`, :math:`\alpha = \ddot\theta e_x`,
gravity reads :math:`g(\theta) = R_x(-\theta) g_0` (:func:`twin.frames.roll_gravity`), and the
centre of mass c (offset from the axis) accelerates by
:math:`a_c = \alpha \times c + \omega \times (\omega \times c)`. Newton-Euler for the part
(mass m, inertia :math:`I_c` about c) held by the clamps, whose wrench about the origin is w:

.. math::

    w = \begin{bmatrix} m (a_c - g) \\ I_c \alpha + \omega \times I_c \omega
        + c \times m (a_c - g) \end{bmatrix} + w_\text{load},

:math:`w_\text{load}` the scenario's ``[load] wrench`` (fixed in the object frame). At rest this
is the scenario's w. The gyroscopic term vanishes for an axisymmetric part about X0 and not
for a full inertia tensor with products of inertia. Inertia: a thin-walled shell
(:math:`I_{xx} = m R^2`, :math:`I_{yy} = I_{zz} = m (R^2/2 + L^2/12)`), a solid cylinder
(:math:`m R^2 / 2`, :math:`m (R^2/4 + L^2/12)`), or the ``[motion] inertia_kgm2`` tensor.
"""

from __future__ import annotations

import numpy as np

from ..frames import roll_gravity


def inertia_tensor(scenario, options) -> np.ndarray:
    """I_c about the centre of mass, object frame, (3, 3) [kg m^2]."""
    if options.inertia_kgm2 is not None:
        return np.asarray(options.inertia_kgm2, dtype=float)
    m = scenario.part.mass_kg or 0.0
    R, L = scenario.part.radius_m, scenario.part.length_m or 0.0
    if options.inertia_model == "shell":
        return np.diag([m * R**2, m * (R**2 / 2 + L**2 / 12), m * (R**2 / 2 + L**2 / 12)])
    return np.diag([m * R**2 / 2, m * (R**2 / 4 + L**2 / 12), m * (R**2 / 4 + L**2 / 12)])


def roll_wrench(mass_kg: float, com_m, inertia_kgm2, g0_mps2, theta, omega, alpha,
                load_wrench_N=None) -> tuple[np.ndarray, np.ndarray]:
    """w (T, 6) [N, N m] and gravity in the object frame (T, 3) [m/s^2] along a roll.

    Args:
        mass_kg, com_m, inertia_kgm2: m, c (3,) [m], I_c (3, 3) [kg m^2].
        g0_mps2: Gravity at theta = 0, object frame (3,) [m/s^2].
        theta, omega, alpha: Angle, rate and acceleration of the roll, (T,) [rad, rad/s, rad/s^2].
        load_wrench_N: The scenario's [load] wrench (6,) [N, N m], or None.
    """
    theta, omega, alpha = (np.atleast_1d(np.asarray(x, dtype=float)) for x in (theta, omega, alpha))
    c = np.asarray(com_m, dtype=float)
    I = np.asarray(inertia_kgm2, dtype=float)
    g = roll_gravity(g0_mps2, np.degrees(theta))
    zero = np.zeros_like(theta)
    w_vec = np.stack([omega, zero, zero], axis=-1)
    a_vec = np.stack([alpha, zero, zero], axis=-1)
    a_c = np.cross(a_vec, c) + np.cross(w_vec, np.cross(w_vec, c))
    force = mass_kg * (a_c - g)
    moment = a_vec @ I.T + np.cross(w_vec, w_vec @ I.T) + np.cross(c, force)
    w = np.concatenate([force, moment], axis=-1)
    if load_wrench_N is not None:
        w = w + np.asarray(load_wrench_N, dtype=float)
    return w, g


def roll_wrench_at(mass_kg: float, c, I, g0, theta: float, omega: float, alpha: float,
                   load=None) -> tuple[np.ndarray, np.ndarray]:
    """:func:`roll_wrench` at one instant, written out (omega, alpha along X0): w (6,), g (3,)."""
    cos, sin = np.cos(theta), np.sin(theta)
    g = np.array([g0[0], cos * g0[1] + sin * g0[2], -sin * g0[1] + cos * g0[2]])
    a_c = np.array([0.0, -alpha * c[2] - omega**2 * c[1], alpha * c[1] - omega**2 * c[2]])
    F = mass_kg * (a_c - g)
    w = np.empty(6)
    w[:3] = F
    w[3] = alpha * I[0, 0] + c[1] * F[2] - c[2] * F[1]
    w[4] = alpha * I[1, 0] - omega**2 * I[2, 0] + c[2] * F[0] - c[0] * F[2]
    w[5] = alpha * I[2, 0] + omega**2 * I[1, 0] + c[0] * F[1] - c[1] * F[0]
    if load is not None:
        w += load
    return w, g


def scenario_roll_wrench(scenario, options, theta, omega, alpha):
    """:func:`roll_wrench` for a scenario (its mass, centre of mass, gravity and load)."""
    if scenario.load.gravity_mps2 is None:
        from ..errors import ScenarioError

        raise ScenarioError("load.gravity_mps2", f"{scenario.name}: rolling needs gravity")
    return roll_wrench(scenario.part.mass_kg, scenario.part.center_of_mass_m,
                       inertia_tensor(scenario, options), scenario.load.gravity_mps2, theta,
                       omega, alpha, scenario.load.wrench)
