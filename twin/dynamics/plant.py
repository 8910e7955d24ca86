r"""The closed loop as one ODE: controller, valves, chambers, pistons, the part held in stick.

State per clamp i: the chamber's absolute pressure :math:`p_i` [Pa], the rod force on the
linkage :math:`F_i` [N], the pressure loop's integral :math:`z_i` [Pa s] and the force trim
:math:`s_i` [Pa]. At time t (roll angle, rate, acceleration from the profile; the arms'
gravity gamma):

- the normal force the pad delivers (what a load cell at the pad reads): the arm as a force
  source, linear about the rest state (:mod:`.stick`),
  :math:`n_i = n^0_i + z_i^T g_i (\tau_i - \tau^0_i) + z_i^T \Gamma_i (\gamma - \gamma^0)`,
  :math:`\tau_i = F_i r_{c,i}`; clamp by clamp, so the loop is block-diagonal (the fixture's
  coupling and friction enter at the samples: the forward twin's delivered normal force minus
  this model's, held until the next sample, is added, as a load cell would read it);
- setpoints from the re-solved optimizer (:mod:`.targets`): the normal-force target
  :math:`n^*_i` and its pressure :math:`p^*_i` (the inverse twin), the **feedforward**;
- force loop (``feedback = "force"``, slow): :math:`\dot s_i = k_f (n^*_i - n_i) / g_i`,
  :math:`g_i = \partial n_i / \partial p_i` the arm's gain, so the pressure setpoint
  :math:`p^*_i + s_i` moves until the pad delivers its target (integral action: no steady error);
- pressure loop (PI, fast): setpoint :math:`\bar p_i = \mathrm{clip}(p^*_i + s_i, 0, p_s)`,
  :math:`e_i = \bar p_i - p_{g,i}`, raw command :math:`v_i = u_{ff} + k_p e_i + k_i z_i`,
  :math:`u_i = \mathrm{sat}(v_i)`, :math:`\dot z_i = e_i + (u_i - v_i) / (k_i T_t)`, and the trim
  likewise pulled back by :math:`(\bar p_i - p^*_i - s_i) / T_t` (back-calculation anti-windup,
  :math:`T_t` = 20 ms: continuous, so the stiff solver meets no switch); :math:`u_{ff}` the flow
  :math:`V \dot p^* / (n R T_s)` the setpoint's rate needs, over the valve's full flow;
- piston, chamber and valve flow as in :mod:`.pneumatics`.

The cascade keeps the loops apart: the pressure loop's bandwidth (about
:math:`k_p n R T_s \dot m_\max / V`, some 200 rad/s with the defaults) is far above the force
trim's :math:`k_f` (20 rad/s), and the force loop never sees the pistons' fast stick-slip.

The integrator calls the right-hand side and its Jacobian in the compiled core
(``twin/native/loop.c``, one call each, every constant packed once into a float64 buffer);
:meth:`ClosedLoop.rhs_python` and :meth:`ClosedLoop.jacobian_python` are the numpy reference
it is tested against, and the fallback for a ``gravity_of`` other than :class:`RotatedGravity`.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .. import _core
from . import pneumatics as pn

TRACKING_S = 0.02
"""Tracking time of the back-calculation anti-windup [s]."""
JAC_FLOOR = (1e5, 10.0, 10.0, 1e3)
"""Scale of each state group for the finite-difference steps: Pa, N, Pa s, Pa."""


@dataclass(frozen=True)
class ClampHardware:
    """Per-clamp constants (N,): piston area [m^2], eta, moment arm [m], rod stiffness
    k_p [N/m], supply (absolute) [Pa], dead volume [m^3], piston travel at the clamped pose
    [m], and the force-to-pressure gain of the force feedback [N/Pa]."""

    area_m2: np.ndarray
    efficiency: np.ndarray
    moment_arm_m: np.ndarray
    rod_stiffness_N_per_m: np.ndarray
    supply_abs_Pa: np.ndarray
    dead_volume_m3: np.ndarray
    stroke_m: np.ndarray
    normal_per_Pa: np.ndarray


@dataclass(frozen=True)
class RotatedGravity:
    """The arms' gravity in the object frame at roll angle theta [rad]: ``g0_mps2`` (3,)
    [m/s^2] turned about X0, :math:`(g_x, c g_y + s g_z, -s g_y + c g_z)`."""

    g0_mps2: np.ndarray

    def __call__(self, theta):
        g0 = self.g0_mps2
        c, s = np.cos(theta), np.sin(theta)
        return np.array([g0[0], c * g0[1] + s * g0[2], -s * g0[1] + c * g0[2]])


def grouped_jacobian(rhs, t, y, n: int) -> np.ndarray:
    """d rhs / d y (4N x 4N) by four grouped forward differences: each clamp's derivatives
    depend only on its own states, so all clamps' p (then F, z, s) move at once."""
    f0 = rhs(t, y)
    J = np.zeros((4 * n, 4 * n))
    rows = np.arange(4 * n).reshape(4, n)
    for g in range(4):
        h = 1e-7 * np.maximum(np.abs(y[g * n:(g + 1) * n]), JAC_FLOOR[g])
        yp = y.copy()
        yp[g * n:(g + 1) * n] += h
        d = (rhs(t, yp) - f0).reshape(4, n) / h
        J[rows, rows[g][None, :]] = d
    return J


