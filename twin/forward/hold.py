"""``twin.hold(scenario, pressures_Pa)``: is the part held at these pressures, and how.

Thin orchestration of the pure core: validate the pressures, build the fixture
(:class:`~.system.ForwardFixture`), the touch state, the forward Newton solve with the arms'
travel (:mod:`.newton`), the admissible interval (:mod:`.limits`), the verdict
(:mod:`.verdict`) and the result (:class:`~.result.HoldResult`). No I/O.
"""

from __future__ import annotations

import time
from dataclasses import replace
from typing import Any

import numpy as np

from ..arm.compliance import actuator_torque_Nm, pad_compliance
from ..arm.geometry import JOINT_NAMES
from ..errors import ScenarioError
from . import limits
from .newton import NewtonOutcome, solve, touch
from .options import ForwardOptions, forward_options
from .result import HoldResult, SlipMode
from .system import (
    LIFTED,
    OFF,
    Array,
    ForwardFixture,
    ForwardState,
    IntArray,
    Travel,
    equilibrium,
    linearise,
    travel,
)
from .verdict import Evidence, Verdict, decide

SLIP_RATE_TOL = 1e-6  # relative: a pad's slip rate in the collapse mode counts above this
ON_CONE = 1e-6  # a pad at least 1 - ON_CONE of its cone is on it

Touch = tuple[Array, Array, Array]


def check_pressures(pressures_Pa: Any, count: int) -> Array:
    """(N,) finite, non-negative gauge pressures [Pa]; ScenarioError naming the entry."""
    try:
        p = np.asarray(pressures_Pa, dtype=float).reshape(-1)
    except (TypeError, ValueError):
        raise ScenarioError("pressures_Pa", "must be numbers [Pa]") from None
    if len(p) != count:
        raise ScenarioError(
            "pressures_Pa", f"has {len(p)} values, the scenario has {count} clamps")
    for i, value in enumerate(p):
        if not np.isfinite(value):
            raise ScenarioError(f"pressures_Pa[{i}]",
                                f"must be a finite number (got {float(value)!r})")
        if value < 0:
            raise ScenarioError(f"pressures_Pa[{i}]",
                                f"must be >= 0 Pa (gauge), got {value:g} Pa")
    return p


def forward_fixture(scenario: Any, arms: Any, torque_Nm: Array, wrench_N: Array | None = None,
                    gravity_mps2: Array | None = None,
                    options: ForwardOptions | None = None) -> ForwardFixture:
    """The fixed data of a forward solve: arms at torques (N,) [N m], the contacts, the load."""
    if scenario.fixture.contact_model != "point":
        raise ScenarioError(
            "fixture.contact_model",
            f"the forward statics models point contacts; {scenario.fixture.contact_model!r} "
            "is not supported (the arm has no pad-torsion stiffness)")
    options = options or forward_options(scenario)
    problem = scenario.problem(wrench_N=wrench_N)
    frames = problem.frames
    gravity = arms.default_gravity_mps2 if gravity_mps2 is None else gravity_mps2
    wall = options.part_tangential_stiffness_N_per_m
    return ForwardFixture(
        rows=arms.arrays,
        gravity_mps2=np.broadcast_to(np.asarray(gravity, dtype=float), (arms.count, 3)).copy(),
        torque_Nm=np.asarray(torque_Nm, dtype=float),
        points_m=frames.positions,
        normals=frames.normals,
        tangents=np.stack([frames.tangents_1, frames.tangents_2], axis=-1),
        mu=problem.mu,
        wrench_N=np.array(problem.wrench_N, dtype=float),
        length_m=problem.reference_length_m,
        part_compliance_m_per_N=0.0 if wall is None else 1.0 / wall,
    )


def force_scale_N(fx: ForwardFixture) -> float:
    """The forces' size: the load or the swings' pressing force, at least 1 N."""
    return limits.force_scale(fx)


