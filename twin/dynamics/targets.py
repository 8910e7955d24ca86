r"""The optimizer re-solved along the roll: force targets and their pressures, then interpolated.

At the re-solve instants :math:`t_k = k / f_\text{opt}` the optimizer takes the dynamic wrench
:math:`w(t_k)` (Newton-Euler, :mod:`.wrench`) and returns the force targets; each solve starts
from the previous one (warm start). The Eq. 14 objective runs through the batched Newton
iteration (``newton_batch``) in chunks, each chunk warm-started from the last solution of the
one before; a hardware-aware objective (``paper-limited``, ``min-pressure``, issue 10) runs
through :func:`twin.pipeline.run` one instant after the other. The inverse twin then gives each
target's pressure (``statics_batch``, with the arms' weight in the rotated gravity), scaled by
``target_scale`` with the normal targets. Between instants the controller's setpoints follow a
cubic spline through the samples (smooth, so the stiff integrator meets no kink every sample).

**Streaming** (:class:`TargetStream`): a long roll's instants are solved window by window
(``WINDOW`` instants, each window's spline on ``OVERLAP`` more instants at both ends, its
first solves warm-started from the last of the window before), so the memory does not grow
with the roll's duration. A cubic spline's dependence on far knots decays by 2 - sqrt(3) per
knot, so over the overlap the windowed splines equal the whole roll's to rounding.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.interpolate import CubicSpline

from ..errors import InfeasibleLoad

CHUNK = 64
WINDOW = 2048
"""Instants per target window (20 s at the default 100 Hz)."""
OVERLAP = 32
"""Extra instants at both ends of a window's spline: (2 - sqrt(3))^32 ~ 1e-18."""


@dataclass(frozen=True)
class Targets:
    """Targets at the re-solve instants and their splines.

    Attributes:
        times_s: t_k, (K,) [s].
        forces_N: Target force of each clamp, object frame, (K, N, 3) [N].
        normal_N: Target normal forces x target_scale, (K, N) [N].
        pressure_Pa: The inverse twin's gauge pressures for them, (K, N) [Pa] (at least 0).
        return_chamber: Where a target needs the return chamber (not modelled), (K, N) bool.
        iterations: Newton iterations per instant, (K,).
    """

    times_s: np.ndarray
    forces_N: np.ndarray
    normal_N: np.ndarray
    pressure_Pa: np.ndarray
    return_chamber: np.ndarray
    iterations: np.ndarray

    def __post_init__(self):
        both = CubicSpline(self.times_s, np.concatenate([self.normal_N, self.pressure_Pa], axis=1))
        object.__setattr__(self, "_both", both)
        object.__setattr__(self, "_rate", both.derivative())

    def squeezed(self, squeeze_Pa: float, normal_per_Pa: np.ndarray) -> Targets:
        """The same targets with ``squeeze_Pa`` added to every pressure and its normal force
        (``normal_per_Pa`` (N,) [N/Pa], the arms' gain) to every normal target."""
        if squeeze_Pa == 0:
            return self
        return Targets(self.times_s, self.forces_N, self.normal_N + normal_per_Pa * squeeze_Pa,
                       self.pressure_Pa + squeeze_Pa, self.return_chamber, self.iterations)

    def at(self, t):
        """(normal targets (N,) [N], pressures (N,) [Pa], their rate (N,) [Pa/s]) at t [s]."""
        n = self.normal_N.shape[1]
        both, rate = self._both(t), self._rate(t)
        return both[..., :n], both[..., n:], rate[..., n:]


