"""The one list of report tables: each table's number, file stem and builder, in the paper's order.

Everything that names tables (build_tables, the workflow's outputs, the report outline, the
findings' table references) derives from :data:`TABLES`.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

from ikbench.paper.numbers import not_paper_robot_reason, paper_poses
from ikbench.rendering.table_model import NOT_APPLICABLE, Table, ours_only, table_stem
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
from ikbench.report.tables.trajectory_tables import (
    trajectory_joints_table,
    trajectory_mse_table,
    waypoints_table,
)

__all__ = ["TableSpec", "TABLES", "table_spec", "table_stems", "summary_numbers"]


@dataclass(frozen=True)
class TableSpec:
    """One table: number ('8', '15b'), builder(inputs, number[, pose]) and, for the per-pose
    tables, the paper pose it shows."""

    number: str
    builder: Callable[..., Table]
    pose: str | None = None

    @property
    def stem(self) -> str:
        return table_stem(self.number)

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


def _tables() -> list[TableSpec]:
    specs = [TableSpec("2", dh_table), TableSpec("3", hyperparameter_table),
             TableSpec("4", poses_table), TableSpec("5", normality_table),
             TableSpec("6", levene_table), TableSpec("7", lm_table)]  # fmt: skip
    for i, pose in enumerate(paper_poses()):
        specs += [TableSpec(str(8 + 2 * i), summary_table, pose),
                  TableSpec(str(9 + 2 * i), best_joints_table, pose)]  # fmt: skip
    specs += [TableSpec("14", mse_table), TableSpec("15", friedman_table),
              TableSpec("15b", mean_rank_table), TableSpec("15c", wilcoxon_table),
              TableSpec("16", execution_error_table), TableSpec("17", fk_check_table),
              TableSpec("18", waypoints_table), TableSpec("19", trajectory_mse_table),
              TableSpec("20", trajectory_joints_table)]  # fmt: skip
    return specs


TABLES = _tables()


def table_spec(number: str) -> TableSpec:
    """The table of that number; KeyError naming it when there is none."""
    for spec in TABLES:
        if spec.number == number:
            return spec
    raise KeyError(f"no table {number!r} (tables: {[s.number for s in TABLES]})")


def table_stems() -> list[str]:
    """File stems of every table, in the paper's order (the workflow's outputs)."""
    return [spec.stem for spec in TABLES]


def summary_numbers() -> dict[str, str]:
    """{paper pose: number of its performance-summary table}, e.g. {'pose1': '8', ...}."""
    return {s.pose: s.number for s in TABLES if s.builder is summary_table}
