"""The statistics tables of a study (rule stats): every table the report reads, from the run
table, as {root}/stats/<name>.csv and .parquet."""

from __future__ import annotations

import logging
import os
from collections.abc import Mapping
from pathlib import Path

import pandas as pd

from ikbench.statistics.descriptive import summary
from ikbench.statistics.diagnostics import levene, normality
from ikbench.statistics.ranks import friedman, mean_ranks, wilcoxon_holm
from ikbench.statistics.table_names import STATS_TABLES
from ikbench.storage.atomic import write_csv, write_frame
from ikbench.storage.parquet_read import read_parquet

__all__ = ["STATS_TABLES", "compute_all", "write_all", "run"]

log = logging.getLogger(__name__)

OBJECTIVE = "f_pose"
TIME = "time_s"


# builder(runs, alpha, zero_method) of every statistics table, by name (STATS_TABLES' order).
_BUILDERS = dict(
    zip(
        STATS_TABLES,
        (
            lambda runs, alpha, zm: normality(runs, OBJECTIVE, alpha),
            lambda runs, alpha, zm: levene(runs, OBJECTIVE, alpha),
            lambda runs, alpha, zm: friedman(runs, OBJECTIVE, alpha),
            lambda runs, alpha, zm: friedman(runs, TIME, alpha),
            lambda runs, alpha, zm: mean_ranks(runs, OBJECTIVE),
            lambda runs, alpha, zm: mean_ranks(runs, TIME),
            lambda runs, alpha, zm: wilcoxon_holm(runs, OBJECTIVE, alpha, zm),
            lambda runs, alpha, zm: wilcoxon_holm(runs, TIME, alpha, zm),
            lambda runs, alpha, zm: summary(runs),
        ),
        strict=True,
    )
)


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


def run(spec: Mapping, inputs: Mapping, outputs: Mapping) -> None:
    """Rule stats: a study's statistics -> {root}/stats/<name>.{csv,parquet}. spec:
    ikbench.paper.specs.stats_spec (alpha, zero_method, success_mm, success_deg);
    inputs["runs"]: the study's run table; outputs: parquet, csv (the files of
    :data:`STATS_TABLES`, written into their folder)."""
    tests = {"alpha": spec["alpha"], "zero_method": spec["zero_method"]}
    success = {"success_mm": spec["success_mm"], "success_deg": spec["success_deg"]}
    table = read_parquet(inputs["runs"])
    results = compute_all(table, **tests)
    results["summary"] = summary(table, **success)
    outdir = Path(outputs["parquet"][0]).parent
    paths = write_all(results, outdir)
    log.info("stats of %d runs -> %d files in %s", len(table), len(paths), outdir)