def _solve_paper(problem, wrenches_N: np.ndarray, start=None):
    """Eq. 14 at every load (K, 6) [N, N m]: (forces (K, N, 3) [N], iterations (K,), the last
    solution in the problem's units, to warm-start the next window). ``start``: the solution
    before the first load (None: the first is solved from the problem's own start)."""
    from ..feasibility import internal_force
    from ..initial.cone import closure_start
    from ..solvers import solve
    from ..solvers.newton import newton_batch

    K = len(wrenches_N)
    if start is None:
        first = solve(problem.with_load(wrenches_N[0]))
        start, first_its, begin = first.x, first.iterations, 1
    else:
        first_its, begin = 0, 0
    X = np.empty((K,) + np.shape(start))
    its = np.zeros(K, dtype=int)
    if begin:
        X[0], its[0] = start, first_its
    last = start
    squeeze = internal_force(problem)
    for lo in range(begin, K, CHUNK):
        hi = min(lo + CHUNK, K)
        w = wrenches_N[lo:hi] / problem.scale
        X0 = np.broadcast_to(last, (hi - lo,) + np.shape(last)).copy()
        Xk, _, kkt, it, _ = newton_batch(problem, w, X0)
        bad = ~np.isfinite(kkt) | (kkt > 1e-6)
        if bad.any():  # far from the warm start: the fixture's own start
            X0b = closure_start(problem, w[bad], squeeze)
            Xk[bad], _, kkt_b, it[bad], _ = newton_batch(problem, w[bad], X0b)
            if (~np.isfinite(kkt_b) | (kkt_b > 1e-6)).any():
                k = lo + int(np.flatnonzero(bad)[0])
                raise InfeasibleLoad(
                    f"the optimizer finds no force holding the dynamic load at re-solve {k}",
                    wrench_N=wrenches_N[k], unbalanced_wrench_N=np.zeros(6), min_mu=np.inf,
                    mu=problem.mu)
        X[lo:hi], its[lo:hi] = Xk, it
        last = Xk[-1]
    return problem.to_object_frame(X), its, last


def _solve_objective(scenario, arms, wrenches_N, gravity, objective, init=None):
    """A hardware-aware objective at every load, one after the other: (forces (K, N, 3) [N],
    iterations (K,), the last result to warm-start the next window)."""
    from ..pipeline import run

    forces, its = [], []
    for w, g in zip(wrenches_N, gravity):
        outcome = run(scenario, wrench_N=w, gravity_mps2=g, arms=arms, objective=objective,
                      init=init)
        if not outcome.feasible:
            raise outcome.infeasible
        forces.append(outcome.result.forces_N)
        its.append(outcome.result.iterations)
        init = outcome.result
    return np.array(forces), np.array(its), init


def dynamic_targets(scenario, arms, times_s, wrenches_N, gravity_mps2, objective: str,
                    target_scale: float, start=None, problem=None) -> Targets:
    """Targets at the instants ``times_s`` (K,) for loads (K, 6) [N, N m] and gravity (K, 3).

    ``start``: the solution before the first instant (warm start; see :class:`TargetStream`);
    the solution after the last is ``Targets.last``."""
    problem = scenario.problem() if problem is None else problem
    if objective == "paper":
        forces, its, last = _solve_paper(problem, np.asarray(wrenches_N, dtype=float), start)
    else:
        forces, its, last = _solve_objective(scenario, arms, wrenches_N, gravity_mps2,
                                             objective, start)
    normal = np.einsum("mk,tmk->tm", problem.frames.normals, forces)
    statics = arms.statics_batch(target_scale * forces, np.asarray(gravity_mps2, dtype=float))
    back = ~statics.clamping_chamber
    pressure = np.where(back, 0.0, statics.pressure_Pa)
    out = Targets(np.asarray(times_s, dtype=float), forces, target_scale * normal, pressure,
                  back, its)
    object.__setattr__(out, "last", last)
    return out


