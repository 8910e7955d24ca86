r"""The forward statics as equations: arms, contacts, the part (friction law: :mod:`.coulomb`).

Unknowns: per clamp i the arm pose :math:`q_i` (4), the force on the part :math:`f_i` (3,
object frame) and the slip :math:`\sigma_i` (2, the part's tangential displacement relative to
the pad since they touched, contact axes t1, t2); for the part its small rigid displacement
:math:`d = (u, \theta)` (6: translation [m], rotation [rad], object frame). The part's material
point at contact i moves by :math:`B_i d = u + \theta \times r_i`, and
:math:`\sum_i B_i^T f_i` is the wrench of the forces (G f).

Equations, scaled to newtons (7 per clamp, 6 for the part):

==== ======================================================================================
0    closure: the pad on the part's nominal surface, :math:`k (\lVert P_{yz}\rVert - \rho_i)`
1-3  spring balances of adapt, tilt, felt: :math:`(K_j (q_j - q_{0j}) + \tau_j) / \ell_j`
4    force source: :math:`(\tau_1(q, f) - \tau_\text{act}) / L_1` (the set pressure); for a
     swing at its **end stop** instead the stop's kinematics,
     :math:`k\, (z^T v)\, (q_\text{stop} - q_1 - \beta)` (below)
5-6  compatibility: :math:`k\,[\Pi_v (P - P^0 - B d) - c_w T^T f + \sigma]`, the pad follows
     the part's wall point tangentially (the wall yields by :math:`c_w t`), less the slip;
     :math:`\Pi_v = T^T (I - v z^T / z^T v)` projects along the swing path v (the swing takes
     up the part's normal motion)
part :math:`\sum_i B_i^T f_i - w` (moments over the reference length)
==== ======================================================================================

:math:`P^0` is where the pad touched the part (clamps closed at the set pressures on the
supported part, no tangential force), k a tangential stiffness scale
:math:`(K_a + K_t) / 2 \ell^2` [N/m]. Linearised at an iterate (exact derivatives by complex
step, except the swing path v, frozen: its change is second order in the displacement), the
7 x 7 block of each arm gives its force as an affine function of what the part does to the
pad, :math:`\Delta e_i = B_i \Delta d - T_i \Delta\sigma_i`:

.. math:: f_i + \Delta f_i = f_i + \Delta f_{0i} + N_i \Delta e_i,

:math:`-N_i` being the small-displacement stiffness :math:`K_0` of :mod:`twin.arm.compliance`.

**Arm travel.** The pose q keeps the pad on the part's nominal surface; the part's normal
motion at the pad is taken up along the swing path, by the swing rotation

.. math:: \beta_i = z_i^T (B_i d - (P_i - P^0_i)) / z_i^T v_i,

so the arm's actual pose is :math:`q_i + \beta_i\, \delta q_i` (:math:`\delta q_i` the joints'
motion along the path, swing component 1). A swing whose actual angle reaches a bound of
``swing_limits_rad`` stops there: it is no longer a force source. Row 4 then holds the
actual swing at the stop (the pad can no longer follow the part's normal motion, so the felt
takes it), and the stop takes the torque :math:`\tau_\text{act} - \tau_1(q, f)` (>= 0 at the
closing stop, <= 0 at the opening one). A pad at a closing stop whose part moves further
away can only pull; it **lifts off** instead: rows 4 to 6 then say f = 0 (the pad has lost
contact; it touches again once the free swing could follow the part within its travel).
The other joints' travel (adapt, tilt, felt) is checked on the actual pose (:func:`travel`);
their stops are not modelled.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace
from typing import Any

import numpy as np
import numpy.typing as npt

from ..arm.compliance import arm_tangent, balance_jacobian, closure_gradient, swing_path
from ..arm.geometry import ArmArrays

Array = npt.NDArray[np.floating[Any]]
"""Float arrays (float64 throughout; numpy's stubs type some results as any floating)."""
IntArray = npt.NDArray[np.int8]
BoolArray = npt.NDArray[np.bool_]
LIFTED = 2
"""``ForwardState.stop`` of a swing at its closing stop whose pad has lost contact."""
OFF = 3
"""``ForwardState.stop`` of a free swing whose pad has lost contact: it would have to pull (the
arm's weight beats the cylinder), so it presses no more."""


@dataclass(frozen=True)
class ForwardFixture:
    """Everything fixed during one forward solve (M clamps).

    Attributes:
        rows: Arm parameters.
        gravity_mps2: Gravity on the arms, (M, 3) [m/s^2].
        torque_Nm: tau_act of each swing at its set pressure, (M,) [N m].
        points_m, normals, tangents: r_i (M, 3) [m], z_i (M, 3), T_i = [t1 t2] (M, 3, 2).
        mu: Friction coefficient.
        wrench_N: w, the wrench the clamps must exert, (6,) [N, N m].
        length_m: Reference length of moments [m].
        touch_m: Pad point P^0 at touch, (M, 3) [m] (set by :func:`twin.forward.newton.touch`).
        part_compliance_m_per_N: Local tangential compliance of the part's wall under each pad
            (M,) [m/N]; 0: rigid. The pad sticks to the wall point, which yields by t c.

    Derived (set in ``__post_init__``): ``stiffness_scale`` k (M,) [N/m], the wrist springs over
    the squared holder length; ``lengths`` l_j of the spring rows (M, 3) [m, m, 1];
    ``B`` = [I, -[r_i]x] (M, 3, 6); ``B_scaled_T``, d(part residual)/d f_i (M, 6, 3), moments
    over ``length_m``.
    """

    rows: ArmArrays
    gravity_mps2: Array
    torque_Nm: Array
    points_m: Array
    normals: Array
    tangents: Array
    mu: float
    wrench_N: Array
    length_m: float
    touch_m: Array | None = None
    part_compliance_m_per_N: Array | float = 0.0
    stiffness_scale: Array = field(init=False, repr=False)
    lengths: Array = field(init=False, repr=False)
    B: Array = field(init=False, repr=False)
    B_scaled_T: Array = field(init=False, repr=False)

    def __post_init__(self) -> None:
        rows, r = self.rows, self.points_m
        arm = rows.holder_m + rows.felt_m
        cross = np.zeros((len(r), 3, 3))
        cross[:, 0, 1], cross[:, 0, 2], cross[:, 1, 2] = -r[:, 2], r[:, 1], -r[:, 0]
        cross -= np.swapaxes(cross, 1, 2)
        B = np.concatenate([np.broadcast_to(np.eye(3), cross.shape), -cross], axis=2)
        B_t = np.swapaxes(B, 1, 2).copy()
        B_t[:, 3:] /= self.length_m
        derived = {
            "stiffness_scale": 0.5 * (rows.stiffness[:, 0] + rows.stiffness[:, 1]) / arm**2,
            "lengths": np.stack([arm, arm, np.ones(len(r))], axis=1),
            "B": B,
            "B_scaled_T": B_t,
        }
        for key, value in derived.items():
            object.__setattr__(self, key, value)

    @property
    def count(self) -> int:
        return len(self.torque_Nm)

    @property
    def touch(self) -> Array:
        """P^0, (M, 3) [m]; ValueError before the touch state is known."""
        if self.touch_m is None:
            raise ValueError("the fixture has no touch point yet (twin.forward.newton.touch)")
        return self.touch_m

    def with_touch(self, touch_m: Array) -> ForwardFixture:
        return replace(self, touch_m=np.asarray(touch_m, dtype=float))


@dataclass
class ForwardState:
    """Iterate: q (M, 4), f (M, 3) [N], sigma (M, 2) [m], d (6,) [m, rad]; ``stop`` (M,): each
    swing free (0), at its closing stop (+1, the upper bound of ``swing_limits_rad``), at its
    opening stop (-1), at its closing stop with the pad lifted off the part (``LIFTED``), or
    free with its pad off the part (``OFF``); None: all free."""

    q: Array
    f: Array
    sigma: Array
    d: Array
    stop: IntArray | None = None

    def stops(self) -> IntArray:
        """``stop`` as an array (M,), zeros when None."""
        return np.zeros(len(self.q), np.int8) if self.stop is None else self.stop


def wrench_scaled(fx: ForwardFixture) -> Array:
    """w with its moments over the reference length, (6,) [N]."""
    w = np.array(fx.wrench_N, dtype=float)
    w[3:] /= fx.length_m
    return w


def equilibrium(fx: ForwardFixture, f: Array) -> Array:
    """sum B_i^T f_i - w, moments over the reference length, (6,) [N]."""
    out: Array = np.einsum("mjk,mk->j", fx.B_scaled_T, f) - wrench_scaled(fx)
    return out


@dataclass(frozen=True)
class ArmLaw:
    """The arms linearised at an iterate (M clamps).

    Attributes:
        residual: Arm rows 0 to 6, (M, 7) [N].
        part: Part residual, (6,) [N].
        force_step: Delta f_0, the force change that zeroes the residual at Delta e = 0, (M, 3) [N].
        pose_step: Delta q_0, (M, 4).
        force_gain: N = d f / d e, (M, 3, 3) [N/m].
        pose_gain: d q / d e, (M, 4, 3).
        swing_path: v, (M, 3) [m/rad].
        extra: J^-1 of the extra right-hand sides given to :func:`linearise`, (M, 7, k), or
            None (rows: dq (4), df (3)).
        pose: The arms' actual pose q + beta dq, (M, 4) [rad, rad, rad, m] (see the module).
        swing_torque_Nm: tau_1(q, f), (M,) [N m].
    """

    residual: Array
    part: Array
    force_step: Array
    pose_step: Array
    force_gain: Array
    pose_gain: Array
    swing_path: Array
    extra: Array | None
    pose: Array
    swing_torque_Nm: Array

    @property
    def error_N(self) -> float:
        """Largest scaled residual [N]."""
        return max(float(np.abs(self.residual).max()), float(np.abs(self.part).max()))


def linearise(fx: ForwardFixture, s: ForwardState, extra: Array | None = None) -> ArmLaw:
    """Residuals at the iterate and the arms' affine law (one complex-step evaluation).

    ``extra`` (M, 7, k): more right-hand sides to solve with the arm block (sensitivities).
    Swings at a stop (``s.stop``) take the stop's row 4 (module doc).
    """
    rows, m = fx.rows, fx.count
    t = arm_tangent(rows, s.q, s.f, fx.gravity_mps2)
    k, lengths, L1 = fx.stiffness_scale, fx.lengths, rows.lever_m
    path_q, v = swing_path(rows, t)
    z, T = fx.normals, fx.tangents
    zv = np.einsum("mk,mk->m", z, v)
    oblique = np.eye(3) - v[:, :, None] * z[:, None, :] / zv[:, None, None]
    project = np.einsum("mka,mkj->maj", T, oblique)  # Pi_v, (M, 2, 3)
    springs = rows.stiffness * s.q[:, 1:] - rows.preload + t.tau[:, 1:]
    part_moves = np.einsum("mkj,j->mk", fx.B, s.d)
    moved = t.pad - fx.touch - part_moves
    beta = -np.einsum("mk,mk->m", z, moved) / zv
    stop = s.stops()
    any_stop = bool(stop.any())

    res = np.empty((m, 7))
    res[:, 0] = k * (np.linalg.norm(t.pad[:, 1:], axis=1) - rows.contact_radius_m)
    res[:, 1:4] = springs / lengths
    res[:, 4] = (t.tau[:, 0] - fx.torque_Nm) / L1
    wall = fx.part_compliance_m_per_N * np.ones(m)
    tangential = np.einsum("mka,mk->ma", T, s.f)
    res[:, 5:7] = k[:, None] * (np.einsum("maj,mj->ma", project, moved)
                                - wall[:, None] * tangential + s.sigma)

    jac = np.zeros((m, 7, 7))
    balance = balance_jacobian(rows, t)
    jt = np.swapaxes(t.jac, 1, 2)  # d tau / d f, (M, 4, 3)
    jac[:, 0, :4] = k[:, None] * closure_gradient(rows, t)
    jac[:, 1:4, :4] = balance[:, 1:] / lengths[:, :, None]
    jac[:, 1:4, 4:7] = jt[:, 1:] / lengths[:, :, None]
    jac[:, 4, :4] = balance[:, 0] / L1[:, None]
    jac[:, 4, 4:7] = jt[:, 0] / L1[:, None]
    jac[:, 5:7, :4] = k[:, None, None] * (project @ t.jac)
    jac[:, 5:7, 4:7] = -(k * wall)[:, None, None] * np.swapaxes(T, 1, 2)
    # J [dq; df] = -r + k [0; Pi_v de]  (compatibility rows: k Pi_v (J dq - B dd) + k dsigma);
    # a stopped swing's row 4 gains k z^T de
    more = 0 if extra is None else extra.shape[2]
    rhs = np.zeros((m, 7, 4 + more))
    rhs[:, 5:7, 1:4] = k[:, None, None] * project
    if extra is not None:
        rhs[:, :, 4:] = extra
    if any_stop:
        at = np.flatnonzero((stop == 1) | (stop == -1))
        if len(at):  # the stop's row: k (z^T (P - P0 - B d) + z^T v (q_stop - q1))
            limit = np.where(stop[at] > 0, rows.upper[at, 0], rows.lower[at, 0])
            res[at, 4] = k[at] * zv[at] * (limit - s.q[at, 0] - beta[at])
            stop_row = np.einsum("mk,mkj->mj", z[at], t.jac[at])
            stop_row[:, 0] -= zv[at]
            jac[at, 4, :4] = k[at, None] * stop_row
            jac[at, 4, 4:7] = 0.0
            rhs[at, 4, 1:4] = k[at, None] * z[at]
            rhs[at, 4, 4:] = 0.0
        at = np.flatnonzero((stop == LIFTED) | (stop == OFF))
        if len(at):  # the pad has lost contact: f = 0
            res[at, 4:7] = s.f[at]
            jac[at, 4:7, :] = 0.0
            jac[at, 4:7, 4:7] = np.eye(3)
            rhs[at, 4:7, 1:] = 0.0
    rhs[:, :, 0] = -res
    sol = np.asarray(np.linalg.solve(jac, rhs), dtype=np.float64)
    pose = s.q + beta[:, None] * path_q
    return ArmLaw(res, equilibrium(fx, s.f), sol[:, 4:7, 0], sol[:, :4, 0], sol[:, 4:7, 1:4],
                  sol[:, :4, 1:4], v, sol[:, :, 4:] if more else None, pose, t.tau[:, 0].copy())


@dataclass(frozen=True)
class Travel:
    """Where every joint is against its travel, at a forward state (M clamps).

    Attributes:
        pose: The actual pose (M, 4) [rad, rad, rad, m] (joints: swing, adapt, tilt, felt).
        beyond: A joint past its bound, (M, 4) bool (a stopped swing is at its bound, not past).
        stop: The swings' stop state (M,) (0 free, +1 closing stop, -1 opening stop,
            ``LIFTED``: at the closing stop, the pad off the part; ``OFF``: free, the pad off).
        stop_torque_Nm: Torque the swing's stop takes, tau_act - tau_1 (M,) [N m] (0 if free).
    """

    pose: Array
    beyond: BoolArray
    stop: IntArray
    stop_torque_Nm: Array


def travel(fx: ForwardFixture, s: ForwardState, law: ArmLaw, slack: float = 1e-9) -> Travel:
    """The joints' actual positions against their travel at the state ``s`` (linearised as
    ``law``); ``slack`` [rad, m] tolerates rounding at a bound."""
    rows, stop = fx.rows, s.stops()
    pose = law.pose
    beyond = (pose < rows.lower - slack) | (pose > rows.upper + slack)
    beyond[:, 0] &= stop == 0
    beyond[stop == OFF] = False  # the pad is off the part: its pose is not the arm's
    reaction = np.where((stop != 0) & (stop != OFF), fx.torque_Nm - law.swing_torque_Nm, 0.0)
    return Travel(pose, beyond, stop.copy(), reaction)
