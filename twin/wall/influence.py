r"""Influence matrices of the wall: deflection and stress at every pad per unit clamp force.

The wall is linear elastic and the pads' footprints are fixed (the load shape of each clamp is
its :class:`~twin.wall.parameters.Footprint`; the patch's shape changes with the force, see
docs/contact.md), so every output is linear in the clamp forces:

.. math::

    w = D\, f, \qquad \sigma = S\, f,

with f stacking each clamp's force in the **wall basis** (inward normal, along
:math:`e_\theta`, along +X0) [N]: f = (f_1n, f_1t, f_1x, f_2n, ...), shape (3N,).

- ``radial_m_per_N`` (N pads, N clamps, 3): the outward radial displacement at each pad centre;
  ``distortion_m_per_N`` the same less the section's rigid translation (its n = 1 harmonic):
  the ovalisation that the section's shape feels, independent of how the net force is reacted;
- ``stress_Pa_per_N`` (N pads, 2 surfaces (inner, outer), 3 components
  (:math:`\sigma_x, \sigma_\theta, \tau_{x\theta}`), N clamps, 3);
- ``ring_radial_m_per_N`` (S stations, T angles, N clamps, 3): the radial displacement around
  the circumference at each clamp ring's axial station (ovalisation plots).

von Mises at a surface is :math:`\sqrt{\sigma^T V \sigma}` with
:math:`V = [[1, -1/2, 0], [-1/2, 1, 0], [0, 0, 3]]`: with :math:`V = F^T F`
(:data:`VON_MISES_FACTOR`) the bound :math:`\|F S_i f\| \le \sigma_\text{allow}` is a
second-order cone in f.

Two methods: ``"series"`` (:mod:`twin.wall.shell`, the default: about a second for 8 clamps) and
``"fe"`` (:mod:`twin.wall.fe`, the check). Results are cached in memory per (layout, wall,
footprints, method, resolution): the numerical core does no I/O (:mod:`twin.wall.cache` keeps
them on disk).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .parameters import Footprint, Layout, Wall
from .shell import ShellSeries, strain_rows

VON_MISES_FACTOR = np.linalg.cholesky(
    np.array([[1.0, -0.5, 0.0], [-0.5, 1.0, 0.0], [0.0, 0.0, 3.0]])
).T
"""F with F^T F = V: von Mises = ||F sigma|| for sigma = (sigma_x, sigma_theta, tau)."""


@dataclass(frozen=True)
class WallInfluence:
    """Deflections and stresses per unit clamp force (see the module docstring for shapes)."""

    layout: Layout
    wall: Wall
    footprints: tuple[Footprint, ...]
    method: str
    radial_m_per_N: np.ndarray
    distortion_m_per_N: np.ndarray
    stress_Pa_per_N: np.ndarray
    stations_m: np.ndarray
    ring_angles_rad: np.ndarray
    ring_radial_m_per_N: np.ndarray
    ring_distortion_m_per_N: np.ndarray

    # the optimizer's linear rows -------------------------------------------------------------
    @property
    def deflection_rows(self) -> np.ndarray:
        """D, (N pads, 3N) [m/N]: outward radial displacement at each pad = D f."""
        return self.radial_m_per_N.reshape(self.layout.count, -1)

    @property
    def distortion_rows(self) -> np.ndarray:
        """(N pads, 3N) [m/N]: the section's distortion at each pad (n = 1 removed)."""
        return self.distortion_m_per_N.reshape(self.layout.count, -1)

    @property
    def stress_rows(self) -> np.ndarray:
        """S, (N pads, 2, 3, 3N) [Pa/N]: stress components at both surfaces = S f."""
        return self.stress_Pa_per_N.reshape(self.layout.count, 2, 3, -1)

    # evaluations -----------------------------------------------------------------------------
    def radial_displacement(self, forces_N) -> np.ndarray:
        """w at the pads, (N,) [m], of clamp forces (N, 3) in the wall basis."""
        return self.deflection_rows @ np.asarray(forces_N, float).ravel()

    def distortion(self, forces_N) -> np.ndarray:
        """Distortion at the pads, (N,) [m]."""
        return self.distortion_rows @ np.asarray(forces_N, float).ravel()

    def stress(self, forces_N) -> np.ndarray:
        """Stress components at the pads, (N, 2, 3) [Pa]."""
        return self.stress_rows @ np.asarray(forces_N, float).ravel()

    def von_mises(self, forces_N) -> np.ndarray:
        """von Mises stress at both surfaces of every pad, (N, 2) [Pa]."""
        return np.linalg.norm(self.stress(forces_N) @ VON_MISES_FACTOR.T, axis=-1)

    def object_frame_rows(self) -> np.ndarray:
        """D for object-frame force vectors, (N pads, 3N) [m/N]: w = D_obj f_obj with f_obj the
        clamps' force vectors on the part stacked (f_1x, f_1y, f_1z, f_2x, ...)."""
        B = wall_basis(self.layout.angles_rad)
        return np.einsum("pjk,jkl->pjl", self.radial_m_per_N, B).reshape(self.layout.count, -1)

    def ring(self, forces_N) -> np.ndarray:
        """Radial displacement around each station, (S, T) [m]."""
        return self.ring_radial_m_per_N.reshape(
            self.ring_radial_m_per_N.shape[:2] + (-1,)) @ np.asarray(forces_N, float).ravel()