def solve_forward(fx: ForwardFixture, options: ForwardOptions,
                  careful: bool = False) -> tuple[ForwardFixture, Touch, NewtonOutcome]:
    """Touch, then the loaded equilibrium: (fixture with P^0, touch (q, f, n), Newton outcome).

    ``careful``: finer load steps in the first Newton step (a load near the holding limit).
    """
    tol = options.tolerance * force_scale_N(fx)
    q, f, n, pad, ok = touch(fx, tol)
    if not ok:
        raise ScenarioError("pressures_Pa", "no arm pose touches the part at these pressures "
                            "(check the arm limits with twin solve)")
    fx = fx.with_touch(pad)
    start = ForwardState(q, f, np.zeros((fx.count, 2)), np.zeros(6))
    return fx, (q, f, n), solve(fx, start, tol, options.max_displacement_m, careful)


def _joint_names(names: tuple[str, ...], mask: Any) -> tuple[str, ...]:
    """"clamp joint" for every True of the (N, 4) mask."""
    return tuple(f"{names[i]} {JOINT_NAMES[j]}" for i, j in zip(*np.nonzero(mask)))


def _stop_names(names: tuple[str, ...], stop: IntArray | None) -> tuple[str, ...]:
    """"clamp swing" of each swing at a stop ("clamp swing (lifted)": its pad off the part)."""
    if stop is None:
        return ()
    return tuple(f"{names[i]} swing" + (" (lifted)" if stop[i] == LIFTED else "")
                 for i in np.flatnonzero((stop != 0) & (stop != OFF)))


