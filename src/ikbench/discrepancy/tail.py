"""The paper's best against our runs: a two-sided test of the minimum of m runs, with a model of
our lower tail for a best below all of them.

The paper's best of a cell is the minimum of m = 1000 runs; ours are n runs at the cut. Were
both draws of one continuous distribution, two statistics would have known null distributions:

* **too high**: J = the number of our runs below the paper's best. The j smallest of all
  n + m runs are ours with probability P(J >= j) = C(n, j) / C(n + m, j), whatever the
  distribution (exchangeability), so this side is exact and needs no model.
* **too low**: below our smallest run J = 0, which happens with probability m / (n + m) (1/2
  at n = m) under the null: no distribution-free test can reject a best below all our runs.
  A model of the lower tail can: on the log scale, the k = TAIL_SHARE x n smallest runs lie
  below the threshold u (the (k + 1)-th smallest) and their excesses u - ln x follow a
  generalized Pareto distribution (peaks over threshold). The statistic
  T = (ln our smallest - ln paper's best) / sigma, sigma the mean excess (the exponential
  tail's maximum-likelihood scale, ``scipy.stats.expon.fit``), is free of the tail's
  location and scale; its null distribution at n, m, k and the tail's shape xi is simulated
  once (:data:`NULL_DRAWS` pairs of samples drawn from the generalized Pareto law,
  ``scipy.stats.genpareto``, seeded by n, m, k and xi: the parametric bootstrap of the
  minimum of m draws with the tail refitted in every draw). xi is the maximum-likelihood
  shape of the excesses on the grid 0, XI_STEP, ..., XI_MAX (``scipy.stats.genpareto.logpdf``
  on a grid of shapes and scales, one vectorised call: the shape only picks one of these
  null distributions, and ``genpareto.fit``'s simplex costs 20-90 ms a cell): ln f_pose has
  no lower end, and a negative shape fitted to 50 excesses would end the tail at our
  smallest run, the very ceiling this test removes.

With the printed best's rounding (b +- h), "too high" is judged at b - h and "too low" at
b + h (the end most favourable to the paper), each at level alpha / 2; the best is
*consistent* when neither rejects. A cell with fewer than TAIL_MIN distinct runs among its
k + 1 smallest has no tail model and cannot be judged too low (``tail_fitted`` False).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from functools import lru_cache

import numpy as np
from scipy import stats as sps
from scipy.special import gammaln

__all__ = ["TAIL_SHARE", "TAIL_MIN", "NULL_DRAWS", "Tail", "fit_tail", "p_too_high",
           "p_too_low", "best_test"]  # fmt: skip

TAIL_SHARE = 0.05  # the lowest 5 % of our runs define the tail (50 of 1000)
TAIL_MIN = 10  # fewer distinct runs than this among the k + 1 smallest: no tail model
NULL_DRAWS = 4000
XI_STEP, XI_MAX = 0.1, 1.0
XI_GRID = np.round(np.arange(0.0, XI_MAX + XI_STEP / 2, XI_STEP), 6)
SCALE_FACTORS = np.geomspace(0.2, 2.0, 61)  # the scale's profile (the mean excess: 1)


@dataclass(frozen=True)
class Tail:
    """Our lower tail on the log scale: n runs, k of them below the threshold u, the smallest
    ln f_pose, the mean excess (scale) and the shape xi of the excesses u - ln x (scale None:
    no model)."""

    n: int
    k: int
    smallest: float
    threshold: float
    scale: float | None
    shape: float

    @property
    def fitted(self) -> bool:
        return self.scale is not None

    def scaled(self, log_scale: float) -> Tail:
        """The tail of the same runs multiplied by e^log_scale (the excesses do not change)."""
        return replace(self, smallest=self.smallest + float(log_scale),
                       threshold=self.threshold + float(log_scale))  # fmt: skip


def _k(n: int) -> int:
    return min(max(TAIL_MIN, int(round(TAIL_SHARE * n))), n - 1)


def fit_tail(column: np.ndarray) -> Tail:
    """The lower-tail model of our runs ``column`` (n,) (module docstring)."""
    logs = np.sort(np.log(np.maximum(np.asarray(column, dtype=np.float64),
                                     np.finfo(np.float64).tiny)))  # fmt: skip
    n = len(logs)
    k = _k(n)
    threshold = float(logs[k])
    excess = threshold - logs[:k]
    if len(np.unique(logs[: k + 1])) < TAIL_MIN:
        return Tail(n, k, float(logs[0]), threshold, None, 0.0)
    _, scale = sps.expon.fit(excess, floc=0.0)
    return Tail(n, k, float(logs[0]), threshold, float(scale), _shape(excess, scale))


def _shape(excess: np.ndarray, scale: float) -> float:
    """The maximum-likelihood shape of a generalized Pareto law of ``excess`` on XI_GRID, its
    scale profiled out on SCALE_FACTORS x the mean excess (one vectorised logpdf call)."""
    scales = scale * SCALE_FACTORS
    logpdf = sps.genpareto.logpdf(excess[None, None, :], XI_GRID[:, None, None], 0.0,
                                  scales[None, :, None]).sum(axis=2)  # fmt: skip
    return float(XI_GRID[int(np.argmax(logpdf.max(axis=1)))])


def p_too_high(column: np.ndarray, best: float, m: int) -> float:
    """P(J >= j) = C(n, j) / C(n + m, j), j = our runs strictly below ``best``: the exact
    p-value of a paper's best too high for m of our runs (module docstring)."""
    n = len(column)
    j = int(np.sum(np.asarray(column) < best))
    return float(np.exp(gammaln(n + 1) - gammaln(n - j + 1) - gammaln(n + m + 1)
                        + gammaln(n + m - j + 1)))  # fmt: skip


