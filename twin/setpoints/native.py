"""The sticking solve in the compiled core (``twin_stick_solve``, twin/native/stick.c).

The same equations and Newton iteration as :mod:`.sticking` (held to it at 1e-9 of the force
scale by the tests), per case in C: the touch, the sticking equilibrium and, at the answer,
the gains the linear stick model is built from (N_i, g_i, d P0_i / d tau_i), so
:func:`.model.linear_stick` needs no further linearisation. :func:`available` says whether
the core has it.
"""

from __future__ import annotations

import numpy as np

from .states import Gains, StickStates

MAX_NEWTON = 30


def _core():
    try:
        from .. import core
    except ImportError:  # the binding layer without twin.core
        return None
    return core if hasattr(core.lib, "twin_stick_solve") else None


def available() -> bool:
    """The compiled core has the sticking solve."""
    return _core() is not None


def solve(st, tol_N, gains: bool = True):
    """The :class:`.states.StickStates` of the stacked cases, in C (with its ``gains``)."""
    from ..arm.capacity import arm_buffer

    core = _core()
    ffi, lib = core.ffi, core.lib
    fx, C, N = st.fixture, st.cases, st.count
    M = C * N
    at_touch = st.touch_arms()
    dense = lambda a, shape=None: np.ascontiguousarray(
        a if shape is None else np.broadcast_to(a, shape), dtype=float)
    arms = dense(arm_buffer(fx.rows))
    gravity, touch_gravity = dense(fx.gravity_mps2), dense(st.touch_fixture.gravity_mps2[at_touch])
    torque, touch_torque = dense(fx.torque_Nm), dense(st.touch_fixture.torque_Nm[at_touch])
    points, normals, tangents = dense(fx.points_m), dense(fx.normals), dense(fx.tangents)
    wall = dense(fx.part_compliance_m_per_N, (M,))
    wrench = dense(st.wrench_N)
    tol = dense(tol_N, (C,))
    q, f, d = np.empty((M, 4)), np.empty((M, 3)), np.empty((C, 6))
    touch_q, touch_f, touch_pad = np.empty((M, 4)), np.empty((M, 3)), np.empty((M, 3))
    converged, iterations = np.empty(C, np.intc), np.empty(C, np.intc)
    residual = np.empty(C)
    out = (np.empty((M, 3, 3)), np.empty((M, 3)), np.empty((M, 3))) if gains else None
    null = ffi.NULL
    lib.twin_stick_solve(
        C, N, ffi.cast("twin_arm *", core.doubles(arms, 41 * M, "arms")),
        core.doubles(gravity, 3 * M), core.doubles(touch_gravity, 3 * M),
        core.doubles(torque, M), core.doubles(touch_torque, M), core.doubles(points, 3 * M),
        core.doubles(normals, 3 * M), core.doubles(tangents, 6 * M), core.doubles(wall, M),
        core.doubles(wrench, 6 * C), float(fx.length_m), core.doubles(tol, C), MAX_NEWTON,
        core.writable(q), core.writable(f), core.writable(d), core.writable(touch_q),
        core.writable(touch_f), core.writable(touch_pad), core.ints(converged, out=True),
        core.ints(iterations, out=True), core.writable(residual),
        *((null, null, null) if out is None else tuple(core.writable(a) for a in out)))
    return StickStates(q, f, d, touch_q, touch_f, touch_pad, converged.astype(bool), residual,
                       iterations.astype(int), None if out is None else Gains(*out))
