"""Distribution diagnostics: normality per (pose, solver) and Levene's test per pose.

Degenerate inputs give NaN statistics and a flag instead of an exception or a warning:
"too_few" (fewer than 3 finite values, or no degrees of freedom), "constant" (zero spread),
"single_solver" (Levene needs two groups). Non-finite values are dropped first. A p-value that
underflows is kept as 0.0 (the paper prints "< 1e-300").
"""

from __future__ import annotations

import numpy as np
import pandas as pd
from scipy import stats
from statsmodels.stats.diagnostic import normal_ad

from ikbench.statistics.descriptive import (
    FLAG_OK,
    FLAG_TOO_FEW,
    family_frame,
    finite_values,
    iter_families,
    quiet_numerics,
    solver_order,
)

FLAG_CONSTANT = "constant"
FLAG_SINGLE_SOLVER = "single_solver"
REJECTED = "rejected"
NOT_REJECTED = "not rejected"
UNDETERMINED = "undetermined"
MIN_NORMALITY_N = 3

NORMALITY_COLUMNS = [
    "solver", "metric", "n", "shapiro_W", "shapiro_p", "ad_stat", "ad_p", "alpha", "verdict",
    "flag",
]  # fmt: skip
LEVENE_COLUMNS = ["metric", "k", "n", "statistic", "p", "alpha", "verdict", "flag"]


def normality_verdict(shapiro_p: float, ad_p: float, alpha: float) -> str:
    """Verdict on normality: "rejected" if either p-value is below alpha, "not rejected" if
    neither is, "undetermined" if a p-value is NaN.

    This reproduces all 15 verdicts of the paper's Table 5. No row of that table has its two
    p-values on opposite sides of 0.05, so "either" and "both" fit it equally; "either" is the
    conservative reading (normality is assumed only if neither test rejects it).
    """
    if np.isnan(shapiro_p) or np.isnan(ad_p):
        return UNDETERMINED
    return p_verdict(min(shapiro_p, ad_p), alpha)


def p_verdict(p: float, alpha: float) -> str:
    """Verdict on a null hypothesis: "rejected" if p < alpha, else "not rejected";
    "undetermined" if p is NaN."""
    if np.isnan(p):
        return UNDETERMINED
    return REJECTED if p < alpha else NOT_REJECTED


def normality(runs: pd.DataFrame, metric: str = "f_pose", alpha: float = 0.05) -> pd.DataFrame:
    """Shapiro-Wilk and Anderson-Darling (statsmodels normal_ad, with p-value) per
    (study, pose, solver), as in the paper's Table 5.

    Columns: [study,] pose, solver, metric, n (finite values), shapiro_W, shapiro_p, ad_stat
    (A^2), ad_p, alpha, verdict (see normality_verdict), flag ("ok", "too_few", "constant").
    """
    records = []
    for family, rows in iter_families(runs):
        for solver in solver_order(rows["solver"]):
            values = finite_values(rows[rows["solver"] == solver], metric)
            records.append(
                family
                | {"solver": solver, "metric": metric, "alpha": alpha}
                | _normality_tests(values, alpha)
            )
    return family_frame(records, runs, NORMALITY_COLUMNS)


def _normality_tests(values: np.ndarray, alpha: float) -> dict:
    """Shapiro-Wilk and Anderson-Darling on one sample, shape (n,)."""
    flag = _sample_flag(values)
    if flag != FLAG_OK:
        shapiro_w = shapiro_p = ad_stat = ad_p = np.nan
    else:
        with quiet_numerics():
            shapiro_w, shapiro_p = stats.shapiro(values)
            ad_stat, ad_p = normal_ad(values)
    return {
        "n": values.size,
        "shapiro_W": float(shapiro_w),
        "shapiro_p": float(shapiro_p),
        "ad_stat": float(ad_stat),
        "ad_p": float(ad_p),
        "verdict": normality_verdict(shapiro_p, ad_p, alpha),
        "flag": flag,
    }


def _sample_flag(values: np.ndarray) -> str:
    """Why a normality test cannot run on `values`, or "ok"."""
    if values.size < MIN_NORMALITY_N:
        return FLAG_TOO_FEW
    if np.ptp(values) == 0:
        return FLAG_CONSTANT
    return FLAG_OK


def levene(runs: pd.DataFrame, metric: str = "f_pose", alpha: float = 0.05) -> pd.DataFrame:
    """Levene's test of equal variances across solvers per (study, pose), center='median'
    (Brown-Forsythe), as in the paper's Table 6.

    Columns: [study,] pose, metric, k (solvers), n (finite values over all solvers), statistic,
    p, alpha, verdict ("rejected" if p < alpha), flag ("ok", "single_solver", "too_few" when
    n <= k, "constant" when the absolute deviations from each solver's median have no spread).
    """
    records = []
    for family, rows in iter_families(runs):
        samples = [
            finite_values(rows[rows["solver"] == solver], metric)
            for solver in solver_order(rows["solver"])
        ]
        records.append(family | {"metric": metric, "alpha": alpha} | _levene_test(samples, alpha))
    return family_frame(records, runs, LEVENE_COLUMNS)


def _levene_test(samples: list[np.ndarray], alpha: float) -> dict:
    """Levene (median-centred) on k samples; NaN with a flag when it is undefined."""
    k = len(samples)
    n = int(sum(sample.size for sample in samples))
    statistic = p = np.nan
    if k < 2:
        flag = FLAG_SINGLE_SOLVER
    elif n <= k or any(sample.size == 0 for sample in samples):
        flag = FLAG_TOO_FEW
    else:
        with quiet_numerics():
            statistic, p = stats.levene(*samples, center="median")
        flag = FLAG_OK if np.isfinite(statistic) else FLAG_CONSTANT
        if flag != FLAG_OK:
            statistic = p = np.nan
    return {
        "k": k,
        "n": n,
        "statistic": float(statistic),
        "p": float(p),
        "verdict": p_verdict(p, alpha),
        "flag": flag,
    }