class TargetStream:
    """The targets of a whole roll, solved window by window (module doc).

    Args:
        scenario, arms: What is rolled.
        wrench_of: t (K,) [s] -> (w (K, 6) [N, N m], gravity (K, 3) [m/s^2]), the dynamic load.
        duration_s: The roll's duration [s]; instants at k / rate_Hz and at the end.
        rate_Hz: The re-solve rate.
        objective, target_scale: As :func:`dynamic_targets`.
        squeeze_Pa, normal_per_Pa: The squeeze added to every window (:meth:`Targets.squeezed`);
            ``normal_per_Pa`` may be set later (before the second window).
        feedforward: ``(times (K,), w (K, 6), gravity (K, 3)) -> Targets`` (one row per
            instant), the setpoints from elsewhere instead of the optimizer (the hold
            setpoints, :mod:`twin.dynamics.feedforward`); None: the optimizer.
    """

    def __init__(self, scenario, arms, wrench_of, duration_s: float, rate_Hz: float,
                 objective: str, target_scale: float, squeeze_Pa: float = 0.0,
                 window: int = WINDOW, overlap: int = OVERLAP, feedforward=None):
        self.scenario, self.arms, self.wrench_of = scenario, arms, wrench_of
        self.duration_s, self.dt = float(duration_s), 1.0 / rate_Hz
        self.objective, self.target_scale, self.squeeze_Pa = objective, target_scale, squeeze_Pa
        self.normal_per_Pa = None
        self.feedforward = feedforward
        self.window, self.overlap = window, overlap
        self.count = int(np.ceil(self.duration_s / self.dt - 1e-9)) + 1  # instants
        self.problem = scenario.problem()
        self.index = -1
        self.current = None
        self._cache = None  # (first instant, Targets) of the window solved last
        self.solves = 0  # instants solved
        self.peak_pressure_Pa = None  # the largest pressure setpoint of each clamp so far
        self.return_chamber = None  # a target needed the return chamber (not modelled)

    def time(self, k):
        """t_k [s] of instants k (the last one at the roll's end)."""
        return np.minimum(np.asarray(k) * self.dt, self.duration_s)

    def window_of(self, t: float) -> int:
        return min(int(t / (self.window * self.dt)), max(self.count - 2, 0) // self.window)

    def end_s(self, index: int) -> float:
        """The end of window ``index``'s validity [s]."""
        last = index >= max(self.count - 2, 0) // self.window
        return self.duration_s if last else (index + 1) * self.window * self.dt

    def at(self, t: float) -> Targets:
        """The window valid at t [s] (solved when first needed). Windows only go forward: a t
        before the current window's start is within its overlap."""
        index = self.window_of(t)
        if index > self.index:
            for k in range(self.index + 1, index + 1):
                self.current, self.index = self._solve(k), k
        return self.current

    def set_gain(self, normal_per_Pa) -> Targets:
        """The arms' normal force per pascal (N,) [N/Pa], known once the fixture is at rest:
        the squeeze's normal force; the current window squeezed again."""
        self.normal_per_Pa = np.asarray(normal_per_Pa, dtype=float)
        if self._cache is not None:
            self.current = self._cache[1].squeezed(self.squeeze_Pa, self.normal_per_Pa)
        return self.current

    def _solve(self, index: int) -> Targets:
        lo = max(index * self.window - self.overlap, 0)
        hi = min((index + 1) * self.window + self.overlap + 1, self.count)
        k = np.arange(lo, hi)
        parts, start, first = [], None, lo
        if self._cache is not None:
            c0, cached = self._cache
            keep = k[(k >= c0) & (k < c0 + len(cached.times_s))]
            if len(keep):
                a, b = keep[0] - c0, keep[-1] - c0 + 1
                parts.append(_slice(cached, a, b))
                # the windows advance by one: the overlap ends at the last instant solved
                first, start = keep[-1] + 1, getattr(cached, "last", None)
            elif k[0] == c0 + len(cached.times_s):
                start = cached.last
        if first < hi:
            todo = np.arange(first, hi)
            w, gamma = self.wrench_of(self.time(todo))
            if self.feedforward is not None:
                fresh = self.feedforward(self.time(todo), w, gamma)
            else:
                fresh = dynamic_targets(self.scenario, self.arms, self.time(todo), w, gamma,
                                        self.objective, self.target_scale, start, self.problem)
            self.solves += len(todo)
            parts.append(fresh)
        raw = _join(parts)
        self._cache = (lo, raw)
        self._peaks(raw)
        if self.squeeze_Pa and self.normal_per_Pa is not None:
            return raw.squeezed(self.squeeze_Pa, self.normal_per_Pa)
        return raw

    def _peaks(self, raw: Targets) -> None:
        peak = raw.pressure_Pa.max(axis=0) + self.squeeze_Pa
        back = raw.return_chamber.any(axis=0)
        if self.peak_pressure_Pa is None:
            self.peak_pressure_Pa, self.return_chamber = peak, back
        else:
            self.peak_pressure_Pa = np.maximum(self.peak_pressure_Pa, peak)
            self.return_chamber = self.return_chamber | back


def _slice(t: Targets, a: int, b: int) -> Targets:
    return Targets(t.times_s[a:b], t.forces_N[a:b], t.normal_N[a:b], t.pressure_Pa[a:b],
                   t.return_chamber[a:b], t.iterations[a:b])


def _join(parts: list[Targets]) -> Targets:
    if len(parts) == 1:
        return parts[0]
    cat = lambda name: np.concatenate([getattr(p, name) for p in parts])
    out = Targets(cat("times_s"), cat("forces_N"), cat("normal_N"), cat("pressure_Pa"),
                  cat("return_chamber"), cat("iterations"))
    object.__setattr__(out, "last", getattr(parts[-1], "last", None))
    return out
