"""``twin.roll(scenario)``: the closed-loop roll, integrated with a stiff solver.

Orchestration of the pure core: options, their ranges and the profile (:mod:`.options`,
:mod:`.ranges`, :mod:`.profile`), the dynamic wrench along the roll (:mod:`.wrench`), the
optimizer re-solved at its rate, window by window (:class:`.targets.TargetStream`), the
forward equilibrium at rest and its stick model (:mod:`twin.forward`, :mod:`.stick`), the
closed loop (:mod:`.plant`) through scipy's stiff integrators. No I/O.

**The checks** run on three nested grids of instants:

- every ``1 / check_Hz`` (at least 200 Hz by default, :func:`check_rate_Hz`) the **slip
  check**: the forward twin's linear stick regime about the last full solve (all pads
  sticking, the forces affine in the swing torques, the arms' gravity and the load,
  :class:`~.stick.StickModel`) gives the forces and their cone use; a pad within
  ``NEAR_CONE`` of its cone falls back to the full solve;
- every ``1 / sample_Hz`` (the controller's cycle) the **full forward solve** (nonlinear arms,
  Coulomb at every pad, end stops) follows the fixture from the last one: the pads' slips, the
  part's motion, and whether it is still held;
- the **outputs** at those cycles, thinned to at most ``MAX_SAMPLES`` over the roll (a fixed
  rate), so the memory does not grow with the roll's duration.

Each check's delivered normal forces set the load cells' coupling of the loop from then on.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, replace

import numpy as np

from ..arm import FixtureArms
from ..arm.compliance import actuator_torque_Nm
from ..forward import forward_fixture, forward_options, solve_forward
from ..motion.options import motion_options
from ..motion.profile import profile_from_options
from ..motion.wrench import inertia_tensor, roll_wrench_at, scenario_roll_wrench
from . import pneumatics as pn
from .options import pneumatic_options
from .plant import ClampHardware, ClosedLoop, RotatedGravity
from .ranges import check_duration, check_motion, check_pneumatics
from .result import RollResult
from .stick import StickModel
from .targets import TargetStream

NEAR_CONE = 0.98
"""A slip check whose linear stick forces use more than this of a cone falls back to the full
forward solve."""
MIN_CHECK_HZ, MAX_CHECK_HZ = 200.0, 2000.0
CHECKS_PER_LOOP_PERIOD = 4.0
"""The default check rate: this many checks per period of the pressure loop's bandwidth."""
MAX_SAMPLES = 20000
"""Most output samples kept over a roll (longer rolls keep a coarser fixed rate)."""
STALE_S = 0.25
"""The linear stick regime is re-anchored by a full forward solve at least this often [s]."""
STALE_CHANGE = 0.02
"""... and whenever a swing torque, the load or the arms' gravity has changed by this share of
its scale since the anchor (2 %, about 1.1 deg of gravity's turn)."""
GAIN_AGE = 0.2
"""The stick regime's gains are rebuilt after this share of change (about 11 deg)."""


class _Scales:
    """Whether the inputs x = (tau (N), gamma (3), w (6)) changed by more than a share of
    their scales: the largest rest torque, gravity's size, the rest load's size (or the
    forces' scale when there is no load)."""

    def __init__(self, fx, forces, g0):
        n = fx.count
        tau = max(float(np.abs(fx.torque_Nm).max()), 1e-9)
        gravity = max(float(np.linalg.norm(g0)), 1e-9)
        w = np.asarray(fx.wrench_N, dtype=float)
        load = max(float(np.linalg.norm(w[:3])), float(np.abs(forces).max()), 1.0)
        moment = max(float(np.linalg.norm(w[3:])), load * fx.length_m)
        self.scale = np.concatenate([np.full(n, tau), np.full(3, gravity), np.full(3, load),
                                     np.full(3, moment)])

    def changed(self, x, x0, share: float = STALE_CHANGE) -> bool:
        return bool((np.abs(x - x0) > share * self.scale).any())


def supply_gauge_Pa(rows, options) -> np.ndarray:
    """Each clamp's supply, gauge (N,) [Pa]: the ``[pneumatics]`` one, else each arm's."""
    if options.supply_pressure_Pa is None:
        return rows.supply_Pa.copy()
    return np.full(rows.count, options.supply_pressure_Pa)


