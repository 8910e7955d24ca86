r"""The part's wall, its ring frames, the clamp layout and the pads' load footprints.

Plain dataclasses, built from the scenario's ``[part]`` by :meth:`twin.scenario.Scenario.wall`:

- :class:`Wall`: a thin isotropic cylindrical wall, ``wall_thickness_m`` h, ``youngs_modulus_Pa``
  E, ``poisson_ratio`` nu, on the part's radius R and length; optional ring :class:`Frame`\ s.
- :class:`Layout`: where the clamps are, angle about X0 (from +Y0 towards +Z0) and axial position.
- :class:`Footprint`: how one pad's force is spread on the wall, a separable profile
  (axial uniform, circumferential :math:`A - B t^2`) whose Fourier transforms are closed forms.

Shell rigidities: bending :math:`D = E h^3 / (12 (1 - \nu^2))` [N m], membrane
:math:`C = E h / (1 - \nu^2)` [N/m]. SI units.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np


def _positive(owner: str, name: str, value) -> None:
    if not (isinstance(value, (int, float)) and math.isfinite(value) and value > 0):
        raise ValueError(f"{owner}.{name} must be a positive number, got {value!r}")


@dataclass(frozen=True)
class Frame:
    """A ring frame (stiffener) on the wall at an axial station.

    Attributes:
        axial_m: Position along X0 [m] (object frame: 0 at the part's centre).
        area_m2: Cross-section area [m^2].
        inertia_m4: Second moment of area for in-plane (ovalising) bending [m^4].

    The frame is of the wall's material (its E) and sits on the wall's mid-surface.
    """

    axial_m: float
    area_m2: float
    inertia_m4: float

    def __post_init__(self):
        if not math.isfinite(self.axial_m):
            raise ValueError(f"frame.axial_m must be finite, got {self.axial_m!r}")
        _positive("frame", "area_m2", self.area_m2)
        _positive("frame", "inertia_m4", self.inertia_m4)


@dataclass(frozen=True)
class Wall:
    """The part's thin cylindrical wall (simply supported at its two ends, see
    :mod:`twin.wall.shell`).

    Attributes:
        radius_m: Mid-surface radius R [m].
        length_m: Length between the end supports [m] (the part's length).
        thickness_m: h [m] (``wall_thickness_m``).
        youngs_modulus_Pa: E [Pa].
        poisson_ratio: nu [-].
        frames: Ring frames (the shell series models them; the FE model does not yet).
    """

    radius_m: float
    length_m: float
    thickness_m: float
    youngs_modulus_Pa: float
    poisson_ratio: float = 0.3
    frames: tuple[Frame, ...] = field(default_factory=tuple)

    def __post_init__(self):
        for name in ("radius_m", "length_m", "thickness_m", "youngs_modulus_Pa"):
            _positive("wall", name, getattr(self, name))
        if not (math.isfinite(self.poisson_ratio) and -1.0 < self.poisson_ratio < 0.5):
            raise ValueError(f"wall.poisson_ratio must be in (-1, 0.5), got {self.poisson_ratio!r}")
        if self.thickness_m >= 0.5 * self.radius_m:
            raise ValueError(
                f"wall.thickness_m = {self.thickness_m:g} m is not a thin wall on R = "
                f"{self.radius_m:g} m (at most R/2; thin-shell theory wants R/h >= 10)"
            )
        object.__setattr__(self, "frames", tuple(self.frames))
        for i, frame in enumerate(self.frames):
            if abs(frame.axial_m) >= 0.5 * self.length_m:
                raise ValueError(
                    f"wall.frames[{i}].axial_m = {frame.axial_m:g} m is outside the part "
                    f"(|x| < {0.5 * self.length_m:g} m)"
                )

    @property
    def bending_rigidity_Nm(self) -> float:
        """D = E h^3 / (12 (1 - nu^2)) [N m]."""
        nu = self.poisson_ratio
        return self.youngs_modulus_Pa * self.thickness_m**3 / (12.0 * (1.0 - nu * nu))

    @property
    def membrane_rigidity_N_per_m(self) -> float:
        """C = E h / (1 - nu^2) [N/m]."""
        nu = self.poisson_ratio
        return self.youngs_modulus_Pa * self.thickness_m / (1.0 - nu * nu)

    def key(self) -> tuple:
        """A hashable description (for caches)."""
        return (
            "wall", self.radius_m, self.length_m, self.thickness_m, self.youngs_modulus_Pa,
            self.poisson_ratio,
            tuple((f.axial_m, f.area_m2, f.inertia_m4) for f in self.frames),
        )


@dataclass(frozen=True)
class Layout:
    """Where the clamps press on the wall.

    Attributes:
        angles_rad: Clamp angles about X0, from +Y0 towards +Z0, (N,) [rad].
        axial_m: Axial positions along X0 (object frame), (N,) [m].
    """

    angles_rad: tuple[float, ...]
    axial_m: tuple[float, ...]

    def __post_init__(self):
        angles = tuple(float(a) for a in np.atleast_1d(self.angles_rad))
        axial = tuple(float(a) for a in np.broadcast_to(np.atleast_1d(self.axial_m),
                                                         (len(angles),)))
        if not angles:
            raise ValueError("layout needs at least one clamp")
        if not all(math.isfinite(a) for a in angles + axial):
            raise ValueError("layout angles and axial positions must be finite")
        object.__setattr__(self, "angles_rad", angles)
        object.__setattr__(self, "axial_m", axial)

    @classmethod
    def ring(cls, angles_deg, axial_m=0.0) -> Layout:
        """Clamps on one ring at the given angles [deg]."""
        angles = np.radians(np.atleast_1d(np.asarray(angles_deg, dtype=float)))
        return cls(tuple(angles), tuple(np.broadcast_to(axial_m, angles.shape)))

    @property
    def count(self) -> int:
        return len(self.angles_rad)

    def key(self) -> tuple:
        return ("layout", self.angles_rad, self.axial_m)


@dataclass(frozen=True)
class Footprint:
    r"""How a pad spreads its force on the wall: a separable unit profile.

    The traction of a pad force F is :math:`F\, X(x)\, S(s)` with

    - axial :math:`X` uniform on the pad length :math:`\ell`: :math:`X = 1/\ell`;
    - circumferential (arc length s from the clamp's angle)
      :math:`S(s) \propto A - B (s - s_c)^2` on :math:`|s - s_c| \le b`, normalised to
      :math:`\int S\, ds = 1`: ``uniform`` (B = 0), the Winkler strip (the parabola of
      half-width a clipped at b = min(a, W/2)).

    Both transforms are closed forms (:meth:`axial_transform`, :meth:`circumferential_transform`).
    Tangential tractions are spread like the pressure (uniform friction use over the patch).

    Attributes:
        length_m: Axial length of the loaded area [m].
        half_width_m: b, half its circumferential extent [m].
        curvature: B / A [1/m^2]: 0 uniform, 1 / a^2 a Winkler strip of half-width a.
        offset_m: s_c, the profile's centre against the clamp's angle (arc length) [m].
    """

    length_m: float = 0.160
    half_width_m: float = 0.0625
    curvature: float = 0.0
    offset_m: float = 0.0

    def __post_init__(self):
        _positive("footprint", "length_m", self.length_m)
        _positive("footprint", "half_width_m", self.half_width_m)
        if not (math.isfinite(self.curvature) and self.curvature >= 0):
            raise ValueError(f"footprint.curvature must be >= 0, got {self.curvature!r}")
        if self.curvature * self.half_width_m**2 > 1.0 + 1e-12:
            raise ValueError("footprint: the parabola would be negative inside the footprint")
        if not math.isfinite(self.offset_m):
            raise ValueError("footprint.offset_m must be finite")

    @classmethod
    def uniform(cls, length_m: float = 0.160, width_m: float = 0.125) -> Footprint:
        """Uniform pressure over a pad of length x width [m]."""
        return cls(length_m, 0.5 * width_m, 0.0)

    @classmethod
    def strip(cls, length_m: float, half_width_m: float, pad_width_m: float,
              offset_m: float = 0.0) -> Footprint:
        """The Winkler strip: parabola of half-width a, clipped at the pad's half width."""
        return cls(length_m, min(half_width_m, 0.5 * pad_width_m), 1.0 / half_width_m**2,
                   offset_m)

    @classmethod
    def from_patch(cls, patch, index: int, pad_width_m: float, part_radius_m: float,
                   pad_radius_m: float | None = None, adapt_rad: float = 0.0) -> Footprint:
        """The footprint of pad ``index`` of an untilted :class:`~twin.contact.patch.PatchResult`.

        Its pressure k (d + alpha s - c s^2) is the parabola of vertex s_v = alpha / 2c and
        half-width a = sqrt(d_v / c) (d_v the compression at the vertex): exact while the strip
        lies inside the pad, or is clipped symmetrically (s_v = 0); clipped on one side it is
        spread uniformly over the contact's extent (an approximation); a conforming pad
        (c <= 0) uniformly over the contact.
        """
        c = 0.5 * (1.0 / part_radius_m - (0.0 if pad_radius_m is None else 1.0 / pad_radius_m))
        length = float(patch.length_m[index])
        hw = 0.5 * pad_width_m
        if c <= 0.0:
            return cls(length, 0.5 * float(patch.width_m[index]), 0.0,
                       float(patch.centre_of_pressure_m[index, 1]))
        d = float(patch.approach_m[index])
        vertex = adapt_rad / (2.0 * c)
        half = float(np.sqrt(max(d + adapt_rad * vertex - c * vertex**2, 0.0) / c))
        lo, hi = max(vertex - half, -hw), min(vertex + half, hw)
        if lo == vertex - half and hi == vertex + half:
            return cls(length, half, 1.0 / half**2, vertex)
        if vertex == 0.0:
            return cls(length, hw, 1.0 / half**2, 0.0)
        return cls(length, 0.5 * (hi - lo), 0.0, 0.5 * (hi + lo))

    def _amplitude(self) -> float:
        """A such that the circumferential profile integrates to 1."""
        b = self.half_width_m
        return 1.0 / (2.0 * b - 2.0 * self.curvature * b**3 / 3.0)

    def axial_transform(self, k) -> np.ndarray:
        r""":math:`\int X(x) \cos(k (x - x_j))\, dx = \mathrm{sinc}(k \ell / 2)` (unit integral)."""
        k = np.asarray(k, dtype=float)
        return np.sinc(k * self.length_m / (2.0 * np.pi))

    def circumferential_transform(self, k) -> np.ndarray:
        r""":math:`\int S(s) \cos(k (s - s_c))\, ds` [-], (the profile is even about s_c).

        :math:`A \cdot 2 \sin(kb)/k - B \cdot 2 [b^2 \sin(kb)/k + 2b \cos(kb)/k^2 -
        2 \sin(kb)/k^3]`, by its Taylor series where kb < 0.5 (cancellation).
        """
        k = np.abs(np.asarray(k, dtype=float))
        b = self.half_width_m
        A = self._amplitude()
        B = A * self.curvature
        x = k * b
        small = x < 0.5
        xs = np.where(small, x, 1.0)
        kb = np.where(small, 1.0, k)
        xl = np.where(small, 1.0, x)
        # closed forms (large kb)
        even0 = 2.0 * np.sin(xl) / kb
        even2 = 2.0 * (b * b * np.sin(xl) / kb + 2.0 * b * np.cos(xl) / kb**2
                       - 2.0 * np.sin(xl) / kb**3)
        # Taylor series in x = kb: int_-b^b t^(2p) cos(kt) dt = 2 b^(2p+1) sum_j (-1)^j
        # x^(2j) / ((2j)! (2j + 2p + 1))
        s0 = np.zeros_like(xs)
        s2 = np.zeros_like(xs)
        term = np.ones_like(xs)
        for j in range(10):
            if j:
                term = term * (-xs * xs) / ((2 * j - 1) * (2 * j))
            s0 = s0 + term / (2 * j + 1)
            s2 = s2 + term / (2 * j + 3)
        even0 = np.where(small, 2.0 * b * s0, even0)
        even2 = np.where(small, 2.0 * b**3 * s2, even2)
        return A * even0 - B * even2

    def key(self) -> tuple:
        return ("footprint", self.length_m, self.half_width_m, self.curvature, self.offset_m)