def wall_basis(angles_rad) -> np.ndarray:
    """Rows (inward normal, e_theta, +X0) of each clamp's wall basis in the object frame,
    (N, 3, 3): forces in the wall basis are ``wall_basis(angles) @ f`` for object-frame force
    vectors f (N, 3), and D_object = D reshaped (N, N, 3) contracted with it."""
    th = np.atleast_1d(np.asarray(angles_rad, float))
    zero, one = np.zeros_like(th), np.ones_like(th)
    return np.stack([
        np.stack([zero, -np.cos(th), -np.sin(th)], axis=-1),
        np.stack([zero, -np.sin(th), np.cos(th)], axis=-1),
        np.stack([one, zero, zero], axis=-1),
    ], axis=1)


def to_wall_basis(forces_object_N, angles_rad) -> np.ndarray:
    """Object-frame force vectors of the clamps on the part, (N, 3) [N], in the wall basis."""
    return np.einsum("nij,nj->ni", wall_basis(angles_rad), np.asarray(forces_object_N, float))


_CACHE: dict[tuple, WallInfluence] = {}


def clear_cache() -> None:
    """Forget every cached influence matrix."""
    _CACHE.clear()


def cache_key(layout: Layout, wall: Wall, footprint, method: str = "series",
              modes: tuple[int, int] = (200, 200), ring_points: int = 360,
              fe_elements: int = 192) -> tuple:
    """The hashable key of one influence computation (arguments as :func:`wall_influence`)."""
    footprints = _footprints(layout, footprint)
    resolution = (tuple(modes), ring_points) if method == "series" else (fe_elements, ring_points)
    return (layout.key(), wall.key(), tuple(f.key() for f in footprints), method, resolution)


def cached(key: tuple) -> WallInfluence | None:
    """The in-memory cache's entry for a key, or None."""
    return _CACHE.get(key)


def remember(key: tuple, result: WallInfluence) -> None:
    """Put a result in the in-memory cache."""
    _CACHE[key] = result


def _footprints(layout: Layout, footprint) -> tuple[Footprint, ...]:
    if footprint is None:
        footprint = Footprint()
    if isinstance(footprint, Footprint):
        return (footprint,) * layout.count
    footprints = tuple(footprint)
    if len(footprints) != layout.count:
        raise ValueError(f"{len(footprints)} footprints for {layout.count} clamps")
    return footprints


