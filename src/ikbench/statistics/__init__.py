"""Statistics of the benchmark runs: diagnostics, rank tests, descriptive summaries.

Input: a runs DataFrame, one row per (study, pose, solver, run), with f_pose (objective, lower is
better), time_s, position_mm, rotation_deg, evaluations. compute_all builds every table the
report uses; write_all stores them as CSV and Parquet.
"""

from __future__ import annotations

import os
from pathlib import Path

import pandas as pd

from ikbench.statistics.descriptive import ecdf_to_target, summary
from ikbench.statistics.diagnostics import levene, normality, normality_verdict, p_verdict
from ikbench.statistics.ranks import (
    complete_blocks,
    friedman,
    friedman_statistic,
    holm,
    mean_ranks,
    nemenyi_cd,
    p_matrix,
    significant_pair_counts,
    wilcoxon_holm,
)
from ikbench.storage.atomic import write_csv, write_frame

__all__ = [
    "STATS_TABLES", "complete_blocks", "compute_all", "ecdf_to_target", "friedman",
    "friedman_statistic", "holm", "levene", "mean_ranks", "nemenyi_cd", "normality",
    "normality_verdict", "p_matrix", "p_verdict", "significant_pair_counts", "summary",
    "wilcoxon_holm", "write_all",
]  # fmt: skip

OBJECTIVE = "f_pose"
TIME = "time_s"


# name -> builder(runs, alpha, zero_method) of every statistics table, in file order.
_BUILDERS = {
    "normality": lambda runs, alpha, zm: normality(runs, OBJECTIVE, alpha),
    "levene": lambda runs, alpha, zm: levene(runs, OBJECTIVE, alpha),
    "friedman_objective": lambda runs, alpha, zm: friedman(runs, OBJECTIVE, alpha),
    "friedman_time": lambda runs, alpha, zm: friedman(runs, TIME, alpha),
    "ranks_objective": lambda runs, alpha, zm: mean_ranks(runs, OBJECTIVE),
    "ranks_time": lambda runs, alpha, zm: mean_ranks(runs, TIME),
    "wilcoxon_objective": lambda runs, alpha, zm: wilcoxon_holm(runs, OBJECTIVE, alpha, zm),
    "wilcoxon_time": lambda runs, alpha, zm: wilcoxon_holm(runs, TIME, alpha, zm),
    "summary": lambda runs, alpha, zm: summary(runs),
}
STATS_TABLES = tuple(_BUILDERS)  # the file stems of results/stats/


def compute_all(
    runs: pd.DataFrame, alpha: float = 0.05, zero_method: str = "wilcox"
) -> dict[str, pd.DataFrame]:
    """Every statistics table of the report, keyed by name; each has a 'pose' column (and
    'study' if runs has one).

    normality and levene are on f_pose; friedman_*/ranks_*/wilcoxon_* on f_pose (objective) and
    time_s (time); summary uses success thresholds of 1 mm and 1 deg.
    """
    return {name: build(runs, alpha, zero_method) for name, build in _BUILDERS.items()}


def write_all(results: dict[str, pd.DataFrame], outdir: str | os.PathLike) -> list[Path]:
    """Write each table as outdir/<name>.csv and outdir/<name>.parquet (no index), atomically
    (ikbench.storage.atomic). Creates outdir.
    Returns the paths written."""
    outdir = Path(outdir)
    outdir.mkdir(parents=True, exist_ok=True)
    written = []
    for name, table in results.items():
        if not name or Path(name).name != name:
            raise ValueError(f"table name must be a plain file stem, got {name!r}")
        for suffix, write in ((".csv", write_csv), (".parquet", write_frame)):
            target = outdir / f"{name}{suffix}"
            write(table, target)
            written.append(target)
    return written
