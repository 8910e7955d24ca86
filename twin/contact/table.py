r"""Fast look-ups of a pad's patch against its normal force, for the optimizer's rounds.

The soft-contact cone of the patch model needs the torsion length :math:`e(f_n)` (and the centre
of pressure) at every round of the solve, where :math:`f_n` changes. :func:`~twin.contact.patch.
felt_patch` solves for the approach by Newton's method; here the patch is evaluated once on a
grid of approaches :math:`d_j = g_\min + \delta_\text{top}\, x_j^2` (:math:`x_j` uniform in
[0, 1], no iteration: :func:`~twin.contact.patch.felt_patch_at_approach`), and a look-up
interpolates linearly in :math:`f_n^{1/3}` (the strip's half-width grows as :math:`f_n^{1/3}`,
so the outputs are smooth in it). Between grid points the error is second order in the spacing:
``PatchTable.build(...).max_error`` reports it against direct solves at the mid-points.

Shapes: a table of P pads holds (P, G) arrays; look-ups take (P,) forces.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .felt import Felt
from .patch import Pad, _setup, felt_patch, felt_patch_at_approach


@dataclass(frozen=True)
class PatchTable:
    """Patch outputs of P pads on a grid of G normal forces (rows increasing).

    Attributes:
        normal_force_N: (P, G) [N], from 0 to the force that compresses the felt by
            ``top_compression_m``.
        torsion_length_m: e, (P, G) [m].
        centre_of_pressure_m: (P, G, 2) [m].
        peak_pressure_Pa: (P, G) [Pa].
        width_m: (P, G) [m].
        torsional_stiffness_Nm_per_rad: (P, G).
        top_compression_m: The largest felt compression on the grid [m].
        felt: The felt (the peak pressure is its law at the interpolated peak compression).
        grid: The grid parameter x_j per pad, (P, G): peak compression top x_j^2.
    """

    normal_force_N: np.ndarray
    torsion_length_m: np.ndarray
    centre_of_pressure_m: np.ndarray
    peak_pressure_Pa: np.ndarray
    width_m: np.ndarray
    torsional_stiffness_Nm_per_rad: np.ndarray
    top_compression_m: float
    felt: Felt
    grid: np.ndarray

    @classmethod
    def build(
        cls,
        part_radius_m,
        pad: Pad | None = None,
        felt: Felt | None = None,
        adapt_rad=0.0,
        tilt_rad=0.0,
        *,
        points: int = 64,
        top_compression_m: float | None = None,
    ) -> PatchTable:
        """Evaluate the patch of P pads (arguments broadcast to (P,)) on ``points`` approaches.

        Args:
            part_radius_m, pad, felt, adapt_rad, tilt_rad: as :func:`~twin.contact.patch.
                felt_patch`.
            points: G, grid points per pad (the first at f_n = 0).
            top_compression_m: Largest felt compression covered [m]; default 0.95 of the felt's
                thickness (beyond its allowed compression, so a look-up past it is still
                answered; the allowed compression is a limit for the caller to check).
        """
        pad, felt, geo, _ = _setup(part_radius_m, pad, felt, adapt_rad, tilt_rad, 8, None)
        top = 0.95 * felt.thickness_m if top_compression_m is None else top_compression_m
        if not 0 < top < felt.thickness_m:
            raise ValueError(
                f"top_compression_m must be in (0, {felt.thickness_m:g}) m, got {top!r}"
            )
        x = np.linspace(0.0, 1.0, points)
        P = geo.c.shape[0]
        d = geo.g_min[:, None] + top * x[None, :] ** 2
        radius = np.broadcast_to(np.atleast_1d(part_radius_m), (P,))
        rep = lambda a: np.repeat(np.broadcast_to(np.atleast_1d(a), (P,)), points)
        r = felt_patch_at_approach(
            d.ravel(), rep(radius), pad, felt, rep(adapt_rad), rep(tilt_rad)
        )
        shape = (P, points)
        return cls(
            normal_force_N=r.normal_force_N.reshape(shape),
            torsion_length_m=r.torsion_length_m.reshape(shape),
            centre_of_pressure_m=r.centre_of_pressure_m.reshape(shape + (2,)),
            peak_pressure_Pa=r.peak_pressure_Pa.reshape(shape),
            width_m=r.width_m.reshape(shape),
            torsional_stiffness_Nm_per_rad=r.torsional_stiffness_Nm_per_rad.reshape(shape),
            top_compression_m=top,
            felt=felt,
            grid=np.broadcast_to(x, shape).copy(),
        )

    def __post_init__(self):
        # the search grid: each row's f_n^(1/3), scaled into [2i, 2i + 1], one sorted array
        x = np.cbrt(self.normal_force_N)
        top = x[:, -1].copy()
        object.__setattr__(self, "_top", top)
        object.__setattr__(self, "_rows", 2.0 * np.arange(len(x)))
        object.__setattr__(self, "_flat", (x / top[:, None] + self._rows[:, None]).ravel())
        object.__setattr__(self, "_x", x / top[:, None])

    def _interp(self, normal_force_N, values: np.ndarray) -> np.ndarray:
        f = np.asarray(normal_force_N, dtype=float)
        if f.shape != self._top.shape:
            f = np.broadcast_to(f, self._top.shape)
        if not (np.isfinite(f).all() and (f >= 0).all()):
            raise ValueError(f"normal_force_N must be finite and >= 0, got {f}")
        x = np.cbrt(f) / self._top
        if (x > 1.0).any():
            i = int(np.argmax(x > 1.0))
            raise ValueError(
                f"pad {i}: f_n = {f[i] / 1e3:.3f} kN compresses the felt beyond "
                f"{1e3 * self.top_compression_m:.3f} mm (the table's top, "
                f"{self.normal_force_N[i, -1] / 1e3:.3f} kN)"
            )
        G = self._x.shape[1]
        i = np.arange(len(x))
        j = np.searchsorted(self._flat, x + self._rows, side="right") - 1 - i * G
        j = np.minimum(np.maximum(j, 0), G - 2)
        x0, x1 = self._x[i, j], self._x[i, j + 1]
        weight = (x - x0) / np.where(x1 > x0, x1 - x0, 1.0)
        if values.ndim == 3:
            weight = weight[:, None]
        return (1.0 - weight) * values[i, j] + weight * values[i, j + 1]

    def at(self, normal_force_N) -> PatchPoint:
        """Every tabled output at the forces f_n, (P,) [N] (broadcast)."""
        return PatchPoint(
            torsion_length_m=self._interp(normal_force_N, self.torsion_length_m),
            centre_of_pressure_m=self._interp(normal_force_N, self.centre_of_pressure_m),
            peak_pressure_Pa=self.peak_pressure(normal_force_N),
            width_m=self._interp(normal_force_N, self.width_m),
            torsional_stiffness_Nm_per_rad=self._interp(
                normal_force_N, self.torsional_stiffness_Nm_per_rad
            ),
        )

    def peak_pressure(self, normal_force_N) -> np.ndarray:
        """Peak skin pressure at f_n [Pa], (P,): the felt's law at the peak compression
        top x^2, x interpolated (x is nearly linear in f_n^(1/3), the pressure is not)."""
        x = self._interp(normal_force_N, self.grid)
        return self.felt.pressure(self.top_compression_m * x * x)

    def torsion_length(self, normal_force_N) -> np.ndarray:
        """e(f_n) [m], (P,): the soft-finger ellipse's length."""
        return self._interp(normal_force_N, self.torsion_length_m)

    def max_error(self, part_radius_m, pad=None, felt=None, adapt_rad=0.0, tilt_rad=0.0):
        """Largest relative error of the look-up of e against direct solves at the grid's
        mid-points (in f_n^(1/3)); the same arguments as :meth:`build`."""
        x = np.cbrt(self.normal_force_N)
        mid = (0.5 * (x[:, 1:] + x[:, :-1])) ** 3
        worst = 0.0
        for j in range(1, mid.shape[1]):
            direct = felt_patch(mid[:, j], part_radius_m, pad, felt, adapt_rad, tilt_rad)
            looked = self.torsion_length(mid[:, j])
            worst = max(worst, float(np.max(np.abs(looked / direct.torsion_length_m - 1))))
        return worst


@dataclass(frozen=True)
class PatchPoint:
    """Tabled patch outputs at given forces, each over the P pads."""

    torsion_length_m: np.ndarray
    centre_of_pressure_m: np.ndarray
    peak_pressure_Pa: np.ndarray
    width_m: np.ndarray
    torsional_stiffness_Nm_per_rad: np.ndarray