def _hardware(arms, stick, options) -> ClampHardware:
    rows = arms.arrays
    ratio = rows.moment_arm_m / rows.lever_m
    supply = supply_gauge_Pa(rows, options)
    gain = np.einsum("mk,mk->m", stick.fixture.normals, stick.g_tau)
    return ClampHardware(
        area_m2=rows.clamp_area_m2, efficiency=rows.efficiency, moment_arm_m=rows.moment_arm_m,
        rod_stiffness_N_per_m=rows.stiffness[:, 2] / ratio**2,
        supply_abs_Pa=supply + options.atmosphere_Pa,
        dead_volume_m3=np.full(rows.count, options.dead_volume_m3),
        stroke_m=np.full(rows.count, options.clamped_stroke_m),
        normal_per_Pa=gain * rows.efficiency * rows.clamp_area_m2 * rows.moment_arm_m,
    )


def loop_bandwidth_radps(hw: ClampHardware, options) -> float:
    r"""The pressure loop's bandwidth [rad/s]: :math:`k_p\, n R T_s \dot m_\max / V`, the
    chamber's pressure rate per unit of valve opening (choked, from the supply, into the
    volume at the clamped stroke) times the loop's gain; the fastest clamp's."""
    mdot = pn.mass_flow(options.valve_C_m3_per_s_Pa, options.valve_b, options.valve_m,
                        hw.supply_abs_Pa, 0.0, options.temperature_K)
    volume = hw.dead_volume_m3 + hw.area_m2 * hw.stroke_m
    rate = options.polytropic_n * pn.R_AIR * options.temperature_K * mdot / volume
    return float(np.max(options.kp_per_Pa * rate))


def check_rate_Hz(hw: ClampHardware, options) -> float:
    """The slip check's rate [Hz]: ``[pneumatics] check_Hz``, else CHECKS_PER_LOOP_PERIOD per
    period of the pressure loop's bandwidth, within [MIN_CHECK_HZ, MAX_CHECK_HZ]."""
    if options.check_Hz is not None:
        return float(options.check_Hz)
    chosen = CHECKS_PER_LOOP_PERIOD * loop_bandwidth_radps(hw, options) / (2 * np.pi)
    return float(np.clip(chosen, MIN_CHECK_HZ, MAX_CHECK_HZ))


@dataclass(frozen=True)
class RollSetup:
    """A roll ready to integrate (:func:`prepare_roll`): the validated options ``mo``, ``po``,
    the profile, the forward twin's fixture ``fx`` and ``rest`` at the first targets and its
    options ``fopts``, the closed ``loop`` (:class:`~.plant.ClosedLoop`), its initial state
    ``y0`` (4N,), the output instants ``samples`` [s], the targets' ``stream``, and the
    rate of the slip check ``check_Hz``."""

    mo: object
    po: object
    profile: object
    fopts: object
    fx: object
    rest: object
    loop: ClosedLoop
    y0: np.ndarray
    samples: np.ndarray
    stream: TargetStream
    check_Hz: float


def _wrench_of(scenario, mo):
    """t (K,) -> (w (K, 6), gravity (K, 3)) along the profile: for the target stream."""
    profile = profile_from_options(mo)

    def at(t):
        theta, omega, alpha = profile(t)
        return scenario_roll_wrench(scenario, mo, theta, omega, alpha)

    return at


def _grid(duration_s: float, cycle_s: float) -> tuple[int, int]:
    """(cycles, cycles per output sample) of a roll."""
    cycles = int(np.ceil(duration_s / cycle_s - 1e-9))
    return cycles, max(1, int(np.ceil(cycles / MAX_SAMPLES)))


