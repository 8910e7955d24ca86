r"""How sure a Monte Carlo share is, and how many samples a scenario program needs.

**Clopper-Pearson.** With k of n samples held, the one-sided lower confidence bound at level
:math:`1 - \alpha` on the holding probability is the p at which k or more successes are as
unlikely as :math:`\alpha`:

.. math:: L = \inf\{p : P(X \ge k \mid n, p) \ge \alpha\}, \qquad X \sim \mathrm{Bin}(n, p),

found here by bisection on the binomial tail (it equals the beta quantile
:math:`B^{-1}(\alpha; k, n - k + 1)`, which the tests check against scipy). L = 0 when k = 0.

**Scenario approach** (Campi and Garatti 2008; Calafiore and Campi 2006). A convex program
in d decision variables whose constraints are imposed on N independent samples of the
uncertainty has a solution that violates a new sample with probability at most
:math:`\epsilon`, with confidence at least :math:`1 - \beta`, when

.. math:: \sum_{i=0}^{d-1} \binom{N}{i} \epsilon^i (1 - \epsilon)^{N - i} \le \beta,

for which :math:`N \ge \frac{2}{\epsilon}\left(\ln\frac{1}{\beta} + d\right)` suffices (the
explicit bound). :func:`scenario_sample_size` gives both.
"""

from __future__ import annotations

import math

from scipy import stats


def _tail(k: int, n: int, p: float) -> float:
    """P(X >= k), X ~ Bin(n, p)."""
    return float(stats.binom.sf(k - 1, n, p))


def clopper_pearson_lower(held: int, samples: int, confidence: float = 0.95) -> float:
    """The one-sided lower confidence bound on the holding probability [-].

    Args:
        held: k, the samples held.
        samples: n.
        confidence: 1 - alpha.
    """
    k, n = int(held), int(samples)
    if not 0 <= k <= n or n <= 0:
        raise ValueError(f"need 0 <= held <= samples and samples > 0 (got {k} of {n})")
    if k == 0:
        return 0.0
    alpha = 1.0 - confidence
    lo, hi = 0.0, 1.0
    for _ in range(200):  # P(X >= k) rises with p: bisect for P = alpha
        mid = 0.5 * (lo + hi)
        if _tail(k, n, mid) < alpha:
            lo = mid
        else:
            hi = mid
        if hi - lo < 1e-15:
            break
    return 0.5 * (lo + hi)


def scenario_sample_size(epsilon: float, beta: float, dimension: int) -> tuple[int, int]:
    """(the least N of the binomial condition, the explicit bound's N) for violation
    probability ``epsilon``, confidence 1 - ``beta`` and ``dimension`` decision variables."""
    d = int(dimension)

    def violated(N):
        return float(stats.binom.cdf(d - 1, N, epsilon))

    explicit = math.ceil(2.0 / epsilon * (math.log(1.0 / beta) + d))
    lo, hi = d, explicit
    while violated(hi) > beta:
        hi *= 2
    while hi - lo > 1:
        mid = (lo + hi) // 2
        lo, hi = (mid, hi) if violated(mid) > beta else (lo, mid)
    return hi, explicit
