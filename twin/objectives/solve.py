r"""The hardware-aware objectives: force targets the arms can deliver.

With the rod-force map of each arm at its pose (:mod:`twin.arm.capacity`), the pressure of
clamp i is :math:`p_i = \max(F_i / (\eta A_c), -F_i / (\eta A_r))`, F_i affine in the clamp
force, and the arm delivers f_i when :math:`-F_\text{ret} \le F_i \le F_\text{clamp}` (supply
and rod-force rating). Both objectives keep G f = w and every contact strictly inside its
friction cone, and both are solved in one call of the compiled core (``twin_solve_objective``,
twin/native/objectives.c: its barrier drivers and active-set finish, the arm statics of arm.c),
with the map re-taken at the pose of each answer until it no longer moves (the pose rounds of
:mod:`.pose`, in C):

``min-pressure``
    :math:`t^* = \min_f \max_i p_i / p_\text{ref}` (to :data:`T_STAR_RTOL`), then Eq. 14
    among the forces with :math:`p_i \le t^* (1 + \epsilon_t) p_\text{ref}`
    (:data:`PEAK_RTOL`, 0.1 %: with no headroom the clamps the least peak does not need go to
    zero force, where Eq. 14 is infinite). :math:`t^* p_\text{ref}` is the least common
    supply pressure that holds the load with these arms (:func:`least_supply_pressure`);
    p_ref is the largest supply of the arms.
``paper-limited``
    :math:`\min_f \phi(f)` (Eq. 14) subject to the capacity of every arm. Started from the
    ``min-pressure`` forces when they are within capacity; when no force is (the least
    supply pressure is above the supply, or a rod-force rating binds), it raises
    :class:`~twin.errors.CapacityExceeded` with the least supply pressure and, per clamp, the
    arm limits' remedies at the ``min-pressure`` forces.

Units: the core works in the objective's force unit (x, w), the rows are normalised (pressure
rows by p_ref, capacity rows by each capacity), pressures are reported in Pa.
"""

from __future__ import annotations

import time
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np

from .. import core
from ..arm.capacity import Rows as CapacityRows
from ..arm.capacity import arm_structs, cylinder_map
from ..core import ffi, lib
from ..errors import CapacityExceeded, InfeasibleLoad, ScenarioError, SolverError
from ..initial import Start, initial_force
from ..objective import is_interior, phi
from ..problem import ForceProblem
from ..scenario import OBJECTIVE_KINDS
from ..solvers import native
from ..solvers.result import ForceResult, History
from .pose import PRESSURE_RTOL, Settled
from .report import (
    BAR,
    CapacityReport,
    CapacityShortfall,
    rating_pressure_Pa,
    shortfall_message,
)

if TYPE_CHECKING:
    from ..arm import FixtureArms
    from ..pipeline import Outcome

KINDS = ("paper-limited", "min-pressure")
"""The objectives solved here (``paper``, Eq. 14 alone, is :func:`twin.solve`'s)."""

KIND_CODES = {kind: code for code, kind in enumerate(OBJECTIVE_KINDS)}
"""The objectives' codes in the C core and the FMU's ``objective_kind`` parameter: 0 paper,
1 paper-limited, 2 min-pressure (``twin_objective_kind``, twin/native/objectives.h)."""

PEAK_RTOL = 1e-3
"""eps_t: the Eq. 14 tie-breaker of ``min-pressure`` works among the forces whose peak
pressure is within 1 + eps_t of the least (t* itself is found to :data:`T_STAR_RTOL`)."""

T_STAR_RTOL = 1e-9
"""Relative accuracy of t*, the least peak (the core's barrier path on t)."""

CAPACITY_RESERVE = 2 * PRESSURE_RTOL
"""Share of each capacity ``paper-limited`` keeps in reserve: twice the pose iteration's
tolerance, so that the full statics of its forces find every arm within its capacity."""

STATUS = {0: "ok", 1: "not-settled", 2: "failed", 3: "over-capacity", 4: "invalid"}
"""``twin_objective_status`` (twin/native/objectives.h) by name."""

