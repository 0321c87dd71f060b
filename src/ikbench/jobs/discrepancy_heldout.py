"""Rule discrepancy_heldout: the budget families and the mean-matched protocol fitted on the
paper study's curves (means only) and judged held out, their per-cell table, and the bootstrap
bands of the figure."""

from __future__ import annotations

import logging
from collections.abc import Mapping

from ikbench.analysis.discrepancy.verdict_tables import band_table, heldout_tables
from ikbench.runs.atomic import write_csv
from ikbench.runs.parquet_read import read_parquet

__all__ = ["run"]

log = logging.getLogger("ikbench.jobs.discrepancy_heldout")


def run(spec: Mapping, inputs: Mapping, outputs: Mapping) -> None:
    """spec: setup.hypotheses.heldout_spec; inputs: curves, runs (the paper study's); outputs:
    heldout, cells, bands (CSV)."""
    curves = read_parquet(inputs["curves"], columns=["solver", "pose", "run", "best_f_pose",
                                                        "evaluations"])  # fmt: skip
    runs = read_parquet(inputs["runs"], columns=["solver", "pose", "run", "time_s",
                                                    "evaluations"])  # fmt: skip
    summary, cells, prepared, _ = heldout_tables(curves, runs, spec)
    write_csv(summary, outputs["heldout"])
    write_csv(cells, outputs["cells"])
    write_csv(band_table(prepared, float(spec["alpha"])), outputs["bands"])
    log.info("held-out table:\n%s", summary[["family", "k", "neg2ll", "aicc", "in_sample",
                                             "lopo", "heldout_std", "explained", "kept",
                                             "chosen"]])  # fmt: skip
