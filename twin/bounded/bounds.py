r"""The upper bounds the skin and the wall put on the clamp forces, in the solver's units.

Three families, each a constraint on the contact components x (N, k + 1) [objective unit]
of every objective (issue 23):

``contact``
    the peak skin pressure under pad i is increasing in its normal force
    (:func:`twin.contact.patch.max_normal_force_N`), so ``part.allowable_contact_pressure_Pa``
    is the bound :math:`x_{i0} \le f_{n,i}^\max` (also capped by the felt's allowed
    compression). One row per clamp.
``deflection``
    the wall's radial deflection at every pad is linear in the clamp forces,
    :math:`w = D f` (:mod:`twin.wall.influence`); the bound is
    :math:`|D_i x| \le \delta_\max` (``part.max_radial_deflection_m``), two rows per pad.
    :math:`w` is the deflection less the section's rigid translation (its n = 1 harmonic,
    ``distortion_rows``): the ovalisation. The shell model holds the part at its two ends, so
    the n = 1 part of its deflection is the part bending as a beam between supports it does
    not have in the fixture (the weight the clamps carry is spread over the part itself).
``stress``
    the von Mises stress at both skins of every pad, :math:`\|F S_{i,s} x\| \le
    \sigma_\text{allow} / n_s` (``part.allowable_stress_Pa`` over ``part.stress_safety_factor``):
    one second-order cone per pad and surface, F the factor of :data:`twin.wall.VON_MISES_FACTOR`.

The wall's loads are each pad's force spread uniformly over the pad plate
(:meth:`twin.wall.Footprint.uniform`, ``pad_length_m`` x ``pad_width_m``); the influence
matrices are cached per layout on disk (:mod:`twin.wall.cache`).

Shapes: N clamps, k + 1 components each; a row acts on ``x.ravel()`` (N (k + 1),).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from ..problem import ForceProblem
from ..scenario import Scenario

FAMILIES = ("contact", "deflection", "stress")
"""The bound families, in the order their rows are stacked."""

RELIEF = {
    "contact": "more clamps, a wider or longer pad (fixture.pad_width_m, pad_length_m), or a "
               "softer felt",
    "deflection": "more clamps, or a ring frame near the clamps (part.frames)",
    "stress": "more clamps, a ring frame near the clamps (part.frames), or a thicker wall",
}
"""What relieves each bound, for the messages."""

FIELDS = {
    "contact": "part.allowable_contact_pressure_Pa",
    "deflection": "part.max_radial_deflection_m",
    "stress": "part.allowable_stress_Pa",
}


@dataclass(frozen=True)
class PartBounds:
    """The bounds of one scenario on its fixture's contact components.

    Attributes:
        names: Clamp names, (N,).
        size: k + 1, components per contact.
        scale: Newtons per objective unit.
        normal_max: Largest normal force per clamp, (N,) [objective unit], or None (unbounded).
        normal_cause: Per clamp, what sets it: ``"contact pressure"`` or ``"felt compression"``.
        contact_pressure_Pa: The allowable skin pressure [Pa], or None.
        deflection_rows: D, (N pads, N (k + 1)) [m per objective unit], or None (rigid part).
        max_deflection_m: delta_max [m], or None (unbounded).
        stress_rows: S, (N pads, 2 surfaces, 3 components, N (k + 1)) [Pa per objective unit]
            (sigma_x, sigma_theta, tau), or None (rigid part).
        max_stress_Pa: The allowable over the safety factor [Pa], or None (unbounded).
        von_mises_factor: F with F^T F the von Mises form, (3, 3).
        influence: The wall's :class:`~twin.wall.WallInfluence` (ovalisation plots), or None.
    """

    names: tuple[str, ...]
    size: int
    scale: float
    normal_max: np.ndarray | None = None
    normal_cause: tuple[str, ...] = ()
    contact_pressure_Pa: float | None = None
    deflection_rows: np.ndarray | None = None
    max_deflection_m: float | None = None
    stress_rows: np.ndarray | None = None
    max_stress_Pa: float | None = None
    von_mises_factor: np.ndarray | None = None
    influence: Any = None

    @property
    def count(self) -> int:
        return len(self.names)

    @property
    def active(self) -> tuple[str, ...]:
        """The families that bound something (their limit is given)."""
        out = []
        if self.normal_max is not None:
            out.append("contact")
        if self.deflection_rows is not None and self.max_deflection_m is not None:
            out.append("deflection")
        if self.stress_rows is not None and self.max_stress_Pa is not None:
            out.append("stress")
        return tuple(out)

    @property
    def any(self) -> bool:
        return bool(self.active)

    # --- evaluations --------------------------------------------------------------------------
    def deflection_m(self, x: np.ndarray) -> np.ndarray | None:
        """Radial deflection (less the rigid translation) at every pad, (N,) [m], outward +."""
        if self.deflection_rows is None:
            return None
        w: np.ndarray = self.deflection_rows @ np.asarray(x, float).ravel()
        return w

    def von_mises_Pa(self, x: np.ndarray) -> np.ndarray | None:
        """von Mises stress at both skins of every pad, (N, 2) [Pa]."""
        if self.stress_rows is None or self.von_mises_factor is None:
            return None
        sigma = self.stress_rows @ np.asarray(x, float).ravel()  # (N, 2, 3)
        vm: np.ndarray = np.linalg.norm(sigma @ self.von_mises_factor.T, axis=-1)
        return vm

    def ratios(self, x: np.ndarray) -> dict[str, np.ndarray]:
        """Each active family's use of its bound per clamp, (N,) [-]: 1 on the bound."""
        out: dict[str, np.ndarray] = {}
        x = np.asarray(x, float)
        if self.normal_max is not None:
            out["contact"] = x[:, 0] / self.normal_max
        if "deflection" in self.active:
            w = self.deflection_m(x)
            assert w is not None and self.max_deflection_m is not None
            out["deflection"] = np.abs(w) / self.max_deflection_m
        if "stress" in self.active:
            vm = self.von_mises_Pa(x)
            assert vm is not None and self.max_stress_Pa is not None
            out["stress"] = vm.max(axis=1) / self.max_stress_Pa
        return out

    def worst(self, x: np.ndarray) -> tuple[str, int, float] | None:
        """(family, clamp, ratio) of the largest use of any bound, or None without bounds."""
        best = None
        for family, r in self.ratios(x).items():
            i = int(np.argmax(r))
            if best is None or r[i] > best[2]:
                best = (family, i, float(r[i]))
        return best

    def satisfied(self, x: np.ndarray, rtol: float = 1e-9) -> bool:
        """True when every bound holds at x (to ``rtol`` of its limit)."""
        return all(bool((r <= 1.0 + rtol).all()) for r in self.ratios(x).values())

    def binding(self, x: np.ndarray, rtol: float = 1e-6) -> list[tuple[str, int]]:
        """(family, clamp) of every bound met within ``rtol`` of its limit at x."""
        return [(family, int(i)) for family, r in self.ratios(x).items()
                for i in np.flatnonzero(r >= 1.0 - rtol)]

    def describe(self, family: str, clamp: int) -> str:
        """``deflection at clamp_3`` (the words of JSON's ``binding_bound``)."""
        what = "contact pressure" if family == "contact" else family
        if family == "contact" and self.normal_cause:
            what = self.normal_cause[clamp]
        return f"{what} at {self.names[clamp]}"


