"""Rule studies_report: report/studies.html and report/studies.tex, one section per study
group (rule studies_pdf compiles the PDF)."""

from __future__ import annotations

import logging
from collections.abc import Mapping

from ikbench.studies.studies_report import write_studies_report

__all__ = ["run"]

log = logging.getLogger("ikbench.jobs.studies_report")


def run(spec: Mapping, inputs: Mapping, outputs: Mapping) -> None:
    """spec: the report's config sections plus ``studies`` and ``roots`` (study name ->
    results folder); inputs: every study's files (read from the roots); outputs: html, tex."""
    config = {k: v for k, v in spec.items() if k != "roots"}
    for path in write_studies_report(config, outputs["html"], outputs["tex"],
                                     dict(spec["roots"]), pdf=False):  # fmt: skip
        log.info("wrote %s", path)