def hold(scenario: Any, pressures_Pa: Any, *, chambers: Any = None, wrench_N: Any = None,
         gravity_mps2: Any = None, arms: Any = None, targets_N: Any = None,
         limit_analysis: bool = True) -> HoldResult:
    """The forward statics at the set pressures, and its verdict.

    Args:
        scenario: The scenario (its load, contacts, friction, arms, ``[forward]`` options).
        pressures_Pa: Gauge pressure set at each clamp, (N,) [Pa].
        chambers: Per clamp ``"clamping"`` (default) or ``"return"``: where the pressure is.
        wrench_N: Another load w, (6,) [N, N m] (default the scenario's).
        gravity_mps2: Gravity on the arms, object frame (default the arms' own).
        arms: A FixtureArms to reuse.
        targets_N: The optimizer's force targets to compare with, (N, 3) [N].
        limit_analysis: Also compute the admissible interval [lambda_min, lambda_max] (the
            verdict's margin needs it), and when not held the slip mode and the pressure
            scales that would hold.

    Raises:
        ScenarioError: bad pressures (count, NaN, negative) or an unsupported contact model.
    """
    from ..arm import FixtureArms

    n = scenario.count
    p = check_pressures(pressures_Pa, n)
    chambers = tuple(chambers) if chambers is not None else ("clamping",) * n
    options = forward_options(scenario)
    arms = arms or FixtureArms.from_scenario(scenario)
    names = tuple(arms.names)
    clamping = np.array([c == "clamping" for c in chambers])
    fx = forward_fixture(scenario, arms, actuator_torque_Nm(arms.arrays, p, clamping),
                         wrench_N, gravity_mps2, options)
    t0 = time.perf_counter()
    fx, (_, f_touch, n_touch), out = solve_forward(fx, options)
    wall = time.perf_counter() - t0
    gravity = fx.gravity_mps2[0]
    interval = None
    if limit_analysis:
        interval = limits.admissible_interval(fx, arms, gravity, fx.torque_Nm,
                                              out.state.f if out.converged else f_touch)
        inside = (not interval.empty and (interval.lambda_min or 0.0) <= 1.0
                  <= (interval.lambda_max or 0.0))
        if not out.converged and inside:
            # statically admissible: look again with finer load steps before saying not held
            fx, _, out = solve_forward(fx, options, careful=True)
    s = out.state
    law = out.law if out.law is not None else linearise(fx, s)
    reach = travel(fx, s, law)
    moved = np.einsum("mkj,j->mk", fx.B, s.d)
    slip = np.einsum("mka,ma->mk", fx.tangents, s.sigma)
    moved_size, slip_size = np.linalg.norm(moved, axis=1), np.linalg.norm(slip, axis=1)
    largest = float(moved_size.max())
    evidence = Evidence(
        equilibrium=out.converged,
        interval_known=interval is not None and "undecided" not in interval.high.status,
        lambda_min=None if interval is None else interval.lambda_min,
        lambda_max=None if interval is None else interval.lambda_max,
        margin=options.verdict_margin,
        at_stop=_stop_names(names, reach.stop) if out.converged else (),
        beyond=_joint_names(names, reach.beyond) if out.converged else (),
        stops_at_failure=() if out.converged else _stop_names(names, out.stops_at_failure),
        displacement_m=largest, moved_pad=names[int(np.argmax(moved_size))],
        tolerance_m=options.position_tolerance_m,
        largest_slip_m=float(slip_size.max()), slip_pad=names[int(np.argmax(slip_size))],
        fraction=out.reached,
        lifted=tuple(name for i, (name, value) in enumerate(zip(names, n_touch))
                     if value <= 0 or (out.converged and reach.stop[i] == OFF)),
        stops_seen=() if out.converged or out.stops_seen is None else
        tuple(f"{names[i]} swing" for i in np.flatnonzero(out.stops_seen)),
    )
    verdict = decide(evidence)
    f, shown, share, mode = s.f, "equilibrium", 1.0, None
    states = tuple("slip" if np.linalg.norm(x) > 0 else "stick" for x in s.sigma)
    scales = None
    if interval is not None and verdict.verdict != "held":
        f, shown, share, mode, states = _shown(fx, arms, gravity, interval, verdict, out, names,
                                               states)
        if not interval.zero_load:
            scales = limits.scale_range(fx, arms, gravity, fx.torque_Nm, f_touch,
                                        options.verdict_margin)
    normal, tangential = _normal_tangential(fx, f)
    check = arms.statics_batch(f[None], fx.gravity_mps2[:1])
    free = reach.stop == 0 if out.converged and shown == "equilibrium" else np.ones(n, bool)
    pressure_error = np.abs(check.pressure_Pa[0] - p)[free] / np.maximum(p[free], 1.0)
    message = "; ".join(verdict.reasons)
    return HoldResult(
        scenario=scenario, names=names, pressures_Pa=p, chambers=chambers,
        held=verdict.verdict == "held", message=message,
        translation_m=s.d[:3].copy(), rotation_rad=s.d[3:].copy(),
        forces_N=f, normal_forces_N=normal, tangential_forces_N=tangential,
        cone_use=cone_use(fx.mu, normal, tangential), states=states,
        slip_m=slip, touch_normal_forces_N=n_touch, pad_displacement_m=largest,
        stiffness_N_per_m=pad_compliance(arms, f, gravity).stiffness_N_per_m,
        load_factor=None if interval is None else _finite_or_none(interval.lambda_max),
        pressure_scale_to_hold=None if scales is None else scales[0], slip_mode=mode,
        target_forces_N=None if targets_N is None else np.asarray(targets_N, dtype=float),
        equilibrium_residual_N=float(np.linalg.norm(equilibrium(
            replace(fx, wrench_N=_shown_load(fx, f_touch, share, out.reached)), f))),
        pressure_residual=float(pressure_error.max(initial=0.0)), iterations=out.iterations,
        wall_time_s=wall, small_displacement=largest <= options.small_displacement_m,
        gravity_mps2=gravity.copy(),
        verdict=verdict.verdict, reasons=verdict.reasons, failing_side=verdict.failing_side,
        equilibrium=out.converged,
        lambda_min=None if interval is None else interval.lambda_min,
        lambda_max=None if interval is None else interval.lambda_max,
        zero_load=bool(interval is not None and interval.zero_load),
        joints_at_stop=(evidence.at_stop if out.converged else
                        tuple(dict.fromkeys(evidence.stops_at_failure + evidence.stops_seen))),
        joints_beyond_travel=evidence.beyond,
        joint_positions=reach.pose, stop_torque_Nm=_stop_torque(reach, out),
        stop_state=(reach.stop if out.converged else
                    out.stops_at_failure if out.stops_at_failure is not None else reach.stop),
        supply_Pa=arms.arrays.supply_Pa.copy(), pressure_scale_range=scales,
        forces_shown=shown, moved_by=evidence.moved_by if largest > 0 else None,
        position_tolerance_m=options.position_tolerance_m,
        verdict_margin=options.verdict_margin,
    )


def _finite_or_none(value: float | None) -> float | None:
    return None if value is None else float(value)


def _shown_load(fx: ForwardFixture, f_touch: Array, share: float, reached: float) -> Array:
    """The load the shown forces balance: share x w, or part way along the support's release
    (share NaN) W0 + reached (w - W0), W0 the touch wrench."""
    if np.isfinite(share):
        return share * fx.wrench_N
    start: Array = np.einsum("mkj,mk->j", fx.B, f_touch)
    return start + reached * (fx.wrench_N - start)