def _rows(rows: CapacityRows) -> native.Rows:
    return native.Rows(rows.contact, rows.c, rows.d, rows.e)


def hardware(problem: ForceProblem, arms: FixtureArms, gravity: Any) -> tuple[Any, list[Any]]:
    """The core's ``twin_hardware`` (contact frames, the arms as ``twin_arm`` structs, the
    gravity they feel) and the arrays it points into (keep them alive while it is used)."""
    f, count = problem.frames, problem.count
    normals = np.ascontiguousarray(f.normals, dtype=float)
    if problem.size > 1:
        tangents = np.ascontiguousarray(np.concatenate([f.tangents_1, f.tangents_2], axis=1))
    else:
        tangents = np.zeros((count, 6))
    structs, buffer = arm_structs(arms.arrays)
    views = [core.doubles(normals, 3 * count, "normals"),
             core.doubles(tangents, 6 * count, "tangents")]
    hw = ffi.new("twin_hardware *", {
        "count": count, "size": problem.size, "normals": views[0], "tangents": views[1],
        "scale": float(problem.scale), "arms": structs,
        "gravity": [float(g) for g in np.asarray(gravity, dtype=float).reshape(3)]})
    return hw, [normals, tangents, structs, buffer, views]


@dataclass(frozen=True)
class TieBroken:
    """``min-pressure`` on fixed rows: t* and the Eq. 14 optimum within its headroom.

    Attributes:
        t_star: The least peak t* (rows' units: over p_ref).
        peak: The core's min_peak answer (the t-path's point, ``native.BarrierSolution``).
        tie: The core's limited answer at t = t* (1 + eps_t), whose forces are the result.
    """

    t_star: float
    peak: native.BarrierSolution
    tie: native.BarrierSolution

    @property
    def x(self) -> np.ndarray:
        return self.tie.x

    @property
    def t(self) -> float:
        return self.tie.t

    @property
    def converged(self) -> bool:
        return self.peak.converged and self.tie.converged

    @property
    def iterations(self) -> int:
        return self.peak.iterations + self.tie.iterations


def min_pressure_step(problem: ForceProblem, rows: CapacityRows, x0: Any) -> TieBroken:
    """t* of fixed rows (the core's min_peak without its own tie-breaker), then Eq. 14 within
    t* (1 + eps_t) (limited, from the t-path's point): one pose round of ``min-pressure``."""
    core_rows = _rows(rows)
    peak = native.min_peak(problem, core_rows, x0, t_rtol=T_STAR_RTOL, tie_break=False)
    t_star = peak.t / (1.0 + 0.5 * T_STAR_RTOL)
    tie = native.limited(problem, core_rows, peak.x, t=t_star * (1.0 + PEAK_RTOL))
    return TieBroken(t_star, peak, tie)


@dataclass(frozen=True)
class ChainAnswer:
    """One settled answer of the core's objective chain (``twin_settled``).

    Attributes:
        x: Forces, (N, k + 1) [objective unit].
        t: min-pressure: the tie-breaker's t = t* (1 + eps_t); else None.
        t_star: min-pressure: the least peak t* over p_ref; else None.
        phi: phi of Eq. 14 at x [objective unit].
        status: The last driver's status (``"converged"``, ...).
        iterations: Newton iterations over every driver and pose round.
        kkt: The last driver's relative KKT residual.
        nu: Its multipliers of G x = w, (6,).
        rating_limited: paper-limited over capacity where a rod-force rating binds.
    """

    x: np.ndarray
    t: float | None
    t_star: float | None
    phi: float
    status: str
    iterations: int
    kkt: float
    nu: np.ndarray
    rating_limited: bool = False

    @property
    def converged(self) -> bool:
        return self.status == "converged"