def wall_influence(
    layout: Layout,
    wall: Wall,
    footprint: Footprint | tuple[Footprint, ...] | None = None,
    *,
    method: str = "series",
    modes: tuple[int, int] = (200, 200),
    ring_points: int = 360,
    fe_elements: int = 192,
    cache: bool = True,
) -> WallInfluence:
    """The influence matrices of a clamp layout on a wall (cached in memory).

    Args:
        layout: The clamps' angles and axial positions.
        wall: The wall.
        footprint: One footprint for all clamps, or one per clamp; default the uniform
            160 x 125 mm pad.
        method: ``"series"`` (Navier series, :mod:`twin.wall.shell`) or ``"fe"`` (pyfe3d).
        modes: (M, N) of the series.
        ring_points: T, angles around each station.
        fe_elements: Elements around the circumference for ``"fe"``.
        cache: Look up and store in the in-memory cache.
    """
    footprints = _footprints(layout, footprint)
    key = cache_key(layout, wall, footprints, method, modes, ring_points, fe_elements)
    if cache and key in _CACHE:
        return _CACHE[key]
    if method == "series":
        result = _series(layout, wall, footprints, modes, ring_points)
    elif method == "fe":
        result = _fe(layout, wall, footprints, fe_elements, ring_points)
    else:
        raise ValueError(f"unknown method {method!r}; known: 'series', 'fe'")
    if cache:
        _CACHE[key] = result
    return result


def _stations(layout: Layout) -> np.ndarray:
    return np.unique(np.round(np.asarray(layout.axial_m), 12))


def _series(layout, wall, footprints, modes, ring_points) -> WallInfluence:
    series = ShellSeries.build(wall, *modes)
    R, L, h = wall.radius_m, wall.length_m, wall.thickness_m
    nu = wall.poisson_ratio
    Q = wall.youngs_modulus_Pa / (1 - nu * nu) * np.array(
        [[1.0, nu, 0.0], [nu, 1.0, 0.0], [0.0, 0.0, (1 - nu) / 2]])
    M, N = series.axial_modes, series.circumferential_modes
    lam = np.arange(M + 1) * np.pi / L
    n = np.arange(N + 1)
    B = [strain_rows(lam[:, None], n[None, :], z, R) for z in (-0.5 * h, 0.5 * h)]
    x = np.asarray(layout.axial_m) + 0.5 * L
    th = np.asarray(layout.angles_rad)
    sx, cx = np.sin(np.outer(x, lam)), np.cos(np.outer(x, lam))
    cn, sn = np.cos(np.outer(th, n)), np.sin(np.outer(th, n))
    not_one = (n != 1).astype(float)
    stations = _stations(layout)
    ring_theta = 2.0 * np.pi * np.arange(ring_points) / ring_points
    ring_cn, ring_sn = np.cos(np.outer(ring_theta, n)), np.sin(np.outer(ring_theta, n))
    sx_st = np.sin(np.outer(stations + 0.5 * L, lam))

    P = layout.count
    radial = np.zeros((P, P, 3))
    distortion = np.zeros((P, P, 3))
    stress = np.zeros((P, 2, 3, P, 3))
    ring = np.zeros((len(stations), ring_points, P, 3))
    ring_dist = np.zeros_like(ring)
    for j in range(P):
        amp = series.amplitudes(
            series.load_coefficients(layout.axial_m[j], layout.angles_rad[j], footprints[j])
        )  # (3 directions, 2 families, M+1, N+1, 3)
        WA, WB = amp[:, 0, :, :, 2], amp[:, 1, :, :, 2]
        # w at the pads: sum sin(lam x) [WA cos(n th) + WB sin(n th)]
        wa = np.einsum("km,dmn->dkn", sx, WA)
        wb = np.einsum("km,dmn->dkn", sx, WB)
        radial[:, j, :] = (np.einsum("dkn,kn->kd", wa, cn) + np.einsum("dkn,kn->kd", wb, sn))
        distortion[:, j, :] = (np.einsum("dkn,kn->kd", wa * not_one, cn)
                               + np.einsum("dkn,kn->kd", wb * not_one, sn))
        for s, Bz in enumerate(B):
            e = np.einsum("mnij,dfmnj->dfmni", Bz, amp)
            eA, eB = e[:, 0], e[:, 1]
            ex = (np.einsum("km,kn,dmn->dk", sx, cn, eA[..., 0])
                  + np.einsum("km,kn,dmn->dk", sx, sn, eB[..., 0]))
            et = (np.einsum("km,kn,dmn->dk", sx, cn, eA[..., 1])
                  + np.einsum("km,kn,dmn->dk", sx, sn, eB[..., 1]))
            g = (np.einsum("km,kn,dmn->dk", cx, sn, eA[..., 2])
                 - np.einsum("km,kn,dmn->dk", cx, cn, eB[..., 2]))
            sigma = np.stack([ex, et, g], axis=-1) @ Q.T  # (3 dirs, K pads, 3 comps)
            stress[:, s, :, j, :] = np.transpose(sigma, (1, 2, 0))
        wa_st = np.einsum("sm,dmn->dsn", sx_st, WA)
        wb_st = np.einsum("sm,dmn->dsn", sx_st, WB)
        ring[:, :, j, :] = np.transpose(wa_st @ ring_cn.T + wb_st @ ring_sn.T, (1, 2, 0))
        ring_dist[:, :, j, :] = np.transpose(
            (wa_st * not_one) @ ring_cn.T + (wb_st * not_one) @ ring_sn.T, (1, 2, 0))
    return WallInfluence(layout, wall, footprints, "series", radial, distortion, stress,
                         stations, ring_theta, ring, ring_dist)