def _stop_torque(reach: Travel, out: NewtonOutcome) -> Array:
    return reach.stop_torque_Nm if out.converged else np.zeros(len(reach.stop))


def _shown(fx: ForwardFixture, arms: Any, gravity: Array, interval: limits.Interval,
           verdict: Verdict, out: NewtonOutcome, names: tuple[str, ...],
           states: tuple[str, ...]) -> tuple[Array, str, float, SlipMode | None,
                                             tuple[str, ...]]:
    """The forces shown when not held, what they are, the share they balance, the slip mode
    and the pads' states. An equilibrium found (at the stops, or moved) is shown as it is;
    otherwise the failing side's limit state, or with no equilibrium inside the interval the
    forward solve's last equilibrium part way. The slip mode is the failing side's collapse
    mode, else the forward solve's own motion."""
    side = verdict.failing_side
    state = interval.high if side == "under-pressure" else interval.low
    failing = side is not None and state.forces_N is not None and state.value is not None
    mode = _slip_mode(state, names, fx) if failing else None
    if out.converged:
        return out.state.f, "equilibrium", 1.0, mode, states
    if failing:
        assert state.forces_N is not None and state.value is not None
        pads = () if mode is None else mode.pads
        what = ("limit state: the largest share of the load the pressures hold"
                if side == "under-pressure" else
                "limit state: the least share of the load the pressures balance")
        return (state.forces_N, what, float(state.value), mode,
                tuple("slip" if name in pads else "stick" for name in names))
    what = (f"the forward solve's last equilibrium, {100 * out.reached:.1f} % of the way "
            "through the loading path (no equilibrium beyond)")
    return out.state.f, what, float("nan"), _motion_mode(out, names, fx), states


def cone_use(mu: float, normal: Array, tangential: Array) -> Array:
    """|t| / (mu n) per pad; inf where the pad does not press (n <= 0) but carries a
    tangential force, 0 where it carries nothing."""
    with np.errstate(divide="ignore", invalid="ignore"):
        use = np.where(normal > 0, tangential / (mu * np.where(normal > 0, normal, 1.0)),
                       np.where(tangential > 0, np.inf, 0.0))
    return np.asarray(use, dtype=float)


def _normal_tangential(fx: ForwardFixture, f: Array) -> tuple[Array, Array]:
    """Normal force and tangential force magnitude of each pad (M,) [N] for forces f (M, 3)."""
    return (np.einsum("mk,mk->m", fx.normals, f),
            np.linalg.norm(np.einsum("mka,mk->ma", fx.tangents, f), axis=1))


def _direction(velocity: Array) -> tuple[Array, Array, float]:
    u, w = velocity[:3], velocity[3:]
    nu, nw = float(np.linalg.norm(u)), float(np.linalg.norm(w))
    return (u / nu if nu > 0 else np.zeros(3), w / nw if nw > 0 else np.zeros(3),
            nw / nu if nu > 0 else np.inf)


def _slip_mode(state: limits.LimitState, names: tuple[str, ...],
               fx: ForwardFixture) -> SlipMode | None:
    """Pads on their cone with a slip rate in the collapse mode, and the part's motion."""
    if state.velocity is None or state.slip_rates is None or state.forces_N is None:
        return None
    rates = np.linalg.norm(state.slip_rates, axis=1)
    normal, tangential = _normal_tangential(fx, state.forces_N)
    use = tangential / (fx.mu * np.maximum(normal, 1e-300))
    moving = (rates > SLIP_RATE_TOL * max(float(rates.max()), 1e-300)) & (use >= 1 - ON_CONE)
    pads = tuple(n for n, m in zip(names, moving) if m)
    return SlipMode(pads, *_direction(state.velocity))


def _motion_mode(out: NewtonOutcome, names: tuple[str, ...],
                 fx: ForwardFixture) -> SlipMode | None:
    """The forward solve's own motion when it found no equilibrium: the part's displacement
    and the pads that slipped."""
    d = out.state.d
    if not np.any(d):
        return None
    pads = tuple(n for n, slipping in zip(names, out.slipping) if slipping)
    return SlipMode(pads, *_direction(d))
