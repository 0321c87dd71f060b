"""One cell's summary against the paper's row, with sampling noise on both sides.

For mean and std: our point value, our bootstrap interval of ln(statistic) (replicates at the
budget refitted in each replicate), widened by the paper's own sampling error of that statistic
at its n (our replicates at the fixed point budget, their spread scaled by sqrt(n / n_paper))
and compared with the paper's printed value +- half a unit: "inside" when the two overlap.
For the best: the two-sided test of the minimum of n_paper of our runs against a model of our
lower tail (:mod:`~ikbench.discrepancy.tail`), at both ends of its rounding interval.
"""

from __future__ import annotations

import math
from collections.abc import Mapping

import numpy as np
from scipy import stats as sps

from ikbench.discrepancy.resampling import (
    inside,
    paper_interval,
    percentile_interval,
    widened_interval,
)
from ikbench.discrepancy.tail import Tail, best_test

__all__ = ["HALF_UNIT", "cell_statistics"]

# Tables 8/10/12 print f_pose with three decimals: the printed value is +- half a unit.
HALF_UNIT = 5e-4


def cell_statistics(log_mean_refit: np.ndarray, log_mean_fixed: np.ndarray,
                    log_std_refit: np.ndarray, log_std_fixed: np.ndarray, column: np.ndarray,
                    tail: Tail, target: Mapping[str, float], n_paper: int,
                    alpha: float) -> dict:  # fmt: skip
    """The statistics of one cell (module docstring). Replicate arrays are (B,), element 0 the
    sample itself; ``column`` (n,) our runs' f_pose at the point budget and ``tail`` its
    lower-tail model; ``target`` the paper's mean, std and best. Keys: mean, std, log_mean,
    log_std (ln ours / paper's), mean_low/high, std_low/high (widened intervals of ln ours),
    mean_inside, std_explained, the best test's keys (p_min_low/high, best_consistent,
    best_too_low/high, best_below_all, tail_fitted), explained (std and best, the held-out
    statistics)."""
    n = len(column)
    z = float(sps.norm.ppf(1 - alpha / 2))
    row = {}
    for stat, refit, fixed in (("mean", log_mean_refit, log_mean_fixed),
                               ("std", log_std_refit, log_std_fixed)):  # fmt: skip
        low, high = percentile_interval(refit, alpha)
        se_paper = float(np.std(fixed, ddof=1)) * math.sqrt(n / n_paper) if len(fixed) > 1 else 0.0
        ours = widened_interval(refit[0], low, high, se_paper, z)
        row[stat] = float(np.exp(refit[0]))
        row[f"log_{stat}"] = float(refit[0] - math.log(target[stat]))
        row[f"{stat}_low"], row[f"{stat}_high"] = float(ours[0]), float(ours[1])
        hit = bool(inside(ours, paper_interval(target[stat], HALF_UNIT)))
        row["mean_inside" if stat == "mean" else "std_explained"] = hit
    row.update(best_test(tail, column, float(target["best"]), HALF_UNIT, n_paper, alpha))
    row["explained"] = row["std_explained"] and row["best_consistent"]
    return row