class ClosedLoop:
    """The ODE right-hand side of the closed loop (see the module doc); states (4N,).

    ``native`` (default: when ``gravity_of`` is a :class:`RotatedGravity`) evaluates
    :meth:`rhs` and :meth:`jacobian` in the compiled core. The hardware, options, profile,
    stick model and targets are packed on the first call; ``F_ref`` repacks, and the load
    cells' ``coupling_N`` is read at every call."""

    def __init__(self, hw: ClampHardware, options, profile, stick, targets, gravity_of,
                 native: bool | None = None):
        self.hw, self.o, self.profile = hw, options, profile
        self.stick, self.targets = stick, targets
        self.gravity_of = gravity_of  # theta -> the arms' gravity, object frame (3,)
        self.n = len(hw.area_m2)
        self.native = isinstance(gravity_of, RotatedGravity) if native is None else native
        if self.native and not isinstance(gravity_of, RotatedGravity):
            raise ValueError("native: the compiled loop needs gravity_of = RotatedGravity(g0)")
        self.F_ref = None
        self.coupling_N = np.zeros(self.n)
        z = stick.fixture.normals  # the arms' normal-force response, once
        self._n0 = np.einsum("mk,mk->m", z, stick.f0)
        self._gn = np.einsum("mk,mk->m", z, stick.g_tau) * hw.moment_arm_m
        self._Gn = np.einsum("mk,mkl->ml", z, stick.g_gamma)
        self._floor = 0.1 * pn.mass_flow(options.valve_C_m3_per_s_Pa, options.valve_b,
                                         options.valve_m, hw.supply_abs_Pa, 0.0,
                                         options.temperature_K)

    def set_targets(self, targets) -> None:
        """Another window of targets (:class:`~.targets.TargetStream`): packed again on the
        next native call."""
        self.targets = targets
        self._params = None

    @property
    def F_ref(self):
        """The rod forces of the volumes' reference stroke (N,) [N]."""
        return self._F_ref

    @F_ref.setter
    def F_ref(self, value):
        self._F_ref = value
        self._params = None  # packed again on the next native call

    @property
    def coupling_N(self):
        """The load cells' coupling (N,) [N], held between samples."""
        return self._coupling

    @coupling_N.setter
    def coupling_N(self, value):
        self._coupling = np.ascontiguousarray(value, dtype=float)

    def _pack(self) -> np.ndarray:
        """Every constant of the loop in the layout of ``twin/native/loop.h``."""
        o, hw, stick, prof = self.o, self.hw, self.stick, self.profile
        spline = self.targets._both
        knots, segments = len(spline.x), len(prof.jerk)
        header = [self.n, knots, segments, o.feedback == "force", o.atmosphere_Pa,
                  o.valve_C_m3_per_s_Pa, o.valve_b, o.valve_m, o.temperature_K, o.polytropic_n,
                  o.breakaway_pressure_Pa, o.viscous_N_s_per_m, o.kp_per_Pa, o.ki_per_Pa_s,
                  o.force_trim_per_s, TRACKING_S, prof.duration_s,
                  *self.gravity_of.g0_mps2, *stick.gamma0, *JAC_FLOOR]
        clamps = [hw.area_m2, hw.efficiency, hw.rod_stiffness_N_per_m, hw.supply_abs_Pa,
                  hw.dead_volume_m3, hw.stroke_m, hw.normal_per_Pa,
                  np.broadcast_to(self.F_ref, (self.n,)), self._floor, self._n0, self._gn,
                  stick.tau0 / hw.moment_arm_m, self._Gn]
        params = np.concatenate([np.asarray(a, dtype=float).ravel() for a in (
            header, *clamps, prof.starts_s, prof.states, prof.jerk, spline.x, spline.c)])
        assert len(params) == _core.loop_size(self.n, knots, segments)
        return params

    def unpack(self, y):
        """(p, F, z, s) of the state y (4N,)."""
        n = self.n
        return y[:n], y[n:2 * n], y[2 * n:3 * n], y[3 * n:]

    def friction_N(self, p_gauge):
        """Coulomb seal friction A (p_b + (1 - eta) p_g) [N]."""
        hw = self.hw
        return hw.area_m2 * (self.o.breakaway_pressure_Pa
                             + (1 - hw.efficiency) * np.maximum(p_gauge, 0.0))

    def volume(self, F):
        hw = self.hw
        return hw.dead_volume_m3 + hw.area_m2 * (hw.stroke_m + (F - self.F_ref)
                                                 / hw.rod_stiffness_N_per_m)

    def arm_normal(self, F, gamma):
        """The pads' normal forces (N,) [N] the arms deliver at rod forces F (N,) [N] and arm
        gravity gamma (3,) [m/s^2], without the coupling (:meth:`normal` less ``coupling_N``)."""
        d = np.asarray(gamma, dtype=float) - self.stick.gamma0
        tau0 = self.stick.tau0 / self.hw.moment_arm_m
        G = self._Gn
        return self._n0 + self._gn * (F - tau0) + (G[:, 0] * d[0] + G[:, 1] * d[1]
                                                   + G[:, 2] * d[2])

    def normal(self, t, F):
        """The pads' normal forces (N,) [N] at time t as the load cells read them: the arms as
        force sources, plus the fixture's coupling the forward twin found at the last sample
        (``self.coupling_N``, held between samples)."""
        theta, _, _ = self.profile(t)
        d = self.gravity_of(theta) - self.stick.gamma0
        tau0 = self.stick.tau0 / self.hw.moment_arm_m
        G = self._Gn  # Gamma_n d summed in a fixed order (no BLAS): loop.c's, to the bit
        return (self._n0 + self._gn * (F - tau0) + (G[:, 0] * d[0] + G[:, 1] * d[1]
                                                   + G[:, 2] * d[2]) + self.coupling_N)

    def controls(self, t, y):
        """(valve openings u (N,), integral rate (N,) [Pa], force-trim rate (N,) [Pa/s])."""
        o, hw = self.o, self.hw
        p, F, z, trim = self.unpack(y)
        p_g = p - o.atmosphere_Pa
        n_ref, p_ref, dp_ref = self.targets.at(t)
        setpoint = p_ref + trim
        held = np.clip(setpoint, 0.0, hw.supply_abs_Pa - o.atmosphere_Pa)
        if o.feedback == "force":
            normal = self.normal(t, F)
            # back-calculation: a setpoint beyond atmosphere or supply pulls the trim back
            d_trim = (o.force_trim_per_s * (n_ref - normal) / hw.normal_per_Pa
                      + (held - setpoint) / TRACKING_S)
        else:
            d_trim = np.zeros(self.n)
        e = held - p_g
        fill, vent = pn.full_flow(o.valve_C_m3_per_s_Pa, o.valve_b, o.valve_m, p,
                                  hw.supply_abs_Pa, o.atmosphere_Pa, o.temperature_K)
        need = self.volume(F) * dp_ref / (o.polytropic_n * pn.R_AIR * o.temperature_K)
        # the full-opening flow vanishes at the supply and at the atmosphere: bound the
        # denominator at 10 % of the choked flow so the feedforward stays continuous
        floor = self._floor
        u_ff = np.clip(np.where(need >= 0, need / np.maximum(fill, floor),
                                need / np.maximum(vent, floor)), -1.0, 1.0)
        raw = u_ff + o.kp_per_Pa * e + o.ki_per_Pa_s * z
        u = np.clip(raw, -1.0, 1.0)
        # back-calculation anti-windup (continuous, so the stiff solver meets no switch)
        dz = e + (u - raw) / (max(o.ki_per_Pa_s, 1e-30) * TRACKING_S)
        self._flows = (fill, vent)  # reused by rhs: the flow is linear in the conductance
        return u, dz, d_trim

    def _native_params(self):
        """The packed constants when the compiled loop runs (packed once), else None."""
        if not self.native or self.F_ref is None:
            return None
        if self._params is None:
            self._params = self._pack()
        return self._params

    def rhs(self, t, y):
        """dy/dt (4N,) at time t [s] and state y (4N,)."""
        params = self._native_params()
        if params is None:
            return self.rhs_python(t, y)
        f = np.empty(4 * self.n)
        _core.loop_rhs(params, t, np.ascontiguousarray(y, dtype=float), self._coupling, f)
        return f

    def jacobian(self, t, y):
        """d rhs / d y (4N x 4N), as :meth:`jacobian_python`."""
        params = self._native_params()
        if params is None:
            return self.jacobian_python(t, y)
        J = np.empty((4 * self.n, 4 * self.n))
        _core.loop_jacobian(params, t, np.ascontiguousarray(y, dtype=float), self._coupling, J)
        return J

    def jacobian_python(self, t, y):
        """d rhs / d y (4N x 4N) in numpy (:func:`grouped_jacobian` of :meth:`rhs_python`)."""
        return grouped_jacobian(self.rhs_python, t, y, self.n)

    def rhs_python(self, t, y):
        """dy/dt (4N,) in numpy: the reference of the compiled :meth:`rhs`."""
        o, hw = self.o, self.hw
        p, F, _, _ = self.unpack(y)
        p_g = p - o.atmosphere_Pa
        u, dz, d_trim = self.controls(t, y)
        dF = (hw.rod_stiffness_N_per_m / o.viscous_N_s_per_m) * pn.dead_zone(
            p_g * hw.area_m2 - F, self.friction_N(p_g))
        V = self.volume(F)
        dV = hw.area_m2 * dF / hw.rod_stiffness_N_per_m
        fill, vent = self._flows
        mdot = np.maximum(u, 0.0) * fill - np.maximum(-u, 0.0) * vent
        dp = pn.chamber_rate(p, V, dV, mdot, o.polytropic_n, o.temperature_K)
        return np.concatenate([dp, dF, dz, d_trim])
