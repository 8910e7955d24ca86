r"""The part's wall as a thin cylindrical shell: the Navier (double Fourier) series.

Theory
------
A circular cylinder of radius R, length L, thickness h, isotropic (E, nu), **simply supported**
at both ends (SS3: w = v = 0, N_x = M_x = 0 at x = 0 and x = L, u free): end closures, bulkheads
or end frames that hold the section round but do not resist axial motion or end rotation. Axial
coordinate x from one end (the part's X0 = x - L/2), angle theta about X0, radial displacement w
outward, v along e_theta, u axial.

Kirchhoff-Love kinematics with Flügge's exact metric: a point at distance z from the
mid-surface moves by :math:`U_x = u - z w_{,x}`, :math:`U_\theta = v (1 + z/R) - z w_{,\theta}/R`,
:math:`U_r = w`, and its strains at radius :math:`r = R + z` are

.. math::

    \varepsilon_x = u_{,x} - z w_{,xx}, \quad
    \varepsilon_\theta = \frac{v_{,\theta} (1 + z/R) - z w_{,\theta\theta} / R + w}{R + z},

.. math::

    \gamma_{x\theta} = \frac{u_{,\theta} - z w_{,x\theta}}{R + z}
        + v_{,x} (1 + z/R) - \frac{z}{R} w_{,x\theta}

(Flügge, *Stresses in Shells*, 1973, Ch. 5; the rigid-body motions give zero strain exactly,
and the ring limit keeps the (n^2 - 1)^2 of ring theory that Donnell's shallow theory loses: at
n = 2 Donnell is 78 % too stiff). Plane stress :math:`\sigma = Q \varepsilon`; the strain energy
:math:`\tfrac12 \int \varepsilon^T Q \varepsilon\, (R + z)\, dz\, d\theta\, dx` is integrated
through the thickness by Gauss-Legendre (no expansion in z/R).

Navier's modes satisfy SS3 term by term (``family A``; ``family B`` is A turned by
:math:`\pi/2n`):

.. math::

    u = U \cos\lambda x \cos n\theta, \quad v = V \sin\lambda x \sin n\theta, \quad
    w = W \sin\lambda x \cos n\theta, \qquad \lambda = m\pi/L,

and each (m, n) decouples into :math:`\hat K_{mn} q = R\, P_{mn}`, with
:math:`\hat K = \int B(z)^T Q B(z) (R + z) dz` (3 x 3, from the strains above) and
:math:`P_{mn}` the traction's Fourier coefficients (axial, circumferential, radial per unit
mid-surface area). m = 0 carries the axial warping :math:`u = U \cos n\theta` (n >= 1); the rigid
axial translation (m = n = 0) is not represented: a net axial force is balanced by a uniform
axial body force (the part's inertia). A net radial or tangential force goes into the end
supports.

Loads are the pads' :class:`~twin.wall.parameters.Footprint`\ s, whose Fourier transforms are
closed forms, so every coefficient is exact; the series is truncated at m <= M, n <= N.

Ring frames (``wall.frames``) couple the axial modes of each harmonic through their ring
stiffness (:func:`_frame_operators`): one small system per harmonic, solved once at build.

Outputs: displacements (u, v, w) anywhere, and the membrane plus bending stresses
:math:`\sigma_x, \sigma_\theta, \tau_{x\theta}` at the inner and outer surfaces
(z = -h/2, +h/2) from the same strains.

Shapes: (m, n) grids are (M + 1, N + 1); loads (C,) cases; points (K,). SI units.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .parameters import Footprint, Wall

LOAD_COMPONENT = (2, 1, 0)
"""The traction component (0 axial U, 1 circumferential V, 2 radial W) of each load direction
(0 inward normal, 1 e_theta, 2 +X0)."""

THICKNESS_POINTS = 5
"""Gauss points through the thickness (the integrand is rational in z; 5 is exact to 1e-12 for
R/h >= 10)."""


def _frame_operators(wall: Wall, lam: np.ndarray, n: np.ndarray, flex: np.ndarray):
    r"""The frames' coupling, per harmonic n and family.

    A frame g at :math:`x_g` is a thin ring on the mid-surface (radius R, the wall's E, its
    ``area_m2`` and ``inertia_m4``): for harmonic n its stiffness against line displacements
    (W, V) is the ring's 2 x 2 :math:`K_g(n)` (:mod:`twin.wall.ring`), and it pushes the shell
    with the line loads :math:`-K_g u_g` (eccentricity, torsion and axial stiffness of the frame
    neglected). The shell's flexibility between frame stations for harmonic n is
    :math:`\Phi_{gh} = \sum_m \sin\lambda_m x_g\, (2/L) \sin\lambda_m x_h\, F_{mn}` (F the modal
    flexibility's (W, V) block), so the frames' displacements solve
    :math:`(I + \Phi K) u = u_0` with :math:`u_0` the pads' alone.

    Returns:
        sines (G, M+1), K (N+1, 2G, 2G), (I + Phi K)^-1 (2 families, N+1, 2G, 2G).
    """
    R, L, E = wall.radius_m, wall.length_m, wall.youngs_modulus_Pa
    x = np.array([f.axial_m for f in wall.frames]) + 0.5 * L
    G = len(x)
    S = np.sin(np.outer(x, lam))                                   # (G, M+1)
    a = E * np.array([f.area_m2 for f in wall.frames]) / R**2
    b = E * np.array([f.inertia_m4 for f in wall.frames]) / R**4
    nn = n.astype(float)[:, None]
    k11 = a + b * nn**4
    k12 = a * nn + b * nn**3
    k22 = (a + b) * nn**2
    K = np.zeros((len(n), 2 * G, 2 * G))
    idx = np.arange(G)
    K[:, 2 * idx, 2 * idx] = k11
    K[:, 2 * idx, 2 * idx + 1] = k12
    K[:, 2 * idx + 1, 2 * idx] = k12
    K[:, 2 * idx + 1, 2 * idx + 1] = k22
    block = flex[..., [2, 1], :][..., [2, 1]]                     # (2, M+1, N+1, 2, 2): (W, V)
    Phi = (2.0 / L) * np.einsum("gm,hm,fmnij->fngihj", S, S, block, optimize=True)
    Phi = Phi.reshape(2, len(n), 2 * G, 2 * G)
    eye = np.eye(2 * G)
    solve = np.linalg.inv(eye + Phi @ K[None])
    return S, K, solve


def _plane_stress(E: float, nu: float) -> np.ndarray:
    return E / (1 - nu * nu) * np.array([[1.0, nu, 0.0], [nu, 1.0, 0.0], [0.0, 0.0, (1 - nu) / 2]])


def strain_rows(lam, n, z, R) -> np.ndarray:
    r"""B(z): (e_x, e_theta, gamma) amplitudes per unit (U, V, W) of family A, shape
    (..., 3, 3) broadcast over lam, n, z. e_x and e_theta multiply :math:`\sin\lambda x
    \cos n\theta`, gamma :math:`\cos\lambda x \sin n\theta`."""
    lam, n, z = np.broadcast_arrays(np.asarray(lam, float), np.asarray(n, float),
                                    np.asarray(z, float))
    r = R + z
    B = np.zeros(lam.shape + (3, 3))
    B[..., 0, 0] = -lam
    B[..., 0, 2] = z * lam * lam
    B[..., 1, 1] = n * (1 + z / R) / r
    B[..., 1, 2] = (z * n * n / R + 1.0) / r
    B[..., 2, 0] = -n / r
    B[..., 2, 1] = lam * (1 + z / R)
    B[..., 2, 2] = z * lam * n / r + z * lam * n / R
    return B


@dataclass(frozen=True)
class ShellSeries:
    """The truncated Navier series of one wall: its modal flexibilities, ready for loads.

    Attributes:
        wall: The wall.
        axial_modes: M.
        circumferential_modes: N.
        flexibility: R K^-1 per (m, n) and family (A, B), with the absent degrees of freedom
            zeroed, (2, M + 1, N + 1, 3, 3) [m^3/N... per unit coefficient].
    """

    wall: Wall
    axial_modes: int
    circumferential_modes: int
    flexibility: np.ndarray
    frame_sines: np.ndarray | None = None
    frame_stiffness: np.ndarray | None = None
    frame_solve: np.ndarray | None = None

    @classmethod
    def build(cls, wall: Wall, axial_modes: int = 240, circumferential_modes: int = 240
              ) -> ShellSeries:
        """Assemble and invert every modal stiffness (vectorised; about 0.1 s for 240 x 240)."""
        R, L, h = wall.radius_m, wall.length_m, wall.thickness_m
        Q = _plane_stress(wall.youngs_modulus_Pa, wall.poisson_ratio)
        m = np.arange(axial_modes + 1)
        n = np.arange(circumferential_modes + 1)
        lam = m * np.pi / L
        zg, wg = np.polynomial.legendre.leggauss(THICKNESS_POINTS)
        zg, wg = 0.5 * h * zg, 0.5 * h * wg
        K = np.zeros((len(m), len(n), 3, 3))
        for z, w in zip(zg, wg):
            B = strain_rows(lam[:, None], n[None, :], z, R)
            K += w * (R + z) * np.einsum("...ki,kl,...lj->...ij", B, Q, B)
        flex = np.zeros((2,) + K.shape)
        for family in (0, 1):
            active = np.ones((len(m), len(n), 3), dtype=bool)
            active[0, :, 1:] = False            # m = 0: u only
            active[0, 0, :] = False             # m = n = 0: rigid axial translation
            if family == 0:
                active[1:, 0, 1] = False        # n = 0 family A: no v (axisymmetric)
            else:
                active[1:, 0, 0] = False        # n = 0 family B: torsion, v only
                active[1:, 0, 2] = False
            mask = active[..., :, None] & active[..., None, :]
            eye = np.broadcast_to(np.eye(3), K.shape)
            Km = np.where(mask, K, 0.0) + np.where(~active[..., :, None], eye, 0.0)
            inv = np.linalg.inv(Km)
            flex[family] = R * np.where(mask, inv, 0.0)
        if not wall.frames:
            return cls(wall, axial_modes, circumferential_modes, flex)
        return cls(wall, axial_modes, circumferential_modes, flex,
                   *_frame_operators(wall, lam, n, flex))

    # --- loads -------------------------------------------------------------------------------

    def load_coefficients(self, axial_m, angle_rad, footprint: Footprint) -> np.ndarray:
        r"""Fourier coefficients of a unit pad force, (3 directions, 2 families, M+1, N+1).

        Direction 0 is the inward normal (traction :math:`p_r = -X S`, component W), 1 the
        tangent e_theta (:math:`p_\theta`, component V), 2 the axis +X0 (:math:`p_x`,
        component U): :data:`LOAD_COMPONENT`. Family A: radial and axial tractions go with
        :math:`\cos n\theta`, circumferential with :math:`\sin n\theta`; family B turned.

        Args:
            axial_m: The pad centre's X0 [m] (object frame).
            angle_rad: The clamp's angle theta_j [rad].
            footprint: How the force is spread.
        """
        R, L = self.wall.radius_m, self.wall.length_m
        x_j = axial_m + 0.5 * L
        half = 0.5 * footprint.length_m
        if x_j - half < -1e-12 * L or x_j + half > L * (1 + 1e-12):
            raise ValueError(
                f"pad at X0 = {axial_m:g} m reaches beyond the part's ends (length {L:g} m)"
            )
        m = np.arange(self.axial_modes + 1)
        n = np.arange(self.circumferential_modes + 1)
        lam = m * np.pi / L
        theta = angle_rad + footprint.offset_m / R
        fx = footprint.axial_transform(lam)
        fs = footprint.circumferential_transform(n / R)
        eps_m = np.where(m == 0, 1.0, 2.0) / L          # 2/L (1/L for the m = 0 cosine term)
        pi_n = np.where(n == 0, 2.0 * np.pi, np.pi)
        common = (fs / (pi_n * R))[None, :]
        sin_x = (2.0 / L * fx * np.sin(lam * x_j))[:, None]
        cos_x = (eps_m * fx * np.cos(lam * x_j))[:, None]
        cn, sn = np.cos(n * theta)[None, :], np.sin(n * theta)[None, :]
        return np.stack([
            np.stack([-sin_x * common * cn, -sin_x * common * sn]),   # inward normal
            np.stack([sin_x * common * sn, -sin_x * common * cn]),    # along e_theta
            np.stack([cos_x * common * cn, cos_x * common * sn]),     # along +X0
        ])

    def amplitudes(self, coefficients: np.ndarray) -> np.ndarray:
        """(U, V, W) per family and (m, n), (3, 2, M+1, N+1, 3) [m], of the three unit pad
        forces whose coefficients :meth:`load_coefficients` gives (frames included)."""
        amp = np.stack([
            self.flexibility[..., LOAD_COMPONENT[k]] * coefficients[k][..., None]
            for k in range(3)
        ])
        if self.frame_solve is None:
            return amp
        return amp + self._frame_response(amp)

    def _frame_response(self, amp: np.ndarray) -> np.ndarray:
        """The amplitudes added by the frames' reactions to the pad-only amplitudes ``amp``
        (..., 2, M+1, N+1, 3): the frames' ring displacements (W, V) per harmonic follow from
        (I + Phi K) u = u0, their line loads are -K u (see :func:`_frame_operators`)."""
        S = self.frame_sines                                   # (G, M+1)
        G = S.shape[0]
        # pad-only (W, V) at the frames, (..., 2, N+1, 2G): frame-major, (W, V) inside
        u0 = np.einsum("gm,...fmnc->...fngc", S, amp[..., [2, 1]])
        u0 = u0.reshape(u0.shape[:-2] + (2 * G,))
        u = np.einsum("fnij,...fnj->...fni", self.frame_solve, u0)
        q = -np.einsum("nij,...fnj->...fni", self.frame_stiffness, u)
        q = q.reshape(q.shape[:-1] + (G, 2))                   # line loads (radial, tangential)
        L = self.wall.length_m
        # their coefficients: (2 / L) sin(lambda x_g) per unit line load, components (V, W)
        P = np.zeros(amp.shape)
        P[..., 2] = (2.0 / L) * np.einsum("gm,...fng->...fmn", S, q[..., 0])
        P[..., 1] = (2.0 / L) * np.einsum("gm,...fng->...fmn", S, q[..., 1])
        return np.einsum("fmnij,...fmnj->...fmni", self.flexibility, P)

    # --- outputs -----------------------------------------------------------------------------

    def _trig(self, axial_m, angle_rad):
        L = self.wall.length_m
        x = np.atleast_1d(np.asarray(axial_m, float)) + 0.5 * L
        th = np.atleast_1d(np.asarray(angle_rad, float))
        lam = np.arange(self.axial_modes + 1) * np.pi / L
        n = np.arange(self.circumferential_modes + 1)
        return (np.sin(np.outer(x, lam)), np.cos(np.outer(x, lam)),
                np.cos(np.outer(th, n)), np.sin(np.outer(th, n)))

    def displacements(self, amplitudes: np.ndarray, axial_m, angle_rad) -> np.ndarray:
        """(u, v, w) at K points (x_k, theta_k), (..., K, 3) [m]; w outward."""
        sx, cx, cn, sn = self._trig(axial_m, angle_rad)
        A, Bf = amplitudes[..., 0, :, :, :], amplitudes[..., 1, :, :, :]
        u = (np.einsum("km,kn,...mn->...k", cx, cn, A[..., 0])
             + np.einsum("km,kn,...mn->...k", cx, sn, Bf[..., 0]))
        v = (np.einsum("km,kn,...mn->...k", sx, sn, A[..., 1])
             - np.einsum("km,kn,...mn->...k", sx, cn, Bf[..., 1]))
        w = (np.einsum("km,kn,...mn->...k", sx, cn, A[..., 2])
             + np.einsum("km,kn,...mn->...k", sx, sn, Bf[..., 2]))
        return np.stack([u, v, w], axis=-1)

    def ring_of_points(self, amplitudes: np.ndarray, axial_m: float, angles_rad) -> np.ndarray:
        """Radial displacement w around one axial station, (..., T) [m] (faster than
        :meth:`displacements` for many angles)."""
        sx, _, cn, sn = self._trig(axial_m, angles_rad)
        A = np.einsum("m,...mn->...n", sx[0], amplitudes[..., 0, :, :, 2])
        Bf = np.einsum("m,...mn->...n", sx[0], amplitudes[..., 1, :, :, 2])
        return A @ cn.T + Bf @ sn.T

    def stresses(self, amplitudes: np.ndarray, axial_m, angle_rad) -> np.ndarray:
        """(sigma_x, sigma_theta, tau_x_theta) at the inner (z = -h/2) and outer (z = +h/2)
        surface of K points, (..., K, 2, 3) [Pa]."""
        wall = self.wall
        R, L, h = wall.radius_m, wall.length_m, wall.thickness_m
        Q = _plane_stress(wall.youngs_modulus_Pa, wall.poisson_ratio)
        lam = np.arange(self.axial_modes + 1) * np.pi / L
        n = np.arange(self.circumferential_modes + 1)
        sx, cx, cn, sn = self._trig(axial_m, angle_rad)
        out = []
        for z in (-0.5 * h, 0.5 * h):
            B = strain_rows(lam[:, None], n[None, :], z, R)          # (M+1, N+1, 3, 3)
            e = np.einsum("mnij,...fmnj->...fmni", B, amplitudes)     # (..., 2, M+1, N+1, 3)
            A, Bf = e[..., 0, :, :, :], e[..., 1, :, :, :]
            ex = (np.einsum("km,kn,...mn->...k", sx, cn, A[..., 0])
                  + np.einsum("km,kn,...mn->...k", sx, sn, Bf[..., 0]))
            et = (np.einsum("km,kn,...mn->...k", sx, cn, A[..., 1])
                  + np.einsum("km,kn,...mn->...k", sx, sn, Bf[..., 1]))
            g = (np.einsum("km,kn,...mn->...k", cx, sn, A[..., 2])
                 - np.einsum("km,kn,...mn->...k", cx, cn, Bf[..., 2]))
            strain = np.stack([ex, et, g], axis=-1)
            out.append(strain @ Q.T)
        return np.stack(out, axis=-2)