class _Answer:
    """A ``twin_settled`` and the arrays it writes: x (N, k + 1), q_map and q (N, 4)."""

    def __init__(self, problem: ForceProblem) -> None:
        self.x = np.empty((problem.count, problem.size))
        self.q_map, self.q = np.empty((problem.count, 4)), np.empty((problem.count, 4))
        self._views = [core.writable(a) for a in (self.x, self.q_map, self.q)]
        self.struct = ffi.new("twin_settled *", dict(zip(("x", "q_map", "q"), self._views)))

    def settled(self, arms: FixtureArms, gravity: Any, with_t: bool) -> Settled[ChainAnswer]:
        """The settled answer, its fields read by name."""
        s = self.struct
        answer = ChainAnswer(
            x=self.x, t=float(s.t) if with_t else None, t_star=float(s.t_star) if with_t else None,
            phi=float(s.phi), status=core.STATUS.get(s.core_status, "stalled"),
            iterations=int(s.iterations), kkt=float(s.kkt), nu=core.array(s.nu),
            rating_limited=bool(s.rating_limited))
        return Settled(answer, cylinder_map(arms.arrays, self.q_map, gravity), self.q,
                       float(s.error_Pa), int(s.rounds), bool(s.settled))


def _chain(problem: ForceProblem, arms: FixtureArms, gravity: Any, kind: str, x0: np.ndarray,
           q_start: Any = None
           ) -> tuple[str, Settled[ChainAnswer], Settled[ChainAnswer] | None]:
    """The core's chain (twin_solve_objective): (status name, least Settled, answer Settled)."""
    least = _Answer(problem)
    answer = _Answer(problem) if kind == "paper-limited" else None
    hw, keep = hardware(problem, arms, gravity)
    m = problem.count * problem.size
    x0 = np.ascontiguousarray(x0, dtype=float)
    start = (ffi.NULL if q_start is None else
             core.doubles(np.ascontiguousarray(q_start, dtype=float), 4 * problem.count,
                          "q_start"))
    options = ffi.new("twin_barrier_options *")
    lib.twin_default_barrier_options(options)
    status = lib.twin_solve_objective(
        core.fixture(problem), hw, core.doubles(np.ascontiguousarray(problem.wrench), 6, "w"),
        KIND_CODES[kind], core.doubles(x0, m, "x0"), start, options, least.struct,
        ffi.NULL if answer is None else answer.struct,
        core.objective_work(problem.count, problem.size))
    del keep
    if status == lib.TWIN_OBJECTIVE_INVALID:
        raise SolverError(f"{kind}: the core refused the problem (a start outside a cone?)")
    return (STATUS[status], least.settled(arms, gravity, True),
            None if answer is None else answer.settled(arms, gravity, False))


@dataclass(frozen=True)
class LeastPressure:
    """The ``min-pressure`` solution, settled at its own arm poses.

    Attributes:
        settled: The settled answer (``settled.answer`` a :class:`ChainAnswer`).
        reference_Pa: p_ref, the pressure one unit of t stands for [Pa].
        min_supply_pressure_Pa: t* p_ref, the least supply pressure that holds the load [Pa].
    """

    settled: Settled[ChainAnswer]
    reference_Pa: float
    min_supply_pressure_Pa: float

    @property
    def x(self) -> np.ndarray:
        return self.settled.answer.x


def _gravity(arms: FixtureArms, gravity_mps2: Any) -> np.ndarray:
    return np.asarray(arms.default_gravity_mps2 if gravity_mps2 is None else gravity_mps2,
                      dtype=float)


def _start(problem: ForceProblem, init: Any) -> tuple[np.ndarray, str]:
    """A start strictly inside every cone: an initial-value algorithm's, or a warm start.

    A ForceResult (another load's answer, e.g. the last time step's) warm-starts Newton on
    Eq. 14 for this load, and the chain starts from that Eq. 14 answer, as the native FMU does:
    inside every cone with every clamp loaded (a min-pressure answer itself has clamps next to
    their cone's apex, where a barrier path crawls).
    """
    if isinstance(init, ForceResult):
        if init.x.shape == (problem.count, problem.size) and is_interior(init.x, problem.mu):
            from ..solvers import solve

            try:
                eq14 = solve(problem, init=init)
            except (SolverError, InfeasibleLoad):
                return np.array(init.x, dtype=float), "warm"
            if eq14.converged and is_interior(eq14.x, problem.mu):
                return np.array(eq14.x, dtype=float), "warm"
            return np.array(init.x, dtype=float), "warm"
        init = None
    if isinstance(init, Start):
        return np.asarray(init.x, dtype=float), init.method
    if init is not None and not isinstance(init, str):
        raise SolverError(f"init must be a name, a Start or a ForceResult, not "
                          f"{type(init).__name__}")
    start = initial_force(problem, init)
    return np.asarray(start.x, dtype=float), start.method