@lru_cache(maxsize=64)
def _null(n: int, m: int, k: int, shape: float) -> np.ndarray:
    """The sorted null draws of T (module docstring) at n, m, k and the tail's shape."""
    rng = np.random.default_rng([n, m, k, int(round(shape / XI_STEP))])
    draws = []
    for size in np.diff(np.linspace(0, NULL_DRAWS, 5).astype(int)):  # 4 chunks: bounded memory
        # ln f_pose = -(a generalized Pareto variable): its lower tail is the law's upper tail
        ours = -sps.genpareto.rvs(shape, size=(size, n), random_state=rng)
        theirs = -sps.genpareto.rvs(shape, size=(size, m), random_state=rng).max(axis=1)
        low = np.sort(np.partition(ours, k, axis=1)[:, : k + 1], axis=1)
        scale = np.mean(low[:, k : k + 1] - low[:, :k], axis=1)
        draws.append((low[:, 0] - theirs) / scale)
    return np.sort(np.concatenate(draws))


def p_too_low(tail: Tail, best: float, m: int) -> float:
    """The parametric-bootstrap p-value of a paper's best too low for m of our runs: the
    share of null draws of T at least the observed one (1 without a tail model)."""
    if not tail.fitted:
        return 1.0
    if best <= 0.0:
        return 1.0 / (NULL_DRAWS + 1)
    observed = (tail.smallest - math.log(best)) / tail.scale
    null = _null(tail.n, int(m), tail.k, tail.shape)
    above = len(null) - int(np.searchsorted(null, observed, side="left"))
    return (1 + above) / (1 + len(null))


def best_test(tail: Tail, column: np.ndarray, best: float, half_unit: float, m: int,
              alpha: float) -> dict:  # fmt: skip
    """The two-sided test of the printed best (module docstring): p_too_high (at best - half
    unit), p_too_low (at best + half unit), best_too_high, best_too_low, best_consistent,
    best_below_all (the printed best below every run of ours: the ceiling case of a test
    without a tail model), tail_fitted."""
    high = p_too_high(column, best - half_unit, m)
    low = p_too_low(tail, best + half_unit, m)
    too_high, too_low = high < alpha / 2, low < alpha / 2
    return {"p_too_high": high, "p_too_low": low, "best_too_high": bool(too_high),
            "best_too_low": bool(too_low), "best_consistent": not (too_high or too_low),
            "best_below_all": bool(best + half_unit < float(np.min(column))),
            "tail_fitted": tail.fitted}  # fmt: skip
