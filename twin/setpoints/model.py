r"""The linear stick model: the forward twin's forces as an affine map of the pressures and load.

At a sticking equilibrium of case c (:mod:`.sticking`: forces :math:`f_i`, the part's
displacement d, pads at :math:`P^0_i + B_i d`), the arms' exact linearisation
(:func:`twin.forward.system.linearise`) gives each pad's force as

.. math:: \Delta f_i = N_i (B_i \Delta d + \Delta P^0_i) + g_i\, \Delta\tau_i,

:math:`N_i = \partial f_i / \partial e_i` (:math:`-K_0`, the small-displacement stiffness),
:math:`g_i = \partial f_i / \partial \tau_i` the force a swing torque delivers at a fixed pad,
and :math:`\Delta P^0_i = (\partial P^0_i / \partial \tau^0_i) \Delta\tau^0_i` the touch point's
move when the pressure the clamps closed at changes (:func:`.sticking.touch_sensitivity`). The
part's equilibrium :math:`\sum_i B_i^T f_i = w` gives

.. math:: S \Delta d = \Delta w - \sum_i B_i^T (g_i \Delta\tau_i + N_i \Delta P^0_i),
          \qquad S = \sum_i B_i^T N_i B_i,

(moments over the reference length), so with :math:`\tau_i = \eta_i A_i r_{c,i} p_i`:

.. math:: f = f^* + J^\text{now} \Delta p + J^\text{touch} \Delta p^0 + F_w \Delta w,
          \qquad d = d^* + D^\text{now} \Delta p + D^\text{touch} \Delta p^0 + D_w \Delta w:

the touch forces plus the compliance split, affine in the pressures set now and at the touch
(the same for constant setpoints) and in the load.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..forward.system import ForwardState, linearise
from .stack import torques
from .sticking import Stacked, StickStates, take, touch_sensitivity


@dataclass(frozen=True)
class LinearStick:
    """The linear stick model of C cases of N clamps at their equilibria.

    Attributes:
        pressure_now_Pa, pressure_touch_Pa: Where it is linearised, (C, N) [Pa].
        wrench_N: The loads, (C, 6).
        forces_N: f* (C, N, 3) [N]; displacement: d* (C, 6) [m, rad].
        J_now, J_touch: d f / d p (C, N, 3, N) [N/Pa] (now, at the touch).
        D_now, D_touch: d d / d p (C, 6, N) [m/Pa, rad/Pa].
        F_w: d f / d w (C, N, 3, 6); D_w: d d / d w (C, 6, 6).
        B: B_i = [I, -[r_i]x] (C, N, 3, 6): a pad's displacement is B_i d.
        normals (C, N, 3), tangents (C, N, 3, 2): the contact frames.
    """

    pressure_now_Pa: np.ndarray
    pressure_touch_Pa: np.ndarray
    wrench_N: np.ndarray
    forces_N: np.ndarray
    displacement: np.ndarray
    J_now: np.ndarray
    J_touch: np.ndarray
    D_now: np.ndarray
    D_touch: np.ndarray
    F_w: np.ndarray
    D_w: np.ndarray
    B: np.ndarray
    normals: np.ndarray
    tangents: np.ndarray

    @property
    def cases(self) -> int:
        return len(self.forces_N)

    def predict(self, pressure_now_Pa, pressure_touch_Pa=None, wrench_N=None):
        """(forces (C, N, 3) [N], displacement (C, 6)) at other pressures (C, N) and loads."""
        dp = np.asarray(pressure_now_Pa, dtype=float) - self.pressure_now_Pa
        dp0 = (dp if pressure_touch_Pa is None
               else np.asarray(pressure_touch_Pa, dtype=float) - self.pressure_touch_Pa)
        dw = (np.zeros_like(self.wrench_N) if wrench_N is None
              else np.asarray(wrench_N, dtype=float) - self.wrench_N)
        f = (self.forces_N + np.einsum("cmkj,cj->cmk", self.J_now, dp)
             + np.einsum("cmkj,cj->cmk", self.J_touch, dp0)
             + np.einsum("cmkj,cj->cmk", self.F_w, dw))
        d = (self.displacement + np.einsum("cij,cj->ci", self.D_now, dp)
             + np.einsum("cij,cj->ci", self.D_touch, dp0) + np.einsum("cij,cj->ci", self.D_w, dw))
        return f, d

    def pad_displacements(self, d) -> np.ndarray:
        """|B_i d| of every pad, (C, N) [m], for displacements d (C, 6)."""
        return np.linalg.norm(np.einsum("cmkj,cj->cmk", self.B, d), axis=-1)


def linear_stick(st: Stacked, states: StickStates, pressure_now_Pa, pressure_touch_Pa
                 ) -> LinearStick:
    """The model at the converged states of the stacked cases (pressures (C, N) [Pa])."""
    fx, C, N = st.fixture, st.cases, st.count
    L = fx.length_m
    per_Pa = torques(fx.rows, np.ones(fx.count))  # d tau / d p, (M,) [N m / Pa]
    if states.gains is not None:  # the compiled core's, at its answer
        N_gain = states.gains.force_gain
        g = states.gains.torque_gain * per_Pa[:, None]
        dP0 = states.gains.touch_gain * per_Pa[:, None]
    else:
        shifted = states.touch_m + np.einsum("mkj,mj->mk", fx.B,
                                             np.repeat(states.d, N, axis=0))
        extra = np.zeros((fx.count, 7, 1))
        extra[:, 4, 0] = 1.0 / fx.rows.lever_m  # d res_4 / d tau_act = -1 / L1
        law = linearise(take(fx, np.arange(fx.count), touch_m=shifted),
                        ForwardState(states.q, states.f, np.zeros((fx.count, 2)), np.zeros(6)),
                        extra)
        N_gain = law.force_gain  # (M, 3, 3)
        g = law.extra[:, 4:7, 0] * per_Pa[:, None]  # d f / d p now, fixed pad, (M, 3)
        at_touch = take(st.touch_fixture, st.touch_arms())
        dP0 = touch_sensitivity(at_touch, states.touch_q, states.touch_f) * per_Pa[:, None]
    h = np.einsum("mkl,ml->mk", N_gain, dP0)  # d f / d p at the touch, fixed part, (M, 3)
    B = fx.B.reshape(C, N, 3, 6)
    Bs_T = fx.B_scaled_T.reshape(C, N, 6, 3)
    NB = (N_gain @ fx.B).reshape(C, N, 3, 6)
    S = np.einsum("cmjk,cmkl->cjl", Bs_T, NB)
    S_inv = np.linalg.inv(S)

    def response(direct):
        """Direct force of each clamp's unit pressure (C, N, 3) -> (df (C, N, 3, N), dd)."""
        rhs = -np.einsum("cmjk,cmk->cjm", Bs_T, direct)  # (C, 6, N): column j for clamp j
        dd = S_inv @ rhs
        df = np.einsum("cmkj,cjn->cmkn", NB, dd)
        idx = np.arange(N)
        df[:, idx, :, idx] += np.moveaxis(direct, 1, 0)
        return df, dd

    J_now, D_now = response(g.reshape(C, N, 3))
    J_touch, D_touch = response(h.reshape(C, N, 3))
    scale = np.concatenate([np.ones(3), np.full(3, 1.0 / L)])
    D_w = S_inv * scale[None, None, :]
    F_w = np.einsum("cmkj,cjl->cmkl", NB, D_w)
    return LinearStick(
        np.asarray(pressure_now_Pa, dtype=float).reshape(C, N),
        np.asarray(pressure_touch_Pa, dtype=float).reshape(C, N), st.wrench_N.copy(),
        states.f.reshape(C, N, 3).copy(), states.d.copy(), J_now, J_touch, D_now, D_touch,
        F_w, D_w, B, fx.normals.reshape(C, N, 3), fx.tangents.reshape(C, N, 3, 2))