def _least(settled: Settled[ChainAnswer], arms: FixtureArms) -> LeastPressure:
    reference = float(arms.arrays.supply_Pa.max())
    t_star = settled.answer.t_star
    assert t_star is not None  # the least-pressure answer always carries t*
    return LeastPressure(settled, reference, t_star * reference)


def least_supply_pressure(problem: ForceProblem, arms: FixtureArms, gravity_mps2: Any = None,
                          x0: Any = None) -> LeastPressure:
    """The ``min-pressure`` solution and the least supply pressure that holds the load.

    Args:
        problem: The fixture and load.
        arms: Its :class:`~twin.arm.FixtureArms`.
        gravity_mps2: Gravity the arms feel, (3,) [m/s^2] (default the arms').
        x0: A start strictly inside every cone, (N, k + 1) (default the fixture's own).

    Raises:
        InfeasibleLoad: no force inside the friction cones holds the load at all.
    """
    gravity = _gravity(arms, gravity_mps2)
    if x0 is None:
        x0, _ = _start(problem, None)
    status, least, _ = _chain(problem, arms, gravity, "min-pressure", x0)
    if status == "failed" or not _sound(problem, least.answer):
        retry = _eq14_start(problem)
        if retry is not None:
            status, least, _ = _chain(problem, arms, gravity, "min-pressure", retry)
    if status == "failed":
        raise SolverError(f"min-pressure: the core's driver stopped ({least.answer.status}) "
                          f"after {least.answer.iterations} Newton iterations; no least supply "
                          f"pressure")
    if status == "not-settled":
        raise SolverError(_unsettled(least))
    _check_sound(problem, least.answer, "min-pressure")
    return _least(least, arms)


def _unsettled(settled: Settled[ChainAnswer]) -> str:
    """Why a least supply pressure whose arm poses did not settle is no boundary."""
    return (f"min-pressure: the arms' poses did not settle in {settled.rounds} round"
            f"{'s' if settled.rounds != 1 else ''} (the "
            f"pressures at the answer's own pose still differ by {settled.error_Pa:.3g} Pa from "
            "those it was solved with; the arms are far outside their travel at this load, "
            "where the least pressure depends on where the poses start): no least supply "
            "pressure")


def _eq14_start(problem: ForceProblem) -> np.ndarray | None:
    """Eq. 14's optimum as the chain's start after the fixture's own start failed (measured:
    5000 clamps on one 50 m ring, where the barrier path from the closure start drifts off
    G x = w and from Eq. 14's forces converges in 1.1 s); None if Eq. 14 has none."""
    from ..solvers import solve

    try:
        eq14 = solve(problem)
    except (SolverError, InfeasibleLoad):
        return None
    return np.array(eq14.x, dtype=float) if is_interior(eq14.x, problem.mu) else None


def _sound(problem: ForceProblem, answer: ChainAnswer) -> bool:
    """The chain's answer is an answer: phi finite, every force inside its cone, the load
    balanced to 1e-6 of it, a least peak that is a positive number."""
    x = np.asarray(answer.x)
    residual = float(np.max(problem.equilibrium_residual_N(x)))
    t_star = answer.t_star
    return bool(np.isfinite(answer.phi) and bool(is_interior(x, problem.mu))
                and residual <= 1e-6 * problem.load_norm_N()
                and (t_star is None or (np.isfinite(t_star) and t_star > 0)))


