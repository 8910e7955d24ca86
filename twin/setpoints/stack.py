"""Cases stacked into one fixture: the scenario's N clamps repeated for C loads and pressures.

:func:`base_fixture` is the forward twin's own fixture of the scenario
(:func:`twin.forward.forward_fixture`); :func:`stack` repeats it case by case with each case's
gravity, swing torques (now and at the touch) and load. :func:`stack_geometries` does the
same for cases whose clamps sit at other angles (the Monte Carlo's angle errors): the arms'
mount frames and the contact frames are rebuilt per case.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from ..arm.compliance import actuator_torque_Nm
from ..arm.geometry import mount_frames
from ..forward import forward_fixture
from ..forward.system import ForwardFixture
from ..frames import ring_frames
from .sticking import Stacked, take


def base_fixture(scenario, arms, fopts) -> ForwardFixture:
    """The forward twin's fixture of the scenario's N clamps (its load and arm gravity)."""
    return forward_fixture(scenario, arms, np.zeros(arms.count), options=fopts)


def torques(rows, pressures_Pa) -> np.ndarray:
    """Swing torques of pressures (..., N) [Pa] in the clamping chambers, (..., N) [N m]."""
    return actuator_torque_Nm(rows, pressures_Pa)


def stack(fx: ForwardFixture, wrench_N, gravity_mps2, touch_gravity_mps2, pressure_now_Pa,
          pressure_touch_Pa) -> Stacked:
    """C cases of the fixture ``fx`` (N clamps); cases with the same touch share it.

    Args:
        fx: The scenario's fixture (:func:`base_fixture`).
        wrench_N: Loads, (C, 6) [N, N m].
        gravity_mps2, touch_gravity_mps2: Arm gravity now and at the touch, (C, 3) [m/s^2].
        pressure_now_Pa, pressure_touch_Pa: Set pressures now and when the clamps closed,
            (C, N) [Pa].
    """
    wrench = np.atleast_2d(np.asarray(wrench_N, dtype=float))
    C, N = len(wrench), fx.count
    now_p = np.broadcast_to(np.asarray(pressure_now_Pa, dtype=float), (C, N))
    touch_p = np.broadcast_to(np.asarray(pressure_touch_Pa, dtype=float), (C, N))
    gravity = np.broadcast_to(np.asarray(gravity_mps2, dtype=float), (C, 3))
    touch_g = np.broadcast_to(np.asarray(touch_gravity_mps2, dtype=float), (C, 3))
    _, first, touch_of_case = np.unique(np.concatenate([touch_g, touch_p], axis=1), axis=0,
                                           return_index=True, return_inverse=True)
    arms = np.tile(np.arange(N), C)
    rows = fx.rows.take(arms)
    now = take(fx, arms, gravity_mps2=np.repeat(gravity, N, axis=0),
               torque_Nm=torques(rows, now_p.ravel()))
    touch_arms = np.tile(np.arange(N), len(first))
    at_touch = take(fx, touch_arms, gravity_mps2=np.repeat(touch_g[first], N, axis=0),
                    torque_Nm=torques(fx.rows.take(touch_arms), touch_p[first].ravel()))
    return Stacked(now, at_touch, touch_of_case.ravel(), wrench, N)


def stack_geometries(scenario, arms, fx: ForwardFixture, angles_deg, wrench_N, gravity_mps2,
                     pressure_Pa, mu=None) -> Stacked:
    """C cases whose clamps sit at the angles ``angles_deg`` (C, N) [deg]: the arms' mounts
    and the contact frames turned with them (radii and axial positions as in the scenario).

    ``pressure_Pa`` (C, N) [Pa] is set at the touch and now; ``gravity_mps2`` (C, 3) on the
    arms both times; ``wrench_N`` (C, 6).
    """
    angles = np.asarray(angles_deg, dtype=float)
    C, N = angles.shape
    clamps = scenario.fixture.clamps
    axial = np.array([c.axial_m for c in clamps])
    radii = scenario.contact_radii_m
    flat = angles.ravel()
    params = arms.parameters * C
    rotation, pivot = mount_frames(flat, np.tile(axial, C), scenario.part.radius_m, params)
    index = np.tile(np.arange(N), C)
    rows = replace(fx.rows.take(index), rotation=rotation, pivot_m=pivot)
    frames = ring_frames(flat, np.tile(radii, C), np.tile(axial, C),
                         scenario.fixture.tangent_convention)
    per_arm = lambda g: np.repeat(np.broadcast_to(np.asarray(g, float), (C, 3)), N, axis=0)
    tau = torques(rows, np.asarray(pressure_Pa, dtype=float).ravel())
    wall = fx.part_compliance_m_per_N
    now = ForwardFixture(
        rows=rows, gravity_mps2=per_arm(gravity_mps2), torque_Nm=tau, points_m=frames.positions,
        normals=frames.normals, tangents=np.stack([frames.tangents_1, frames.tangents_2], axis=-1),
        mu=fx.mu if mu is None else mu, wrench_N=fx.wrench_N, length_m=fx.length_m,
        part_compliance_m_per_N=np.tile(wall, C) if np.ndim(wall) else wall)
    return Stacked(now, now, np.arange(C), np.atleast_2d(wrench_N), N)


def turned_arms(scenario, arms, angles_deg):
    """The scenario's arms mounted at the clamp angles ``angles_deg`` (N,) [deg] (the
    vectorised arrays and contact points; the Pinocchio models stay the nominal ones, which
    the forward twin does not use)."""
    clamps = scenario.fixture.clamps
    rotation, pivot = mount_frames(np.asarray(angles_deg, dtype=float),
                                   [c.axial_m for c in clamps], scenario.part.radius_m,
                                   arms.parameters)
    frames = ring_frames(np.asarray(angles_deg, dtype=float), scenario.contact_radii_m,
                         np.array([c.axial_m for c in clamps]),
                         scenario.fixture.tangent_convention)
    return replace(arms, arrays=replace(arms.arrays, rotation=rotation, pivot_m=pivot),
                   contact_points_m=frames.positions)
