r"""Coulomb friction at each pad, for the linearised arms: stick, or slip on the cone.

With the arms linearised (:mod:`.system`), a pad's force depends on its total slip sigma
(2, contact axes) as :math:`f(\sigma) = f_b + L (\sigma - \sigma^c)`, :math:`L = -N T`
(:math:`\approx K_0 T`, the tangential stiffness), f_b the force with the slip kept at
:math:`\sigma^c`. Its tangential part :math:`t = T^T f` and normal part :math:`n = z^T f` are
then affine in sigma,

.. math:: t(\sigma) = t_s + A \sigma, \quad n(\sigma) = n_s + c^T \sigma, \qquad
          A = T^T L,\ c = L^T z,

(:math:`t_s, n_s` at the slip :math:`\sigma^r` of the last load step). Coulomb's law on the
slip increment :math:`\delta = \sigma - \sigma^r` of a load step:

- **stick**: :math:`\delta = 0` and :math:`\lVert t_s \rVert \le \mu n_s`;
- **slip**: :math:`t = -\mu\, n\, \delta / \lVert\delta\rVert` (on the cone, the friction on
  the part opposite to its slip), solved by Newton in 2D from the isotropic estimate. n
  depends on sigma (c != 0: the arm's normal force changes with the tangential
  deflection), so the law is not associated: no convex program gives it exactly.

:func:`return_map` also gives :math:`\partial\sigma / \partial f_b` (the consistent tangent) for
the part's Newton iteration. The return map runs in the C core (``twin/native/coulomb.c``);
:func:`return_map_numpy` is the same law in numpy, the reference the tests hold it to.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from .. import _core
from .system import Array, BoolArray

ReturnMap = tuple[Array, Array, BoolArray, Array, BoolArray]

MAX_ITER = 30


@dataclass(frozen=True)
class PadLaw:
    """What the return map needs of M pads, fixed for one linearisation.

    Attributes:
        gain: L = d f / d sigma, (M, 3, 2) [N/m].
        tangents, normals: T (M, 3, 2) and z (M, 3).
        A: T^T L, (M, 2, 2) [N/m]; c: L^T z, (M, 2) [N/m].
    """

    gain: Array
    tangents: Array
    normals: Array
    A: Array
    c: Array

    @classmethod
    def build(cls, gain: Array, tangents: Array, normals: Array) -> PadLaw:
        A = np.einsum("mka,mkb->mab", tangents, gain)
        return cls(gain, tangents, normals, A, np.einsum("mka,mk->ma", gain, normals))


def return_map(f_b: Array, law: PadLaw, mu: float, sigma_c: Array, sigma_r: Array | None = None,
               tol_m: float = 1e-13) -> ReturnMap:
    """Slip of every pad for the forces f_b (M, 3) [N] at slip sigma_c (M, 2) [m].

    Args:
        f_b: Force with the slip unchanged, (M, 3) [N].
        law: The pads' linear law.
        mu: Friction coefficient.
        sigma_c: Slip at which f_b holds, (M, 2) [m].
        sigma_r: Slip at the end of the last load step (stick keeps it), (M, 2) [m];
            default zero (one load step from the touch).
        tol_m: Slip tolerance [m].

    Returns:
        (sigma (M, 2) [m], force (M, 3) [N], slipping (M,), d sigma / d f_b (M, 2, 3),
        converged (M,)).
    """
    sigma_r = np.zeros_like(sigma_c) if sigma_r is None else sigma_r
    count = len(sigma_c)
    sigma, force, d_sigma = np.empty((count, 2)), np.empty((count, 3)), np.empty((count, 2, 3))
    slip, ok = np.empty(count, np.int32), np.empty(count, np.int32)

    def dense(a: Any) -> Array:
        return np.ascontiguousarray(a, dtype=float)

    _core.return_map(dense(law.gain), dense(law.tangents), dense(law.normals), dense(law.A),
                     dense(law.c), dense(f_b), float(mu), dense(sigma_c), dense(sigma_r),
                     float(tol_m), MAX_ITER, sigma, force, slip, d_sigma, ok)
    return sigma, force, slip.astype(bool), d_sigma, ok.astype(bool)


def return_map_numpy(f_b: Array, law: PadLaw, mu: float, sigma_c: Array,
                     sigma_r: Array | None = None, tol_m: float = 1e-13) -> ReturnMap:
    """:func:`return_map` in numpy (every slipping pad iterated until all have converged)."""
    T, z, A, c, gain = law.tangents, law.normals, law.A, law.c, law.gain
    sigma_r = np.zeros_like(sigma_c) if sigma_r is None else sigma_r
    t_s = np.einsum("mka,mk->ma", T, f_b) + np.einsum("mab,mb->ma", A, sigma_r - sigma_c)
    n_s = np.einsum("mk,mk->m", z, f_b) + np.einsum("ma,ma->m", c, sigma_r - sigma_c)
    size = np.linalg.norm(t_s, axis=1)
    slip = size > mu * np.maximum(n_s, 0.0)
    sigma = sigma_r.copy()
    d_sigma = np.zeros((len(size), 2, 3))
    converged = np.ones(len(size), dtype=bool)
    if slip.any():
        delta, d_sigma[slip], converged[slip] = _slip(
            t_s[slip], n_s[slip], A[slip], c[slip], T[slip], z[slip], mu, tol_m
        )
        sigma[slip] += delta
    force = f_b + np.einsum("mka,ma->mk", gain, sigma - sigma_c)
    return sigma, force, slip, d_sigma, converged


def _norm2(v: Array) -> Array:
    """|v| of each row of v (k, 2)."""
    return np.hypot(v[:, 0], v[:, 1])


def _solve2(M: Array, b: Array) -> Array:
    """M^-1 b for k 2 x 2 systems by Cramer's rule: M (k, 2, 2), b (k, 2) or (k, 2, r).

    np.linalg.solve's dispatch costs more than the arithmetic for the few slipping pads."""
    a: Array
    bb: Array
    c: Array
    d: Array
    a, bb, c, d = M[:, 0, 0], M[:, 0, 1], M[:, 1, 0], M[:, 1, 1]
    det: Array = a * d - bb * c
    if b.ndim == 3:
        a, bb, c, d, det = (x[:, None] for x in (a, bb, c, d, det))
    return np.stack([(d * b[:, 0] - bb * b[:, 1]) / det, (a * b[:, 1] - c * b[:, 0]) / det],
                    axis=1)