def _check_sound(problem: ForceProblem, answer: ChainAnswer, kind: str) -> None:
    """Refuse an answer of the chain that is no answer (:func:`_sound`)."""
    if _sound(problem, answer):
        return
    x = np.asarray(answer.x)
    residual = float(np.max(problem.equilibrium_residual_N(x)))
    raise SolverError(
        f"{kind}: the core's chain ended outside the problem (phi = {answer.phi:.3g}, "
        f"equilibrium residual {residual:.3g} N of a {problem.load_norm_N():.3g} N load) after "
        f"{answer.iterations} Newton iterations ({answer.status}); no answer at this load")


def _capacity_report(problem: ForceProblem, arms: FixtureArms, gravity: Any, kind: str,
                     settled: Settled[ChainAnswer], least: float,
                     least_settled: bool = True) -> CapacityReport:
    forces = problem.to_object_frame(settled.answer.x)
    own = cylinder_map(arms.arrays, settled.q, gravity)
    t = settled.answer.t if kind == "min-pressure" else None
    return CapacityReport(problem.names, kind, own.pressure_Pa(forces),
                          arms.arrays.supply_Pa.copy(), least, settled.cmap, t,
                          rating_pressure_Pa(arms.arrays), least_settled)


def _shortfall(problem: ForceProblem, arms: FixtureArms, gravity: Any, least: LeastPressure,
               rating_limited: bool) -> CapacityExceeded:
    """CapacityExceeded with the remedies of the arm limits at the min-pressure forces."""
    statics = arms.statics(problem.to_object_frame(least.x), gravity_mps2=gravity)
    remedies = {
        name: [m for m in messages if m.startswith(("pressure:", "cylinder force:"))]
        for name, messages in zip(problem.names, statics.limit_messages)
    }
    remedies = {name: m for name, m in remedies.items() if m}
    supply = float(arms.arrays.supply_Pa.max())
    report = CapacityShortfall(problem.names, arms.arrays.supply_Pa.copy(),
                               least.min_supply_pressure_Pa, statics.pressure_Pa, remedies)
    return CapacityExceeded(
        shortfall_message(least.min_supply_pressure_Pa, supply, rating_limited,
                          rating_pressure_Pa(arms.arrays), least.settled.converged),
        wrench_N=problem.wrench_N, mu=problem.mu, supply_pressure_Pa=supply,
        min_supply_pressure_Pa=least.min_supply_pressure_Pa, remedies=remedies, report=report)


