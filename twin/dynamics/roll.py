"""``twin.roll(scenario)``: the closed-loop roll, integrated with a stiff solver.

Orchestration of the pure core: options and profile (:mod:`.options`, :mod:`.profile`), the
dynamic wrench along the roll (:mod:`.wrench`), the optimizer re-solved at its rate
(:mod:`.targets`), the forward equilibrium at rest and its stick model (:mod:`twin.forward`,
:mod:`.stick`), the closed loop (:mod:`.plant`) through ``scipy.integrate.solve_ivp`` (Radau:
implicit, L-stable, for the stiff pistons and chambers), then the outputs sampled at the
output instants, where the forward twin (nonlinear arms, Coulomb) follows the fixture from
sample to sample (:mod:`.result`). No I/O.
"""

from __future__ import annotations

import time
from dataclasses import dataclass

import numpy as np

from ..arm import FixtureArms
from ..arm.compliance import actuator_torque_Nm
from ..forward import forward_fixture, forward_options, solve_forward
from .options import motion_options, pneumatic_options
from .plant import ClampHardware, ClosedLoop, RotatedGravity
from .profile import profile_from_options
from .result import RollResult, sample_outputs
from .stick import StickModel
from .targets import dynamic_targets
from .wrench import scenario_roll_wrench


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


def _integrate(loop, y0, samples, po, fx, rest, profile, scenario, mo, fopts, rtol, progress):
    """One stiff integration of the loop; whenever a step passes a sample, the state there
    (dense output) goes to the forward twin, one incremental step to the new torques, gravity
    and load; its delivered normal forces update the load-cell coupling from then on (within a
    step of the sample, as a digital controller's delay). Returns (outputs, right-hand sides)."""
    from dataclasses import replace

    from scipy.integrate import BDF, Radau

    from ..forward.hold import force_scale_N
    from ..forward.newton import follow

    n = loop.n
    theta, omega, alpha = profile(samples)
    w, gamma = scenario_roll_wrench(scenario, mo, theta, omega, alpha)
    K = len(samples)
    Y = np.empty((K, len(y0)))
    forces = np.full((K, n, 3), np.nan)
    slips, moved = np.full((K, n, 2), np.nan), np.full((K, 6), np.nan)
    held = np.zeros(K, dtype=bool)
    atol = np.concatenate([np.full(n, 1.0), np.full(n, 0.1), np.full(n, 1e-3), np.full(n, 1.0)])
    tol = fopts.tolerance * force_scale_N(fx)
    state, previous = rest.state, fx
    bar = _Progress(profile.duration_s, progress)

    def check(k, y):
        nonlocal state, previous
        Y[k] = y
        if k and not held[k - 1]:
            return
        current = replace(fx, torque_Nm=y[n:2 * n] * loop.hw.moment_arm_m, wrench_N=w[k],
                          gravity_mps2=np.broadcast_to(gamma[k], (n, 3)).copy())
        out = follow(previous, current, state, tol, fopts.max_displacement_m)
        if out.converged:
            state, previous, held[k] = out.state, current, True
            forces[k], slips[k], moved[k] = state.f, state.sigma, state.d
            delivered = np.einsum("mk,mk->m", fx.normals, state.f)
            loop.coupling_N = delivered - (loop.normal(samples[k], y[n:2 * n]) - loop.coupling_N)

    check(0, y0)
    method = {"Radau": Radau, "BDF": BDF}[po.integrator]
    solver = method(loop.rhs, 0.0, y0, profile.duration_s, rtol=rtol, atol=atol,
                    jac=loop.jacobian, max_step=1.0 / po.sample_Hz)
    k = 1
    while solver.status == "running" and k < K:
        solver.step()
        if solver.status == "failed":
            raise RuntimeError(f"the integrator failed at t = {solver.t:.4f} s")
        dense = solver.dense_output()
        while k < K and samples[k] <= solver.t + 1e-12:
            check(k, dense(samples[k]))
            k += 1
        bar(solver.t)
    bar.close()
    return sample_outputs(loop, samples, Y, w, gamma, theta, omega, alpha, forces, slips, moved,
                          held, po, rest), solver.nfev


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


