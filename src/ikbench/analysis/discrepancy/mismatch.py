"""The match statistic: how close a set of runs comes to the paper's own numbers.

Per solver x pose cell, with ours and the paper's mean, std and best of f_pose:

    mismatch = mean of |ln(ours / paper)| over mean, std, and best where comparable

"Comparable" means our best is >= ``best_floor``: below it our best run found an exact
solution (1e-16) and the paper's best (0.03-0.12) is no ratio away from it that means anything;
the mean and std are always compared. The score of a variant is the mean mismatch over the
cells (0 = the paper's Tables 8/10/12 exactly; ln 2 = 0.69 = a factor 2 off on average).

The paper's best is the minimum of 1000 runs; with n runs of ours we compare it with the
*expected* minimum of ``best_of`` = 1000 draws with replacement from our n runs
(:func:`expected_minimum`, exact, no resampling noise), so fewer runs bias neither way.

Beside the score: Kendall's tau between our and the paper's Friedman mean ranks (Table 15),
per pose and metric (objective, time), and the agreement of the Table 5 normality verdicts.
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np
import pandas as pd
from scipy import stats as sps

__all__ = [
    "TINY",
    "log_ratio",
    "expected_minimum",
    "mismatch",
    "cell_scores",
    "rank_agreement",
    "verdict_agreement",
]

# Floor of a value before its logarithm: a zero std or mean gives a large but finite term.
TINY = 1e-300


def log_ratio(ours, paper):
    """ln(ours / paper) elementwise; ours is floored at TINY, paper must be > 0."""
    paper = np.asarray(paper, dtype=np.float64)
    if np.any(paper <= 0):
        raise ValueError(f"log_ratio: the paper's value must be > 0, got {paper}")
    return np.log(np.maximum(np.asarray(ours, dtype=np.float64), TINY) / paper)


def expected_minimum(values, k: int, axis: int = 0):
    """Expected minimum of k draws with replacement from the values along ``axis``.

    With x_(1) <= ... <= x_(n) sorted, the minimum of k draws is x_(i) with probability
    ((n - i + 1) / n)^k - ((n - i) / n)^k. k = 1 gives the mean; k -> inf the sample minimum.
    """
    if int(k) != k or k < 1:
        raise ValueError(f"expected_minimum: k must be an integer >= 1, got {k}")
    x = np.sort(np.asarray(values, dtype=np.float64), axis=axis)
    n = x.shape[axis]
    if n == 0:
        raise ValueError("expected_minimum: no values")
    above = (n - np.arange(n, dtype=np.float64)) / n  # P(one draw >= x_(i)), i = 1..n
    weights = above**k - np.append(above[1:], 0.0) ** k
    shape = [1] * x.ndim
    shape[axis] = n
    return np.sum(x * weights.reshape(shape), axis=axis)


def mismatch(mean, std, best, paper: Mapping[str, float], best_floor: float):
    """The cell mismatch (module docstring), elementwise over arrays of ours (mean, std, best)."""
    terms = np.abs(log_ratio(mean, paper["mean"])) + np.abs(log_ratio(std, paper["std"]))
    comparable = np.asarray(best, dtype=np.float64) >= best_floor
    terms = terms + np.where(comparable, np.abs(log_ratio(best, paper["best"])), 0.0)
    return terms / (2.0 + comparable)


def cell_scores(ours: pd.DataFrame, paper: pd.DataFrame, best_floor: float) -> pd.DataFrame:
    """Per cell: the log ratios of mean, std and best (NaN where best is not comparable) and
    the mismatch. ``ours`` and ``paper`` have columns solver, pose, mean, std, best; cells of
    ours without a paper row are dropped."""
    both = ours.merge(paper, on=["solver", "pose"], suffixes=("", "_paper"))
    comparable = both["best"] >= best_floor
    out = both[["solver", "pose"]].copy()
    out["log_mean"] = log_ratio(both["mean"], both["mean_paper"])
    out["log_std"] = log_ratio(both["std"], both["std_paper"])
    out["log_best"] = np.where(comparable, log_ratio(both["best"], both["best_paper"]), np.nan)
    out["mismatch"] = [
        float(mismatch(r.mean, r.std, r.best,
                       {"mean": r.mean_paper, "std": r.std_paper, "best": r.best_paper},
                       best_floor))
        for r in both.itertuples()
    ]  # fmt: skip
    return out


def rank_agreement(ours: Mapping[str, float], paper: Mapping[str, float]) -> float:
    """Kendall's tau-b between two solver -> mean rank mappings over their common solvers."""
    solvers = sorted(set(ours) & set(paper))
    if len(solvers) < 2:
        raise ValueError(f"rank_agreement needs >= 2 common solvers, got {solvers}")
    tau = sps.kendalltau([ours[s] for s in solvers], [paper[s] for s in solvers]).statistic
    return float(tau)


def verdict_agreement(ours: Mapping, paper: Mapping) -> tuple[int, int]:
    """(cells with equal verdicts, cells compared) over the keys both mappings have."""
    keys = sorted(set(ours) & set(paper))
    return sum(ours[k] == paper[k] for k in keys), len(keys)
