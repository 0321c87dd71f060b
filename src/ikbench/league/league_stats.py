"""League statistics from the gathered runs (:data:`ikbench.league.query_shard.RUN_COLUMNS`).

Times: ``time_s`` is the wall time of the whole solve call (what a caller waits for; every
table, test and the goal use it), ``search_s`` the search alone (shown beside it, median only).

* :func:`league_table`: per solver over all its queries: queries, success rate, mean / median /
  p99 call time (ms, failures at the time they used), the median search time (ms), the
  throughput one call at a time on one core (queries / s = 1 / mean call time), mean
  evaluations (NaN where not counted), the
  reached accuracy (median per-axis position error in m and orientation error in rad), the stop
  reasons; and the success rate of each query set.
* :func:`success_ecdf`: fraction of a solver's random queries solved within t (s).
* :func:`paired_tests`: Friedman and Holm-corrected Wilcoxon tests
  (:func:`ikbench.statistics.friedman`, :func:`ikbench.statistics.wilcoxon_holm`) on the
  *time to success*, the time of a solved query and :data:`FAILED_TIME` for a miss (so a miss ranks
  below every success), blocked by query. Families: each query set, and the random set restricted
  to the queries every solver with at least that many solved (one family per distinct count:
  the 1,000 common to all, the 10,000 of the fast peers, ...).
* :func:`goal`: which solvers reach a success rate on the random set with a median call time at
  or below a reference solver's (TRAC-IK's) median call time in the same run.
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from ikbench.league.queries import RANDOM
from ikbench.statistics import ranks as rank_tests

__all__ = ["FAILED_TIME", "league_table", "success_ecdf", "paired_frame", "paired_tests", "goal"]

FAILED_TIME = 1.0e3  # s: far above any time limit, so every miss ranks below every success
TABLE_COLUMNS = [
    "solver", "queries", "success_rate", "time_mean_ms", "time_median_ms", "time_p99_ms",
    "search_median_ms", "queries_per_s", "evaluations_mean", "position_error_median_m",
    "orientation_error_median_rad", "stops",
]  # fmt: skip


def _ordered(runs: pd.DataFrame, order: list[str] | None) -> list[str]:
    present = list(dict.fromkeys(runs["solver"]))
    return [s for s in order if s in present] if order else present


def league_table(runs: pd.DataFrame, order: list[str] | None = None) -> pd.DataFrame:
    """One row per solver (module docstring), plus ``success_<set>`` columns."""
    sets = list(dict.fromkeys(runs["set"]))
    records = []
    for solver in _ordered(runs, order):
        rows = runs[runs["solver"] == solver]
        ms = 1e3 * rows["time_s"].to_numpy()
        stops = rows["stop_reason"].value_counts()
        record = {
            "solver": solver,
            "queries": len(rows),
            "success_rate": float(rows["success"].mean()),
            "time_mean_ms": float(ms.mean()),
            "time_median_ms": float(np.median(ms)),
            "time_p99_ms": float(np.quantile(ms, 0.99)),
            "search_median_ms": float(1e3 * rows["search_s"].median()),
            "queries_per_s": float(1e3 / ms.mean()),
            "evaluations_mean": float(rows["evaluations"].mean()),
            "position_error_median_m": float(rows["position_error_m"].median()),
            "orientation_error_median_rad": float(rows["orientation_error_rad"].median()),
            "stops": ", ".join(f"{k} {v}" for k, v in stops.items()),
        }
        for name in sets:
            in_set = rows[rows["set"] == name]
            record[f"success_{name}"] = float(in_set["success"].mean()) if len(in_set) else np.nan
        records.append(record)
    columns = TABLE_COLUMNS + [f"success_{name}" for name in sets]
    return pd.DataFrame.from_records(records, columns=columns)


def success_ecdf(runs: pd.DataFrame, solver: str, times: np.ndarray) -> np.ndarray:
    """Fraction (len(times),) of the solver's random queries solved within each t (s)."""
    rows = runs[(runs["solver"] == solver) & (runs["set"] == RANDOM)]
    solved = np.sort(rows.loc[rows["success"], "time_s"].to_numpy())
    if len(rows) == 0:
        return np.full(len(times), np.nan)
    return np.searchsorted(solved, times, side="right") / len(rows)


def paired_frame(runs: pd.DataFrame) -> pd.DataFrame:
    """The runs as the statistics functions want them: ``pose`` = family, ``run`` = query
    index within it, ``time_to_success_s`` (module docstring)."""
    frames = []
    for name in dict.fromkeys(runs["set"]):
        rows = runs[runs["set"] == name]
        if name != RANDOM:
            frames.append(rows.assign(pose=name))
            continue
        index = rows.groupby("solver")["query"].rank(method="first").astype(int) - 1
        rows = rows.assign(random_index=index.to_numpy())
        counts = rows.groupby("solver").size()
        for n in sorted(set(counts)):
            chosen = counts.index[counts >= n]
            part = rows[rows["solver"].isin(chosen) & (rows["random_index"] < n)]
            frames.append(part.assign(pose=f"random, first {n:,} ({len(chosen)} solvers)"))
    paired = pd.concat(frames, ignore_index=True)
    paired["run"] = paired.groupby(["pose", "solver"]).cumcount()
    paired["time_to_success_s"] = np.where(paired["success"], paired["time_s"], FAILED_TIME)
    return paired


def paired_tests(runs: pd.DataFrame, alpha: float, zero_method: str) -> dict[str, pd.DataFrame]:
    """friedman, ranks and wilcoxon tables on the time to success (module docstring)."""
    paired = paired_frame(runs)
    metric = "time_to_success_s"
    return {
        "friedman": rank_tests.friedman(paired, metric, alpha),
        "ranks": rank_tests.mean_ranks(paired, metric),
        "wilcoxon": rank_tests.wilcoxon_holm(paired, metric, alpha, zero_method),
    }


def goal(runs: pd.DataFrame, reference: str, rate: float) -> pd.DataFrame:
    """Per solver on the random set: queries, success rate, misses, median call time (ms,
    ``time_s``), the reference solver's median in the same run, and ``meets_goal`` (success >=
    rate and median <= the reference's). Empty when the reference did not run."""
    rows = runs[runs["set"] == RANDOM]
    grouped = rows.groupby("solver", sort=False)
    frame = pd.DataFrame({
        "queries": grouped.size(),
        "success_rate": grouped["success"].mean(),
        "misses": grouped["success"].apply(lambda ok: int((~ok).sum())),
        "median_ms": 1e3 * grouped["time_s"].median(),
    }).reset_index()  # fmt: skip
    if reference not in set(frame["solver"]):
        return frame.iloc[:0].assign(reference_median_ms=[], meets_goal=[])
    reference_median = float(frame.loc[frame["solver"] == reference, "median_ms"].iloc[0])
    frame["reference_median_ms"] = reference_median
    frame["meets_goal"] = (frame["success_rate"] >= rate) & (frame["median_ms"] <= reference_median)
    return frame