def prepare_roll(scenario, *, motion=None, pneumatics=None, arms=None,
                 feedforward=None) -> RollSetup:
    """Everything :func:`roll` integrates (same arguments): options, profile, the first
    window of re-solved targets, the forward twin at rest and its stick model, the closed loop
    and its state."""
    mo = motion_options(scenario, **(motion or {}))
    po = pneumatic_options(scenario, **(pneumatics or {}))
    check_motion(mo)
    check_pneumatics(po)
    profile = profile_from_options(mo)
    check_duration(profile)
    arms = arms or FixtureArms.from_scenario(scenario)  # validates [arm]: bad input first
    scenario_roll_wrench(scenario, mo, 0.0, 0.0, 0.0)  # needs gravity: fail before the work
    objective = po.objective or scenario.objective.kind
    if feedforward is None and objective == "hold":  # the hold setpoints (twin.setpoints)
        from .feedforward import roll_feedforward

        feedforward = roll_feedforward(scenario, arms, motion=motion)
    stream = TargetStream(scenario, arms, _wrench_of(scenario, mo), profile.duration_s,
                          po.optimizer_rate_Hz, objective, po.target_scale, po.squeeze_Pa,
                          feedforward=feedforward)
    first = stream.at(0.0)
    w0, g0 = scenario_roll_wrench(scenario, mo, *profile(np.array([0.0])))

    # the fixture at rest at the first targets' pressures: the forward twin, then its stick model
    rows = arms.arrays
    p_ref0 = first.pressure_Pa[0] + po.squeeze_Pa
    torque0 = actuator_torque_Nm(rows, p_ref0)
    fopts = forward_options(scenario)
    fx = forward_fixture(scenario, arms, torque0, w0[0], g0[0], fopts)
    fx, _, rest = solve_forward(fx, fopts)
    stick = StickModel.at(fx, rest.state)
    hw = _hardware(arms, stick, po)
    targets = stream.set_gain(hw.normal_per_Pa)

    gravity_of = RotatedGravity(np.asarray(scenario.load.gravity_mps2, dtype=float))
    loop = ClosedLoop(hw, po, profile, stick, targets, gravity_of)
    F0 = rows.efficiency * rows.clamp_area_m2 * p_ref0
    loop.F_ref = F0
    p0 = p_ref0 + po.breakaway_pressure_Pa / rows.efficiency + po.atmosphere_Pa
    y0 = np.concatenate([p0, F0, np.zeros(rows.count),
                         np.full(rows.count, po.breakaway_pressure_Pa / rows.efficiency)])
    cycle = 1.0 / po.sample_Hz
    cycles, every = _grid(profile.duration_s, cycle)
    samples = np.append(np.arange(0, cycles, every) * cycle, profile.duration_s)
    samples = samples[np.concatenate([np.diff(samples) > 1e-12, [True]])]
    return RollSetup(mo, po, profile, fopts, fx, rest, loop, y0, samples, stream,
                     check_rate_Hz(hw, po))


class _Outputs:
    """The output samples, preallocated (K,) and filled in time order."""

    def __init__(self, count: int, n: int, states: int):
        self.k = 0
        shapes = {"time_s": (), "angle_rad": (), "rate_radps": (), "accel_radps2": (),
                  "wrench_N": (6,), "gravity_mps2": (3,), "target_N": (n,),
                  "target_pressure_Pa": (n,), "forces_N": (n, 3), "Y": (states,),
                  "valve": (n,), "slips_m": (n, 2), "displacement": (6,), "held": ()}
        self.data = {key: np.full((count,) + shape, np.nan) for key, shape in shapes.items()}
        self.data["held"] = np.zeros(count, dtype=bool)

    def add(self, **values) -> None:
        for key, value in values.items():
            self.data[key][self.k] = value
        self.k += 1

    def series(self, loop, options, rest) -> dict:
        d = {key: value[:self.k] for key, value in self.data.items()}
        n, fx = loop.n, loop.stick.fixture
        Y, forces = d.pop("Y"), d["forces_N"]
        normal = np.einsum("mk,tmk->tm", fx.normals, forces)
        tangential = np.linalg.norm(np.einsum("mka,tmk->tma", fx.tangents, forces), axis=-1)
        d.update(normal_N=normal, pressure_Pa=Y[:, :n] - options.atmosphere_Pa,
                 rod_force_N=Y[:, n:2 * n],
                 cone_use=tangential / (fx.mu * np.maximum(normal, 1e-300)),
                 slip_m=np.linalg.norm(d["slips_m"] - rest.state.sigma, axis=-1))
        return d


@dataclass
class CheckLog:
    """What the checks found over the whole roll (not only at the outputs).

    Attributes:
        checks, full_solves, fallbacks: Slip checks run; full forward solves; checks whose
            linear stick regime came near a cone and fell back to the full solve.
        min_margin: Least 1 - cone use over every check and pad.
        first_slip_time_s, first_slip_clamp: The first full solve where a pad had slid more
            than the tolerance (None if none).
        lost_time_s, lost_angle_rad: Where the forward twin first found no equilibrium.
        lost_message: Its message.
    """

    checks: int = 0
    full_solves: int = 0
    fallbacks: int = 0
    min_margin: float = np.inf
    first_slip_time_s: float | None = None
    first_slip_clamp: int | None = None
    lost_time_s: float | None = None
    lost_angle_rad: float | None = None
    lost_message: str = ""


