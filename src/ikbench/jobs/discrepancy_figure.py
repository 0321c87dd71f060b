"""Rule discrepancy_figure (script: workflow/scripts/discrepancy_figure.py): mean best-so-far
f_pose against evaluations with the paper's mean and best and the matched budget."""

from __future__ import annotations

import logging

import pandas as pd

from ikbench.analysis.discrepancy.figure import budget_figure
from ikbench.analysis.discrepancy.score_table import paper_cells
from ikbench.analysis.figures.style import save_figure
from ikbench.runs.parquet_read import read_parquet

__all__ = ["run"]

log = logging.getLogger("ikbench.jobs.discrepancy_figure")


def run(curves_path: str, cells_path: str, outdir: str) -> None:
    """outdir/budget.png and .pdf: mean best-so-far f_pose against evaluations per solver and
    pose (discrepancy.figure)."""
    curves = read_parquet(curves_path)
    paper = paper_cells(sorted(curves["pose"].unique()))
    fig = budget_figure(curves, pd.read_csv(cells_path), paper)
    for path in save_figure(fig, outdir, "budget"):
        log.info("wrote %s", path)