def _remove_translation(theta: np.ndarray, w: np.ndarray) -> np.ndarray:
    """w(theta) less its least-squares n = 1 harmonic (rows of w are angles)."""
    basis = np.stack([np.cos(theta), np.sin(theta)], axis=1)
    coef, *_ = np.linalg.lstsq(basis, w.reshape(len(theta), -1), rcond=None)
    return w - (basis @ coef).reshape(w.shape)


def _fe(layout, wall, footprints, elements, ring_points) -> WallInfluence:
    from .fe import ShellMesh

    stations = _stations(layout)
    mesh = ShellMesh.build(wall, stations, circumferential_elements=elements)
    P = layout.count
    loads = np.concatenate(
        [mesh.load_vectors(layout.axial_m[j], layout.angles_rad[j], footprints[j])
         for j in range(P)], axis=1)  # (dofs, 3P): clamp-major
    u = mesh.solve(loads)
    radial = mesh.radial_displacement(u, layout.axial_m, layout.angles_rad).reshape(P, P, 3)
    stress = mesh.stresses(u, layout.axial_m, layout.angles_rad)  # (K, 3P, 2, 3)
    stress = np.transpose(stress.reshape(P, P, 3, 2, 3), (0, 3, 4, 1, 2))
    ring_theta = 2.0 * np.pi * np.arange(ring_points) / ring_points
    ring = np.stack([
        mesh.radial_displacement(u, np.full(ring_points, x), ring_theta).reshape(
            ring_points, P, 3) for x in stations])
    ring_dist = np.stack([_remove_translation(ring_theta, r) for r in ring])
    distortion = np.zeros_like(radial)
    for k in range(P):
        # the pad's own station, sampled around from the pad's angle (row 0 is the pad)
        around = mesh.radial_displacement(
            u, np.full(ring_points, layout.axial_m[k]),
            ring_theta + layout.angles_rad[k]).reshape(ring_points, P, 3)
        distortion[k] = _remove_translation(ring_theta + layout.angles_rad[k], around)[0]
    return WallInfluence(layout, wall, footprints, "fe", radial, distortion, stress,
                         stations, ring_theta, ring, ring_dist)
