"""Rule discrepancy_figure: our mean and std of f_pose with bootstrap bands along the budget
axis against the paper's values, and the budgets fitted per solver."""

from __future__ import annotations

import logging
from collections.abc import Mapping
from pathlib import Path

import pandas as pd

from ikbench.discrepancy.budget_figure import band_figure
from ikbench.discrepancy.verdict_tables import paper_frame
from ikbench.rendering.figure_style import save_figure

__all__ = ["run"]

log = logging.getLogger("ikbench.jobs.discrepancy_figure")


def run(spec: Mapping, inputs: Mapping, outputs: Mapping) -> None:
    """inputs: bands, cells (of discrepancy_heldout); outputs: png, pdf (band_figure)."""
    bands = pd.read_csv(inputs["bands"])
    cells = pd.read_csv(inputs["cells"])
    paper = paper_frame(sorted(bands["pose"].unique()))
    fig = band_figure(bands, cells[cells["family"] == "per_solver"], paper)
    png = Path(outputs["png"])
    for path in save_figure(fig, png.parent, png.stem):
        log.info("wrote %s", path)
