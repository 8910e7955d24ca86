r"""Newton's method for Eq. 13, exploiting the block structure (beyond the paper).

Each step solves the KKT system of the equality-constrained problem,

.. math::

    \begin{bmatrix} H & G^T \\ G & 0 \end{bmatrix}
    \begin{bmatrix} \Delta f \\ -\nu \end{bmatrix} =
    \begin{bmatrix} -\nabla\phi \\ w - G f \end{bmatrix},

with H block diagonal (one (k+1) x (k+1) block per contact), so a step costs O(N):
the 9N^2-column vec(P) of the paper is never formed. With :math:`H^{-1} = F F^T`
(F from the eigen-coordinates of each P_i, accurate next to a cone boundary) and
:math:`\Delta f = F z`, the system is a least-squares problem in z, solved through
the Householder QR factorisation :math:`(G F)^T = Q R`:

.. math::

    z = -(I - Q Q^T) F^T \nabla\phi + Q R^{-T} (w - G f), \qquad
    \nu = R^{-1}(Q^T F^T \nabla\phi + R^{-T}(w - G f)),

which keeps the digits that the normal equations (the 6 x 6 Schur complement
:math:`G H^{-1} G^T`, condition number up to 1e16 near a boundary) would lose; a
few rounds of iterative refinement on the exact residual finish the job. The step
is cut to stay inside the cones (half-way to the nearest boundary when a full step
leaves one) and, once G f = w holds, to satisfy Armijo's decrease; phi is strictly
convex, so the iterates converge quadratically to the unique optimum.

A start that does not satisfy G f = w (a warm start from another load) is
handled as an infeasible start: full steps restore equilibrium, shorter ones
shrink its residual by the factor (1 - alpha).

It stops when the relative KKT residual is below ``tol``, or right after a step whose
Newton decrement (the decrease it predicts) was below phi's rounding error: next to a cone
boundary the gradient's own rounding keeps the KKT residual above any fixed tolerance, while
the decrement still falls to rounding (``twin/native/twin_core.h``, "Stopping").

The loop is the compiled C core (``twin_newton``, :mod:`twin.solvers.native`), built at
install time: no compilation at run time, no BLAS. :func:`newton_method` is one solve (the
``newton`` method of :func:`twin.solve`); :func:`newton_batch` solves B loads that share a
fixture in one call.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from ..problem import ForceProblem
from . import native
from .backend import MethodOutcome


def newton_batch(
    problem: ForceProblem,
    wrenches: np.ndarray,
    X0: np.ndarray,
    tol: float = 1e-11,
    max_iter: int = 100,
    on_iterate: Callable[[int, np.ndarray, np.ndarray, np.ndarray], None] | None = None,
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Newton's method on B loads at once (the C core, :func:`twin.solvers.native.newton`).

    Args:
        problem: The fixture (its own load is ignored).
        wrenches: Loads w, (B, 6) [objective unit].
        X0: Starts strictly inside the cones, (B, N, k + 1) [objective unit];
            they need not satisfy G f = w.
        tol: Stop a case when its relative KKT residual is below ``tol``.
        max_iter: Iteration limit.
        on_iterate: With B = 1 only: called as ``on_iterate(iteration, X, phi, alpha)``
            for every iterate, in order, once the compiled loop has run (it may raise
            StopIteration, which then ends the run at that iterate).

    Returns:
        (X, phi, kkt, iterations, nu): solutions (B, N, k + 1), objectives (B,),
        final relative KKT residuals (B,), iterations per case (B,), and the
        multipliers nu (B, 6) with grad phi = G^T nu (so d phi* / d w = nu).
    """
    if on_iterate is not None and len(X0) != 1:
        raise ValueError("on_iterate needs a single case (B = 1)")
    run = native.newton(problem, wrenches, X0, tol=tol, max_iter=max_iter,
                        trace=on_iterate is not None)
    if on_iterate is not None:
        assert run.trace_x is not None and run.trace_step is not None
        assert run.trace_phi is not None
        for it, (xi, alpha, fi) in enumerate(zip(run.trace_x, run.trace_step, run.trace_phi), 1):
            on_iterate(it, xi[None], np.array([fi]), np.array([alpha]))
    return run.x, run.phi, run.kkt, run.iterations, run.nu


def newton_method(problem: ForceProblem, x0: np.ndarray, *, tol: float, max_iter: int,
                  on_iterate: Callable[[int, np.ndarray, float, float], None] | None
                  ) -> MethodOutcome:
    """One solve from x0 (N, k + 1), as a :class:`~twin.solvers.backend.MethodOutcome`.

    ``on_iterate(iteration, x, phi, alpha)`` sees every iterate once the compiled loop has run.
    The status is the core's: ``"converged"`` (KKT test, or the rounding floor next to a cone
    boundary, which the message names), ``"max-iterations"`` or ``"stalled"``.
    """
    run = native.newton(problem, problem.wrench[None], x0[None], tol=tol, max_iter=max_iter,
                        trace=True)
    return newton_outcome(run, tol, on_iterate)


def newton_outcome(run: native.NewtonRun, tol: float,
                   on_iterate: Callable[[int, np.ndarray, float, float], None] | None = None
                   ) -> MethodOutcome:
    """The outcome of a traced single-case run (from :func:`newton_method`, or the cold solve
    of :func:`twin.solvers.native.solve_cold`), its iterates handed to ``on_iterate`` first."""
    if on_iterate is not None and run.trace_x is not None:
        assert run.trace_step is not None and run.trace_phi is not None
        for it, (xi, alpha, fi) in enumerate(zip(run.trace_x, run.trace_step, run.trace_phi),
                                              1):
            on_iterate(it, xi, float(fi), float(alpha))
    it, kkt, status = int(run.iterations[0]), float(run.kkt[0]), native.STATUS[run.status[0]]
    if status == "converged" and kkt < tol:
        message = f"newton converged in {it} iterations: relative KKT residual {kkt:.1e} < {tol:g}"
    elif status == "converged":
        message = (f"newton converged in {it} iterations to the rounding floor: the last step "
                   f"predicted a decrease below phi's rounding error (relative KKT residual "
                   f"{kkt:.1e}, held above {tol:g} by the gradient's rounding next to a cone "
                   "boundary)")
    else:
        message = (f"newton stopped ({status}) after {it} iterations with relative KKT residual "
                   f"{kkt:.1e} >= {tol:g}")
    return MethodOutcome(run.x[0], float(run.phi[0]), it, status, message, kkt, run.nu[0])
