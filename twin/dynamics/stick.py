r"""The forward twin's stick regime, linear: the fast path for the closed loop.

At a forward equilibrium (:mod:`twin.forward`: forces :math:`f^0`, swing torques
:math:`\tau^0`, arm gravity :math:`\gamma^0`, load :math:`w^0`) the exact arm linearisation
(:func:`twin.forward.system.linearise`) gives each pad's force, every pad sticking (no slip
increment), as

.. math:: f_i = f_i^0 + N_i B_i \Delta d + g_i \Delta\tau_i + \Gamma_i \Delta\gamma,

:math:`g_i = \partial f_i / \partial \tau_i` (the force a swing torque delivers at fixed pad
deflection), :math:`\Gamma_i = \partial f_i / \partial \gamma` (the arm's weight). Equilibrium
:math:`\sum_i B_i^T f_i = w` gives the part's displacement step from one 6 x 6 system, factored
once:

.. math:: \Big(\sum_i B_i^T N_i B_i\Big) \Delta d = w - w^0
          - \sum_i B_i^T (g_i \Delta\tau_i + \Gamma_i \Delta\gamma).

A pad's slip :math:`\sigma_i` (the part relative to the pad) adds :math:`L_i (\sigma_i -
\sigma^0_i)` to its force (:math:`L_i = -N_i T_i`, the tangential stiffness). The closed loop
uses only each arm's own normal-force response (:meth:`StickModel.normal_forces`); the part's
motion, the coupling and friction are the forward twin's at the checks.

For the roll's slip checks the whole response is one affine map (:class:`LinearStick`):
stacking the inputs :math:`x = (\tau, \gamma, w)` (N + 9),

.. math:: f = f^a + A (x - x^a), \qquad
          A = \big[(I - N B\, S^{-1} B^T) [D_\tau\ D_\gamma],\ N B\, S^{-1} W\big],

anchored at the last full forward solve :math:`(f^a, x^a)` (W scales the moments by the
reference length), one small matrix-vector product per check.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.linalg

from ..arm import kinematics
from ..forward.system import ForwardFixture, ForwardState, linearise


@dataclass(frozen=True)
class StickModel:
    """The linear stick response of the fixture around one equilibrium (N clamps)."""

    fixture: ForwardFixture
    f0: np.ndarray  # (N, 3) [N]
    tau0: np.ndarray  # (N,) [N m]
    gamma0: np.ndarray  # (3,) [m/s^2]
    w0: np.ndarray  # (6,) [N, N m]
    NB: np.ndarray  # (N, 3, 6)
    g_tau: np.ndarray  # (N, 3) [N / (N m)]
    g_gamma: np.ndarray  # (N, 3, 3) [N / (m/s^2)]
    lu: tuple
    tangential_stiffness: np.ndarray  # (N,) [N/m], the softer of each pad's two
    sigma0: np.ndarray  # (N, 2) [m], the slips at the equilibrium
    gain: np.ndarray  # L = d f / d sigma, (N, 3, 2) [N/m]
    d0: np.ndarray  # (6,) the part's displacement at the equilibrium [m, rad]

    @classmethod
    def at(cls, fx: ForwardFixture, state: ForwardState) -> StickModel:
        """The model at a converged forward state (fixture with its touch point)."""
        rows, m = fx.rows, fx.count
        gamma = fx.gravity_mps2
        dtau = np.stack([kinematics.static_torque(rows, state.q, state.f,
                                                  np.broadcast_to(e, (m, 3)))[0]
                         for e in np.eye(3)], axis=-1)
        dtau = dtau - kinematics.static_torque(rows, state.q, state.f,
                                               np.zeros((m, 3)))[0][..., None]
        extra = np.zeros((m, 7, 4))
        extra[:, 4, 0] = 1.0 / rows.lever_m  # d res / d tau_act = -1 / L1
        extra[:, 1:4, 1:] = -dtau[:, 1:] / fx.lengths[:, :, None]
        extra[:, 4, 1:] = -dtau[:, 0] / rows.lever_m[:, None]
        law = linearise(fx, state, extra)
        NB = law.force_gain @ fx.B
        S = np.einsum("mjk,mkl->jl", fx.B_scaled_T, NB)
        K_t = -np.einsum("mka,mkl,mlb->mab", fx.tangents, law.force_gain, fx.tangents)
        k_t = np.linalg.eigvalsh(0.5 * (K_t + np.swapaxes(K_t, 1, 2)))[:, 0]
        w0 = np.einsum("mkj,mk->j", fx.B, state.f)
        tau0 = fx.torque_Nm.copy()
        return cls(fx, state.f.copy(), tau0, gamma[0].copy(), w0, NB, law.extra[:, 4:7, 0],
                   law.extra[:, 4:7, 1:], scipy.linalg.lu_factor(S), k_t, state.sigma.copy(),
                   -law.force_gain @ fx.tangents, state.d.copy())

    def forces(self, tau, gamma, w, sigma=None):
        """Pad forces (..., N, 3) [N] and the part's displacement step (..., 6) [m, rad] for
        swing torques tau (..., N) [N m], arm gravity (..., 3) [m/s^2], load w (..., 6) and
        the pads' slips sigma (..., N, 2) [m] (default: those of the equilibrium)."""
        fx = self.fixture
        d_tau = np.asarray(tau, dtype=float) - self.tau0
        d_gamma = np.asarray(gamma, dtype=float) - self.gamma0
        direct = d_tau[..., None] * self.g_tau + np.einsum("mkl,...l->...mk", self.g_gamma, d_gamma)
        if sigma is not None:
            direct = direct + np.einsum("mka,...ma->...mk", self.gain,
                                        np.asarray(sigma) - self.sigma0)
        rhs = np.asarray(w, dtype=float) - self.w0
        rhs = rhs * np.concatenate([np.ones(3), np.full(3, 1.0 / fx.length_m)])
        rhs = rhs - np.einsum("mjk,...mk->...j", fx.B_scaled_T, direct)
        dd = scipy.linalg.lu_solve(self.lu, rhs.T).T if rhs.ndim > 1 else scipy.linalg.lu_solve(
            self.lu, rhs)
        return self.f0 + np.einsum("mkj,...j->...mk", self.NB, dd) + direct, dd

    def normal_forces(self, tau, gamma):
        """Each pad's normal force (..., N) [N] as its arm delivers it at fixed pad deflection:
        n0 + z^T g (tau - tau0) + z^T Gamma (gamma - gamma0) (no coupling through the part)."""
        z = self.fixture.normals
        gn = np.einsum("mk,mk->m", z, self.g_tau)
        Gn = np.einsum("mk,mkl->ml", z, self.g_gamma)
        d_gamma = np.asarray(gamma, dtype=float) - self.gamma0
        return (np.einsum("mk,mk->m", z, self.f0) + gn * (np.asarray(tau, dtype=float) - self.tau0)
                + np.einsum("ml,...l->...m", Gn, d_gamma))

    def linear(self) -> LinearStick:
        """The response as one affine map in x = (tau (N), gamma (3), w (6)), anchored here."""
        fx = self.fixture
        m = fx.count
        S = np.einsum("mjk,mkl->jl", fx.B_scaled_T, self.NB)
        S_inv = np.linalg.inv(S)
        NBf = self.NB.reshape(3 * m, 6)
        Bt = np.transpose(fx.B_scaled_T, (1, 0, 2)).reshape(6, 3 * m)
        direct = np.zeros((3 * m, m + 3))
        direct[np.arange(3 * m), np.repeat(np.arange(m), 3)] = self.g_tau.ravel()
        direct[:, m:] = self.g_gamma.reshape(3 * m, 3)
        scale = np.diag(np.concatenate([np.ones(3), np.full(3, 1.0 / fx.length_m)]))
        d_direct = -S_inv @ Bt @ direct  # (6, N + 3)
        A = np.concatenate([direct + NBf @ d_direct, NBf @ S_inv @ scale], axis=1)
        D = np.concatenate([d_direct, S_inv @ scale], axis=1)
        x0 = np.concatenate([self.tau0, self.gamma0, self.w0])
        frames = np.concatenate([fx.normals[:, None, :], np.swapaxes(fx.tangents, 1, 2)],
                                axis=1)  # (N, 3, 3): rows z, t1, t2
        C = np.zeros((3 * m, 3 * m))
        for i in range(m):
            C[3 * i:3 * i + 3, 3 * i:3 * i + 3] = frames[i]
        return LinearStick(A, D, self.f0.copy(), self.d0.copy(), x0, fx.normals, fx.tangents,
                           fx.mu, C @ A, (C @ self.f0.ravel()).reshape(m, 3), C)

    def cone(self, f):
        """(cone use (..., N), estimated slip to get back on the cone (..., N) [m])."""
        fx = self.fixture
        n = np.einsum("mk,...mk->...m", fx.normals, f)
        t = np.linalg.norm(np.einsum("mka,...mk->...ma", fx.tangents, f), axis=-1)
        bound = fx.mu * np.maximum(n, 0.0)
        use = t / np.maximum(bound, 1e-300)
        return use, np.maximum(t - bound, 0.0) / self.tangential_stiffness


