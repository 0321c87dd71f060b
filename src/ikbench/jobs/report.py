"""Rule report (script: workflow/scripts/report.py): report/report.html and report/report.tex
of the paper study.

The report documents every solver the study runs (defaults and the "Choices" of each solver's
docstring, ikbench.analysis.report.methods), so its code inputs hold those solvers' modules too.
"""

from __future__ import annotations

import logging
from collections.abc import Mapping, Sequence

from ikbench.analysis.report.render import write_report

__all__ = ["run"]

log = logging.getLogger("ikbench.jobs.report")


def run(config: Mapping, html: str, tex: str, tables_dir: str, figures_dir: str, runs: str,
        lm: str | None, trajectory: str | None, stats: Sequence[str], benchmarks: Sequence[str],
        benchmark_root: str, discrepancy_dir: str) -> None:  # fmt: skip
    """config: the sections the report reads; the rest: files and folders (no PDF: rule
    report_pdf compiles it)."""
    paths = write_report(dict(config), html, tex, tables_dir, figures_dir, runs, lm, trajectory,
                         list(stats), list(benchmarks), benchmark_root, pdf=False,
                         discrepancy_dir=discrepancy_dir)  # fmt: skip
    for path in paths:
        log.info("wrote %s", path)
