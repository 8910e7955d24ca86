r"""The felt patch: a pad pressed on the part's cylinder through a Winkler felt layer.

Geometry (pad frame, one per clamp)
-----------------------------------
Origin at the foot of the pad centre on the part's surface; ``u`` axial (along +X0), ``s``
circumferential (along :math:`e_\theta`, the direction of increasing clamp angle), ``n`` the
inward normal (into the part). (u, s, n) is right-handed and is the arm's pad-face frame
[e_x, e_c, -e_r] at the clamped pose (docs/arm.md).

The pad plate is rigid, ``pad_length_m`` :math:`L` along u by ``pad_width_m`` :math:`W` along s,
flat or curved about an axis parallel to X0 with radius :math:`R_p` (``pad_radius_m``). The felt
(free thickness :math:`t`) sits on it. The pad is pressed in by the approach :math:`d` and turned
by two small angles relative to the part's tangent plane: :math:`\alpha` right-handed about u
(the wrist's **adapt** axis, X0) and :math:`\beta` right-handed about s (the **tilt** axis). With
the part's radius :math:`R` the felt's compression is, to second order in s/R and first order in
the angles (shallow-shell geometry, as in Hertz theory),

.. math::

    \delta(u, s) = d + \alpha s - \beta u - c\, s^2, \qquad
    c = \tfrac12 \left(\frac{1}{R} - \frac{1}{R_p}\right),

(:math:`1/R_p = 0` for a flat pad, :math:`c = 0` for a conforming one) and the pressure is
:math:`p = p_\text{felt}(\delta^+ / t)` (:mod:`twin.contact.felt`). The exact sagitta
:math:`R - \sqrt{R^2 - s^2}` exceeds :math:`s^2 / 2R` by the factor
:math:`1 + s^2 / 4R^2 + \dots`: 0.2 % at the edge of a 125 mm pad on R = 0.7 m. Angles enter
through their first order: at 0.15 rad (the wrist's travel) the footprint's cosine is 0.989.

The normal force fixes the approach:

.. math::

    f_n = \iint_\text{pad} p\big(\delta(u, s) / t\big)\, du\, ds,

solved for :math:`d` by Newton's method (:math:`f_n(d)` is increasing and convex). The
**contact patch** is :math:`\{\delta > 0\}` within the pad's rectangle.

Closed forms this reduces to (the tests check them)
---------------------------------------------------
- Flat pad, centred load, linear felt :math:`p = k\delta` (:math:`k = E/t`): a central strip of
  half-width :math:`a = (3 R f_n / (2 L k))^{1/3}` while :math:`a < W/2`, peak
  :math:`k a^2 / 2R`, approach :math:`a^2 / 2R` (Winkler foundation under a cylinder: Johnson,
  *Contact Mechanics*, 1985, Section 5.9).
- Adapt angle :math:`\alpha` on a flat pad: the strip rolls to :math:`s_c = \alpha R` (the
  vertex of :math:`\delta`) unchanged in shape.
- Conforming pad with a tilt :math:`\beta`: the trapezoid :math:`p = k(d - \beta u)`, centre of
  pressure :math:`u_c = -\beta L^2 / (12 d)` while the whole pad is in contact.

Friction over the patch
-----------------------
For a sticking-then-slipping pad with friction coefficient :math:`\mu` the largest moment about
the normal with no net tangential force is (Howe and Cutkosky, *Practical force-motion models for
sliding manipulation*, IJRR 1996; Goyal, Ruina and Papadopoulos, Wear 1991)

.. math::

    m_\text{max} = \mu \min_{c} \iint p\, |r - c|\, dA = \mu\, e\, f_n,

the minimiser :math:`c` being the pressure's geometric median (the rotation centre of pure
twisting: the friction forces sum to zero about it). :math:`e` [m] is the **torsion length** of
the soft-finger ellipse :math:`\sqrt{f_t^2 + (m_n / e)^2} \le \mu f_n` (the ellipse through the
limit surface's pure-force and pure-moment points). A uniform disc of radius r has
:math:`e = 2r/3`.

Stiffness of the sticking felt (for the forward twin)
-----------------------------------------------------
- normal: :math:`k_n = df_n/dd = \iint dp/d\delta\, dA` [N/m];
- tangential: :math:`k_t = G A / t` [N/m] (felt shear modulus G, contact area A);
- torsional: :math:`k_\theta = (G / t) \iint_A |r - c_A|^2 dA` [N m/rad], about the contact area's
  centroid :math:`c_A`;
- rocking: :math:`k_\alpha = \iint dp/d\delta\, (s - s_c)^2 dA`,
  :math:`k_\beta = \iint dp/d\delta\, (u - u_c)^2 dA` [N m/rad] about the centre of pressure.

Quadrature
----------
The pad is integrated exactly where possible: along s each axial station is split at the roots of
:math:`\delta` (the patch edges) and Gauss-Legendre integrated on each piece, where the integrand
is smooth (exact for the linear felt with two nodes); along u the pad is split where the patch
meets a side of the pad or appears, and each piece is integrated with Gauss-Legendre after a
smoothstep change of variable that removes the endpoint's power singularity. Without a tilt
:math:`\beta` every axial station is the same and one is used. The torsion integral's kink at the
rotation centre is split out the same way.

Every function is vectorised over pads: arrays of shape (P,) or broadcastable to it. SI units.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass

import numpy as np

from .felt import Felt

_TINY = 1e-300


@dataclass(frozen=True)
class Pad:
    """The pad plate.

    Attributes:
        length_m: L, axial (along X0) [m] (``pad_length_m``, default 0.160).
        width_m: W, circumferential [m] (``pad_width_m``, default 0.125).
        radius_m: R_p of a curved pad, concave towards the part [m] (``pad_radius_m``);
            None for a flat pad.
    """

    length_m: float = 0.160
    width_m: float = 0.125
    radius_m: float | None = None

    def __post_init__(self):
        for name in ("length_m", "width_m"):
            value = getattr(self, name)
            if not (np.isfinite(value) and value > 0):
                raise ValueError(f"pad {name} must be a positive number, got {value!r}")
        if self.radius_m is not None and not (np.isfinite(self.radius_m) and self.radius_m > 0):
            raise ValueError(
                f"pad radius_m must be a positive number or None, got {self.radius_m!r}"
            )

    @property
    def area_m2(self) -> float:
        """L W [m^2]."""
        return self.length_m * self.width_m

    def curvature_mismatch(self, part_radius_m) -> np.ndarray:
        """c = (1/R - 1/R_p) / 2 [1/m], (P,) from the part radius R [m] (broadcast)."""
        inverse_pad = 0.0 if self.radius_m is None else 1.0 / self.radius_m
        return 0.5 * (1.0 / np.asarray(part_radius_m, dtype=float) - inverse_pad)


@dataclass(frozen=True)
class PatchResult:
    """The felt patch of P pads (every array's first axis is the pad).

    Attributes:
        normal_force_N: f_n, (P,) [N].
        approach_m: d, the pad's approach from first touch of its centre, (P,) [m].
        area_m2: Contact area, (P,) [m^2].
        width_m: Circumferential extent of the contact at the axial station of the centre of
            pressure, (P,) [m] (the strip's width).
        length_m: Axial extent of the contact at the circumferential station of the centre of
            pressure, (P,) [m].
        spans_width: True where the contact reaches both circumferential edges of the pad
            somewhere (the patch is no longer a strip inside the pad), (P,).
        centre_of_pressure_m: (u_c, s_c) against the pad centre, (P, 2) [m].
        peak_pressure_Pa: Largest skin pressure, (P,) [Pa].
        mean_pressure_Pa: f_n / area, (P,) [Pa].
        centre_compression_m: Felt compression at the pad centre, (P,) [m].
        edge_compression_m: At the middle of the edges s = -W/2, s = +W/2, u = -L/2, u = +L/2,
            (P, 4) [m] (0 where the edge does not touch).
        max_compression_m: Largest felt compression, (P,) [m].
        torsion_length_m: e, m_max / (mu f_n), (P,) [m].
        rotation_centre_m: The twisting centre (geometric median of the pressure), (P, 2) [m].
        normal_stiffness_N_per_m: df_n/dd, (P,) [N/m].
        tangential_stiffness_N_per_m: G A / t, (P,) [N/m].
        torsional_stiffness_Nm_per_rad: (G / t) polar moment of the contact area, (P,).
        rocking_stiffness_Nm_per_rad: about u (adapt) and s (tilt), (P, 2).
        nodes_m: A quadrature of the patch, nodes (u, s), (P, Q, 2) [m] (for loads on the wall,
            plots, and any other integral over the patch).
        weights_m2: Its weights, (P, Q) [m^2] (0 outside the contact).
        pressure_Pa: Pressure at the nodes, (P, Q) [Pa]: sum(weights * pressure) = f_n.
    """

    normal_force_N: np.ndarray
    approach_m: np.ndarray
    area_m2: np.ndarray
    width_m: np.ndarray
    length_m: np.ndarray
    spans_width: np.ndarray
    centre_of_pressure_m: np.ndarray
    peak_pressure_Pa: np.ndarray
    mean_pressure_Pa: np.ndarray
    centre_compression_m: np.ndarray
    edge_compression_m: np.ndarray
    max_compression_m: np.ndarray
    torsion_length_m: np.ndarray
    rotation_centre_m: np.ndarray
    normal_stiffness_N_per_m: np.ndarray
    tangential_stiffness_N_per_m: np.ndarray
    torsional_stiffness_Nm_per_rad: np.ndarray
    rocking_stiffness_Nm_per_rad: np.ndarray
    nodes_m: np.ndarray
    weights_m2: np.ndarray
    pressure_Pa: np.ndarray

    def torsional_capacity_Nm(self, mu: float) -> np.ndarray:
        """m_max = mu e f_n [N m], (P,)."""
        return mu * self.torsion_length_m * self.normal_force_N


# --- quadrature ----------------------------------------------------------------------------


@functools.cache
def _gauss(n: int) -> tuple[np.ndarray, np.ndarray]:
    """Gauss-Legendre nodes and weights on [0, 1]."""
    x, w = np.polynomial.legendre.leggauss(n)
    return 0.5 * (x + 1.0), 0.5 * w


@functools.cache
def _smoothstep_rule(n: int) -> tuple[np.ndarray, np.ndarray]:
    """Nodes S(tau) and weights S'(tau) w on [0, 1], S = 3 tau^2 - 2 tau^3: a rule that
    integrates endpoint singularities like x^(1/2), x^(3/2) to high order."""
    tau, w = _gauss(n)
    return tau * tau * (3.0 - 2.0 * tau), w * 6.0 * tau * (1.0 - tau)


def _pieces(breaks: np.ndarray, rule: tuple[np.ndarray, np.ndarray]):
    """Map a [0, 1] rule onto consecutive pieces of sorted break points.

    Args:
        breaks: (..., K + 1), sorted.
        rule: nodes and weights on [0, 1], (n,).

    Returns:
        nodes, weights: (..., K n).
    """
    x, w = rule
    a = breaks[..., :-1, None]
    h = breaks[..., 1:, None] - a
    shape = breaks.shape[:-1] + (-1,)
    return (a + h * x).reshape(shape), (h * w).reshape(shape)


def _roots(c, alpha, h, half_width):
    """Both roots of delta(s) = h + alpha s - c s^2 = 0, clipped to [-W/2, W/2], sorted.

    No real root (or c = 0 and alpha = 0) gives two roots at -W/2: an empty split.
    Shapes broadcast; returns two arrays.
    """
    # c s^2 - alpha s - h = 0: the cancellation-free pair q / c and -h / q (c = 0: one root)
    disc = alpha * alpha + 4.0 * c * h
    real = disc >= 0.0
    root = np.sqrt(np.where(real, disc, 0.0))
    q = 0.5 * (alpha + np.where(alpha >= 0.0, root, -root))
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        r1 = np.where(real, q / c, np.nan)
        r2 = np.where(real, -h / q, np.nan)
    r1 = np.clip(np.where(np.isnan(r1), -half_width, r1), -half_width, half_width)
    r2 = np.clip(np.where(np.isnan(r2), -half_width, r2), -half_width, half_width)
    return np.minimum(r1, r2), np.maximum(r1, r2)


class _Geometry:
    """delta(u, s) = d + alpha s - beta u - c s^2 on the pad [-L/2, L/2] x [-W/2, W/2]."""

    def __init__(self, pad: Pad, c, alpha, beta, n_u: int, n_s: int):
        self.L = pad.length_m
        self.W = pad.width_m
        self.c = c
        self.alpha = alpha
        self.beta = beta
        self.tilted = bool(np.any(beta != 0.0))
        self.rule_s = _gauss(n_s)
        self.rule_s_split = _gauss(max(n_s, 6))  # for kinked integrands (the torsion)
        self.rule_u = _smoothstep_rule(n_u)
        hw = 0.5 * self.W
        # the gap g = -alpha s + beta u + c s^2 without the approach: its extremes over the pad
        s_cand = np.stack(
            [np.full_like(c, -hw), np.full_like(c, hw),
             np.clip(np.where(c != 0.0, alpha / (2.0 * np.where(c != 0.0, c, 1.0)), 0.0), -hw, hw)],
            axis=-1,
        )
        g_s = c[..., None] * s_cand**2 - alpha[..., None] * s_cand
        self.g_min = np.min(g_s, axis=-1) - np.abs(beta) * 0.5 * self.L
        self.g_max = np.max(g_s, axis=-1) + np.abs(beta) * 0.5 * self.L

    def compression(self, d, u, s):
        """delta [m] at nodes (u, s) broadcast against the pad axis (first)."""
        extra = (slice(None),) + (None,) * (np.ndim(u) - 1)
        return (
            d[extra] + self.alpha[extra] * s - self.beta[extra] * u - self.c[extra] * s * s
        )

    def _u_breaks(self, d, extra=None):
        """Axial break points, (P, K + 1): the pad's ends, where the patch's s-structure changes
        (a root of delta crosses a pad side, or the roots appear) and ``extra`` (P,)."""
        P = d.shape[0]
        hL, hw = 0.5 * self.L, 0.5 * self.W
        parts = [np.full(P, -hL), np.full(P, hL)]
        if extra is not None:
            parts.append(np.clip(extra, -hL, hL))
        if self.tilted:
            c, alpha, beta = self.c, self.alpha, self.beta
            h_events = [c * hw * hw - alpha * hw, c * hw * hw + alpha * hw]
            safe_c = np.where(c != 0.0, c, 1.0)
            s_v = alpha / (2.0 * safe_c)
            h_events.append(
                np.where((c != 0.0) & (np.abs(s_v) < hw), -alpha * alpha / (4.0 * safe_c), np.nan)
            )
            safe_beta = np.where(beta != 0.0, beta, 1.0)
            for h in h_events:
                with np.errstate(over="ignore", invalid="ignore"):  # a tiny beta: far away
                    u_e = np.where((beta != 0.0) & np.isfinite(h), (d - h) / safe_beta, -hL)
                parts.append(np.clip(u_e, -hL, hL))
        return np.sort(np.stack(parts, axis=-1), axis=-1)

    def u_rule(self, d, extra=None):
        """Axial nodes and weights, (P, Nu). Untilted and unsplit: one station of weight L."""
        if not self.tilted and extra is None:
            return np.zeros((d.shape[0], 1)), np.full((d.shape[0], 1), self.L)
        return _pieces(self._u_breaks(d, extra), self.rule_u)

    def s_rule(self, d, u, extra=None):
        """Circumferential nodes and weights at the axial nodes u, (P, Nu, Ns): pieces split at
        the roots of delta (and at ``extra``, (P,), if given, with at least 6 nodes a piece)."""
        hw = 0.5 * self.W
        h = d[:, None] - self.beta[:, None] * u
        r1, r2 = _roots(self.c[:, None], self.alpha[:, None], h, hw)
        ends = np.broadcast_to(hw, r1.shape)
        parts = [-ends, r1, r2, ends]
        if extra is not None:
            parts.append(np.broadcast_to(np.clip(extra, -hw, hw)[:, None], r1.shape))
        breaks = np.sort(np.stack(parts, axis=-1), axis=-1)
        return _pieces(breaks, self.rule_s if extra is None else self.rule_s_split)

    def quadrature(self, d, split_at=None):
        """Nodes u, s and weights over the whole pad, each (P, Nu, Ns). ``split_at`` (P, 2) adds
        break points through that point (u, s) in both directions (a kinked integrand)."""
        u, wu = self.u_rule(d, None if split_at is None else split_at[:, 0])
        s, ws = self.s_rule(d, u, None if split_at is None else split_at[:, 1])
        return np.broadcast_to(u[:, :, None], s.shape), s, wu[:, :, None] * ws


# --- the patch -----------------------------------------------------------------------------


def _broadcast(*arrays):
    out = np.broadcast_arrays(*[np.atleast_1d(np.asarray(a, dtype=float)) for a in arrays])
    return [np.ascontiguousarray(a) for a in out]


def felt_patch(
    normal_force_N,
    part_radius_m,
    pad: Pad | None = None,
    felt: Felt | None = None,
    adapt_rad=0.0,
    tilt_rad=0.0,
    *,
    nodes_u: int = 8,
    nodes_s: int | None = None,
    tolerance: float = 1e-12,
    max_iterations: int = 60,
) -> PatchResult:
    r"""The felt patch of P pads under their normal forces (see the module's docstring).

    Args:
        normal_force_N: f_n >= 0 of each pad, (P,) or scalar [N].
        part_radius_m: The part's local radius R under each pad, (P,) or scalar [m].
        pad: The pad plate (default 160 x 125 mm, flat).
        felt: The felt layer (default E = 10 MPa, t = 5 mm, linear).
        adapt_rad: alpha, the pad's turn about u (X0) relative to the part's tangent plane,
            (P,) or scalar [rad]: the face's slope across the pad (the angle to first order;
            :func:`pad_angles` gives it from a pad's pose).
        tilt_rad: beta, its turn about s (circumferential), (P,) or scalar [rad]: the face's
            slope along the pad.
        nodes_u, nodes_s: Gauss nodes per piece along u and s; nodes_s None: 2 for the linear
            felt (exact: the integrand is quadratic in s), 10 for a stiffening one.
        tolerance: Relative tolerance on f_n.
        max_iterations: Newton steps at most.

    Returns:
        The :class:`PatchResult`, arrays over the P pads.

    Raises:
        ValueError: a negative or non-finite force, a non-positive radius, or a felt compressed
            through its whole thickness (the plate would touch the skin).
    """
    pad, felt, geo, (force,) = _setup(part_radius_m, pad, felt, adapt_rad, tilt_rad,
                                      nodes_u, nodes_s, normal_force_N)
    if not np.all(np.isfinite(force)) or np.any(force < 0):
        raise ValueError(f"normal_force_N must be finite and >= 0, got {force}")
    c = geo.c
    k0 = felt.foundation_modulus_Pa_per_m
    L, W = pad.length_m, pad.width_m

    # Newton on d, from the centred strip's closed form (exact without tilts) or the full pad
    full = geo.g_max + force / (k0 * L * W)  # f_n(full) >= f_n for any stiffening law
    with np.errstate(divide="ignore", invalid="ignore"):
        strip = geo.g_min + c * np.cbrt(3.0 * force / (4.0 * L * k0 * np.where(c > 0, c, 1.0)))**2
    loaded = force > 0
    d = np.where(loaded, np.where(c > 0, np.minimum(strip, full), full), geo.g_min)
    for _ in range(max_iterations):
        u, s, w = geo.quadrature(d)
        delta = geo.compression(d, u, s)
        value = np.sum(w * felt.pressure(delta), axis=(1, 2))
        slope = np.sum(w * felt.tangent(delta), axis=(1, 2))
        residual = value - force
        done = np.abs(residual) <= tolerance * np.maximum(force, _TINY)
        if np.all(done | ~loaded):
            break
        # Newton on f_n^(2/3), nearly linear in d where the patch is a strip (f_n grows as
        # (d - g_min)^(3/2) there): fewer steps than on f_n itself
        ratio = np.where(value > 0, force / np.where(value > 0, value, 1.0), 1.0)
        step = np.where(slope > 0, 1.5 * value * (1.0 - np.cbrt(ratio) ** 2)
                        / np.where(slope > 0, slope, 1.0), 0.0)
        # no slope: not touching yet; go to first touch plus a little
        d_new = np.where(slope > 0, d - step, geo.g_min + 1e-3 * (full - geo.g_min))
        d = np.where(loaded & ~done, np.maximum(d_new, geo.g_min), d)
    else:
        raise RuntimeError("felt patch: Newton did not converge")  # pragma: no cover
    return _evaluate(geo, felt, d, force, u, s, w, delta)


def _evaluate(geo: _Geometry, felt: Felt, d, force, u, s, w, delta) -> PatchResult:
    """Every output of the patch at the approach d, from its quadrature (u, s, w) and the
    compression delta there, (P, Nu, Ns) each. ``force`` (P,) is the normal force (0: none)."""
    loaded = force > 0
    c, alpha, beta = geo.c, geo.alpha, geo.beta
    L, W = geo.L, geo.W
    p = felt.pressure(delta)
    contact = (delta > 0.0).astype(float)
    tangent = felt.tangent(delta)
    # raw moments in one pass: [p, p u, p s, 1, u, s, u^2, s^2 (contact), t, t u, t s, t u^2,
    # t s^2 (tangent stiffness)]
    ss = s * s
    # untilted: one axial station stands for all (the integrand does not depend on u), and
    # the axial second moment is that of the full length, L^2 / 12 per unit weight
    uu = u * u if geo.tilted else np.full_like(u, L * L / 12.0)
    rows = np.stack([p, p * u, p * s, contact, contact * u, contact * s, contact * uu,
                     contact * ss, tangent, tangent * u, tangent * s, tangent * uu, tangent * ss])
    m = np.sum(w * rows, axis=(2, 3))
    force_q, area = m[0], m[3]
    safe_f = np.where(force_q > 0, force_q, 1.0)
    safe_a = np.where(area > 0, area, 1.0)
    u_c, s_c = m[1] / safe_f, m[2] / safe_f
    cop = np.stack([u_c, s_c], axis=-1) * loaded[:, None]
    u_a, s_a = m[4] / safe_a, m[5] / safe_a
    polar = (m[6] - area * u_a**2) + (m[7] - area * s_a**2)
    k_n = m[8]
    rock = np.stack([m[12] - 2 * s_c * m[10] + s_c**2 * k_n,
                     m[11] - 2 * u_c * m[9] + u_c**2 * k_n], axis=-1)
    G_t = felt.shear_Pa / felt.thickness_m

    # twisting centre: Newton's method for the pressure's geometric median (nodes split through
    # the centre of pressure), then the torsion integral with its kink split out there
    centre = cop.copy()
    scale = L + W
    def split_quadrature(at):
        ut, st, wt = geo.quadrature(d, split_at=at)
        dt = geo.compression(d, ut, st)
        flat_p = felt.pressure(dt).reshape(len(d), -1)
        flat_wt = np.where(dt > 0.0, wt, 0.0).reshape(len(d), -1)
        return (ut.reshape(len(d), -1), st.reshape(len(d), -1), flat_wt, flat_p,
                flat_wt * flat_p)

    flat_u, flat_s, flat_wt, flat_p, flat_w = split_quadrature(centre)

    def torsion(at):
        return np.sum(flat_w * np.hypot(flat_u - at[:, :1], flat_s - at[:, 1:]), axis=1)

    best = torsion(centre)
    for _ in range(12):
        # Newton on M(c) = sum w |r - c| (convex): gradient -sum w n, Hessian
        # sum w (I - n n^T) / |r - c|; a step is halved until M does not grow (a strip's M is
        # nearly flat along it, where a full step can overshoot)
        du = flat_u - centre[:, :1]
        ds = flat_s - centre[:, 1:]
        r = np.maximum(np.hypot(du, ds), 1e-9 * scale)
        nu, ns, wr = du / r, ds / r, flat_w / r
        g = -np.stack([np.sum(flat_w * nu, axis=1), np.sum(flat_w * ns, axis=1)], axis=-1)
        h11 = np.sum(wr * ns * ns, axis=1)
        h22 = np.sum(wr * nu * nu, axis=1)
        h12 = -np.sum(wr * nu * ns, axis=1)
        det = h11 * h22 - h12 * h12
        ok = det > 1e-30 * np.maximum(h11 * h22, _TINY)
        safe = np.where(ok, det, 1.0)
        step = -np.stack([(h22 * g[:, 0] - h12 * g[:, 1]) / safe,
                          (h11 * g[:, 1] - h12 * g[:, 0]) / safe], axis=-1)
        step = np.where(ok[:, None], step, 0.0)
        step = step * np.minimum(
            1.0, 0.05 * scale / np.maximum(np.max(np.abs(step), axis=-1, keepdims=True), _TINY))
        moved_by = np.zeros(len(d))
        for _ in range(6):
            trial = centre + step
            value = torsion(trial)
            better = value <= best
            centre = np.where(better[:, None], trial, centre)
            moved_by = np.where(better, np.max(np.abs(step), axis=-1), moved_by)
            best = np.where(better, value, best)
            if np.all(better):
                break
            step = np.where(better[:, None], 0.0, 0.5 * step)
        # the torsion integral is stationary at the median: a micrometre is plenty
        if np.max(moved_by) <= 1e-6 * scale:
            break
    moved = np.max(np.abs(centre - cop), axis=-1)
    if np.any(moved > 1e-7 * scale):
        flat_u, flat_s, flat_wt, flat_p, flat_w = split_quadrature(centre)
    twist = np.sum(flat_w * np.hypot(flat_u - centre[:, :1], flat_s - centre[:, 1:]), axis=1)
    e = np.where(loaded, twist / safe_f, 0.0)

    # shape: the contact's extent through the centre of pressure
    hw, hL = 0.5 * W, 0.5 * L
    h_c = d - beta * u_c
    r1, r2 = _roots(c, alpha, h_c, hw)
    inside = geo.compression(d, np.broadcast_to(u_c[:, None], (len(d), 3)),
                             np.stack([0.5 * (r1 - hw), 0.5 * (r1 + r2), 0.5 * (r2 + hw)], -1))
    pieces = np.stack([r1 + hw, r2 - r1, hw - r2], axis=-1)
    width = np.sum(np.where(inside > 0, pieces, 0.0), axis=-1) * loaded
    h_s = d + alpha * s_c - c * s_c**2
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        u_edge = np.where(beta != 0, h_s / np.where(beta != 0, beta, 1.0), np.inf)
    lo = np.where(beta < 0, np.clip(u_edge, -hL, hL), -hL)
    hi = np.where(beta > 0, np.clip(u_edge, -hL, hL), hL)
    length = np.where((beta == 0) & (h_s <= 0), 0.0, np.maximum(hi - lo, 0.0)) * loaded
    # the contact reaches both sides somewhere iff delta > 0 at s = -W/2 and at s = +W/2 for
    # some u: the largest over u is at u = -sign(beta) L/2
    u_best = -np.sign(beta) * hL
    at_minus = geo.compression(d, u_best[:, None], np.full((len(d), 1), -hw))[:, 0]
    at_plus = geo.compression(d, u_best[:, None], np.full((len(d), 1), hw))[:, 0]
    spans = (at_minus > 0) & (at_plus > 0) & loaded

    # compressions: centre, edge middles, the largest (at u = -sign(beta) L/2, s* the vertex)
    zeros = np.zeros(len(d))
    edges_u = np.stack([zeros, zeros, np.full(len(d), -hL), np.full(len(d), hL)], axis=-1)
    edges_s = np.stack([np.full(len(d), -hw), np.full(len(d), hw), zeros, zeros], axis=-1)
    edge = np.maximum(geo.compression(d, edges_u, edges_s), 0.0) * loaded[:, None]
    centre_compression = np.maximum(d, 0.0) * loaded
    with np.errstate(divide="ignore", invalid="ignore"):
        s_star = np.where(c > 0, alpha / (2.0 * np.where(c > 0, c, 1.0)), np.sign(alpha) * hw)
    s_star = np.clip(s_star, -hw, hw)
    delta_max = np.max(
        geo.compression(d, u_best[:, None], np.stack([s_star, np.full(len(d), -hw),
                                                      np.full(len(d), hw)], axis=-1)), axis=-1
    )
    delta_max = np.maximum(delta_max, 0.0) * loaded
    if np.any(delta_max >= felt.thickness_m):
        worst = int(np.argmax(delta_max))
        raise ValueError(
            f"felt patch: pad {worst} would compress the felt by {1e3 * delta_max[worst]:.3f} mm, "
            f"through its {1e3 * felt.thickness_m:g} mm thickness (f_n = "
            f"{force[worst] / 1e3:.3f} kN): a larger or harder pad"
        )

    return PatchResult(
        normal_force_N=force,
        approach_m=d,
        area_m2=area * loaded,
        width_m=width,
        length_m=length,
        spans_width=spans,
        centre_of_pressure_m=cop,
        peak_pressure_Pa=felt.pressure(delta_max),
        mean_pressure_Pa=np.where(area > 0, force / safe_a, 0.0),
        centre_compression_m=centre_compression,
        edge_compression_m=edge,
        max_compression_m=delta_max,
        torsion_length_m=e,
        rotation_centre_m=centre * loaded[:, None],
        normal_stiffness_N_per_m=k_n * loaded,
        tangential_stiffness_N_per_m=G_t * area * loaded,
        torsional_stiffness_Nm_per_rad=G_t * polar * loaded,
        rocking_stiffness_Nm_per_rad=rock * loaded[:, None],
        nodes_m=np.stack([flat_u, flat_s], axis=-1),
        weights_m2=flat_wt,
        pressure_Pa=flat_p,
    )


def _setup(part_radius_m, pad, felt, adapt_rad, tilt_rad, nodes_u, nodes_s, *first):
    """Defaults, broadcasting and checks shared by the entry points."""
    pad = Pad() if pad is None else pad
    felt = Felt() if felt is None else felt
    arrays = _broadcast(part_radius_m, adapt_rad, tilt_rad, *first)
    radius, alpha, beta = arrays[:3]
    if not np.all(np.isfinite(radius)) or np.any(radius <= 0):
        raise ValueError(f"part_radius_m must be finite and > 0, got {radius}")
    if not (np.all(np.isfinite(alpha)) and np.all(np.isfinite(beta))):
        raise ValueError("adapt_rad and tilt_rad must be finite")
    # below 1e-12 rad a turn moves nothing (1e-13 m over the pad): zero, so no event of the
    # quadrature lies at an overflowing distance
    alpha = np.where(np.abs(alpha) < 1e-12, 0.0, alpha)
    beta = np.where(np.abs(beta) < 1e-12, 0.0, beta)
    if nodes_s is None:
        nodes_s = 2 if felt.stiffening == 0.0 else 10
    geo = _Geometry(pad, pad.curvature_mismatch(radius), alpha, beta, nodes_u, nodes_s)
    return pad, felt, geo, arrays[3:]


def felt_patch_at_approach(
    approach_m, part_radius_m, pad: Pad | None = None, felt: Felt | None = None,
    adapt_rad=0.0, tilt_rad=0.0, *, nodes_u: int = 8, nodes_s: int | None = None,
) -> PatchResult:
    """The patch at a given approach d (the compression on the pad centre's normal) instead of
    a force: no iteration. Arguments as :func:`felt_patch`; approach_m (P,) or scalar [m]."""
    pad, felt, geo, (d,) = _setup(part_radius_m, pad, felt, adapt_rad, tilt_rad,
                                  nodes_u, nodes_s, approach_m)
    d = np.maximum(d, geo.g_min)
    u, s, w = geo.quadrature(d)
    delta = geo.compression(d, u, s)
    force = np.sum(w * felt.pressure(delta), axis=(1, 2))
    return _evaluate(geo, felt, d, force, u, s, w, delta)


def max_normal_force_N(
    allowable_pressure_Pa, part_radius_m, pad: Pad | None = None, felt: Felt | None = None,
    adapt_rad=0.0, tilt_rad=0.0, *, nodes_u: int = 8, nodes_s: int | None = None,
) -> np.ndarray:
    r"""The largest normal force whose peak skin pressure is at most the allowable one [N], (P,).

    The peak pressure is :math:`p(\delta_\max / t)` with :math:`\delta_\max = d - g_\min`
    (:math:`g_\min` the smallest gap of the pad's face over the rectangle): increasing in the
    approach d and so in :math:`f_n`. Its inverse is therefore exact and needs no iteration:
    :math:`d^* = g_\min + \delta(p_\text{allow})`, :math:`f_n^* = f_n(d^*)`. The felt's
    allowed compression bounds it too: the smaller of the two.

    Args:
        allowable_pressure_Pa: p_allow > 0, (P,) or scalar [Pa].
        part_radius_m, pad, felt, adapt_rad, tilt_rad: as :func:`felt_patch`.
    """
    pad, felt, geo, (p_allow,) = _setup(part_radius_m, pad, felt, adapt_rad, tilt_rad,
                                        nodes_u, nodes_s, allowable_pressure_Pa)
    if not np.all(np.isfinite(p_allow)) or np.any(p_allow <= 0):
        raise ValueError(f"allowable_pressure_Pa must be finite and > 0, got {p_allow}")
    compression = np.minimum(felt.compression(p_allow), felt.allowed_compression_m)
    d = geo.g_min + compression
    u, s, w = geo.quadrature(d)
    return np.sum(w * felt.pressure(geo.compression(d, u, s)), axis=(1, 2))


def strip_half_width_m(normal_force_N, part_radius_m, pad: Pad, felt: Felt) -> np.ndarray:
    """Closed form of the centred flat pad with a linear felt: a = (3 R f_n / (2 L k))^(1/3) [m]
    (valid while a < W/2 and the felt is linear). For checks and first guesses."""
    k = felt.foundation_modulus_Pa_per_m
    return np.cbrt(3.0 * np.asarray(part_radius_m) * np.asarray(normal_force_N)
                   / (2.0 * pad.length_m * k))


def torsion_integral(nodes_m, weights_m2, pressure_Pa, centre_m) -> np.ndarray:
    r"""The torsional friction integral :math:`\iint p\,|r - c|\, dA` [N m] of any patch given by
    a quadrature, per unit friction coefficient.

    Args:
        nodes_m: (..., Q, 2) [m].
        weights_m2: (..., Q) [m^2].
        pressure_Pa: (..., Q) [Pa].
        centre_m: (..., 2) [m].
    """
    r = np.linalg.norm(nodes_m - np.asarray(centre_m)[..., None, :], axis=-1)
    return np.sum(weights_m2 * pressure_Pa * r, axis=-1)


def pad_angles(pad_normals, pad_centres_m) -> tuple[np.ndarray, np.ndarray]:
    r"""The adapt and tilt arguments (alpha, beta) of :func:`felt_patch` for pads in any pose.

    The local frame at the foot of a pad centre c is (u, s, n) = (e_x, e_theta, -e_r) at its
    angle :math:`\theta_f = \mathrm{atan2}(c_z, c_y)` about X0. The pad's face, a plane through
    its centre with the inward unit normal :math:`(n_u, n_s, n_n)` in that frame, lies at
    :math:`\zeta = \alpha s - \beta u` with the slopes

    .. math::  \alpha = -n_s / n_n, \qquad \beta = n_u / n_n,

    exactly the linear terms of the compression :math:`\delta = d + \alpha s - \beta u - c s^2`
    (for one rotation they are tan alpha and tan beta: the angles to first order).

    Args:
        pad_normals: The pads' inward unit normals (the pad-face frame's z axis), object frame,
            (P, 3).
        pad_centres_m: The pad-face centres, object frame, (P, 3) [m].

    Returns:
        alpha, beta: (P,), the arguments ``adapt_rad`` and ``tilt_rad`` of :func:`felt_patch`.
    """
    n = np.atleast_2d(np.asarray(pad_normals, dtype=float))
    c = np.atleast_2d(np.asarray(pad_centres_m, dtype=float))
    theta = np.arctan2(c[:, 2], c[:, 1])
    e_t = np.stack([np.zeros_like(theta), -np.sin(theta), np.cos(theta)], axis=-1)
    e_n = -np.stack([np.zeros_like(theta), np.cos(theta), np.sin(theta)], axis=-1)
    n_u, n_s, n_n = n[:, 0], np.sum(n * e_t, axis=1), np.sum(n * e_n, axis=1)
    if np.any(n_n <= 0):
        raise ValueError("pad_angles: a pad's normal does not point into the part")
    return -n_s / n_n, n_u / n_n