def _integrate(setup: RollSetup, scenario, rtol: float, progress: bool):
    """The stiff integration of the loop with the checks of the module doc. Returns (outputs,
    right-hand sides, the check log)."""
    from scipy.integrate import BDF, Radau

    from ..forward.hold import force_scale_N
    from ..forward.newton import follow

    loop, po, profile, fx, rest = setup.loop, setup.po, setup.profile, setup.fx, setup.rest
    mo, stream, y0 = setup.mo, setup.stream, setup.y0
    n = loop.n
    T = profile.duration_s
    cycle = 1.0 / po.sample_Hz
    per_cycle = max(1, int(np.ceil(setup.check_Hz * cycle - 1e-9)))
    step_s = cycle / per_cycle
    cycles, every = _grid(T, cycle)
    out = _Outputs(len(setup.samples), n, len(y0))
    log = CheckLog()
    tol = setup.fopts.tolerance * force_scale_N(fx)
    mass, com = scenario.part.mass_kg, np.asarray(scenario.part.center_of_mass_m, dtype=float)
    inertia = inertia_tensor(scenario, mo)
    g0 = np.asarray(scenario.load.gravity_mps2, dtype=float)
    load = None if scenario.load.wrench is None else np.asarray(scenario.load.wrench, float)
    state, previous = rest.state, fx
    held = True
    gains = StickModel.at(fx, rest.state)  # the stick regime's gains, rebuilt as they age
    gains_x, gains_stop = np.concatenate([gains.tau0, gains.gamma0, gains.w0]), None
    linear = gains.linear()
    anchor_t = 0.0
    sigma_rest = rest.state.sigma
    atol = np.concatenate([np.full(n, 1.0), np.full(n, 0.1), np.full(n, 1e-3), np.full(n, 1.0)])
    bar = _Progress(T, progress)
    scale = _Scales(fx, rest.state.f, g0)

    def couple(F, gamma, normal) -> None:
        loop.coupling_N = normal - loop.arm_normal(F, gamma)

    def check(c: int, t: float, y: np.ndarray) -> None:
        nonlocal state, previous, held, linear, gains, gains_x, gains_stop, anchor_t
        theta, omega, alpha = profile.at(t)
        w, gamma = roll_wrench_at(mass, com, inertia, g0, theta, omega, alpha, load)
        F = y[n:2 * n]
        output = (c % per_cycle == 0 and (c // per_cycle) % every == 0) or t >= T
        forces, moved = np.full((n, 3), np.nan), np.full(6, np.nan)
        if held:
            log.checks += 1
            torque = F * loop.hw.moment_arm_m
            x = np.concatenate([torque, gamma, w])
            full = c == 0 or t >= T or t - anchor_t > STALE_S or scale.changed(x, linear.x)
            if not full:
                components = linear.components(x)
                use = linear.use_of(components)
                if use.max() > NEAR_CONE:
                    full = True
                    log.fallbacks += 1
                else:
                    log.min_margin = min(log.min_margin, 1.0 - float(use.max()))
                    couple(F, gamma, components[:, 0])
                    if output:
                        forces, moved = linear.forces(x)
            if full:
                current = replace(fx, torque_Nm=torque, wrench_N=w,
                                  gravity_mps2=np.broadcast_to(gamma, (n, 3)).copy())
                step = follow(previous, current, state, tol, setup.fopts.max_displacement_m)
                log.full_solves += 1
                if step.converged:
                    state, previous, anchor_t = step.state, current, t
                    forces, moved = state.f, state.d
                    stop = state.stops()
                    if (gains_stop is not None and not np.array_equal(stop, gains_stop)) or \
                            scale.changed(x, gains_x, GAIN_AGE):
                        gains = StickModel.at(current, state)
                        gains_x, gains_stop = x, stop
                        linear = gains.linear()
                    elif gains_stop is None:
                        gains_stop = stop
                    linear = linear.anchored(forces, moved, x)
                    use = linear.use_of(linear.c)
                    log.min_margin = min(log.min_margin, 1.0 - float(use.max()))
                    slid = np.linalg.norm(state.sigma - sigma_rest, axis=1)
                    if log.first_slip_time_s is None and slid.max() > po.slip_tolerance_m:
                        log.first_slip_time_s = t
                        log.first_slip_clamp = int(np.argmax(slid > po.slip_tolerance_m))
                    couple(F, gamma, linear.c[:, 0])
                else:
                    held = False
                    log.lost_time_s, log.lost_angle_rad = t, theta
                    log.lost_message = step.message
                    if log.first_slip_time_s is None:  # the pad that had slid most
                        slid = np.linalg.norm(state.sigma - sigma_rest, axis=1)
                        log.first_slip_time_s, log.first_slip_clamp = t, int(np.argmax(slid))
        if output and out.k < len(out.data["held"]):
            n_ref, p_ref, _ = loop.targets.at(t)
            out.add(time_s=t, angle_rad=theta, rate_radps=omega, accel_radps2=alpha,
                    wrench_N=w, gravity_mps2=gamma, target_N=n_ref,
                    target_pressure_Pa=p_ref, forces_N=forces, Y=y,
                    valve=loop.controls(t, y)[0], slips_m=state.sigma if held else np.nan,
                    displacement=moved, held=held)

    check(0, 0.0, y0)
    method = {"Radau": Radau, "BDF": BDF}[po.integrator]
    solver = method(loop.rhs, 0.0, y0, T, rtol=rtol, atol=atol, jac=loop.jacobian,
                    max_step=cycle)
    c, total = 1, cycles * per_cycle
    while solver.status == "running":
        # the targets' window must cover the next step
        if solver.t + 2 * cycle > stream.end_s(stream.index) and stream.index < \
                stream.window_of(T):
            loop.set_targets(stream.at(stream.end_s(stream.index) + 1e-9))
        solver.step()
        if solver.status == "failed":
            raise RuntimeError(f"the integrator failed at t = {solver.t:.4f} s")
        dense = solver.dense_output()
        while c <= total and min(c * step_s, T) <= solver.t + 1e-12:
            t = min(c * step_s, T)
            check(c, t, dense(t))
            c = c + 1 if t < T else total + 1
        bar(solver.t)
    bar.close()
    return out.series(loop, po, rest), solver.nfev, log


class _Progress:
    """tqdm over simulated seconds, updated from inside the right-hand side."""

    def __init__(self, total_s: float, enabled: bool):
        self.bar = None
        if enabled:
            from tqdm.auto import tqdm

            self.bar = tqdm(total=total_s, desc="roll", bar_format=(
                "{l_bar}{bar}| {n:.1f}/{total:.1f} simulated s [{elapsed}<{remaining}]"))
        self.t = 0.0

    def __call__(self, t: float) -> None:
        if self.bar is not None and t > self.t + 0.01 * self.bar.total:
            self.bar.update(t - self.t)
            self.t = t

    def close(self):
        if self.bar is not None:
            self.bar.update(max(self.bar.total - self.t, 0))
            self.bar.close()


def roll(scenario, *, motion=None, pneumatics=None, arms=None, progress: bool = False,
         rtol: float = 1e-4, feedforward=None) -> RollResult:
    """Simulate the closed-loop roll of the scenario's part.

    Args:
        scenario: A scenario with ``part.mass_kg`` and ``load.gravity_mps2``.
        motion: Overrides of the ``[motion]`` table (e.g. ``{"rate_deg_per_s": 20}``).
        pneumatics: Overrides of the ``[pneumatics]`` table
            (e.g. ``{"valve_C_m3_per_s_Pa": 2e-8}``).
        arms: A FixtureArms to reuse.
        progress: Show a progress bar over simulated seconds.
        rtol: Relative tolerance of the integrator.
        feedforward: ``(times_s, wrench_N, gravity_mps2) -> Targets``, one row per instant:
            the controller's setpoints from elsewhere (e.g.
            :func:`twin.dynamics.feedforward.roll_feedforward`) instead of the re-solved
            optimizer; ``[pneumatics] objective = "hold"`` takes the hold setpoints.

    Raises:
        ScenarioError: a bad [motion]/[pneumatics] field or one outside the solvers' range
            (:mod:`.ranges`), no gravity, no mass.
        InfeasibleLoad: the optimizer finds no force for the dynamic load at some instant.
    """
    t0 = time.perf_counter()
    r = prepare_roll(scenario, motion=motion, pneumatics=pneumatics, arms=arms,
                     feedforward=feedforward)
    out, nfev, log = _integrate(r, scenario, rtol, progress)
    return RollResult.build(scenario, r, out, nfev, log, time.perf_counter() - t0)
