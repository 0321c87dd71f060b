"""Rule figures: every report figure of the paper study as PNG and PDF -> results/figures/
(Agg backend, in a process of its own: pyplot is not thread-safe)."""

from __future__ import annotations

import logging
from collections.abc import Mapping
from pathlib import Path

from ikbench.pipeline.entry import optional_file
from ikbench.report.figures.build_figures import write_figures

__all__ = ["run"]

log = logging.getLogger("ikbench.jobs.figures")


def run(spec: Mapping, inputs: Mapping, outputs: Mapping) -> None:
    """spec: the config sections the figures read plus ``ecdf_targets``; inputs: runs, curves,
    lm, trajectory (or none), stats; outputs: png, pdf (written into their folder)."""
    config = {k: v for k, v in spec.items() if k != "ecdf_targets"}
    outdir = Path(outputs["png"][0]).parent
    for path in write_figures(config, outdir, inputs["runs"], inputs["curves"], inputs["lm"],
                              optional_file(inputs["trajectory"]), list(inputs["stats"]),
                              list(spec["ecdf_targets"])):  # fmt: skip
        log.info("wrote %s", path)
