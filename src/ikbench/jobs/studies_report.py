"""Rule studies_report (script: workflow/scripts/studies_report.py): report/studies.html and
report/studies.tex, one section per study group (rule studies_pdf compiles the PDF)."""

from __future__ import annotations

import logging
from collections.abc import Mapping

from ikbench.analysis.report.studies import write_studies_report

__all__ = ["run"]

log = logging.getLogger("ikbench.jobs.studies_report")


def run(config: Mapping, html: str, tex: str, roots: Mapping[str, str]) -> None:
    """config: the report's sections plus ``studies``; roots: study name -> results folder."""
    for path in write_studies_report(dict(config), html, tex, dict(roots), pdf=False):
        log.info("wrote %s", path)
