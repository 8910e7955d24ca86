r"""Starts from the fixture's squeeze (closed form) and from the max-margin cone program.

:func:`squeeze_start` is the default start of a fixture with force closure: the
least-norm balancing force plus the squeeze :attr:`~twin.problem.ForceProblem.squeeze`
scaled until every cone holds (:func:`closure_start`, batched for many loads at once).
:func:`cone_start` is the start of every other fixture, and its verdict: the answer of
:func:`twin.feasibility.max_margin`, strictly inside every cone with a margin of about
5 % of the load per clamp, or :class:`~twin.errors.InfeasibleLoad`.
"""

from __future__ import annotations

import numpy as np

from ..contact import cone_margin
from ..errors import InfeasibleLoad, SolverError
from ..problem import ForceProblem
from .base import Start, project_to_equilibrium

WEAK_CLOSURE = 1e-3
"""Squeezes whose smallest cone margin is below this share of their largest force barely
close the fixture (friction just above what closure needs): the start added to the load
would be huge, so such fixtures start from the cone program for the load itself."""


def squeeze_start(problem: ForceProblem) -> Start:
    """G^+ w plus the fixture's squeeze until every cone holds; needs force closure.

    For a weak squeeze (:data:`WEAK_CLOSURE`) the max-margin start of the load itself is
    used when the cone program finds one (its ``method`` is then ``"cone"``).
    """
    squeeze = problem.squeeze
    if squeeze is None:
        raise SolverError(
            "the closure start needs force closure (an internal squeeze strictly inside every "
            "cone); this fixture has none: use the cone start"
        )
    if cone_margin(squeeze, problem.mu).min() < WEAK_CLOSURE * np.abs(squeeze).max():
        try:
            return cone_start(problem)
        except InfeasibleLoad:
            pass  # the program cannot resolve so thin a margin; the squeeze still holds
    x = closure_start(problem, problem.wrench[None], squeeze)[0]
    return Start(x, float(cone_margin(x, problem.mu).min()), "closure")


def cone_start(problem: ForceProblem) -> Start:
    """The max-margin start; raises :class:`~twin.errors.InfeasibleLoad` if none exists."""
    from ..feasibility import infeasibility, max_margin

    x, margin, _ = max_margin(problem)
    if x is not None:
        # clarabel's equality holds to ~1e-9; Newton wants G f = w to rounding.
        x = project_to_equilibrium(problem, x)
    if x is None or cone_margin(x, problem.mu).min() <= 0:
        raise infeasibility(problem)
    return Start(x, margin, "cone")


def closure_start(problem: ForceProblem, wrenches: np.ndarray, squeeze: np.ndarray) -> np.ndarray:
    r"""Batched strictly feasible starts :math:`x_p + \beta x_c` for many loads.

    :math:`x_p = G^+ w` balances each load and the internal force :math:`x_c`
    (``squeeze``: G x_c = 0, strictly inside every cone) is added until every
    contact is inside: :math:`\beta` is twice the smallest value that reaches
    all cones. The margin is concave in beta with a positive limiting slope, so
    at twice the crossing point it is positive.

    Args:
        problem: The fixture.
        wrenches: Loads w, (B, 6) [objective unit].
        squeeze: Internal force x_c, (N, k + 1) [objective unit].

    Returns:
        Starts, (B, N, k + 1) [objective unit]; beta also adds 1e-6 max |x_p| of each load.
    """
    from ..closure import closure_start as compiled  # the C core (twin_closure_start)

    return compiled(problem, wrenches, squeeze)
