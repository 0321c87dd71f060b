"""Rule discrepancy_budget (script: workflow/scripts/discrepancy_budget.py): the per-cell
matched budgets of the paper study's curves and the common / per-solver budgets."""

from __future__ import annotations

import logging
from collections.abc import Mapping

from ikbench.analysis.discrepancy import budget
from ikbench.analysis.discrepancy.score_table import paper_cells
from ikbench.runs.atomic import write_csv
from ikbench.runs.parquet_read import read_parquet

__all__ = ["run"]

log = logging.getLogger("ikbench.jobs.discrepancy_budget")


def run(spec: Mapping, curves_path: str, cells_out: str, shared_out: str) -> None:
    """Per-cell matched budgets and the common / per-solver budgets with the paper's times."""
    curves = read_parquet(curves_path)
    cells = budget.curve_cells(curves)
    paper = paper_cells(sorted(curves["pose"].unique()))
    table = budget.budget_table(cells, paper, spec["best_of"], spec["best_floor"])
    shared = budget.shared_budgets(cells, paper, spec["best_of"], spec["best_floor"])
    write_csv(table, cells_out)
    write_csv(shared, shared_out)
    log.info("matched budgets of %d cells; common %s", len(table), shared.iloc[0].to_dict())
