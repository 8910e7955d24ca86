r"""What each arm can deliver, as linear constraints on its clamp's contact force.

At a fixed arm pose q the actuator torque is affine in the clamp force f_i (object frame,
what the clamp exerts on the part; :mod:`twin.arm.kinematics`, :mod:`twin.arm.pinpath`):

.. math::

    \tau_1 = g_1(q) + J_{P,1}(q) \cdot f_i, \qquad
    F_\text{cyl} = \tau_1 / r_c = \alpha_i \cdot f_i + \gamma_i,

with :math:`J_{P,1} = u_1 \times (P - o_1)` the swing column of the pad Jacobian,
:math:`g_1` the arm's own weight about the swing axis and :math:`r_c = \lambda L_1` the
cylinder's moment arm. The pressure in the chamber that holds the rod force is

.. math::

    p_i = \max\!\Big(\frac{F_\text{cyl}}{\eta A_\text{clamp}},\
                     \frac{-F_\text{cyl}}{\eta A_\text{return}}\Big),

a maximum of two affine functions: the two rows per clamp below. The arm delivers f_i when
both chambers stay within the supply p_s and the rod force within its rating R:

.. math::

    -F_\text{ret} \le F_\text{cyl} \le F_\text{clamp}, \qquad
    F_\text{clamp} = \min(\eta A_\text{clamp} p_s, R_\text{clamp}),\
    F_\text{ret} = \min(\eta A_\text{return} p_s, R_\text{return}).

The pose depends weakly on f (felt compression, wrist springs, the swing closing on a part
out of tolerance), so the map is exact only at the pose it was taken at: the objectives
(:mod:`twin.objectives`) re-take it at the pose of each new solution until the pressures
it predicts equal the full statics'.

In the solver's units (contact components x_i in the objective unit, ``problem.scale`` N
each: :math:`f_i = s (x_{i0} n_i + x_{i1} t_{1i} + x_{i2} t_{2i})`) every row reads
:math:`c_r \cdot x_{i(r)} \le d_r + e_r t`, normalised so that its right-hand side is about
one: pressure rows by a reference pressure (t is then the peak pressure over that
reference), capacity rows by the capacity itself.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .. import core
from ..core import ffi, lib
from .geometry import ArmArrays

ARM_FIELDS = (
    ("rotation", "rotation", 9), ("pivot", "pivot_m", 3), ("contact_radius", "contact_radius_m", 1),
    ("side", "side", 1), ("lever", "lever_m", 1), ("holder", "holder_m", 1), ("felt", "felt_m", 1),
    ("mass", "masses_kg", 3), ("stiffness", "stiffness", 3), ("preload", "preload", 3),
    ("lower", "lower", 4), ("upper", "upper", 4), ("moment_arm", "moment_arm_m", 1),
    ("efficiency", "efficiency", 1), ("supply", "supply_Pa", 1),
    ("clamp_area", "clamp_area_m2", 1), ("return_area", "return_area_m2", 1),
    ("rated_clamp", "rated_clamp_N", 1), ("rated_return", "rated_return_N", 1),
)
"""The fields of the C arm ``twin_arm`` (twin/native/arm.h) in order: (C name, ArmArrays
field, doubles). The compiled arm statics (arm.c: the closed form of :mod:`twin.arm.kinematics`
and :mod:`twin.arm.equilibrium`, equal to Pinocchio's statics to 1e-11) read one such row per
arm; so do the native FMUs (:mod:`twin.fmu.cfixture`)."""


def arm_buffer(arrays: ArmArrays) -> np.ndarray:
    """The arms as C ``twin_arm`` rows, (N, 41) float64 (:data:`ARM_FIELDS`' order)."""
    n = arrays.count
    return np.ascontiguousarray(np.concatenate(
        [np.asarray(getattr(arrays, field), dtype=float).reshape(n, size)
         for _, field, size in ARM_FIELDS], axis=1))


def arm_structs(arrays: ArmArrays):
    """The arms as the core's ``twin_arm[N]`` (a view of :func:`arm_buffer`'s rows, no copy:
    a row of 41 doubles is the struct), and the buffer it points into (keep it alive)."""
    buffer = arm_buffer(arrays)
    if ffi.sizeof("twin_arm") != buffer.shape[1] * buffer.itemsize:
        raise RuntimeError(f"twin_arm is {ffi.sizeof('twin_arm')} bytes on this build, not "
                           f"{buffer.shape[1]} doubles (ARM_FIELDS and arm.h disagree)")
    return ffi.from_buffer("twin_arm[]", buffer), buffer


@dataclass(frozen=True)
class CylinderMap:
    r"""The affine map from clamp force to rod force at one pose, per clamp (N arms).

    Attributes:
        alpha: Rod force per newton of clamp force, object frame, (N, 3) [N/N].
        gamma_N: Rod force with no clamp force (the arm's own weight), (N,) [N].
        clamp_force_per_Pa: eta A of the clamping chamber, (N,) [N/Pa].
        return_force_per_Pa: eta A of the return chamber, (N,) [N/Pa].
        clamp_capacity_N: Largest clamping rod force F_clamp (supply or rating), (N,) [N].
        return_capacity_N: Largest return rod force F_ret, (N,) [N].
        supply_Pa: Supply pressure of each arm, (N,) [Pa].
        q: The pose the map was taken at, (N, 4).
    """

    alpha: np.ndarray
    gamma_N: np.ndarray
    clamp_force_per_Pa: np.ndarray
    return_force_per_Pa: np.ndarray
    clamp_capacity_N: np.ndarray
    return_capacity_N: np.ndarray
    supply_Pa: np.ndarray
    q: np.ndarray

    @property
    def count(self) -> int:
        return len(self.gamma_N)

    def rod_force_N(self, forces_N: np.ndarray) -> np.ndarray:
        """F_cyl of the map for clamp forces (..., N, 3) [N] -> (..., N) [N]."""
        return np.einsum("nj,...nj->...n", self.alpha, forces_N) + self.gamma_N

    def pressure_Pa(self, forces_N: np.ndarray) -> np.ndarray:
        """Pressure in the chamber that holds the rod force, (..., N) [Pa]."""
        force = self.rod_force_N(forces_N)
        return np.maximum(force / self.clamp_force_per_Pa, -force / self.return_force_per_Pa)

    def capacity_use(self, forces_N: np.ndarray) -> np.ndarray:
        """max(F_cyl / F_clamp, -F_cyl / F_ret), (..., N): at most 1 where the arm delivers."""
        force = self.rod_force_N(forces_N)
        return np.maximum(force / self.clamp_capacity_N, -force / self.return_capacity_N)


def _maps(arrays: ArmArrays, q: np.ndarray, gravity_mps2) -> tuple[np.ndarray, np.ndarray]:
    """alpha (..., N, 3) and gamma (..., N) of the arms at the poses q (..., N, 4) (arm.c)."""
    q = np.ascontiguousarray(q, dtype=float)
    alpha = np.empty(q.shape[:-1] + (3,))
    gamma = np.empty(q.shape[:-1])
    arms, _buffer = arm_structs(arrays)
    n, cases = arrays.count, q.size // (4 * arrays.count)
    pq, g = core.doubles(q, cases * n * 4, "q"), core.doubles(_gravity(gravity_mps2), 3, "gravity")
    pa, pg = core.writable(alpha), core.writable(gamma)
    for k in range(cases * n):
        lib.twin_arm_pressure_map(arms + k % n, pq + 4 * k, g, pa + 3 * k, pg + k)
    return alpha, gamma


def _gravity(gravity_mps2) -> np.ndarray:
    return np.ascontiguousarray(gravity_mps2, dtype=float).reshape(3)


def _cylinder_map(arrays: ArmArrays, q: np.ndarray, alpha, gamma) -> CylinderMap:
    clamp_per_Pa = arrays.efficiency * arrays.clamp_area_m2
    return_per_Pa = arrays.efficiency * arrays.return_area_m2
    return CylinderMap(
        alpha=alpha,
        gamma_N=gamma,
        clamp_force_per_Pa=clamp_per_Pa,
        return_force_per_Pa=return_per_Pa,
        clamp_capacity_N=np.minimum(clamp_per_Pa * arrays.supply_Pa, arrays.rated_clamp_N),
        return_capacity_N=np.minimum(return_per_Pa * arrays.supply_Pa, arrays.rated_return_N),
        supply_Pa=arrays.supply_Pa.copy(),
        q=np.array(q, dtype=float),
    )


def cylinder_map(arrays: ArmArrays, q: np.ndarray, gravity_mps2) -> CylinderMap:
    """The rod-force map of every arm at the poses q.

    alpha = (u_1 x (P - o_1)) / r_c in the object frame and gamma = g_1(q) / r_c (the arm's
    own weight), from the compiled arm statics (``twin_arm_pressure_map``, arm.c: the closed
    form of :func:`twin.arm.kinematics.pad_jacobian` and ``static_torque``).

    Args:
        arrays: The arms' parameters (``FixtureArms.arrays``), N arms.
        q: Poses, (N, 4) [rad, rad, rad, m] (``FixtureStatics.q`` or ``statics_batch``'s).
        gravity_mps2: Gravity the arms feel, object frame, (3,) [m/s^2].
    """
    q = np.asarray(q, dtype=float)
    alpha, gamma = _maps(arrays, q, gravity_mps2)
    return _cylinder_map(arrays, q, alpha, gamma)


@dataclass(frozen=True)
class Rows:
    r"""Linear rows :math:`c_r \cdot x_{i(r)} \le d_r + e_r t` in the solver's units.

    Attributes:
        contact: Contact of each row, (R,) int32.
        c: Coefficients on the contact's components, (R, k + 1) [1 / objective unit].
        d: Right-hand sides, (R,) [-].
        e: Coefficients of t, (R,) [-] (0: t does not enter the row).
        reference: What one unit of the row is: a pressure [Pa] (pressure rows, t is the
            peak pressure over it) or None (capacity rows, normalised per row).
    """

    contact: np.ndarray
    c: np.ndarray
    d: np.ndarray
    e: np.ndarray
    reference: float | None = None

    @property
    def count(self) -> int:
        return len(self.d)

    def values(self, x: np.ndarray) -> np.ndarray:
        """c_r . x_i(r) for contact components x (N, k + 1), (R,)."""
        return np.einsum("rj,rj->r", self.c, np.asarray(x)[self.contact])

    def slack(self, x: np.ndarray, t: float = 0.0) -> np.ndarray:
        """d_r + e_r t - c_r . x_i(r), (R,): positive strictly inside."""
        return self.d + self.e * t - self.values(x)


def contact_coefficients(problem, alpha: np.ndarray) -> np.ndarray:
    """k_i with alpha . f_i = k_i . x_i: (N, k + 1) [N of rod force per objective unit]."""
    frames = problem.frames
    out = np.zeros((problem.count, problem.size))
    out[:, 0] = np.einsum("nj,nj->n", alpha, frames.normals)
    if problem.size > 1:
        out[:, 1] = np.einsum("nj,nj->n", alpha, frames.tangents_1)
        out[:, 2] = np.einsum("nj,nj->n", alpha, frames.tangents_2)
    return out * problem.scale  # a soft contact's torsion (column 3) loads no arm


def _two_rows(problem, cmap: CylinderMap, upper, lower, d_upper, d_lower, e, reference):
    coeff = contact_coefficients(problem, cmap.alpha)
    n = problem.count
    return Rows(
        contact=np.repeat(np.arange(n, dtype=np.int32), 2),
        c=np.stack([coeff / upper[:, None], -coeff / lower[:, None]], axis=1).reshape(2 * n, -1),
        d=np.stack([d_upper, d_lower], axis=1).ravel(),
        e=np.full(2 * n, float(e)),
        reference=reference,
    )


def pressure_rows(problem, cmap: CylinderMap, reference_Pa: float | None = None) -> Rows:
    r"""Rows :math:`p_i / p_\text{ref} \le t`: both chambers of every clamp, (2N rows).

    Row 2i is the clamping chamber, :math:`(\alpha_i \cdot f_i + \gamma_i) / (\eta A_c
    p_\text{ref}) \le t`, row 2i + 1 the return chamber. The minimum t over the forces
    that hold a load is the least common supply pressure, over ``reference_Pa``
    (default: the largest supply of the arms).
    """
    reference = float(cmap.supply_Pa.max() if reference_Pa is None else reference_Pa)
    upper = cmap.clamp_force_per_Pa * reference
    lower = cmap.return_force_per_Pa * reference
    return _two_rows(problem, cmap, upper, lower, -cmap.gamma_N / upper, cmap.gamma_N / lower,
                     1.0, reference)


def capacity_rows(problem, cmap: CylinderMap, scale: float = 1.0) -> Rows:
    r"""Rows :math:`F_\text{cyl} \le F_\text{clamp}` and :math:`-F_\text{cyl} \le F_\text{ret}`
    (2N rows, each over its capacity), with t in place of 1 when ``scale`` is None.

    With ``scale`` a number the rows are :math:`F / F_\text{cap} \le` ``scale`` (e = 0); with
    None they are :math:`F / F_\text{cap} \le t` (e = 1): the least t is the largest share of
    its capacity some clamp must use.
    """
    upper, lower = cmap.clamp_capacity_N, cmap.return_capacity_N
    d_scale = 0.0 if scale is None else float(scale)
    return _two_rows(problem, cmap, upper, lower, d_scale - cmap.gamma_N / upper,
                     d_scale + cmap.gamma_N / lower, 1.0 if scale is None else 0.0, None)


def capacity_slabs(problem, cmap: CylinderMap) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    r"""Each contact's capacity as a slab :math:`lo_i \le a_i \cdot x_i \le hi_i`.

    The slab is the form twin/native/margin.h takes.
    :math:`a_i \cdot x_i = \alpha_i \cdot f_i / F_\text{clamp}`, so
    :math:`hi_i = 1 - \gamma_i / F_\text{clamp}` and
    :math:`lo_i = -(F_\text{ret} + \gamma_i) / F_\text{clamp}`: the two capacity rows of
    :func:`capacity_rows` as one slab.

    Returns:
        a (N, k + 1) [1 / objective unit], lo (N,), hi (N,).
    """
    cap = cmap.clamp_capacity_N
    a = contact_coefficients(problem, cmap.alpha) / cap[:, None]
    return a, -(cmap.return_capacity_N + cmap.gamma_N) / cap, 1.0 - cmap.gamma_N / cap


def equilibrium_pose(arrays: ArmArrays, forces_N, gravity_mps2, q0=None):
    """The arms' equilibrium poses for clamp forces, one or B cases at once (the compiled
    closed-form statics, ``twin_arm_solve`` in arm.c: Newton's method on the residual of
    :mod:`twin.arm.kinematics`, warm started from q0).

    Args:
        arrays: The arms (N).
        forces_N: Clamp forces, object frame, (N, 3) or (B, N, 3) [N].
        gravity_mps2: (3,) [m/s^2], the same for every case.
        q0: Start, the shape of the poses (default the nominal pose 0).

    Returns:
        (q (..., N, 4), converged (..., N) bool).
    """
    forces = np.ascontiguousarray(forces_N, dtype=float)
    shape = forces.shape[:-1]
    q = (np.zeros(shape + (4,)) if q0 is None
         else np.array(np.broadcast_to(q0, shape + (4,)), dtype=float, order="C"))
    found = np.empty(shape, dtype=bool)
    arms, _buffer = arm_structs(arrays)
    n, warm = arrays.count, q0 is not None
    cases = forces.size // (3 * n)
    pf, g = core.doubles(forces, cases * n * 3, "forces"), core.doubles(_gravity(gravity_mps2), 3,
                                                                         "gravity")
    pq, flat = core.writable(q, cases * n * 4, "q"), found.reshape(-1)
    statics = ffi.new("twin_arm_statics *")
    for k in range(cases * n):
        arm, qk = arms + k % n, pq + 4 * k
        lib.twin_arm_solve(arm, pf + 3 * k, g, qk if warm else ffi.NULL, statics)
        if warm and not statics.converged:  # a warm start that fails: from the nominal pose
            lib.twin_arm_solve(arm, pf + 3 * k, g, ffi.NULL, statics)
        ffi.memmove(qk, statics.q, ffi.sizeof(statics.q))
        flat[k] = statics.converged
    return q, found


def cylinder_maps(arrays: ArmArrays, q: np.ndarray, gravity_mps2) -> list[CylinderMap]:
    """:func:`cylinder_map` for B cases at once: q (B, N, 4) -> B maps."""
    q = np.asarray(q, dtype=float)
    alpha, gamma = _maps(arrays, q, gravity_mps2)
    return [_cylinder_map(arrays, q[b], alpha[b], gamma[b]) for b in range(q.shape[0])]
