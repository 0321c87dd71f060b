"""Sampling noise of a cell's summary: bootstrap replicates of mean and std, and intervals.

Runs are resampled within a cell as multinomial count vectors W (B, n) (row b: how often each
run is drawn in replicate b), so every replicate's mean and std over all iterations at once is
a matrix product, W @ values / n, with no Python loop over replicates. The same W is used for
every row scored on a cell (the rows share run indices), which makes differences between rows
paired by run. The paper's own sampling error and its printed rounding widen our interval
before "explained" is decided (:func:`widened_interval`, :func:`inside`).

Shapes: values (n, T + 1) runs x iterations; replicates (B, T + 1).
"""

from __future__ import annotations

import numpy as np

__all__ = [
    "bootstrap_counts",
    "replicate_moments",
    "percentile_interval",
    "widened_interval",
    "paper_interval",
    "inside",
]


def bootstrap_counts(rng: np.random.Generator, replicates: int, n: int) -> np.ndarray:
    """(replicates, n) multinomial counts of n draws with replacement from n runs; row 0 is
    the sample itself (all ones), so replicate 0 is the point estimate."""
    if replicates < 1 or n < 2:
        raise ValueError(
            f"bootstrap_counts needs replicates >= 1 and n >= 2, got {replicates}, {n}"
        )
    counts = rng.multinomial(n, np.full(n, 1.0 / n), size=replicates).astype(np.float64)
    counts[0] = 1.0
    return counts


def replicate_moments(counts: np.ndarray, values: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(mean, std with ddof 1) of every column of values (n, T + 1) in every replicate of
    counts (B, n): two arrays (B, T + 1)."""
    n = values.shape[0]
    mean = counts @ values / n
    square = counts @ (values * values) / n
    var = np.maximum(square - mean * mean, 0.0) * (n / (n - 1))
    return mean, np.sqrt(var)


def percentile_interval(replicates: np.ndarray, alpha: float, axis: int = 0):
    """(low, high) percentile interval of level 1 - alpha along ``axis``."""
    low, high = np.quantile(replicates, [alpha / 2, 1 - alpha / 2], axis=axis)
    return low, high


def widened_interval(point, low, high, paper_se, z: float):
    """Our interval [low, high] around ``point`` widened by z x the paper's standard error (of
    the same quantity at its own n), each side combined in quadrature."""
    point, low, high = (np.asarray(x, dtype=np.float64) for x in (point, low, high))
    extra = (z * np.asarray(paper_se, dtype=np.float64)) ** 2
    return point - np.sqrt((point - low) ** 2 + extra), point + np.sqrt((high - point) ** 2 + extra)


def paper_interval(value, half_unit: float):
    """ln of the paper's printed value +- half a unit of its last digit, (low, high); the low
    end is floored at a tenth of the value (a printed 0.000 has no logarithm)."""
    value = np.asarray(value, dtype=np.float64)
    return np.log(np.maximum(value - half_unit, value / 10)), np.log(value + half_unit)


def inside(interval, target) -> np.ndarray:
    """Whether two intervals (low, high) overlap (a point is an interval of width 0)."""
    return (np.asarray(interval[0]) <= np.asarray(target[1])) & (
        np.asarray(target[0]) <= np.asarray(interval[1])
    )
