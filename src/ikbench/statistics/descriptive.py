"""Descriptive statistics of the runs table, and the grouping helpers the stats modules share.

The runs table has one row per (study, pose, solver, run). Every statistic is computed per
(study, pose) family: `study` is a grouping key whenever the column is present, so two studies
that reuse a pose name are never mixed (their run indices are not paired with each other).
"""

from __future__ import annotations

import warnings
from collections.abc import Iterator
from contextlib import contextmanager

import numpy as np
import pandas as pd

FLAG_OK = "ok"
FLAG_TOO_FEW = "too_few"

SUMMARY_COLUMNS = [
    "solver", "n", "best", "mean", "std", "median",
    "time_mean", "time_std", "evaluations_mean", "success_rate", "flag",
]  # fmt: skip


def group_keys(runs: pd.DataFrame) -> list[str]:
    """The family keys: ["study", "pose"] if `runs` has a study column, else ["pose"]."""
    return ["study", "pose"] if "study" in runs.columns else ["pose"]


def iter_families(runs: pd.DataFrame) -> Iterator[tuple[dict, pd.DataFrame]]:
    """Yield ({key: value}, rows) per (study, pose), sorted by key (categories in their order)."""
    keys = group_keys(runs)
    for values, rows in runs.groupby(keys, sort=True, observed=True):
        yield dict(zip(keys, values, strict=True)), rows


def solver_order(solvers: pd.Series) -> list[str]:
    """Solvers present in `solvers`: category order if categorical, else sorted by name."""
    if isinstance(solvers.dtype, pd.CategoricalDtype):
        present = set(solvers.dropna())
        return [name for name in solvers.cat.categories if name in present]
    return sorted(solvers.dropna().unique())


def finite_values(rows: pd.DataFrame, metric: str) -> np.ndarray:
    """The finite values of column `metric` as float64 (NaN and +-inf dropped), shape (n,)."""
    values = rows[metric].to_numpy(dtype=np.float64)
    return values[np.isfinite(values)]


def family_frame(records: list[dict], runs: pd.DataFrame, columns: list[str]) -> pd.DataFrame:
    """A DataFrame of `records` with the family keys first, then `columns` (also when empty)."""
    return pd.DataFrame.from_records(records, columns=group_keys(runs) + columns)


@contextmanager
def quiet_numerics() -> Iterator[None]:
    """Silence warnings and floating-point errors inside a statistic; degenerate cases are flagged
    by the caller instead."""
    with warnings.catch_warnings(), np.errstate(all="ignore"):
        warnings.simplefilter("ignore")
        yield


def summary(runs: pd.DataFrame, success_mm: float = 1.0, success_deg: float = 1.0) -> pd.DataFrame:
    """Descriptive statistics per (study, pose, solver), as in the paper's Tables 8, 10 and 12.

    Columns: [study,] pose, solver, n (rows), best (min f_pose), mean, std (ddof=1), median of
    f_pose; time_mean, time_std (s, ddof=1); evaluations_mean; success_rate (fraction of runs with
    position_mm <= success_mm and rotation_deg <= success_deg); flag ("ok", or "too_few" when
    n < 2 so the standard deviations are NaN). NaN values are skipped by each statistic.
    """
    records = []
    for family, rows in iter_families(runs):
        for solver in solver_order(rows["solver"]):
            records.append(
                family
                | _solver_summary(rows[rows["solver"] == solver], success_mm, success_deg)
                | {"solver": solver}
            )
    return family_frame(records, runs, SUMMARY_COLUMNS)


def _solver_summary(rows: pd.DataFrame, success_mm: float, success_deg: float) -> dict:
    """The summary statistics of one solver's runs on one pose."""
    success = (rows["position_mm"] <= success_mm) & (rows["rotation_deg"] <= success_deg)
    n = len(rows)
    return {
        "n": n,
        "best": rows["f_pose"].min(),
        "mean": rows["f_pose"].mean(),
        "std": rows["f_pose"].std(ddof=1),
        "median": rows["f_pose"].median(),
        "time_mean": rows["time_s"].mean(),
        "time_std": rows["time_s"].std(ddof=1),
        "evaluations_mean": rows["evaluations"].mean(),
        "success_rate": success.mean(),
        "flag": FLAG_OK if n >= 2 else FLAG_TOO_FEW,
    }


def ecdf_to_target(evals_to_target: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Runtime-to-target ECDF as step data.

    `evals_to_target`, shape (n_runs,): evaluations (or seconds) each run needed to reach the
    target, +inf for a run that never reached it. Returns (x, fraction): the distinct finite values
    in increasing order, and the fraction of ALL runs (never-reaching ones included in the
    denominator) that reached the target within x, so fraction[-1] < 1 if some run never did.
    Both are empty if no run reached the target. NaN is rejected with ValueError.
    """
    values = np.asarray(evals_to_target, dtype=np.float64).ravel()
    if np.isnan(values).any():
        raise ValueError("evals_to_target contains NaN; use +inf for runs that never reached it")
    reached = values[np.isfinite(values)]
    x, counts = np.unique(reached, return_counts=True)
    fraction = np.cumsum(counts) / values.size if values.size else np.empty(0)
    return x, fraction
