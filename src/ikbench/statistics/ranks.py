"""Rank-based comparison of solvers on paired runs, per (study, pose).

Blocks are runs and treatments are solvers: run index i of every solver of a pose shares its
random numbers. Only runs with a finite value for ALL solvers of the pose form blocks; the others
are dropped and counted (n_blocks_dropped). Rank 1 is the lowest (best) value. Degenerate inputs
give NaN and a flag: "single_solver", "too_few_blocks" (fewer than 2 complete blocks),
"all_tied" (every block tied, or a pair with all differences zero). A p-value that underflows
is kept as 0.0.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache
from itertools import combinations

import numpy as np
import pandas as pd
from scipy import stats

from ikbench.statistics.descriptive import (
    FLAG_OK,
    family_frame,
    group_keys,
    iter_families,
    quiet_numerics,
    solver_order,
)
from ikbench.statistics.diagnostics import FLAG_SINGLE_SOLVER

FLAG_TOO_FEW_BLOCKS = "too_few_blocks"
FLAG_ALL_TIED = "all_tied"
ZERO_METHODS = ("wilcox", "pratt", "zsplit")

FRIEDMAN_COLUMNS = [
    "metric", "k", "n_blocks", "n_blocks_dropped", "chi2", "df", "p", "kendall_w", "nemenyi_cd",
    "alpha", "significant", "flag",
]  # fmt: skip
RANK_COLUMNS = ["solver", "metric", "mean_rank", "n_blocks"]
WILCOXON_COLUMNS = [
    "solver_a", "solver_b", "metric", "n_blocks", "statistic", "p_raw", "p_holm", "significant",
    "median_diff", "alpha", "zero_method", "flag",
]  # fmt: skip


@dataclass(frozen=True)
class Blocks:
    """Complete blocks of one pose: values[i, j] is run i of solvers[j]."""

    values: np.ndarray  # shape (n_blocks, k), float64, all finite
    solvers: list[str]
    n_dropped: int  # runs missing or non-finite for at least one solver

    @property
    def n_blocks(self) -> int:
        return self.values.shape[0]

    @property
    def k(self) -> int:
        return self.values.shape[1]

    def flag(self) -> str:
        """Why a rank test cannot run on these blocks, or "ok"."""
        if self.k < 2:
            return FLAG_SINGLE_SOLVER
        if self.n_blocks < 2:
            return FLAG_TOO_FEW_BLOCKS
        return FLAG_OK


def complete_blocks(rows: pd.DataFrame, metric: str) -> Blocks:
    """The complete (run x solver) blocks of `metric` in the rows of one pose.

    Raises ValueError if a (solver, run) pair occurs twice.
    """
    duplicated = rows.duplicated(["solver", "run"])
    if duplicated.any():
        first = rows.loc[duplicated, ["solver", "run"]].iloc[0].tolist()
        raise ValueError(f"duplicate (solver, run) rows in one pose, e.g. {first}")
    solvers = solver_order(rows["solver"])
    table = rows.pivot(index="run", columns="solver", values=metric).reindex(columns=solvers)
    values = table.to_numpy(dtype=np.float64)
    complete = np.isfinite(values).all(axis=1)
    return Blocks(values[complete], solvers, int((~complete).sum()))


def friedman_statistic(values: np.ndarray) -> tuple[float, float]:
    """Tie-corrected Friedman chi2 and its p-value (chi2 with k - 1 df) for values of shape
    (n_blocks, k), k >= 2 (scipy's friedmanchisquare needs k >= 3). (NaN, NaN) if every block
    is all tied."""
    n, k = values.shape
    ranks = stats.rankdata(values, method="average", axis=1)
    rank_sums = ranks.sum(axis=0)
    spread = 12.0 / (n * k * (k + 1)) * np.sum((rank_sums - n * (k + 1) / 2.0) ** 2)
    tie_sizes = (values[:, :, None] == values[:, None, :]).sum(axis=2)  # size of each value's tie
    correction = 1.0 - np.sum(tie_sizes**2 - 1) / (n * k * (k**2 - 1))  # sum of t^3 - t
    if correction <= 0.0:
        return np.nan, np.nan
    chi2 = spread / correction
    return float(chi2), float(stats.chi2.sf(chi2, k - 1))


@lru_cache(maxsize=64)
def _nemenyi_q(k: int, alpha: float) -> float:
    """Demsar's q_alpha: the studentized range quantile for k groups, infinite df, over sqrt 2."""
    with quiet_numerics():
        return float(stats.studentized_range.ppf(1.0 - alpha, k, np.inf) / np.sqrt(2.0))


def nemenyi_cd(k: int, n_blocks: int, alpha: float = 0.05) -> float:
    """Nemenyi critical difference of mean ranks (Demsar 2006): q_alpha sqrt(k (k + 1) / (6 N)).
    NaN if k < 2 or n_blocks < 1."""
    if k < 2 or n_blocks < 1:
        return np.nan
    return _nemenyi_q(k, alpha) * float(np.sqrt(k * (k + 1) / (6.0 * n_blocks)))


def friedman(runs: pd.DataFrame, metric: str = "f_pose", alpha: float = 0.05) -> pd.DataFrame:
    """Friedman test per (study, pose), as in the paper's Table 15.

    Columns: [study,] pose, metric, k, n_blocks (complete runs used), n_blocks_dropped, chi2,
    df (k - 1), p, kendall_w (chi2 / (N (k - 1))), nemenyi_cd (in mean-rank units), alpha,
    significant (p < alpha), flag. Mean ranks per solver: see mean_ranks.
    """
    records = []
    for family, rows in iter_families(runs):
        blocks = complete_blocks(rows, metric)
        records.append(family | {"metric": metric, "alpha": alpha} | _friedman_test(blocks, alpha))
    return family_frame(records, runs, FRIEDMAN_COLUMNS)


def _friedman_test(blocks: Blocks, alpha: float) -> dict:
    """The Friedman statistics of one pose's blocks."""
    flag = blocks.flag()
    chi2 = p = np.nan
    if flag == FLAG_OK:
        chi2, p = friedman_statistic(blocks.values)
        flag = FLAG_ALL_TIED if np.isnan(chi2) else FLAG_OK
    n, k = blocks.n_blocks, blocks.k
    return {
        "k": k,
        "n_blocks": n,
        "n_blocks_dropped": blocks.n_dropped,
        "chi2": chi2,
        "df": k - 1,
        "p": p,
        "kendall_w": chi2 / (n * (k - 1)) if flag == FLAG_OK else np.nan,
        "nemenyi_cd": nemenyi_cd(k, n, alpha),
        "significant": bool(p < alpha),
        "flag": flag,
    }


def mean_ranks(runs: pd.DataFrame, metric: str = "f_pose") -> pd.DataFrame:
    """Mean within-block rank of each solver per (study, pose); rank 1 = lowest, ties averaged.

    Long form, one row per solver. Columns: [study,] pose, solver, metric, mean_rank (NaN if
    there is no complete block), n_blocks.
    """
    records = []
    for family, rows in iter_families(runs):
        blocks = complete_blocks(rows, metric)
        averages = _average_ranks(blocks.values)
        for solver, mean_rank in zip(blocks.solvers, averages, strict=True):
            records.append(
                family
                | {
                    "solver": solver,
                    "metric": metric,
                    "mean_rank": float(mean_rank),
                    "n_blocks": blocks.n_blocks,
                }
            )
    return family_frame(records, runs, RANK_COLUMNS)


def _average_ranks(values: np.ndarray) -> np.ndarray:
    """Column means of the within-row ranks of values (n_blocks, k); NaN if n_blocks == 0."""
    if values.shape[0] == 0:
        return np.full(values.shape[1], np.nan)
    return stats.rankdata(values, method="average", axis=1).mean(axis=0)


def holm(p_values: np.ndarray, alpha: float = 0.05) -> tuple[np.ndarray, np.ndarray]:
    """Holm step-down adjustment (Holm 1979; statsmodels ``multipletests(method='holm')``, not
    its default Holm-Sidak). NaN p-values stay NaN and are not counted in the family size m.

    Returns (p_adjusted, reject), both shaped like p_values: the sorted p-values times m, m-1,
    ..., 1, their running maximum, clipped at 1; reject from the smallest p up to the first with
    p > alpha / (m - i). Written here with statsmodels' own arithmetic (the same bits; a test
    compares them) because statsmodels 0.15's Holm branch calls ``gc.collect()`` on every call:
    ~0.1 s in a job holding scipy, pandas and statsmodels, once per family (statsmodels pull
    request 8671, closed without a merge).
    """
    p_values = np.asarray(p_values, dtype=np.float64)
    adjusted = np.full(p_values.shape, np.nan)
    reject = np.zeros(p_values.shape, dtype=bool)
    tested = np.flatnonzero(~np.isnan(p_values))
    if tested.size:
        order = tested[np.argsort(p_values[tested])]
        ordered = p_values[order]
        factors = np.arange(ordered.size, 0, -1)
        kept = np.flatnonzero(ordered > alpha / factors)
        reject[order[: kept[0] if kept.size else ordered.size]] = True
        adjusted[order] = np.minimum(np.maximum.accumulate(ordered * factors), 1.0)
    return adjusted, reject


def wilcoxon_holm(
    runs: pd.DataFrame, metric: str = "f_pose", alpha: float = 0.05, zero_method: str = "wilcox"
) -> pd.DataFrame:
    """Paired Wilcoxon signed-rank tests of all solver pairs per (study, pose), Holm-adjusted
    within each pose (the family is that pose's pairs of this metric).

    Pairs use the same complete blocks as friedman. scipy.stats.wilcoxon, two-sided,
    method='auto' (exact for n <= 50 without ties or zeros, exhaustive permutation for n <= 13
    with them, else the normal approximation), with `zero_method` ("wilcox" drops zero
    differences, "pratt", "zsplit").
    Columns: [study,] pose, solver_a, solver_b, metric, n_blocks, statistic, p_raw, p_holm,
    significant (p_holm <= alpha), median_diff (median of a - b: negative means a is lower),
    alpha, zero_method, flag ("ok", "too_few_blocks", "all_tied"). A pose with one solver has
    no rows.
    """
    if zero_method not in ZERO_METHODS:
        raise ValueError(f"zero_method must be one of {ZERO_METHODS}, got {zero_method!r}")
    records = []
    for family, rows in iter_families(runs):
        blocks = complete_blocks(rows, metric)
        pairs = [
            _wilcoxon_pair(blocks, a, b, zero_method) for a, b in combinations(range(blocks.k), 2)
        ]
        p_holm, significant = holm(np.array([pair["p_raw"] for pair in pairs]), alpha)
        for pair, p_adjusted, reject in zip(pairs, p_holm, significant, strict=True):
            records.append(
                family
                | pair
                | {
                    "metric": metric,
                    "n_blocks": blocks.n_blocks,
                    "p_holm": float(p_adjusted),
                    "significant": bool(reject),
                    "alpha": alpha,
                    "zero_method": zero_method,
                }
            )
    return family_frame(records, runs, WILCOXON_COLUMNS)


def _wilcoxon_pair(blocks: Blocks, a: int, b: int, zero_method: str) -> dict:
    """Wilcoxon signed-rank test of solver column a against column b of the blocks."""
    differences = blocks.values[:, a] - blocks.values[:, b]
    statistic = p = np.nan
    if blocks.n_blocks < 2:
        flag = FLAG_TOO_FEW_BLOCKS
    elif np.all(differences == 0.0):
        flag = FLAG_ALL_TIED
    else:
        with quiet_numerics():
            statistic, p = stats.wilcoxon(differences, zero_method=zero_method, method="auto")
        flag = FLAG_OK
    median = float(np.median(differences)) if differences.size else np.nan
    return {
        "solver_a": blocks.solvers[a],
        "solver_b": blocks.solvers[b],
        "statistic": float(statistic),
        "p_raw": float(p),
        "median_diff": median,
        "flag": flag,
    }


def p_matrix(pairs: pd.DataFrame, column: str = "p_holm") -> pd.DataFrame:
    """Square, symmetric solver x solver matrix of `column` from the wilcoxon_holm rows of ONE
    (study, pose) and metric; the diagonal is NaN. Raises ValueError if `pairs` mixes families."""
    families = pairs[group_keys(pairs) + ["metric"]].drop_duplicates()
    if len(families) > 1:
        raise ValueError("p_matrix needs the pairs of one (study, pose, metric); filter first")
    solvers = list(dict.fromkeys([*pairs["solver_a"], *pairs["solver_b"]]))
    matrix = pd.DataFrame(np.nan, index=pd.Index(solvers, name="solver"), columns=solvers)
    for a, b, value in zip(pairs["solver_a"], pairs["solver_b"], pairs[column], strict=True):
        matrix.loc[a, b] = matrix.loc[b, a] = value
    return matrix


def significant_pair_counts(pairs: pd.DataFrame) -> pd.DataFrame:
    """Per (study, pose, metric) of wilcoxon_holm rows: n_pairs, n_tested (finite p_raw),
    n_significant (the paper reports 10/10 everywhere)."""
    keys = group_keys(pairs) + ["metric"]
    counts = pairs.groupby(keys, sort=True, observed=True).agg(
        n_pairs=("solver_a", "size"),
        n_tested=("p_raw", "count"),
        n_significant=("significant", "sum"),
    )
    return counts.reset_index()