def _x_rows(problem: ForceProblem, rows_object: np.ndarray) -> np.ndarray:
    """Rows on object-frame clamp force vectors, (..., N clamps, 3) [per N], as rows on the
    contact components x.ravel(), (..., N (k + 1)) [per objective unit]."""
    f = problem.frames
    directions = np.zeros((problem.count, problem.size, 3))
    directions[:, 0] = f.normals
    if problem.size > 1:
        directions[:, 1] = f.tangents_1
        directions[:, 2] = f.tangents_2
    out = np.einsum("...jl,jcl->...jc", rows_object, directions) * problem.scale
    rows: np.ndarray = out.reshape(out.shape[:-2] + (-1,))
    return rows


def wall_influence_of(scenario: Scenario, cache: bool = True) -> Any:
    """The scenario's wall influence matrices (memory and disk cache), or None (rigid part)."""
    wall = scenario.wall()
    if wall is None:
        return None
    from ..wall import Footprint
    from ..wall.cache import cached_wall_influence
    from ..wall.influence import wall_influence

    footprint = Footprint.uniform(scenario.fixture.pad_length_m, scenario.fixture.pad_width_m)
    if cache:
        return cached_wall_influence(scenario.layout(), wall, footprint)
    return wall_influence(scenario.layout(), wall, footprint)


def part_bounds(scenario: Scenario, problem: ForceProblem, influence: Any = None
                ) -> PartBounds:
    """The bounds of ``scenario`` on ``problem``'s contact components (see the module doc).

    Args:
        scenario: Its ``[part]`` bounds and wall, ``[fixture]`` pad and felt.
        problem: The force problem (frames, size, force unit).
        influence: The wall's :class:`~twin.wall.WallInfluence` if already computed.
    """
    part = scenario.part
    normal_max: np.ndarray | None = None
    cause: tuple[str, ...] = ()
    if part.allowable_contact_pressure_Pa is not None:
        from ..contact.patch import max_normal_force_N

        pad, felt = scenario.pad(), scenario.felt()
        radii = scenario.contact_radii_m
        limit = max_normal_force_N(part.allowable_contact_pressure_Pa, radii, pad, felt)
        # which of the two caps it is: the felt's allowed compression or the pressure
        felt_cap = bool(felt.pressure(np.asarray(felt.allowed_compression_m))
                        <= part.allowable_contact_pressure_Pa)
        cause = tuple("felt compression" if felt_cap else "contact pressure" for _ in radii)
        normal_max = np.asarray(limit, float) / problem.scale
    D = S = F = inf = None
    if scenario.has_wall:
        from ..wall import VON_MISES_FACTOR
        from ..wall.influence import wall_basis

        inf = wall_influence_of(scenario) if influence is None else influence
        B = wall_basis(inf.layout.angles_rad)  # (N, 3, 3): wall basis rows in the object frame
        D = _x_rows(problem, np.einsum("pjk,jkl->pjl", inf.distortion_m_per_N, B))
        S = _x_rows(problem, np.einsum("pscjk,jkl->pscjl", inf.stress_Pa_per_N, B))
        F = VON_MISES_FACTOR
    max_stress = (None if part.allowable_stress_Pa is None
                  else part.allowable_stress_Pa / part.stress_safety_factor)
    return PartBounds(problem.names, problem.size, problem.scale, normal_max, cause,
                      part.allowable_contact_pressure_Pa, D, part.max_radial_deflection_m, S,
                      max_stress, F, inf)


def refuse_bounds(scenario: Scenario, what: str) -> None:
    """Raise a ScenarioError naming the first bound of ``scenario``'s part, for the parts of
    twin that do not take the bounds yet (``what`` names them): a bound is never ignored
    silently."""
    from ..errors import ScenarioError

    part = scenario.part
    for family in FAMILIES:
        name = FIELDS[family]
        if getattr(part, name.split(".", 1)[1]) is not None:
            raise ScenarioError(name, f"{what} does not take the part's bounds yet (only the "
                                "objectives paper, paper-limited and min-pressure and twin "
                                "window do); remove the bound or use one of those")
