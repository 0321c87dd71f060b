"""Rule discrepancy_figure (script: workflow/scripts/discrepancy_figure.py): our mean and std of
f_pose with bootstrap bands along the budget axis against the paper's values, and the budgets
fitted per solver."""

from __future__ import annotations

import logging

import pandas as pd

from ikbench.analysis.discrepancy.figure import band_figure
from ikbench.analysis.discrepancy.verdict_tables import paper_frame
from ikbench.analysis.figures.style import save_figure

__all__ = ["run"]

log = logging.getLogger("ikbench.jobs.discrepancy_figure")


def run(bands_path: str, cells_path: str, outdir: str) -> None:
    """outdir/budget.png and .pdf (discrepancy.figure.band_figure)."""
    bands = pd.read_csv(bands_path)
    cells = pd.read_csv(cells_path)
    paper = paper_frame(sorted(bands["pose"].unique()))
    fig = band_figure(bands, cells[cells["family"] == "per_solver"], paper)
    for path in save_figure(fig, outdir, "budget"):
        log.info("wrote %s", path)
