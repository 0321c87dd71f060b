"""Rule discrepancy_budget: the per-cell matched budgets of the paper study's curves and the
common / per-solver budgets."""

from __future__ import annotations

import logging
from collections.abc import Mapping

import pandas as pd

from ikbench.analysis.discrepancy import budget
from ikbench.analysis.discrepancy.score_table import paper_cells
from ikbench.runs.atomic import write_csv

__all__ = ["run"]

log = logging.getLogger("ikbench.jobs.discrepancy_budget")


def run(spec: Mapping, inputs: Mapping, outputs: Mapping) -> None:
    """Per-cell matched budgets and the common / per-solver budgets with the paper's times.
    spec: setup.hypotheses.budget_spec; inputs["curves"]; outputs: cells, shared."""
    curves = pd.read_parquet(inputs["curves"])
    cells = budget.curve_cells(curves)
    paper = paper_cells(sorted(curves["pose"].unique()))
    table = budget.budget_table(cells, paper, spec["best_of"], spec["best_floor"])
    shared = budget.shared_budgets(cells, paper, spec["best_of"], spec["best_floor"])
    write_csv(table, outputs["cells"])
    write_csv(shared, outputs["shared"])
    log.info("matched budgets of %d cells; common %s", len(table), shared.iloc[0].to_dict())
