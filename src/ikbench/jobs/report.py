"""Rule report: report/report.html and report/report.tex of the paper study (rule report_pdf
compiles the PDF).

The report documents every solver the study runs (defaults and choices of each solver,
ikbench.report.methods), so its code inputs hold those solvers' modules too.
"""

from __future__ import annotations

import logging
from collections.abc import Mapping
from pathlib import Path

from ikbench.pipeline.entry import optional_file
from ikbench.report.paper_report import write_report

__all__ = ["run"]

log = logging.getLogger("ikbench.jobs.report")


def _folder(files) -> str:
    return str(Path(files if isinstance(files, str) else files[0]).parent)


def run(spec: Mapping, inputs: Mapping, outputs: Mapping) -> None:
    """spec: the config sections the report reads; inputs: tables, figures (their files, read
    from their folders), runs, lm, trajectory (or none), stats, discrepancy, benchmarks (the
    paper study's benchmark files, under <runs folder>/benchmarks); outputs: html, tex. No
    discrepancy files (a robot other than the paper's UR3): the report has no such section."""
    benchmark_root = str(Path(inputs["runs"]).parent / "benchmarks")
    paths = write_report(dict(spec), outputs["html"], outputs["tex"], _folder(inputs["tables"]),
                         _folder(inputs["figures"]), inputs["runs"], inputs["lm"],
                         optional_file(inputs["trajectory"]), list(inputs["stats"]),
                         list(inputs["benchmarks"]), benchmark_root, pdf=False,
                         discrepancy_dir=_folder(inputs["discrepancy"]) if inputs["discrepancy"]
                         else None)  # fmt: skip
    for path in paths:
        log.info("wrote %s", path)
