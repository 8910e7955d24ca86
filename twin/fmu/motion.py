r"""The load on the part from its motion: weight and inertia, in the object frame.

A plant gives the part's linear acceleration a (of its centre of mass c), its
angular acceleration alpha and the direction of gravity, all in object-frame
axes. Newton-Euler for the rigid part held by the clamps,

.. math::

    m a = \sum_i f_i + m g, \qquad
    I_c \alpha = \sum_i (r_i - c) \times f_i,

gives the load at the centre of mass L = m (g - a) with moment -I_c alpha, and
the wrench the clamps must exert about the object-frame origin

.. math::

    w = -\begin{bmatrix} m (g - a) \\ c \times m (g - a) - I_c \alpha \end{bmatrix}.

The gyroscopic term omega x I_c omega is left out: it vanishes for the rolling
ring, whose angular velocity is along the axis of an axisymmetric part, and it
is small for the slow pitch of a vehicle.

Inertia (assumption): the part is a **thin-walled cylindrical shell** about X0
(a cabin or fuselage section), mass m, radius R, length L, open ends:
I_xx = m R^2, I_yy = I_zz = m (R^2 / 2 + L^2 / 12). A scenario without a length
gives a ring (L = 0).
"""

from __future__ import annotations

import numpy as np


def shell_inertia(mass_kg: float, radius_m: float, length_m: float | None) -> np.ndarray:
    """Inertia tensor I_c of a thin-walled cylindrical shell about X0, (3, 3) [kg m^2]."""
    length = 0.0 if length_m is None else float(length_m)
    axial = mass_kg * radius_m**2
    transverse = mass_kg * (radius_m**2 / 2.0 + length**2 / 12.0)
    return np.diag([axial, transverse, transverse])


def gravity_vector(direction: np.ndarray, magnitude_mps2: float) -> np.ndarray:
    """g = magnitude * direction / |direction|, (3,) [m/s^2]; zero for a zero direction.

    The norm is scaled as the FMU's (``fmu_unit_direction``): s ||direction / s|| with
    s = max |direction_j|, so (0, 1e308, -1e308) is a direction and (0, 0, -5e-324) too.
    """
    direction = np.asarray(direction, dtype=float)
    scale = float(np.max(np.abs(direction))) if direction.size else 0.0
    if not (scale > 0.0 and np.isfinite(scale)):
        return np.zeros(3)
    unit = direction / scale
    unit = unit / np.sqrt(float(unit @ unit))
    return magnitude_mps2 * unit


def motion_wrench(
    mass_kg: float,
    center_of_mass_m: np.ndarray,
    inertia_kgm2: np.ndarray,
    accel_mps2: np.ndarray,
    alpha_radps2: np.ndarray,
    gravity_mps2: np.ndarray,
) -> np.ndarray:
    """w = -L, the wrench the clamps exert to carry weight and inertia, (6,) [N, N m].

    Args:
        mass_kg: m [kg].
        center_of_mass_m: c, object frame, (3,) [m].
        inertia_kgm2: I_c about the centre of mass, (3, 3) [kg m^2].
        accel_mps2: a of the centre of mass, object-frame axes, (3,) [m/s^2].
        alpha_radps2: alpha, object-frame axes, (3,) [rad/s^2].
        gravity_mps2: g, object-frame axes, (3,) [m/s^2].
    """
    force = mass_kg * (np.asarray(gravity_mps2, dtype=float) - np.asarray(accel_mps2, dtype=float))
    alpha = np.asarray(alpha_radps2, dtype=float)
    moment = np.cross(center_of_mass_m, force) - inertia_kgm2 @ alpha
    return -np.concatenate([force, moment])
