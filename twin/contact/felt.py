r"""The felt between pad and part: a Winkler layer, pressure against compression.

The felt is an elastic foundation (Winkler layer): the pressure at a point of the pad depends only
on the felt's compression :math:`\delta` there, not on its neighbours'. With the free thickness
:math:`t` the strain is :math:`\varepsilon = \delta / t` and

.. math::

    p(\varepsilon) = \frac{E_0}{b} \left(e^{b \varepsilon} - 1\right), \qquad
    \frac{dp}{d\varepsilon} = E_0 + b\, p,

the **stiffening law**: the tangent modulus rises in proportion to the pressure, as felt's does
("its stiffness modulus rises nearly in proportion to the static pressure", The Properties of Felt
in the Reduction of Noise and Vibration, J. Acoust. Soc. Am.; see docs/arm.md). :math:`b = 0` is
the linear layer :math:`p = E_0 \varepsilon = k \delta` with the foundation modulus
:math:`k = E_0 / t` [Pa/m] (Winkler 1867; Hetenyi, *Beams on Elastic Foundation*, 1946).

The Winkler layer ignores shear coupling between neighbouring felt columns: for a felt layer much
thinner than the patch (5 mm against 60 to 125 mm) the pressure under a rigid punch differs from
the Winkler one only within about a thickness of the patch edge (Johnson, *Contact Mechanics*,
1985, Section 5.9: the thin elastic layer).

Units: moduli and pressures [Pa], thickness and compression [m], strain [-].
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class Felt:
    """A felt layer.

    Attributes:
        modulus_Pa: Small-strain compression modulus E_0 [Pa] (``felt_modulus_Pa``); the secant
            modulus of the linear layer.
        thickness_m: Free thickness t [m] (``felt_thickness_m``).
        stiffening: b [-], the tangent modulus is E_0 + b p; 0 for the linear layer.
        shear_modulus_Pa: Shear modulus G of the felt [Pa], for the tangential and torsional
            stiffness of a sticking pad; None: E_0 / (2 (1 + 0.3)), an isotropic estimate
            (felt's Poisson ratio is not well known: replace by a measured value).
        max_compression_m: Allowed compression [m] (``felt_max_compression_m``); None: t / 2.
    """

    modulus_Pa: float = 1.0e7
    thickness_m: float = 0.005
    stiffening: float = 0.0
    shear_modulus_Pa: float | None = None
    max_compression_m: float | None = None

    def __post_init__(self):
        for name in ("modulus_Pa", "thickness_m"):
            value = getattr(self, name)
            if not (math.isfinite(value) and value > 0):
                raise ValueError(f"felt {name} must be a positive number, got {value!r}")
        if not (math.isfinite(self.stiffening) and self.stiffening >= 0):
            raise ValueError(f"felt stiffening must be >= 0, got {self.stiffening!r}")
        for name in ("shear_modulus_Pa", "max_compression_m"):
            value = getattr(self, name)
            if value is not None and not (math.isfinite(value) and value > 0):
                raise ValueError(f"felt {name} must be a positive number or None, got {value!r}")
        if self.max_compression_m is not None and self.max_compression_m >= self.thickness_m:
            raise ValueError(
                f"felt max_compression_m = {self.max_compression_m:g} m must be below the "
                f"thickness {self.thickness_m:g} m"
            )

    @property
    def foundation_modulus_Pa_per_m(self) -> float:
        """k = E_0 / t [Pa/m], pressure per compression at small strain."""
        return self.modulus_Pa / self.thickness_m

    @property
    def shear_Pa(self) -> float:
        """Shear modulus G [Pa] (given, or E_0 / 2.6)."""
        if self.shear_modulus_Pa is not None:
            return self.shear_modulus_Pa
        return self.modulus_Pa / (2.0 * 1.3)

    @property
    def allowed_compression_m(self) -> float:
        """Allowed compression [m] (given, or t / 2)."""
        if self.max_compression_m is not None:
            return self.max_compression_m
        return 0.5 * self.thickness_m

    def pressure(self, compression_m: np.ndarray) -> np.ndarray:
        """p(delta / t) [Pa] of a compression delta [m] (any shape); 0 where delta <= 0."""
        strain = np.maximum(compression_m, 0.0) / self.thickness_m
        if self.stiffening == 0.0:
            return self.modulus_Pa * strain
        return self.modulus_Pa / self.stiffening * np.expm1(self.stiffening * strain)

    def tangent(self, compression_m: np.ndarray) -> np.ndarray:
        """dp/d delta [Pa/m] (any shape): (E_0 + b p) / t where delta > 0, else 0."""
        positive = compression_m > 0.0
        if self.stiffening == 0.0:
            return np.where(positive, self.foundation_modulus_Pa_per_m, 0.0)
        strain = np.maximum(compression_m, 0.0) / self.thickness_m
        return np.where(
            positive, self.foundation_modulus_Pa_per_m * np.exp(self.stiffening * strain), 0.0
        )

    def compression(self, pressure_Pa: np.ndarray) -> np.ndarray:
        """The inverse law: compression delta [m] at a pressure p [Pa] >= 0 (any shape)."""
        p = np.maximum(pressure_Pa, 0.0)
        if self.stiffening == 0.0:
            return p / self.foundation_modulus_Pa_per_m
        return self.thickness_m / self.stiffening * np.log1p(self.stiffening * p / self.modulus_Pa)
