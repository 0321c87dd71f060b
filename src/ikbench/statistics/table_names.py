"""The names of a study's statistics tables (the file stems of {root}/stats/, rule stats), in
file order: light to import, since the workflow reads them at every start
(:mod:`ikbench.statistics.study_tables` builds the tables)."""

from __future__ import annotations

__all__ = ["STATS_TABLES"]

STATS_TABLES = (
    "normality",
    "levene",
    "friedman_objective",
    "friedman_time",
    "ranks_objective",
    "ranks_time",
    "wilcoxon_objective",
    "wilcoxon_time",
    "summary",
)