@dataclass(frozen=True)
class RollSetup:
    """A roll ready to integrate (:func:`prepare_roll`): the validated options ``mo``, ``po``,
    the profile, the forward twin's fixture ``fx`` and ``rest`` at the first targets and its
    options ``fopts``, the closed ``loop`` (:class:`~.plant.ClosedLoop`), its initial state
    ``y0`` (4N,) and the output instants ``samples`` [s]."""

    mo: object
    po: object
    profile: object
    fopts: object
    fx: object
    rest: object
    loop: ClosedLoop
    y0: np.ndarray
    samples: np.ndarray


def prepare_roll(scenario, *, motion=None, pneumatics=None, arms=None,
                 feedforward=None) -> RollSetup:
    """Everything :func:`roll` integrates (same arguments): options, profile, the re-solved
    targets, the forward twin at rest and its stick model, the closed loop and its state."""
    mo = motion_options(scenario, **(motion or {}))
    po = pneumatic_options(scenario, **(pneumatics or {}))
    arms = arms or FixtureArms.from_scenario(scenario)
    profile = profile_from_options(mo)
    dt = 1.0 / po.optimizer_rate_Hz
    times = np.append(np.arange(0.0, profile.duration_s, dt), profile.duration_s)
    theta, omega, alpha = profile(times)
    w, gamma = scenario_roll_wrench(scenario, mo, theta, omega, alpha)
    objective = po.objective or scenario.objective.kind
    if feedforward is None and objective == "hold":  # the hold setpoints (twin.setpoints)
        from ..setpoints.feedforward import roll_feedforward

        feedforward = roll_feedforward(scenario, arms, motion=motion)
    if feedforward is not None:  # setpoints from elsewhere: (times, theta, w, gamma) -> Targets
        targets = feedforward(times, theta, w, gamma)
    else:
        targets = dynamic_targets(scenario, arms, times, w, gamma, objective, po.target_scale)

    # the fixture at rest at the first targets' pressures: the forward twin, then its stick model
    rows = arms.arrays
    p_ref0 = targets.pressure_Pa[0] + po.squeeze_Pa
    torque0 = actuator_torque_Nm(rows, p_ref0)
    fopts = forward_options(scenario)
    fx = forward_fixture(scenario, arms, torque0, w[0], gamma[0], fopts)
    fx, _, rest = solve_forward(fx, fopts)
    stick = StickModel.at(fx, rest.state)
    hw = _hardware(arms, stick, po)
    targets = targets.squeezed(po.squeeze_Pa, hw.normal_per_Pa)

    gravity_of = RotatedGravity(np.asarray(scenario.load.gravity_mps2, dtype=float))
    loop = ClosedLoop(hw, po, profile, stick, targets, gravity_of)
    F0 = rows.efficiency * rows.clamp_area_m2 * p_ref0
    loop.F_ref = F0
    p0 = p_ref0 + po.breakaway_pressure_Pa / rows.efficiency + po.atmosphere_Pa
    y0 = np.concatenate([p0, F0, np.zeros(rows.count),
                         np.full(rows.count, po.breakaway_pressure_Pa / rows.efficiency)])
    samples = np.append(np.arange(0.0, profile.duration_s, 1.0 / po.sample_Hz),
                        profile.duration_s)
    return RollSetup(mo, po, profile, fopts, fx, rest, loop, y0, samples)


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
        feedforward: ``(times_s, theta_rad, wrench_N, gravity_mps2) -> Targets``: the
            controller's setpoints from elsewhere (e.g.
            :func:`twin.setpoints.feedforward.roll_feedforward`) instead of the re-solved
            optimizer; ``[pneumatics] objective = "hold"`` takes the hold setpoints.

    Raises:
        ScenarioError: a bad [motion]/[pneumatics] field, no gravity, no mass.
        InfeasibleLoad: the optimizer finds no force for the dynamic load at some instant.
    """
    t0 = time.perf_counter()
    r = prepare_roll(scenario, motion=motion, pneumatics=pneumatics, arms=arms,
                     feedforward=feedforward)
    out, nfev = _integrate(r.loop, r.y0, r.samples, r.po, r.fx, r.rest, r.profile, scenario,
                           r.mo, r.fopts, rtol, progress)
    return RollResult.build(scenario, r.mo, r.po, out, r.rest, nfev, r.profile,
                            time.perf_counter() - t0)
