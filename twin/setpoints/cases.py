r"""The cases the setpoints must hold: the static load, the roll, the part's mass and centre.

Each case is a load on the fixture: the wrench w the clamps exert on the part (6,) [N, N m],
the gravity the arms feel now and when the clamps closed on the part (the touch), and the
friction coefficient. The cases are

- **static**: the scenario's own load (its ``[load]``, the weight at ``part.mass_kg``);
- **roll** (``[hold] roll``, with ``[motion]``): gravity at every ``roll_step_deg`` over the
  turn, :math:`g(\theta) = R_x(-\theta) g_0`, with the Newton-Euler wrench of
  :func:`twin.motion.wrench.roll_wrench` at the profile's peak rate :math:`\omega` and peak
  acceleration :math:`\alpha`. w is affine in :math:`(\omega^2, \alpha)`, so the four vertices
  :math:`\{0, \omega^2\} \times \{-\alpha, +\alpha\}` bound every state of the profile at that
  angle (coinciding vertices are merged: with the centre of mass on the axis and no products
  of inertia, :math:`\omega` drops out). The clamps close at the turn's start angle;
- **mass and centre of mass**: the weight :math:`(m g, c \times m g)` is bilinear in m and c
  (the inertial terms are too, less the small :math:`c \times m (\omega \times \omega \times c)`),
  so over the box :math:`[m_-, m_+] \times \prod_k [c_k - \delta_k, c_k + \delta_k]` it lies in
  the convex hull of the 2 x 8 vertices' wrenches; each vertex is a case (again merged where
  they coincide). The inertia scales with the mass.
- **friction**: in the stick regime the forces do not depend on mu, and the friction cone is
  tightest at the least mu: the lower end of ``mu_range`` is the binding one, and the only one
  used.

With ``[hold] robust = false`` only the nominal part and ``fixture.mu`` are held (the friction
safety is then the only margin; the ranges serve the Monte Carlo).

The regulator error is not a case: the program makes every constraint hold for every
pressure error in the box (:mod:`.program`).

Each case is solved and linearised by the nonlinear forward twin at its own load
(:mod:`.sticking`, :mod:`.model`); cases with the same gravity at the touch share one touch
state.
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass

import numpy as np

from ..motion.wrench import inertia_tensor, roll_wrench

MERGE_RTOL = 1e-12
"""Vertices whose wrenches differ by less than this (relative to the load) are one case."""


@dataclass(frozen=True)
class CaseSet:
    """C cases.

    Attributes:
        names: Case names, (C,).
        kinds: "static" or "roll" per case, (C,).
        wrench_N: w of each case, (C, 6) [N, N m].
        gravity_mps2: Gravity on the arms, object frame, (C, 3) [m/s^2].
        touch_gravity_mps2: Gravity on the arms when the clamps closed, (C, 3) [m/s^2].
        angle_deg: The roll angle of each case, (C,) [deg] (nan: the static load).
        mu: The friction coefficient the cones are checked at (the range's low end).
        peak_rate_radps, peak_accel_radps2: The profile's peak rate and acceleration (0: none).
    """

    names: tuple[str, ...]
    kinds: tuple[str, ...]
    wrench_N: np.ndarray
    gravity_mps2: np.ndarray
    touch_gravity_mps2: np.ndarray
    angle_deg: np.ndarray
    mu: float
    peak_rate_radps: float = 0.0
    peak_accel_radps2: float = 0.0

    @property
    def count(self) -> int:
        return len(self.names)

    @property
    def roll_angles_deg(self) -> np.ndarray:
        """The roll's sampled angles, each once, in order [deg]."""
        a = self.angle_deg[np.isfinite(self.angle_deg)]
        _, first = np.unique(a, return_index=True)
        return a[np.sort(first)]

    def take(self, index) -> CaseSet:
        """The cases ``index`` (an index array)."""
        index = np.asarray(index, dtype=int)
        return CaseSet(tuple(self.names[i] for i in index), tuple(self.kinds[i] for i in index),
                       self.wrench_N[index], self.gravity_mps2[index],
                       self.touch_gravity_mps2[index], self.angle_deg[index], self.mu,
                       self.peak_rate_radps, self.peak_accel_radps2)


def roll_angles_deg(start_deg: float, turn_deg: float, step_deg: float) -> np.ndarray:
    """Angles every ``step_deg`` from the start over the turn, the end included (a full turn
    or more: each angle once) [deg]."""
    if turn_deg >= 360.0:
        count = int(np.ceil(360.0 / step_deg - 1e-9))
        return start_deg + step_deg * np.arange(count)
    count = int(np.floor(turn_deg / step_deg + 1e-9))
    angles = start_deg + step_deg * np.arange(count + 1)
    if angles[-1] < start_deg + turn_deg - 1e-9:
        angles = np.append(angles, start_deg + turn_deg)
    return angles


def profile_peaks(profile) -> tuple[float, float]:
    """(peak |rate| [rad/s], peak |acceleration| [rad/s^2]) of a motion profile."""
    ends = profile.starts_s[1:] - 1e-12
    times = np.concatenate([profile.starts_s, ends, [profile.duration_s]])
    _, omega, alpha = profile(times)
    return float(np.abs(omega).max()), float(np.abs(alpha).max())


def _part_vertices(spec, nominal_mass) -> list[tuple[float, np.ndarray, str]]:
    """(mass, centre of mass, label) at the box's vertices (the nominal part when there is no
    range, or the design is not robust)."""
    if not spec.robust:
        return [(nominal_mass, spec.com_m, "")]
    lo, hi = spec.mass_range_kg
    masses = sorted({lo, hi})
    offsets = [sorted({-b, b}) for b in spec.com_box_m]
    out = []
    for m in masses:
        for dc in itertools.product(*offsets):
            label = []
            if len(masses) > 1:
                label.append(f"m={m:g} kg")
            if any(b > 0 for b in spec.com_box_m):
                label.append("dc=(" + ",".join(f"{1e3 * x:+g}" for x in dc) + ") mm")
            out.append((m, spec.com_m + np.asarray(dc), " ".join(label)))
    return out


def _merge(wrenches: list[np.ndarray], labels: list[str], scale: float):
    """Drop vertices whose wrench repeats an earlier one's."""
    kept_w, kept_l = [], []
    for w, label in zip(wrenches, labels):
        if all(np.abs(w - k).max() > MERGE_RTOL * scale for k in kept_w):
            kept_w.append(w)
            kept_l.append(label)
    return kept_w, kept_l


def hold_cases(scenario, spec, motion=None, arm_gravity_mps2=None) -> CaseSet:
    """The cases of a scenario's ``[hold]`` (``spec``: :func:`.options.hold_spec`).

    Args:
        scenario: The scenario.
        spec: Its resolved ``[hold]``.
        motion: Overrides of ``[motion]`` (e.g. ``{"rate_deg_per_s": 10}``), for the roll.
        arm_gravity_mps2: The arms' gravity when the scenario has none (the arms' default,
            :attr:`twin.arm.FixtureArms.default_gravity_mps2`), (3,) [m/s^2].
    """
    mu = float(spec.design_mu)
    g0 = scenario.load.gravity_mps2
    load = np.asarray(scenario.load.wrench, dtype=float)
    scale = max(float(np.linalg.norm(scenario.wrench_N[:3])), 1.0)
    names, kinds, wrenches, gravity, touch_gravity, angles = [], [], [], [], [], []
    if g0 is None:  # the load is given as w: no weight, no roll
        arm_g = np.zeros((1, 3)) if arm_gravity_mps2 is None else np.reshape(
            np.asarray(arm_gravity_mps2, dtype=float), (1, 3))
        return CaseSet(("static",), ("static",), scenario.wrench_N[None].copy(), arm_g,
                       arm_g.copy(), np.array([np.nan]), mu)

    from ..motion.options import motion_options
    from ..motion.profile import profile_from_options

    g0 = np.asarray(g0, dtype=float)
    mo = motion_options(scenario, **(motion or {}))
    inertia0 = inertia_tensor(scenario, mo)
    m0 = scenario.part.mass_kg
    vertices = _part_vertices(spec, m0)

    def cases_at(thetas_deg, touch_deg, kind, omega, alpha):
        th = np.radians(np.asarray(thetas_deg, dtype=float))
        g = roll_wrench(m0, spec.com_m, inertia0, g0, th, 0.0 * th, 0.0 * th, load)[1]
        touch_g = roll_wrench(m0, spec.com_m, inertia0, g0, np.radians([touch_deg]), [0.0],
                              [0.0], load)[1][0]
        ws, labels = [], []  # per vertex: (K, 6) over the angles
        for m, c, part_label in vertices:
            inertia = inertia0 * (m / m0)
            for om, al in itertools.product(sorted({0.0, omega}), sorted({-alpha, alpha})):
                ws.append(roll_wrench(m, c, inertia, g0, th, om + 0.0 * th, al + 0.0 * th,
                                      load)[0])
                motion_label = ("" if kind == "static" else
                                f"w={np.degrees(om):g} a={np.degrees(al):+g}")
                labels.append(" ".join(x for x in (motion_label, part_label) if x))
        for k, theta in enumerate(np.asarray(thetas_deg, dtype=float)):
            kept, kept_labels = _merge([w[k] for w in ws], labels, scale)
            head = "static" if kind == "static" else f"roll {theta:g} deg"
            for w, label in zip(kept, kept_labels):
                names.append(head if len(kept) == 1 or not label else f"{head} {label}")
                kinds.append(kind)
                wrenches.append(w)
                gravity.append(g[k])
                touch_gravity.append(touch_g)
                angles.append(np.nan if kind == "static" else float(theta))

    cases_at([0.0], 0.0, "static", 0.0, 0.0)
    omega = alpha = 0.0
    if spec.roll:
        profile = profile_from_options(mo)
        omega, alpha = profile_peaks(profile)
        cases_at(roll_angles_deg(mo.start_deg, mo.turn_deg, spec.options.roll_step_deg),
                 mo.start_deg, "roll", omega, alpha)
    return CaseSet(tuple(names), tuple(kinds), np.array(wrenches), np.array(gravity),
                   np.array(touch_gravity), np.array(angles), mu, omega, alpha)
