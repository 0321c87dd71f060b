"""The report tables with their builders: :data:`TABLES` is the catalog
(:mod:`ikbench.report.tables.table_catalog`: number and pose, in the paper's order) with each
table's builder from :data:`BUILDERS` (keyed by number; the per-pose tables by kind).

Everything that builds or cites tables (build_tables, the report outline, the findings' table
references) reads :data:`TABLES`; the workflow's outputs come from the catalog alone.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

from ikbench.paper.numbers import not_paper_robot_reason
from ikbench.rendering.table_model import NOT_APPLICABLE, Table, ours_only
from ikbench.report.inputs import Inputs
from ikbench.report.tables.diagnostic_tables import levene_table, normality_table
from ikbench.report.tables.fk_check import fk_check_table
from ikbench.report.tables.lm_table import lm_table
from ikbench.report.tables.performance import (
    best_joints_table,
    execution_error_table,
    mse_table,
    summary_table,
)
from ikbench.report.tables.ranking import friedman_table, mean_rank_table, wilcoxon_table
from ikbench.report.tables.setup_tables import dh_table, hyperparameter_table, poses_table
from ikbench.report.tables.table_catalog import CATALOG, TableEntry, table_stems
from ikbench.report.tables.trajectory_tables import (
    trajectory_joints_table,
    trajectory_mse_table,
    waypoints_table,
)

__all__ = ["TableSpec", "TABLES", "BUILDERS", "table_spec", "table_stems", "summary_numbers"]


@dataclass(frozen=True)
class TableSpec(TableEntry):
    """A catalog entry (number, pose, kind) and its builder(inputs, number[, pose])."""

    builder: Callable[..., Table] | None = None

    def build(self, inputs: Inputs) -> Table:
        """The table; for a robot other than the paper's UR3 without the paper's columns (its
        numbers are the UR3's)."""
        if self.pose is None:
            table = self.builder(inputs, self.number)
        else:
            table = self.builder(inputs, self.number, self.pose)
        if inputs.paper_robot() or table.columns[0].header == NOT_APPLICABLE:
            return table
        return ours_only(table, paper_not_applicable(inputs))


def paper_not_applicable(inputs: Inputs) -> str:
    """The note of a table whose paper columns are left out."""
    return f"The paper's columns are left out: {not_paper_robot_reason(inputs.robot())}"


# number (per-pose tables: kind) -> builder; the keys are the catalog's (tested)
BUILDERS: dict[str, Callable[..., Table]] = {
    "2": dh_table, "3": hyperparameter_table, "4": poses_table, "5": normality_table,
    "6": levene_table, "7": lm_table, "summary": summary_table, "best_joints": best_joints_table,
    "14": mse_table, "15": friedman_table, "15b": mean_rank_table, "15c": wilcoxon_table,
    "16": execution_error_table, "17": fk_check_table, "18": waypoints_table,
    "19": trajectory_mse_table, "20": trajectory_joints_table,
}  # fmt: skip

TABLES = [
    TableSpec(e.number, e.pose, e.kind, builder=BUILDERS[e.kind or e.number]) for e in CATALOG
]


def table_spec(number: str) -> TableSpec:
    """The table of that number; KeyError naming it when there is none."""
    for spec in TABLES:
        if spec.number == number:
            return spec
    raise KeyError(f"no table {number!r} (tables: {[s.number for s in TABLES]})")


def summary_numbers() -> dict[str, str]:
    """{paper pose: number of its performance-summary table}, e.g. {'pose1': '8', ...}."""
    return {s.pose: s.number for s in TABLES if s.kind == "summary"}
