"""Rule discrepancy_figure: mean best-so-far f_pose against evaluations with the paper's mean
and best and the matched budget."""

from __future__ import annotations

import logging
from collections.abc import Mapping
from pathlib import Path

import pandas as pd

from ikbench.analysis.discrepancy.figure import budget_figure
from ikbench.analysis.discrepancy.score_table import paper_cells
from ikbench.analysis.figures.style import save_figure

__all__ = ["run"]

log = logging.getLogger("ikbench.jobs.discrepancy_figure")


def run(spec: Mapping, inputs: Mapping, outputs: Mapping) -> None:
    """outputs: png, pdf (budget.png and .pdf): mean best-so-far f_pose against evaluations per
    solver and pose (analysis.discrepancy.figure); inputs: curves, cells."""
    curves = pd.read_parquet(inputs["curves"])
    paper = paper_cells(sorted(curves["pose"].unique()))
    fig = budget_figure(curves, pd.read_csv(inputs["cells"]), paper)
    for path in save_figure(fig, Path(outputs["png"]).parent, Path(outputs["png"]).stem):
        log.info("wrote %s", path)
