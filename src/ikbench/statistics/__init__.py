"""Statistics of the benchmark runs: diagnostics, rank tests, descriptive summaries.

Input: a runs DataFrame, one row per (study, pose, solver, run), with f_pose (objective, lower is
better), time_s, position_mm, rotation_deg, evaluations. compute_all builds every table the
report uses; write_all stores them as CSV and Parquet.
"""

from __future__ import annotations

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
from ikbench.statistics.study_tables import STATS_TABLES, compute_all, write_all

__all__ = [
    "STATS_TABLES", "complete_blocks", "compute_all", "ecdf_to_target", "friedman",
    "friedman_statistic", "holm", "levene", "mean_ranks", "nemenyi_cd", "normality",
    "normality_verdict", "p_matrix", "p_verdict", "significant_pair_counts", "summary",
    "wilcoxon_holm", "write_all",
]  # fmt: skip
