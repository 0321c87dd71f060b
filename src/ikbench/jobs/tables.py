"""Rule tables (script: workflow/scripts/tables.py): every paper table of the paper study as CSV,
booktabs LaTeX and an HTML fragment -> results/tables/."""

from __future__ import annotations

import logging
from collections.abc import Mapping, Sequence

from ikbench.analysis.tables.build import write_tables

__all__ = ["run"]

log = logging.getLogger("ikbench.jobs.tables")


def run(config: Mapping, outdir: str, runs: str, lm: str | None, trajectory: str | None,
        stats: Sequence[str], tuning: Sequence[str]) -> None:  # fmt: skip
    """config: the sections the tables read (ikbench.setup.config.config_view); the rest: files."""
    for path in write_tables(dict(config), outdir, runs, lm, trajectory, list(stats),
                             list(tuning)):  # fmt: skip
        log.info("wrote %s", path)