def _jacobian(A: Array, c: Array, unit: Array, rho: Array, n: Array, mu: float) -> Array:
    """dF/ds of F(s) = t_s + A s + mu n(s) s/|s|, (k, 2, 2)."""
    g = mu * np.maximum(n, 0.0)
    across = np.eye(2) - unit[:, :, None] * unit[:, None, :]
    dF = A + mu * (n > 0)[:, None, None] * unit[:, :, None] * c[:, None, :]
    return dF + (g / rho)[:, None, None] * across


def _slip(t_s: Array, n_s: Array, A: Array, c: Array, T: Array, z: Array, mu: float,
          tol_m: float) -> tuple[Array, Array, BoolArray]:
    """Solve t_s + A s + mu (n_s + c.s) s/|s| = 0 for the slipping pads (Newton in 2D)."""
    stiffness = 0.5 * (A[:, 0, 0] + A[:, 1, 1])
    size = _norm2(t_s)
    s = -(t_s / size[:, None]) * ((size - mu * np.maximum(n_s, 0.0)) / stiffness)[:, None]
    ok: BoolArray = np.zeros(len(size), dtype=bool)
    for _ in range(MAX_ITER):
        rho = _norm2(s)
        unit = s / rho[:, None]
        n = n_s + c[:, 0] * s[:, 0] + c[:, 1] * s[:, 1]
        F = t_s + np.einsum("mab,mb->ma", A, s) + (mu * np.maximum(n, 0.0))[:, None] * unit
        step = -_solve2(_jacobian(A, c, unit, rho, n, mu), F)
        # keep the slip on its side of the origin: at most halve its length per step
        length = _norm2(step)
        shrink = np.minimum(1.0, 0.5 * rho / np.maximum(length, 1e-300))
        ahead = np.einsum("ma,ma->m", s + step, s) > 0
        s = s + np.where(ahead[:, None], step, shrink[:, None] * step)
        ok = length < tol_m
        if ok.all():
            break
    rho = _norm2(s)
    unit = s / rho[:, None]
    n = n_s + c[:, 0] * s[:, 0] + c[:, 1] * s[:, 1]
    dF_df = np.swapaxes(T, 1, 2) + mu * unit[:, :, None] * z[:, None, :]
    return s, -_solve2(_jacobian(A, c, unit, rho, n, mu), dF_df), ok
