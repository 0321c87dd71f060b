"""Rules report_pdf and studies_pdf: pdflatex on a report's .tex -> its .pdf."""

from __future__ import annotations

import logging
from collections.abc import Mapping

from ikbench.rendering.latex import compile_pdf

__all__ = ["run"]

log = logging.getLogger("ikbench.jobs.pdf")


def run(spec: Mapping, inputs: Mapping, outputs: Mapping) -> None:
    """inputs["tex"]: the report's LaTeX (its figures beside it); outputs["pdf"]."""
    if compile_pdf(inputs["tex"]) is None:
        raise SystemExit(f"pdflatex not found: {inputs['tex']} not compiled")
    log.info("wrote %s", outputs["pdf"])
