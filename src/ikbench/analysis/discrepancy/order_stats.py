"""The paper's best as a held-out statistic: how likely is the minimum of m of our runs to be at
least the paper's best?

The paper's best of a cell is the minimum of m = 1000 runs. If its runs came from our
distribution F, that minimum b satisfies P(min of m draws >= b) = S(b)^m with S = 1 - F(b-),
which is uniform on (0, 1) for continuous F: a value near 0 says the paper's best is lower than
ours would be, near 1 higher. Two estimators of S(b)^m from our n runs (k of them >= b):

* :func:`min_survival_unbiased` (n >= m): C(k, m) / C(n, m), the U-statistic of the kernel
  prod 1[x_i >= b] over m distinct runs, unbiased for S(b)^m. At n = m it is 0 or 1.
* :func:`min_survival_posterior` (any n): the posterior mean of S^m under the Jeffreys prior
  S ~ Beta(1/2, 1/2) with k of n successes, E[S^m] = B(a + m, c) / B(a, c), a = k + 1/2,
  c = n - k + 1/2: the posterior predictive probability that m fresh runs all end >= b. It is
  smooth in k (never 0/1 at n = m) and includes our own sampling noise; the best test of
  :mod:`~ikbench.analysis.discrepancy.tail` uses it where our runs reach the paper's best.

Neither scipy nor statsmodels has either (scipy's hypergeom gives the ratio only as a pmf
value at a corner, and the Beta-moment would need betaln anyway), so both are a few lines of
gammaln here. Shapes: ``values`` (n, ...) runs along axis 0; ``threshold`` broadcasts with the
trailing shape; results have the trailing shape.
"""

from __future__ import annotations

import numpy as np
from scipy.special import betaln, gammaln

__all__ = [
    "count_at_least",
    "min_survival_unbiased",
    "min_survival_posterior",
]


def count_at_least(values, threshold) -> np.ndarray:
    """Number of runs (axis 0) with value >= threshold; for values (n,) every threshold is
    compared with all n runs."""
    values = np.asarray(values, dtype=np.float64)
    threshold = np.asarray(threshold, dtype=np.float64)
    if values.ndim == 1:
        values = values.reshape(values.shape + (1,) * threshold.ndim)
    return np.sum(values >= threshold, axis=0)


def _check_m(m: int) -> int:
    if int(m) != m or m < 1:
        raise ValueError(f"m (the paper's runs per cell) must be an integer >= 1, got {m}")
    return int(m)


def min_survival_unbiased(values, threshold, m: int) -> np.ndarray:
    """C(k, m) / C(n, m): unbiased estimate of P(min of m runs >= threshold); needs n >= m."""
    m = _check_m(m)
    n = np.asarray(values).shape[0]
    if n < m:
        raise ValueError(f"min_survival_unbiased needs at least m = {m} runs, got {n}")
    k = count_at_least(values, threshold).astype(np.float64)
    safe = np.maximum(k, m)
    log_ratio = gammaln(safe + 1) - gammaln(safe - m + 1) - gammaln(n + 1) + gammaln(n - m + 1)
    return np.where(k >= m, np.exp(log_ratio), 0.0)


def min_survival_posterior(values, threshold, m: int, n: int | None = None) -> np.ndarray:
    """Posterior mean of S(threshold)^m under a Jeffreys prior (module docstring).

    ``values`` are runs along axis 0; or pass counts k as ``values`` with ``n`` given.
    """
    m = _check_m(m)
    if n is None:
        n = np.asarray(values).shape[0]
        k = count_at_least(values, threshold).astype(np.float64)
    else:
        k = np.asarray(values, dtype=np.float64)
    a, c = k + 0.5, n - k + 0.5
    return np.exp(betaln(a + m, c) - betaln(a, c))
