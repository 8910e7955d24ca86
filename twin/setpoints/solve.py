r"""``twin.setpoints.solve_setpoints(scenario)``: the pressures that hold, at the least pressure.

Sequential cone programming on the forward twin:

1. at the current pressures x_k, solve every case's sticking equilibrium with the nonlinear
   forward twin (:mod:`.sticking`) and linearise it (:mod:`.model`);
2. solve the setpoint program on that linear model (:mod:`.program`): the least peak, then the
   least total;
3. solve the nonlinear twin at the new pressures and compare with the linear model's
   prediction there; when they agree to :data:`AGREEMENT` (relative to each case's force
   scale) the pressures are the answer, else linearise there and repeat.

The linear model's Jacobian is exact up to the swing path's change with the pose (frozen in
:func:`twin.forward.system.linearise`), an error proportional to the part's displacement (0.2 %
at 1.6 mm), so the iteration contracts by about that factor per round and stops in 3 to 4.

If no pressures hold (the program is infeasible at any supply), the position rows are dropped
to see whether the arms' compliance is what binds (:func:`least_displacement`, and the wrist
stiffness that would bring the sag within the tolerance, :func:`wrist_stiffness_factor`);
otherwise the friction cannot be held at the friction safety in some case. If pressures hold
but need more than the supply, the least peak is the least supply that holds, and the answer
found there is reported with it.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, replace

import numpy as np

from ..errors import ScenarioError, SolverError
from ..forward import forward_options
from .cases import CaseSet, hold_cases
from .groups import clamp_groups
from .model import LinearStick, linear_stick
from .options import HoldSpec, hold_spec
from .program import (
    BACKOFF,
    BAR,
    PEAK_RTOL,
    Bounds,
    Layout,
    constant_layout,
    constraint_rows,
    schedule_layout,
    schedule_steps,
    solve_working,
)
from .result import Compliance, SetpointResult
from .stack import base_fixture, stack, torques
from .sticking import StickStates, solve_stacked

AGREEMENT = 1e-6
"""The linear stick model and the nonlinear forward twin agree to this at the answer (largest
force difference over the case's force scale)."""
MAX_ROUNDS = 12
COMPLIANCE_ROUNDS = 3


@dataclass(frozen=True)
class Setup:
    """A setpoint problem ready to iterate.

    Attributes:
        scenario, arms, spec (the resolved ``[hold]``), cases, fopts (``[forward]``).
        fixture: The scenario's forward fixture (N clamps).
        group_of_clamp (N,), group_names (G,): the regulator groups.
        layout: The program's variables.
        kappa: mu / s (1 - eps_b) per case (C,).
        tol_N: The forward solve's residual tolerance per case (C,) [N].
        schedule_angles_deg: The schedule's angles (K,), or None.
    """

    scenario: object
    arms: object
    spec: HoldSpec
    cases: CaseSet
    fopts: object
    fixture: object
    group_of_clamp: np.ndarray
    group_names: tuple[str, ...]
    layout: Layout
    kappa: np.ndarray
    tol_N: np.ndarray
    schedule_angles_deg: np.ndarray | None

    def bounds(self, upper) -> Bounds:
        """The pressure bounds [bar] (a schedule's step limit with them)."""
        step = self.spec.options.schedule_step_Pa
        if self.schedule_angles_deg is None or step is None:
            return Bounds(self.lower_bar, upper)
        angles = self.schedule_angles_deg
        closed = len(angles) > 1 and (angles[-1] - angles[0] + np.diff(angles).min()
                                      >= 360.0 - 1e-9)
        return Bounds(self.lower_bar, upper, schedule_steps(self.layout, len(angles), closed),
                      step / BAR)

    @property
    def lower_bar(self) -> np.ndarray:
        return np.full(self.layout.variables, self.spec.min_pressure_Pa / BAR)

    @property
    def supply_bar(self) -> np.ndarray:
        """Each variable's supply [bar] (its group's least)."""
        supply = np.full(len(self.group_names), np.inf)
        np.minimum.at(supply, self.group_of_clamp, self.spec.supply_Pa / BAR)
        reps = self.layout.variables // len(self.group_names)
        return np.tile(supply, reps)

    def scales_N(self) -> np.ndarray:
        """Each case's force scale [N]: the load or the supply's pressing force."""
        rows = self.fixture.rows
        press = np.abs(torques(rows, self.spec.supply_Pa) / rows.lever_m).sum()
        return np.maximum(np.maximum(np.linalg.norm(self.cases.wrench_N[:, :3], axis=1), press),
                          1.0)


def setup(scenario, *, arms=None, schedule: bool = False, motion=None, fixture=None,
          **overrides) -> Setup:
    """Everything the iteration needs (``overrides``: ``[hold]`` fields)."""
    from ..arm import FixtureArms

    arms = arms or FixtureArms.from_scenario(scenario)
    spec = hold_spec(scenario, arms, **overrides)
    cases = hold_cases(scenario, spec, motion, arms.default_gravity_mps2)
    fopts = forward_options(scenario)
    fx = fixture if fixture is not None else base_fixture(scenario, arms, fopts)
    group_of_clamp, group_names = clamp_groups(scenario)
    angles = None
    if schedule:
        angles = cases.roll_angles_deg
        if not len(angles):
            raise ScenarioError("--schedule", "a pressure schedule needs the roll's cases "
                                "([hold] roll, [motion] and gravity)")
        index = np.empty(cases.count, dtype=int)
        for c, a in enumerate(cases.angle_deg):
            target = 0.0 if not np.isfinite(a) else a
            index[c] = int(np.argmin(np.abs((angles - target + 180.0) % 360.0 - 180.0)))
        layout = schedule_layout(group_of_clamp, index, 0, len(angles))
    else:
        layout = constant_layout(group_of_clamp, cases.count)
    kappa = np.full(cases.count, cases.mu / spec.friction_safety * (1.0 - BACKOFF))
    s = Setup(scenario, arms, spec, cases, fopts, fx, group_of_clamp, group_names, layout,
              kappa, np.zeros(cases.count), angles)
    return replace(s, tol_N=fopts.tolerance * s.scales_N())


@dataclass(frozen=True)
class Iterate:
    """One point of the iteration: pressures x [bar], the nonlinear states there, the model."""

    x: np.ndarray
    states: StickStates
    model: LinearStick
    stacked: object


def evaluate(s: Setup, x: np.ndarray, warm: StickStates | None = None, fixture=None
             ) -> tuple[object, StickStates]:
    """The nonlinear forward twin (every pad sticking) of every case at x [bar]."""
    p_now, p_touch = s.layout.pressures(x)
    c = s.cases
    st = stack(fixture if fixture is not None else s.fixture, c.wrench_N, c.gravity_mps2,
               c.touch_gravity_mps2, p_now, p_touch)
    start = None if warm is None else (warm.q, warm.f, warm.d)
    states = solve_stacked(st, s.tol_N, start)
    if not states.converged.all():
        bad = int(np.flatnonzero(~states.converged)[0])
        raise SolverError(f"the forward twin found no sticking equilibrium for case "
                          f"{c.names[bad]!r} at {np.round(p_now[bad] / BAR, 4).tolist()} bar "
                          f"(residual {states.residual_N[bad]:.3g} N)")
    return st, states


def linearise_at(s: Setup, x, warm=None, fixture=None) -> Iterate:
    st, states = evaluate(s, x, warm, fixture)
    p_now, p_touch = s.layout.pressures(x)
    return Iterate(np.asarray(x, dtype=float), states, linear_stick(st, states, p_now, p_touch),
                   st)


def agreement(s: Setup, model: LinearStick, x, states: StickStates) -> float:
    """Largest |f_linear - f_nonlinear| over each case's force scale at x [-]."""
    p_now, p_touch = s.layout.pressures(x)
    f_lin, _ = model.predict(p_now, p_touch)
    f_nl = states.f.reshape(f_lin.shape)
    return float((np.abs(f_lin - f_nl).max(axis=(1, 2)) / s.scales_N()).max())


def _start(s: Setup) -> np.ndarray:
    """A common pressure half-way up the supply [bar]."""
    lo, hi = s.lower_bar, s.supply_bar
    return np.maximum(lo, 0.5 * hi)


@dataclass(frozen=True)
class Programmed:
    """The program's answer on one model: x [bar], tau* [bar], binding block or None, and
    whether the trust region bounds the answer."""

    x: np.ndarray | None
    peak: float | None
    binding: tuple | None
    status: str
    at_trust: bool = False


def program(s: Setup, model: LinearStick, x0, capped: bool, position: bool = True,
            trust: float | None = None) -> Programmed:
    """Stage 1 (least peak, no supply bound), then stage 2 (least total within the supply, or
    within the least peak when the supply cannot hold), both within ``trust`` [bar] of x0 (a
    box; None: none). A program infeasible within the box is tried without it."""
    rows = constraint_rows(model, s.layout, s.kappa,
                           s.spec.position_tolerance_m if position else None,
                           s.spec.design_error_Pa)
    box = None if trust is None else (x0, trust)
    first, work = solve_working(rows, s.layout, s.bounds(None), x0, trust=box)
    if first.x is None and box is not None:
        box = None
        first, work = solve_working(rows, s.layout, s.bounds(None), x0)
    if first.x is None:
        return Programmed(None, None, None, first.status)
    binding = rows.blocks[int(np.argmax(first.duals))] if first.duals is not None else None
    tau = first.peak
    within = tau <= s.supply_bar.min() * (1 + 1e-12)
    upper = s.supply_bar if (capped and within) else None
    second, _ = solve_working(rows, s.layout, s.bounds(upper), first.x,
                              peak_bound=max(tau, s.lower_bar.max()) * (1.0 + PEAK_RTOL),
                              keep=work, trust=box)
    x = second.x if second.x is not None else first.x
    at_trust = box is not None and bool(np.any(np.abs(x - x0) >= trust * (1 - 1e-6)))
    return Programmed(x, tau, binding, second.status, at_trust)


TRUST_BAR = 6.0
"""The first trust region's half-width [bar]: each round's pressures within this of the last
round's (doubled while the answer sits on it)."""


def iterate(s: Setup, x0=None, position: bool = True, fixture=None):
    """Re-linearise until the linear model and the nonlinear twin agree at the answer.

    Returns (x [bar], states there, the last model, tau* [bar], binding block, agreement,
    rounds, stacked cases), or (None, the last iterate, status) when the program is
    infeasible.
    """
    x = _start(s) if x0 is None else np.asarray(x0, dtype=float)
    it = linearise_at(s, x, fixture=fixture)
    trust = TRUST_BAR
    for rounds in range(1, MAX_ROUNDS + 1):
        answer = program(s, it.model, it.x, capped=True, position=position, trust=trust)
        if answer.x is None:
            return None, it, answer.status
        st, states = evaluate(s, answer.x, it.states, fixture)
        agree = agreement(s, it.model, answer.x, states)
        if agree <= AGREEMENT and not answer.at_trust:
            return (answer.x, states, it.model, answer.peak, answer.binding, agree, rounds,
                    st)
        if answer.at_trust:
            trust *= 2.0
        p_now, p_touch = s.layout.pressures(answer.x)
        it = Iterate(answer.x, states, linear_stick(st, states, p_now, p_touch), st)
    raise SolverError(f"the setpoints did not settle in {MAX_ROUNDS} re-linearisations (the "
                      f"linear model and the forward twin differ by {agree:.2e} of the force "
                      "scale)")


def _outputs(s: Setup, st, states: StickStates):
    """(forces (C, N, 3), cone use at the least mu (C, N), pad displacement (C, N))."""
    C, N = s.cases.count, s.fixture.count
    f = states.f.reshape(C, N, 3)
    z = st.fixture.normals.reshape(C, N, 3)
    T = st.fixture.tangents.reshape(C, N, 3, 2)
    n = np.einsum("cmk,cmk->cm", z, f)
    t = np.linalg.norm(np.einsum("cmka,cmk->cma", T, f), axis=-1)
    use = t / (s.cases.mu * np.maximum(n, 1e-300))
    B = st.fixture.B.reshape(C, N, 3, 6)
    disp = np.linalg.norm(np.einsum("cmkj,cj->cmk", B, states.d), axis=-1)
    return f, use, disp


def _pressures_Pa(s: Setup, x) -> np.ndarray:
    """The setpoints per clamp (N,) [Pa] (a schedule: at its first angle)."""
    G = len(s.group_names)
    return np.asarray(x[:G] * BAR)[s.group_of_clamp]


def solve_setpoints(scenario, *, schedule: bool = False, motion=None, arms=None,
                    **overrides) -> SetpointResult:
    """The hold setpoints of the scenario (its ``[hold]`` table, ``overrides`` on top).

    Args:
        scenario: The scenario.
        schedule: Also a pressure schedule over the roll angle (one pressure per group and
            sampled angle).
        motion: Overrides of ``[motion]`` for the roll's cases.
        arms: A FixtureArms to reuse.

    Raises:
        ScenarioError: a bad ``[hold]`` field.
        SolverError: the iteration did not settle.
    """
    t0 = time.perf_counter()
    s = setup(scenario, arms=arms, schedule=schedule, motion=motion, **overrides)
    out = iterate(s)
    if out[0] is None:
        return _infeasible(s, out[1], out[2], t0)
    x, states, model, tau, binding, agree, rounds, st = out
    forces, use, disp = _outputs(s, st, states)
    supply = float(s.spec.supply_Pa.min())
    feasible = tau * BAR <= supply * (1 + 1e-12)
    from .travel import beyond_travel, travel_words

    beyond = travel_words(beyond_travel(st, states), s.arms.names, s.cases.names)
    case, pad, kind = binding if binding is not None else (None, None, None)
    case_name = None if case is None else s.cases.names[case]
    if tau <= s.lower_bar.max() * (1 + 1e-9):
        kind, case_name = "min_pressure", None
    peak = float(np.max(x))
    if feasible:
        message = (f"held in every case: every pad sticks at most "
                   f"{100 / s.spec.friction_safety:.1f} % of its cone at mu = {s.cases.mu:g}, "
                   f"every pad within {1e3 * s.spec.position_tolerance_m:g} mm; peak "
                   f"{peak:.4f} bar, total {_pressures_Pa(s, x).sum() / BAR:.4f} bar")
        if kind == "min_pressure":
            message += "; every pressure at [hold] min_pressure_Pa"
        elif case_name is not None:
            message += f"; the peak is set by {kind} at {s.arms.names[pad]} in case {case_name!r}"
    else:
        kind = "supply"
        rated = float(rated_bar(s).min())
        message = (f"no pressures within the {supply / BAR:.3f} bar supply hold every case: "
                   f"case {case_name!r} needs a peak of {tau:.4f} bar; the least supply that "
                   f"holds every case is {tau:.4f} bar (the setpoints below hold at it: every "
                   f"pad sticks, at most {100 / s.spec.friction_safety:.1f} % of its cone)"
                   + (f"; that is above the cylinders' {rated:g} bar rating: larger bores "
                      "([arm] bore_m) or a longer lever ([arm] lever_ratio) would lower it"
                      if tau > rated * (1 + 1e-12) else ""))
    if beyond:  # a joint beyond its travel: that swing would sit at its end stop, not held
        feasible, kind = False, "travel"
        message = (f"the setpoints need joints beyond their travel ({'; '.join(beyond[:3])}"
                   + (f"; {len(beyond) - 3} more cases" if len(beyond) > 3 else "")
                   + "): not held (the swings would sit at their end stops)")
    schedule_Pa = None
    if schedule:
        G = len(s.group_names)
        schedule_Pa = (x.reshape(-1, G) * BAR)[:, s.group_of_clamp]
    return SetpointResult(
        scenario=scenario, names=s.arms.names, groups=tuple(s.group_names[g]
                                                            for g in s.group_of_clamp),
        pressures_Pa=_pressures_Pa(s, x), feasible=bool(feasible), message=message,
        binding_case=case_name, binding_constraint=kind,
        friction_safety=s.spec.friction_safety, position_tolerance_m=s.spec.position_tolerance_m,
        supply_pressure_Pa=supply, min_supply_pressure_Pa=float(tau * BAR),
        case_names=s.cases.names, case_kinds=s.cases.kinds, case_angles_deg=s.cases.angle_deg,
        forces_N=forces, cone_use=use, pad_displacement_m=disp, mu=s.cases.mu,
        agreement=agree, rounds=rounds, wall_time_s=time.perf_counter() - t0,
        schedule_angles_deg=s.schedule_angles_deg, schedule_Pa=schedule_Pa,
        extra={"x_bar": x, "setup": s, "model": model},
    )


# --- when no pressures hold -------------------------------------------------------------

def rated_bar(s: Setup) -> np.ndarray:
    """Each variable's cylinder rating (its group's least ``rated_pressure_Pa``) [bar]."""
    rated = np.full(len(s.group_names), np.inf)
    np.minimum.at(rated, s.group_of_clamp,
                  np.array([p.rated_pressure_Pa for p in s.arms.parameters]) / BAR)
    return np.tile(rated, s.layout.variables // len(s.group_names))


def least_displacement(s: Setup, it: Iterate, fixture=None, rounds: int = MAX_ROUNDS):
    """The least largest pad displacement over the pressures up to the cylinders' rating,
    every pad sticking at the friction safety: (delta* [m], x [bar], case index).

    The program: min delta s.t. the friction rows and |B_i d_c| <= delta for every case and
    pad, re-linearised at its answer (within a trust region) until the answer settles.
    """
    import clarabel
    import scipy.sparse as sp

    from ..feasibility import solve_cone_program

    ref = max(float(np.abs(it.states.d[:, :3]).max()), 1e-4)
    x, case, V = it.x, 0, s.layout.variables
    upper = rated_bar(s)
    trust = TRUST_BAR
    for _ in range(rounds):
        rows = constraint_rows(it.model, s.layout, s.kappa, ref, s.spec.design_error_Pa)
        position = np.array([k == "position" for _, _, k in rows.blocks])
        first_rows = rows.offsets[position]
        column = sp.csr_matrix((-np.ones(len(first_rows)), (first_rows,
                                np.zeros(len(first_rows), dtype=int))), shape=(rows.A.shape[0], 1))
        b = rows.b.copy()
        b[first_rows] -= 1.0  # s0 = delta / ref - r'
        eye = sp.hstack([sp.eye(V), sp.csr_matrix((V, 1))])
        lo = np.maximum(s.lower_bar, it.x - trust)
        hi = np.minimum(upper, it.x + trust)
        A = sp.vstack([-eye, eye, sp.hstack([rows.A, column])], format="csc")
        q = np.zeros(V + 1)
        q[-1] = 1.0
        out = solve_cone_program(sp.csc_matrix((V + 1, V + 1)), q, A,
                                 np.concatenate([-lo, hi, b]),
                                 [clarabel.NonnegativeConeT(2 * V)] + rows.cones)
        if str(out.status) not in ("Solved", "AlmostSolved"):
            return None, x, None
        new = np.asarray(out.x[:V])
        z = np.asarray(out.z)[2 * V:]
        duals = z[rows.offsets[position]]
        case = rows.blocks[int(np.flatnonzero(position)[np.argmax(duals)])][0]
        step = float(np.abs(new - it.x).max())
        x = new
        it = linearise_at(s, x, it.states, fixture)
        if step < 1e-6:
            break
        if step >= trust * (1 - 1e-6):
            trust *= 2.0
    _, _, disp = _outputs(s, it.stacked, it.states)
    return float(disp.max()), x, case


def _stiffer(s: Setup, factor: float):
    """The fixture with every wrist spring (adapt and tilt) ``factor`` times stiffer."""
    fx = s.fixture
    stiffness = fx.rows.stiffness.copy()
    stiffness[:, :2] *= factor
    rows = replace(fx.rows, stiffness=stiffness)
    return type(fx)(rows=rows, gravity_mps2=fx.gravity_mps2, torque_Nm=fx.torque_Nm,
                    points_m=fx.points_m, normals=fx.normals, tangents=fx.tangents, mu=fx.mu,
                    wrench_N=fx.wrench_N, length_m=fx.length_m,
                    part_compliance_m_per_N=fx.part_compliance_m_per_N)


def wrist_stiffness_factor(s: Setup, it: Iterate, delta1: float, x1) -> tuple[float | None,
                                                                              float]:
    """The factor kappa on the wrist springs that brings the least displacement within the
    tolerance, and the displacement left with rigid wrists [m].

    The part is held in place by the pads' tangential stiffness, the wrist springs in series
    with the rest of the arm, so delta(kappa) = a + b / kappa (b the wrists' share); two
    evaluations fit it, a third checks kappa* (raised by 10 % until it holds, at most 4
    times)."""
    tol = s.spec.position_tolerance_m

    def delta_at(k):
        fx = _stiffer(s, k)
        start = linearise_at(s, x1, fixture=fx)
        d, _, _ = least_displacement(s, start, fixture=fx)
        return d

    k2 = max(4.0, 4.0 * delta1 / tol)
    delta2 = delta_at(k2)
    if delta2 is None:
        return None, float("nan")
    b = (delta1 - delta2) / (1.0 - 1.0 / k2)
    a = delta1 - b
    if a >= tol or b <= 0:
        return None, max(a, 0.0)
    k = b / (tol - a)
    for _ in range(4):
        d = delta_at(k)
        if d is not None and d <= tol:
            return float(k), max(a, 0.0)
        k *= 1.1
    return None, max(a, 0.0)


def _infeasible(s: Setup, it: Iterate, status: str, t0: float) -> SetpointResult:
    """No pressures hold: the compliance, or the friction at some case."""
    supply = float(s.spec.supply_Pa.min())
    common = {
        "scenario": s.scenario, "names": s.arms.names,
        "groups": tuple(s.group_names[g] for g in s.group_of_clamp), "feasible": False,
        "friction_safety": s.spec.friction_safety,
        "position_tolerance_m": s.spec.position_tolerance_m, "supply_pressure_Pa": supply,
        "case_names": s.cases.names, "case_kinds": s.cases.kinds,
        "case_angles_deg": s.cases.angle_deg, "mu": s.cases.mu, "agreement": float("nan"),
        "schedule_angles_deg": s.schedule_angles_deg}
    free = program(s, it.model, it.x, capped=False, position=False)
    if free.x is not None:
        start = linearise_at(s, free.x, it.states)
        delta, x, case = least_displacement(s, start)
        if delta is None:  # the program did not solve: the friction's own answer, an upper bound
            _, _, shown = _outputs(s, start.stacked, start.states)
            delta, x = float(shown.max()), free.x
            case = int(np.argmax(shown.max(axis=1)))
        factor, rest = (wrist_stiffness_factor(s, it, delta, x) if delta > 0
                        else (None, float("nan")))
        stiffness = None
        if factor is not None:
            stiffness = factor * s.fixture.rows.stiffness[:, :2]
        case_name = s.cases.names[case] if case is not None else None
        tol = s.spec.position_tolerance_m
        if factor is not None:
            remedy = (f"wrist springs {factor:.2f} x stiffer (adapt and tilt "
                      f"{stiffness[:, 0].max():.3g} and {stiffness[:, 1].max():.3g} N m/rad) would "
                      f"bring it within {1e3 * tol:g} mm")
        else:
            remedy = (f"no wrist stiffness brings it within {1e3 * tol:g} mm (with rigid wrists "
                      f"the rest of the arms still give {1e3 * rest:.3f} mm)")
        rated = float(rated_bar(s).max())
        message = (f"the arms' compliance binds: with every pad sticking at the friction "
                   f"safety the part moves at least {1e3 * delta:.3f} mm at a pad (case "
                   f"{case_name!r}) at any pressure up to the cylinders' {rated:g} bar "
                   f"rating, beyond the {1e3 * tol:g} mm position tolerance; {remedy}")
        final = linearise_at(s, x, it.states)
        forces, use, disp = _outputs(s, final.stacked, final.states)
        return SetpointResult(
            pressures_Pa=_pressures_Pa(s, x), message=message, binding_case=case_name,
            binding_constraint="position", min_supply_pressure_Pa=None, forces_N=forces,
            cone_use=use, pad_displacement_m=disp, rounds=0,
            wall_time_s=time.perf_counter() - t0,
            compliance=Compliance(delta, case_name, factor, stiffness, rest), **common)
    # friction: find a case that cannot be held alone
    worst = None
    for c in range(s.cases.count):
        sub = replace(s, cases=s.cases.take([c]), kappa=s.kappa[[c]], tol_N=s.tol_N[[c]],
                      layout=constant_layout(s.group_of_clamp, 1))
        sub_it = linearise_at(sub, _start(sub))
        if program(sub, sub_it.model, sub_it.x, capped=False, position=False).x is None:
            worst = c
            break
    name = None if worst is None else s.cases.names[worst]
    message = (f"no pressures hold every pad within {100 / s.spec.friction_safety:.1f} % of its "
               f"friction cone at mu = {s.cases.mu:g}" + (f" in case {name!r}" if name else
                                                          " in every case at once")
               + f" (the program is {status})")
    return SetpointResult(pressures_Pa=None, message=message, binding_case=name,
                          binding_constraint="friction", min_supply_pressure_Pa=None,
                          forces_N=None, cone_use=None, pad_displacement_m=None, rounds=0,
                          wall_time_s=time.perf_counter() - t0, **common)
