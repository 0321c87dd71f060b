"""Rule figures (script: workflow/scripts/figures.py): every report figure of the paper study as
PNG and PDF -> results/figures/ (Agg backend, in a process of its own: pyplot is not
thread-safe)."""

from __future__ import annotations

import logging
from collections.abc import Mapping, Sequence

from ikbench.analysis.figures.build import write_figures

__all__ = ["run"]

log = logging.getLogger("ikbench.jobs.figures")


def run(config: Mapping, outdir: str, runs: str, curves: str, lm: str | None,
        trajectory: str | None, stats: Sequence[str],
        targets: Sequence[Mapping]) -> None:  # fmt: skip
    """config: the sections the figures read; targets: report.ecdf_targets; the rest: files."""
    for path in write_figures(dict(config), outdir, runs, curves, lm, trajectory, list(stats),
                              list(targets)):  # fmt: skip
        log.info("wrote %s", path)