@dataclass(frozen=True)
class LinearStick:
    """The stick regime as one affine map (module doc), anchored at a forward state.

    Attributes:
        A: d f / d x, (3N, N + 9) [N per N m, per m/s^2, per N].
        D: d d / d x, the part's displacement, (6, N + 9).
        f, d, x: The anchor's forces (N, 3) [N], displacement (6,) and inputs (N + 9,).
        normals, tangents, mu: The contacts, for the cone use.
        CA, c, C: The same map in contact components (normal, t1, t2) per pad: C A
            (3N, N + 9), the anchor's components (N, 3), C (3N, 3N) block-diagonal.
    """

    A: np.ndarray
    D: np.ndarray
    f: np.ndarray
    d: np.ndarray
    x: np.ndarray
    normals: np.ndarray
    tangents: np.ndarray
    mu: float
    CA: np.ndarray = None
    c: np.ndarray = None
    C: np.ndarray = None

    def anchored(self, f, d, x) -> LinearStick:
        """The same map anchored at forces f (N, 3), displacement d (6,), inputs x."""
        f = np.asarray(f, float)
        return LinearStick(self.A, self.D, f, np.asarray(d, float), np.asarray(x, float),
                           self.normals, self.tangents, self.mu, self.CA,
                           (self.C @ f.ravel()).reshape(f.shape), self.C)

    def components(self, x):
        """Each pad's (normal, t1, t2) force (N, 3) [N] at the inputs x: the check's fast path."""
        return self.c + (self.CA @ (x - self.x)).reshape(self.c.shape)

    def use_of(self, components) -> np.ndarray:
        """Cone use (N,) of contact components (N, 3); inf where a pad carries a tangential
        force without pressing, 0 where it carries nothing."""
        n = components[:, 0]
        t = np.sqrt(components[:, 1] ** 2 + components[:, 2] ** 2)
        return np.where(n > 0, t / (self.mu * np.where(n > 0, n, 1.0)),
                        np.where(t > 0, np.inf, 0.0))

    def forces(self, x):
        """(forces (N, 3) [N], displacement (6,)) at the inputs x = (tau, gamma, w)."""
        dx = x - self.x
        return self.f + (self.A @ dx).reshape(self.f.shape), self.d + self.D @ dx

    def cone_use(self, f) -> np.ndarray:
        """|T^T f| / (mu z^T f) per pad (N,); inf where a pad carries a tangential force
        without pressing, 0 where it carries nothing."""
        n = np.einsum("mk,mk->m", self.normals, f)
        t = np.einsum("mka,mk->ma", self.tangents, f)
        size = np.sqrt(t[:, 0] ** 2 + t[:, 1] ** 2)
        return np.where(n > 0, size / (self.mu * np.where(n > 0, n, 1.0)),
                        np.where(size > 0, np.inf, 0.0))
