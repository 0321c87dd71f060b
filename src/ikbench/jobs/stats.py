"""Rule stats: a study's statistics -> {root}/stats/<name>.{csv,parquet}."""

from __future__ import annotations

import logging
from collections.abc import Mapping
from pathlib import Path

from ikbench.statistics import compute_all, write_all
from ikbench.statistics import descriptive as summary
from ikbench.storage.parquet_read import read_parquet

__all__ = ["run"]

log = logging.getLogger("ikbench.jobs.stats")


def run(spec: Mapping, inputs: Mapping, outputs: Mapping) -> None:
    """spec: setup.jobspecs.stats_spec (alpha, zero_method, success_mm, success_deg);
    inputs["runs"]: the study's run table; outputs: parquet, csv (the files of
    ikbench.statistics.STATS_TABLES, written into their folder)."""
    tests = {"alpha": spec["alpha"], "zero_method": spec["zero_method"]}
    success = {"success_mm": spec["success_mm"], "success_deg": spec["success_deg"]}
    table = read_parquet(inputs["runs"])
    results = compute_all(table, **tests)
    results["summary"] = summary(table, **success)
    outdir = Path(outputs["parquet"][0]).parent
    paths = write_all(results, outdir)
    log.info("stats of %d runs -> %d files in %s", len(table), len(paths), outdir)
