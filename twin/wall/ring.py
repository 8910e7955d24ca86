r"""A thin circular ring under radial and tangential point or patch loads, by Fourier series.

The ring (radius R, bending rigidity EI, extensional rigidity EA; per ring, or per unit length of
a long cylinder with :math:`D` and :math:`C`, see :class:`twin.wall.parameters.Wall`) carries
loads per unit arc length, outward radial :math:`q_r(\theta)` and tangential :math:`q_t(\theta)`
(along :math:`e_\theta`). Displacements: w outward, v along :math:`e_\theta`. Curved-beam
kinematics (Timoshenko and Gere; Roark's Formulas, Table 9.2):

.. math::

    \varepsilon = \frac{v' + w}{R}, \qquad \kappa = \frac{v' - w''}{R^2},

strain energy :math:`\tfrac12 \oint (EA\, \varepsilon^2 + EI\, \kappa^2) R\, d\theta`. A Fourier
mode m (:math:`w = W \cos m\theta`, :math:`v = V \sin m\theta`, loads
:math:`q_r = Q_r \cos m\theta`, :math:`q_t = Q_t \sin m\theta`; the sine family is the same
turned by :math:`\pi / 2m`) decouples:

.. math::

    \begin{bmatrix} a + b m^4 & a m + b m^3 \\ a m + b m^3 & (a + b) m^2 \end{bmatrix}
    \begin{bmatrix} W \\ V \end{bmatrix} = \begin{bmatrix} Q_r \\ Q_t \end{bmatrix},
    \qquad a = \frac{EA}{R^2},\ b = \frac{EI}{R^4},

with determinant :math:`a b m^2 (m^2 - 1)^2`: the inextensible limit is the classical
:math:`W = Q_r R^4 / (EI (m^2 - 1)^2)`. Mode 0 is the breathing :math:`W_0 = Q_{r0} R^2 / EA`
(and a rigid turn). Mode 1 holds the rigid translations, whose load share (the net force) must
vanish: a load that is not in equilibrium is **balanced by a uniform body force** (the part's
own inertia, d'Alembert), i.e. its rigid-mode component is removed, and the rigid part of the
displacement is taken as zero. Likewise a net moment about the axis is balanced by a uniform
tangential body load.

Point load P at :math:`\theta_j`: :math:`q = (P/R)\,\delta(\theta - \theta_j)`, so
:math:`Q_m = (P / \pi R) \cos m\theta_j` (m >= 1) and :math:`P / 2\pi R` for m = 0. A patch load
spread uniformly over the arc :math:`|\theta - \theta_j| \le \phi` multiplies :math:`Q_m` by
:math:`\sin(m\phi) / (m\phi)`.

The internal forces: hoop force :math:`N = EA\, \varepsilon`, bending moment
:math:`M = EI\, \kappa` (positive when it stretches the outer fibre... here: increases the
curvature change as defined above; the outer fibre strain is :math:`\varepsilon - (h/2)\kappa`).

Checks (tests/test_wall_ring.py): the pinched ring's diameter change
:math:`(\pi/4 - 2/\pi) P R^3 / EI = 0.14878\, P R^3 / EI` (Roark, Table 9.2 case 1) and n equal
radial loads' :math:`P R^3 / EI\, [(\theta + \sin\theta\cos\theta) / (4 \sin^2\theta) -
1/(2\theta)]`, :math:`\theta = \pi / n` (Castigliano; 6.93e-4 for n = 8).

Shapes: loads (N,), evaluation angles (T,); the series runs to ``modes`` M. SI units.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class Ring:
    """A thin circular ring.

    Attributes:
        radius_m: R [m].
        bending_rigidity: EI [N m^2] (or D [N m] per unit length).
        extensional_rigidity: EA [N] (or C [N/m] per unit length).
    """

    radius_m: float
    bending_rigidity: float
    extensional_rigidity: float

    def __post_init__(self):
        for name in ("radius_m", "bending_rigidity", "extensional_rigidity"):
            value = getattr(self, name)
            if not (np.isfinite(value) and value > 0):
                raise ValueError(f"ring.{name} must be a positive number, got {value!r}")

    @classmethod
    def rectangular(cls, radius_m, width_m, depth_m, youngs_modulus_Pa) -> Ring:
        """A ring of rectangular section width x depth (depth radial) [m], EI = E b h^3 / 12."""
        return cls(radius_m, youngs_modulus_Pa * width_m * depth_m**3 / 12.0,
                   youngs_modulus_Pa * width_m * depth_m)


@dataclass(frozen=True)
class RingResult:
    """Displacements and internal forces around the ring.

    Attributes:
        angles_rad: Evaluation angles, (T,).
        radial_m: w, outward, (T, ...) [m] (trailing axes: the load cases).
        tangential_m: v along e_theta, (T, ...) [m].
        hoop_force_N: N, (T, ...) [N] (per unit length for a per-length ring).
        bending_moment_Nm: M = EI kappa, (T, ...) [N m].
    """

    angles_rad: np.ndarray
    radial_m: np.ndarray
    tangential_m: np.ndarray
    hoop_force_N: np.ndarray
    bending_moment_Nm: np.ndarray


def ring_response(
    ring: Ring,
    load_angles_rad,
    inward_N,
    tangential_N,
    eval_angles_rad,
    half_angle_rad=0.0,
    modes: int = 4000,
) -> RingResult:
    r"""The ring's response to N loads at once.

    Args:
        ring: The ring.
        load_angles_rad: theta_j, (N,) [rad].
        inward_N: Inward radial forces (a clamp pushing on the part), (N,) or (N, C) for C load
            cases [N].
        tangential_N: Forces along e_theta at theta_j, same shape [N].
        eval_angles_rad: Where to evaluate, (T,) [rad].
        half_angle_rad: phi, each load spread uniformly over |theta - theta_j| <= phi (0: point
            loads), scalar or (N,).
        modes: M, the highest Fourier mode (point loads: w converges as M^-3, M as M^-1).

    Returns:
        :class:`RingResult` with arrays (T,) or (T, C).
    """
    theta_j = np.atleast_1d(np.asarray(load_angles_rad, dtype=float))
    fn = np.asarray(inward_N, dtype=float)
    ft = np.asarray(tangential_N, dtype=float)
    squeeze = fn.ndim == 1
    fn = fn.reshape(len(theta_j), -1)
    ft = np.broadcast_to(ft.reshape(len(theta_j), -1), fn.shape)
    phi = np.broadcast_to(np.asarray(half_angle_rad, dtype=float), theta_j.shape)
    theta = np.atleast_1d(np.asarray(eval_angles_rad, dtype=float))
    R = ring.radius_m
    a = ring.extensional_rigidity / R**2
    b = ring.bending_rigidity / R**4
    m = np.arange(1, modes + 1, dtype=float)

    # patch factors, (N, M)
    mphi = m[None, :] * phi[:, None]
    spread = np.sinc(mphi / np.pi)
    cos_j = np.cos(m[None, :] * theta_j[:, None]) * spread
    sin_j = np.sin(m[None, :] * theta_j[:, None]) * spread
    # Fourier coefficients of q_r (outward: an inward force is negative) and q_t, (M, C)
    scale = 1.0 / (np.pi * R)
    qr_c = -scale * cos_j.T @ fn
    qr_s = -scale * sin_j.T @ fn
    # q_t = sum Qt_c sin(m theta) - Qt_s cos(m theta): the families of the docstring
    qt_c = scale * sin_j.T @ ft
    qt_s = -scale * cos_j.T @ ft
    qr0 = -np.sum(fn, axis=0) / (2.0 * np.pi * R)

    k11 = a + b * m**4
    k12 = a * m + b * m**3
    k22 = (a + b) * m**2
    det = a * b * m**2 * (m * m - 1.0) ** 2
    W_c = np.zeros_like(qr_c)
    V_c = np.zeros_like(qr_c)
    W_s = np.zeros_like(qr_c)
    V_s = np.zeros_like(qr_c)
    flex = m > 1
    inv = np.where(flex, 1.0 / np.where(flex, det, 1.0), 0.0)[:, None]
    W_c = (k22[:, None] * qr_c - k12[:, None] * qt_c) * inv
    V_c = (k11[:, None] * qt_c - k12[:, None] * qr_c) * inv
    W_s = (k22[:, None] * qr_s - k12[:, None] * qt_s) * inv
    V_s = (k11[:, None] * qt_s - k12[:, None] * qr_s) * inv
    # mode 1: remove the net-force share (null vector (1, -1)), solve along (1, 1)
    k1 = 2.0 * (a + b) * 2.0  # (1,1) K (1,1)^T at m = 1: k11 + 2 k12 + k22 = 4 (a + b)
    for Wm, Vm, qr, qt in ((W_c, V_c, qr_c, qt_c), (W_s, V_s, qr_s, qt_s)):
        amp = (qr[0] + qt[0]) / k1
        Wm[0] = amp
        Vm[0] = amp
    W0 = qr0 * R**2 / ring.extensional_rigidity

    mt = m[:, None] * theta[None, :]
    cos_t, sin_t = np.cos(mt).T, np.sin(mt).T  # (T, M)
    w = W0[None, :] + cos_t @ W_c + sin_t @ W_s
    v = sin_t @ V_c - cos_t @ V_s
    # strains: eps = (v' + w)/R, kappa = (v' - w'')/R^2 (v' = m V cos for the cos family)
    eps = (W0[None, :] + cos_t @ (m[:, None] * V_c + W_c) + sin_t @ (m[:, None] * V_s + W_s)) / R
    kappa = (cos_t @ (m[:, None] * V_c + m[:, None] ** 2 * W_c)
             + sin_t @ (m[:, None] * V_s + m[:, None] ** 2 * W_s)) / R**2
    out = RingResult(
        angles_rad=theta,
        radial_m=w,
        tangential_m=v,
        hoop_force_N=ring.extensional_rigidity * eps,
        bending_moment_Nm=ring.bending_rigidity * kappa,
    )
    if squeeze:
        out = RingResult(theta, w[:, 0], v[:, 0], out.hoop_force_N[:, 0],
                         out.bending_moment_Nm[:, 0])
    return out


def equal_loads_deflection(n: int) -> float:
    r"""Closed form: inward deflection under each of n equal, equally spaced inward radial point
    loads P on an inextensible ring, in units of :math:`P R^3 / EI` (Castigliano; Roark Table 9.2):
    :math:`(\theta + \sin\theta \cos\theta) / (4 \sin^2\theta) - 1 / (2\theta)`,
    :math:`\theta = \pi / n`."""
    if n < 2:
        raise ValueError("n >= 2 loads (one load is not in equilibrium)")
    t = np.pi / n
    return float((t + np.sin(t) * np.cos(t)) / (4.0 * np.sin(t) ** 2) - 1.0 / (2.0 * t))
