r"""Contact frames of clamps on a ring around the part (Section 2.2, Fig. 5).

Object frame B-X0Y0Z0 at the part's geometric centre, X0 the part's axis. A clamp
at angle :math:`\theta_i` (about X0, from +Y0 towards +Z0) and axial position
:math:`a_i` touches the part at

.. math::

    r_i = (a_i,\ \rho_i \cos\theta_i,\ \rho_i \sin\theta_i), \qquad
    z_i = -(0,\ \cos\theta_i,\ \sin\theta_i)

with :math:`\rho_i` the local part radius and :math:`z_i` the inward normal. The
first tangent is axial, :math:`t_{1i} = (-1, 0, 0)` (the paper's x_i). The second
is :math:`t_{2i} = z_i \times t_{1i}` (a right-handed frame), or with the
``"paper"`` convention the paper's :math:`y_i = \pm(0, -\sin\theta_i, \cos\theta_i)`,
+ for odd and - for even clamp numbers, which reproduces the signs of its tables.
The tangent convention changes the signs of tangential components, never phi.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .errors import ScenarioError

TANGENT_CONVENTIONS = ("right-handed", "paper")


_NEXT, _LAST = np.array([1, 2, 0]), np.array([2, 0, 1])


def cross(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """a x b over the last axis (3), written out: np.cross's axis handling costs more than the
    products for the few clamps of a fixture."""
    return a[..., _NEXT] * b[..., _LAST] - a[..., _LAST] * b[..., _NEXT]


def roll_gravity(g0_mps2, theta_deg) -> np.ndarray:
    r"""Gravity in the object frame after the ring rolls the part by theta about X0.

    The part turns by +theta about X0 in the world, so a world-fixed g0 reads
    :math:`g(\theta) = R_x(-\theta)\, g_0`: :math:`g_y = \cos\theta\, g_{0y} + \sin\theta\, g_{0z}`,
    :math:`g_z = -\sin\theta\, g_{0y} + \cos\theta\, g_{0z}`.

    Args:
        g0_mps2: Gravity at theta = 0, (3,) [m/s^2].
        theta_deg: Roll angles, (K,) [deg].

    Returns:
        (K, 3) [m/s^2].
    """
    g0 = np.asarray(g0_mps2, dtype=float)
    th = np.radians(np.asarray(theta_deg, dtype=float))
    c, s = np.cos(th), np.sin(th)
    return np.stack(
        [np.full_like(th, g0[0]), c * g0[1] + s * g0[2], -s * g0[1] + c * g0[2]], axis=-1
    )


@dataclass(frozen=True)
class ContactFrames:
    """Contact points and frames of N clamps, object frame.

    Attributes:
        positions: Contact points r_i, (N, 3) [m].
        normals: Inward unit normals z_i, (N, 3).
        tangents_1: Axial unit tangents, (N, 3).
        tangents_2: Circumferential unit tangents, (N, 3).
    """

    positions: np.ndarray
    normals: np.ndarray
    tangents_1: np.ndarray
    tangents_2: np.ndarray

    @property
    def count(self) -> int:
        return len(self.positions)

    def rotations(self) -> np.ndarray:
        """Rotation matrices [t1 t2 z] of the contact frames, (N, 3, 3)."""
        return np.stack([self.tangents_1, self.tangents_2, self.normals], axis=-1)


def ring_frames(
    angles_deg: np.ndarray,
    radii_m: np.ndarray,
    axial_m: np.ndarray,
    tangent_convention: str = "right-handed",
) -> ContactFrames:
    """Contact frames of clamps on a ring.

    Args:
        angles_deg: Clamp angles theta_i about X0, (N,) [deg].
        radii_m: Local part radius at each clamp, (N,) [m].
        axial_m: Axial positions along X0, (N,) [m].
        tangent_convention: ``"right-handed"`` or ``"paper"`` (see module doc).

    Returns:
        The contact frames.
    """
    if tangent_convention not in TANGENT_CONVENTIONS:
        raise ScenarioError(
            "fixture.tangent_convention",
            f"unknown tangent convention {tangent_convention!r}; known: {TANGENT_CONVENTIONS}",
        )
    theta = np.deg2rad(np.asarray(angles_deg, dtype=float))
    cos, sin, radii = np.cos(theta), np.sin(theta), np.asarray(radii_m, dtype=float)
    positions, normals, tangents_1 = np.zeros((3, len(theta), 3))  # component by component:
    positions[:, 0] = axial_m  # a few clamps cost numpy's per-call overhead, not arithmetic
    positions[:, 1] = cos * radii
    positions[:, 2] = sin * radii
    normals[:, 0] = -0.0  # -(0, cos, sin), signs of zero included
    normals[:, 1] = -cos
    normals[:, 2] = -sin
    tangents_1[:, 0] = -1.0
    tangents_2 = cross(normals, tangents_1)
    if tangent_convention == "paper":
        # The paper's y_i: + for odd clamp numbers (left-handed frames), - for even.
        tangents_2[0::2] *= -1.0  # clamps 1, 3, 5, ... (indices 0, 2, 4, ...)
    return ContactFrames(positions, normals, tangents_1, tangents_2)
