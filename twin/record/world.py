r"""Which way is up: the world frame W the 3D views are drawn in, and gravity in it.

The fixture is logged in the object frame B-X0Y0Z0 (entity ``fixture``); the 3D views look at
the world ``/`` (``RIGHT_HAND_Z_UP``), and ``fixture`` carries the rotation :math:`R_{WB}` that
puts gravity straight down, :math:`R_{WB}\,\hat g = -Z_W`, with the part axis X0 kept as
horizontal as gravity allows (:func:`world_rotation`).

Gravity, in this order (:func:`reference_gravity`):

1. the scenario's ``load.gravity_mps2``;
2. a scenario that states none but gives its load as an explicit wrench: the load is read as a
   weight, gravity along the object axis (+-X0, +-Y0, +-Z0) nearest to the load's force
   :math:`L_F = -w_F` (|g| = 9.80665 m/s^2). paper-15t's w_z = -147 kN is the 15 t weight only
   if gravity points along +Z0 (its own assumption text): its world is Z0-down, its load
   arrow points down, and the clamps at Z0 > 0 (the paper's odd ones) are below the part;
3. no load force at all: -Z0 (Z0 up, the arm model's default).

A roll turns the fixture about X0 in the world (:func:`roll_rotation`); gravity stays down.
"""

from __future__ import annotations

import numpy as np
import rerun as rr

from ..units import STANDARD_GRAVITY_MPS2
from . import colors, moving, paths

GRAVITY_RGB = list(colors.LOAD_RGB)
DEFAULT_GRAVITY_MPS2 = np.array([0.0, 0.0, -STANDARD_GRAVITY_MPS2])


def reference_gravity(scenario) -> tuple[np.ndarray, str]:
    """(gravity in the object frame (3,) [m/s^2], where it comes from, in words)."""
    if scenario.load.gravity_mps2 is not None:
        return np.asarray(scenario.load.gravity_mps2, dtype=float), "the scenario's gravity_mps2"
    load = -np.asarray(scenario.load.wrench, dtype=float)[:3]
    if not np.any(load):
        return DEFAULT_GRAVITY_MPS2.copy(), "no gravity given and no load force: -Z0"
    k = int(np.argmax(np.abs(load)))
    g = np.zeros(3)
    g[k] = np.sign(load[k]) * STANDARD_GRAVITY_MPS2
    axis = f"{'+' if g[k] > 0 else '-'}{'XYZ'[k]}0"
    return g, f"implied by the load (no gravity given): along {axis}, the load's largest force"


def world_rotation(gravity_mps2) -> np.ndarray:
    """R_WB (3, 3): object-frame vectors to world vectors, gravity along -Z_W, X_W = X0 if level.

    Rows are the world axes in object coordinates: z = -g/|g|, x = X0 made orthogonal to z (Y0
    if gravity runs along X0), y = z x x.
    """
    g = np.asarray(gravity_mps2, dtype=float)
    norm = np.linalg.norm(g)
    z = -g / norm if norm > 0 else np.array([0.0, 0.0, 1.0])
    x = np.array([1.0, 0.0, 0.0]) if abs(z[0]) < 0.99 else np.array([0.0, 1.0, 0.0])
    x = x - (x @ z) * z
    x /= np.linalg.norm(x)
    return np.stack([x, np.cross(z, x), z])


def roll_rotation(angle_deg) -> np.ndarray:
    """R_x(theta) for each angle [deg]: the ring turns the part by +theta about X0, (K, 3, 3)."""
    t = np.deg2rad(np.atleast_1d(np.asarray(angle_deg, dtype=float)))
    c, s, one, zero = np.cos(t), np.sin(t), np.ones_like(t), np.zeros_like(t)
    return np.stack(
        [
            np.stack([one, zero, zero], -1),
            np.stack([zero, c, -s], -1),
            np.stack([zero, s, c], -1),
        ],
        axis=-2,
    )


def up(gravity_mps2) -> np.ndarray:
    """World up in the object frame, (3,): the last row of R_WB."""
    return world_rotation(gravity_mps2)[2]


def log_world(
    rec, gravity_mps2, source: str, where_m, length_m: float, rotate: bool = True
) -> np.ndarray:
    """Static: Z up at ``/``, gravity drawn at ``where_m`` (world), and (``rotate``) the
    fixture's rotation R_WB; a roll logs its own rotations instead (:func:`log_roll`).

    Returns R_WB.
    """
    g = np.asarray(gravity_mps2, dtype=float)
    R = world_rotation(g)
    rec.log("/", rr.ViewCoordinates.RIGHT_HAND_Z_UP, static=True, strict=True)
    if rotate:
        rec.log(paths.FIXTURE, rr.Transform3D(mat3x3=R), static=True, strict=True)
    rec.log(
        paths.GRAVITY,
        rr.Arrows3D(
            origins=[where_m],
            vectors=[[0.0, 0.0, -length_m]],
            colors=[GRAVITY_RGB],
            radii=0.02 * length_m,
            labels=["g"],
            show_labels=True,
        ),
        rr.AnyValues(gravity_mps2=g, source=source),
        static=True,
        strict=True,
    )
    return R


def log_roll(rec, index, gravity_mps2, angles_deg) -> None:
    """The fixture turned by the roll angle about X0, per tick: R_WB(theta) = R_WB(0) R_x(theta)."""
    R = world_rotation(gravity_mps2) @ roll_rotation(angles_deg)
    moving.log_rows(rec, paths.FIXTURE, index, rr.Transform3D, len(R), mat3x3=R)
