r"""The paper's discrete gradient flow (Eqs. 15 to 17) and a safeguarded variant.

Both move the entries of P, :math:`y_i = (\mu f_{iz}, t_i)`, along

.. math::

    \operatorname{vec}(\dot P) = (I - A^+ A)\operatorname{vec}(W_i P^{-2} - W_p I),

the Euclidean gradient of phi in vec(P) projected onto A vec(P) = q (Eq. 15).
Restricted to the structured blocks this is the gradient in the metric
:math:`M = \operatorname{diag}(k+1, 2, \dots, 2)` per block (each diagonal entry of
P_i repeats :math:`\mu f_{iz}` k + 1 times, each tangential entry appears twice)
projected in M onto :math:`C y = w`, with C the clamping matrix with its normal
columns divided by mu (A_e of Eq. 11):

.. math::

    d = -\big(I - M^{-1} C^T (C M^{-1} C^T)^{-1} C\big) M^{-1} \nabla_y \phi .

``paper-flow`` takes the heuristic step of Eq. 17, :math:`\alpha_k = 0.2 / \max|d|`
(the largest entry of P moves by 0.2 objective units, kN in the paper), and stops
when phi changes by less than 0.001 between iterations. Nothing keeps P positive
definite, so it checks every iterate and stops, not converged, when a step
leaves a cone. At N <= 64 it builds the paper's literal A and A+ (:mod:`.lmi`).

``safe-flow`` uses the same direction with a Barzilai-Borwein step, cut to stay
inside every cone and halved until phi decreases enough (Armijo), so phi
decreases and every P_i stays positive definite.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from ..objective import gradient, phi
from ..problem import ForceProblem
from . import native
from .backend import MethodOutcome
from .lmi import MAX_LITERAL_CONTACTS, PaperLMI

OnIterate = Callable[[int, np.ndarray, float, float], None]


class BlockFlow:
    """The flow direction of Eq. 15 per block, in P-entry coordinates y = (mu f_z, t)."""

    def __init__(self, problem: ForceProblem):
        self.problem = problem
        size = problem.size
        self.metric_inv = np.concatenate([[1.0 / size], np.full(size - 1, 0.5)])
        C = problem.G.copy()
        C[:, 0::size] /= problem.mu
        self.C = C
        minv = np.tile(self.metric_inv, problem.count)
        self.K = (minv[:, None] * C.T) @ np.linalg.inv((C * minv) @ C.T)
        self.minv = minv

    def to_y(self, x: np.ndarray) -> np.ndarray:
        y = x.copy()
        y[..., 0] *= self.problem.mu
        return y

    def to_x(self, y: np.ndarray) -> np.ndarray:
        x = y.copy()
        x[..., 0] /= self.problem.mu
        return x

    def gradient_y(self, x: np.ndarray) -> np.ndarray:
        p = self.problem
        g = gradient(x, p.mu, p.wp, p.wi)
        g[..., 0] /= p.mu
        return g

    def direction(self, x: np.ndarray) -> np.ndarray:
        """d of the module doc, (N, k + 1) in y coordinates."""
        u = self.minv * self.gradient_y(x).ravel()
        d: np.ndarray = -(u - self.K @ (self.C @ u)).reshape(x.shape)
        return d


def _objective(problem: ForceProblem, x: np.ndarray) -> float:
    return float(phi(x, problem.mu, problem.wp, problem.wi))


def paper_flow(problem: ForceProblem, x0: np.ndarray, tol: float = 1e-3, max_iter: int = 20000,
               step_size: float = 0.2, literal: bool | None = None,
               on_iterate: OnIterate | None = None) -> MethodOutcome:
    """Eqs. 15 to 17 as written.

    Args:
        problem: The problem.
        x0: Strictly feasible start, (N, k + 1) [objective unit].
        tol: Stop when |phi_{k+1} - phi_k| < tol [objective unit].
        max_iter: Iteration limit.
        step_size: The 0.2 of Eq. 17 [objective unit].
        literal: Use the paper's A and A+ (default: when N <= 64).
        on_iterate: ``on_iterate(iteration, x, phi, alpha)`` after every iteration.

    Returns:
        The outcome; its status is ``"converged"``, ``"left-cone"`` (x is then the
        last iterate inside every cone) or ``"max-iterations"``.
    """
    literal = problem.count <= MAX_LITERAL_CONTACTS if literal is None else literal
    block = BlockFlow(problem)
    lmi = PaperLMI(problem) if literal else None
    y = block.to_y(x0)
    if lmi is not None:
        v = lmi.vec(description_blocks(y))
    f = _objective(problem, x0)
    for it in range(1, max_iter + 1):
        x = block.to_x(y)
        if lmi is not None:
            vdot = lmi.flow_direction(lmi.unvec(v))
            alpha = step_size / np.abs(vdot).max()
            v_next = v + alpha * vdot
            y_next = entries_of(lmi.unvec(v_next))
        else:
            d = block.direction(x)
            alpha = step_size / np.abs(d).max()
            y_next = y + alpha * d
        x_next = block.to_x(y_next)
        f_next = _objective(problem, x_next)
        if not np.isfinite(f_next):
            margins = problem.mu * x_next[:, 0] - np.linalg.norm(x_next[:, 1:], axis=1)
            worst = int(np.argmin(margins))
            unit = problem.force_unit
            return MethodOutcome(x, f, it - 1, "left-cone", (
                f"paper-flow stepped out of the friction cone of {problem.names[worst]} at "
                f"iteration {it}: the heuristic step moves P by {step_size:g} {unit} but that "
                "clamp's cone margin was "
                f"{problem.mu * x[worst, 0] - np.linalg.norm(x[worst, 1:]):.3g} "
                f"{unit}; returning the last iterate inside every cone (phi = {f:.6g} {unit}), "
                "not converged. Use safe-flow or newton."
            ))
        if on_iterate is not None:
            on_iterate(it, x_next, f_next, alpha)
        change = abs(f_next - f)
        y, f = y_next, f_next
        if lmi is not None:
            v = v_next
        if change < tol:
            return MethodOutcome(block.to_x(y), f, it, "converged", (
                f"paper-flow converged: phi changed by {change:.3g} < {tol:g} "
                f"{problem.force_unit} at iteration {it}"
            ))
    return MethodOutcome(block.to_x(y), f, max_iter, "max-iterations", (
        f"paper-flow reached the iteration limit {max_iter} with phi still changing"
    ))


def description_blocks(y: np.ndarray) -> np.ndarray:
    """P_i from P-entry coordinates y = (mu f_z, t), (N, k + 1, k + 1)."""
    size = y.shape[-1]
    P = np.zeros(y.shape + (size,))
    idx = np.arange(size)
    P[:, idx, idx] = y[:, :1]
    P[:, size - 1, : size - 1] = y[:, 1:]
    P[:, : size - 1, size - 1] = y[:, 1:]
    return P


def entries_of(P: np.ndarray) -> np.ndarray:
    """y = (P_00, last row's tangential entries) of blocks (N, k + 1, k + 1)."""
    size = P.shape[-1]
    return np.concatenate([P[:, 0, :1], P[:, size - 1, : size - 1]], axis=1)


def newton_gap(problem: ForceProblem, x: np.ndarray) -> float:
    r"""Newton-decrement estimate of phi(x) - phi*, :math:`\tfrac12 \lambda(x)^2`, x on G x = w."""
    from .newton import newton_batch

    X, *_ = newton_batch(problem, problem.wrench[None], x[None], max_iter=1, tol=0.0)
    g = gradient(x, problem.mu, problem.wp, problem.wi)
    return float(-0.5 * (g * (X[0] - x)).sum()) if np.isfinite(X).all() else np.inf


def safe_flow(problem: ForceProblem, x0: np.ndarray, tol: float = 1e-9, max_iter: int = 100000,
              check_every: int = 20, on_iterate: OnIterate | None = None) -> MethodOutcome:
    """The flow direction of Eq. 15 with a safeguarded Barzilai-Borwein step.

    The step length is Barzilai and Borwein's s^T M s / s^T M (d_k - d_{k+1})
    (the paper's heuristic step on the first iteration), cut to 99 % of the way
    to the nearest cone boundary and halved until Armijo's decrease holds: every
    P_i stays positive definite and phi decreases at every iteration.

    Stops when the Newton-decrement estimate of the remaining gap phi - phi*
    falls below ``tol * |phi|`` (checked every ``check_every`` iterations).

    Returns:
        The outcome (``"converged"``, ``"stalled"`` or ``"max-iterations"``).
    """
    mu, wp, wi = problem.mu, problem.wp, problem.wi
    block = BlockFlow(problem)
    metric = 1.0 / block.minv.reshape(x0.shape)
    x = np.array(x0, dtype=float, copy=True)
    f = _objective(problem, x)
    d = block.direction(x)
    alpha = 0.2 / np.abs(d).max()
    for it in range(1, max_iter + 1):
        if (it - 1) % check_every == 0:
            gap = newton_gap(problem, x)
            if gap <= tol * abs(f):
                return MethodOutcome(x, f, it - 1, "converged", (
                    f"safe-flow converged: estimated gap phi - phi* = {gap:.2e} "
                    f"{problem.force_unit} <= {tol:g} |phi|"
                ))
        dx = block.to_x(d)
        slope = float((gradient(x, mu, wp, wi) * dx).sum())
        x_trial = x + alpha * dx
        f_trial = _objective(problem, x_trial)
        if not np.isfinite(f_trial):
            alpha = min(alpha, 0.99 * native.max_step_case(x, dx, mu))
            x_trial = x + alpha * dx
            f_trial = _objective(problem, x_trial)
        while f_trial > f + 1e-4 * alpha * slope:
            alpha *= 0.5
            if alpha * np.abs(dx).max() < 1e-16 * np.abs(x).max():
                return MethodOutcome(x, f, it - 1, "stalled", (
                    f"safe-flow stopped at iteration {it - 1}: no step along the flow decreases "
                    f"phi in floating point (estimated gap {newton_gap(problem, x):.2e} "
                    f"{problem.force_unit})"
                ))
            x_trial = x + alpha * dx
            f_trial = _objective(problem, x_trial)
        taken = alpha
        d_next = block.direction(x_trial)
        s = block.to_y(x_trial) - block.to_y(x)
        curvature = float((s * metric * (d - d_next)).sum())
        alpha = (float((s * metric * s).sum()) / curvature if curvature > 0
                 else 0.2 / np.abs(d_next).max())
        x, f, d = x_trial, f_trial, d_next
        if on_iterate is not None:
            on_iterate(it, x, f, taken)
    return MethodOutcome(x, f, max_iter, "max-iterations", (
        f"safe-flow reached the iteration limit {max_iter} "
        f"(estimated gap {newton_gap(problem, x):.2e} {problem.force_unit})"
    ))