def solve_objective(problem: ForceProblem, kind: str, arms: FixtureArms, gravity_mps2: Any = None,
                    init: Any = None) -> ForceResult:
    """Force targets under a hardware-aware objective (one :class:`ForceResult` for all kinds).

    Both kinds run in one call of the compiled core (twin/native/objectives.c): the least
    supply pressure (``min-pressure``) always, then for ``paper-limited`` Eq. 14 within the
    capacity from the ``min-pressure`` forces (or the least capacity share), each settled at
    its own arm poses.

    Args:
        problem: The fixture and load (:class:`~twin.problem.ForceProblem`).
        kind: ``"paper-limited"`` or ``"min-pressure"``.
        arms: The fixture's :class:`~twin.arm.FixtureArms`.
        gravity_mps2: Gravity the arms feel, (3,) [m/s^2] (default the arms').
        init: Start: an initial-value algorithm's name, a Start, or a ForceResult to warm-start
            from (then the chain starts from this load's Eq. 14 answer, found by Newton from
            that result's forces; default the fixture's own start).

    Returns:
        The result, ``objective_kind`` = kind, ``capacity`` a :class:`.CapacityReport`.

    Raises:
        CapacityExceeded: ``paper-limited`` and no force within the arms' capacity holds the
            load (its ``report``: the least supply pressure and the remedies per clamp).
        InfeasibleLoad: no force inside the friction cones holds it at all.
        ScenarioError: an unknown kind.
    """
    if kind not in KINDS:
        known = ", ".join(repr(k) for k in ("paper", *KINDS))
        raise ScenarioError("objective.kind", f"unknown objective {kind!r}; known: {known}")
    t0 = time.perf_counter()
    gravity = _gravity(arms, gravity_mps2)
    x0, init_name = _start(problem, init)
    status, least_settled, limited = _chain(problem, arms, gravity, kind, x0)
    if status == "failed" or not _sound(problem, least_settled.answer):
        retry = _eq14_start(problem)  # a start the chain's barrier path reaches from
        if retry is not None:
            x0, init_name = retry, f"{init_name}, then Eq. 14"
            status, least_settled, limited = _chain(problem, arms, gravity, kind, x0)
    _check_sound(problem, least_settled.answer, "min-pressure")
    least = _least(least_settled, arms)
    iterations, rounds = least_settled.answer.iterations, least_settled.rounds
    if kind == "min-pressure":
        settled = least_settled
        message = (f"min-pressure: least peak pressure {least.min_supply_pressure_Pa / BAR:.4f} "
                   f"bar; Eq. 14 among the forces within {100 * PEAK_RTOL:g} % of it")
        if status == "not-settled":  # a peak at unsettled poses is no least: say so
            message = _unsettled(least_settled).replace(": no least supply pressure",
                                                        ": not converged")
    else:
        assert limited is not None  # paper-limited always has its own answer
        if status == "over-capacity":
            raise _shortfall(problem, arms, gravity, least,
                             rating_limited=limited.answer.rating_limited)
        settled = limited
        _check_sound(problem, settled.answer, kind)
        iterations += settled.answer.iterations
        rounds += settled.rounds
        message = (f"paper-limited: Eq. 14 within the arms' capacity at the "
                   f"{arms.arrays.supply_Pa.max() / BAR:.3f} bar supply")
    answer = settled.answer
    x = np.asarray(answer.x)
    history = History()
    history.append(x0, float(phi(x0, problem.mu, problem.wp, problem.wi)), 0.0)
    history.append(x, float(answer.phi), 1.0)
    converged = (status == "ok" and answer.converged and settled.converged
                 and bool(is_interior(x, problem.mu)))
    message += (f"; core {answer.status} in {iterations} Newton iterations over {rounds} pose "
                f"rounds (capacity at the answer's own pose to {settled.error_Pa:.1e} Pa)")
    return ForceResult(
        problem=problem, x=x, objective=float(answer.phi), converged=converged,
        status="converged" if converged else ("max-iterations" if answer.status ==
                                               "max-iterations" else "stalled"),
        message=message, iterations=int(iterations), method="newton", init=init_name,
        history=history, kkt_residual=float(answer.kkt), multipliers=np.asarray(answer.nu),
        start_x=x0, wall_time_s=time.perf_counter() - t0, objective_kind=kind,
        capacity=_capacity_report(problem, arms, gravity, kind, settled,
                                  least.min_supply_pressure_Pa, least_settled.converged),
    )


def capacity_report(outcome: Outcome) -> CapacityReport:
    """The capacity of a feasible outcome's forces (its full statics) and the least supply.

    The least supply pressure comes from the result when its objective computed it, else from
    a ``min-pressure`` solve of the same load started from the outcome's own forces (so every
    objective reports it).
    """
    result, arms, statics = outcome.result, outcome.arms, outcome.statics
    if result is None or arms is None or statics is None:
        raise ValueError("capacity_report needs a feasible outcome with the arms' statics")
    if isinstance(result.capacity, CapacityReport):
        least = result.capacity.min_supply_pressure_Pa
    else:
        x0 = result.x if is_interior(result.x, outcome.problem.mu) else None
        least = least_supply_pressure(outcome.problem, arms, outcome.gravity_mps2,
                                      x0=x0).min_supply_pressure_Pa
    solved = result.capacity if isinstance(result.capacity, CapacityReport) else None
    return CapacityReport(outcome.problem.names, result.objective_kind, statics.pressure_Pa,
                          statics.supply_pressure_Pa, least,
                          None if solved is None else solved.cmap,
                          None if solved is None else solved.t,
                          rating_pressure_Pa(arms.arrays),
                          True if solved is None else solved.settled)
