"""Rule tables: every paper table of the paper study as CSV, booktabs LaTeX and an HTML
fragment -> results/tables/."""

from __future__ import annotations

import logging
from collections.abc import Mapping
from pathlib import Path

from ikbench.pipeline.entry import optional_file
from ikbench.report.tables.build_tables import write_tables

__all__ = ["run"]

log = logging.getLogger("ikbench.jobs.tables")


def run(spec: Mapping, inputs: Mapping, outputs: Mapping) -> None:
    """spec: the config sections the tables read (setup.config.config_view); inputs: runs, lm,
    trajectory (or none), stats, tuning; outputs: csv, tex, html (written into their folder)."""
    outdir = Path(outputs["csv"][0]).parent
    for path in write_tables(dict(spec), outdir, inputs["runs"], inputs["lm"],
                             optional_file(inputs["trajectory"]), list(inputs["stats"]),
                             list(inputs["tuning"])):  # fmt: skip
        log.info("wrote %s", path)
