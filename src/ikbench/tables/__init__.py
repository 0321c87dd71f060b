"""Every paper table (2-20, plus companions 15b and 15c), ours beside the paper's.

`build_tables(inputs)` returns the tables in the paper's order; `write_tables` writes each as
CSV, booktabs LaTeX and an HTML fragment (results/tables/table-NN.{csv,tex,html}).
"""

from __future__ import annotations

import os
from pathlib import Path

from ikbench.tables.diagnostics import levene_table, normality_table
from ikbench.tables.fk_check import fk_check_table
from ikbench.tables.inputs import Inputs, load_inputs
from ikbench.tables.lm_table import lm_table
from ikbench.tables.model import Table
from ikbench.tables.paper import paper_poses
from ikbench.tables.performance import (
    best_joints_table,
    execution_error_table,
    mse_table,
    summary_table,
)
from ikbench.tables.ranking import friedman_table, mean_rank_table, wilcoxon_table
from ikbench.tables.render import write_table_files
from ikbench.tables.setup import dh_table, hyperparameter_table, poses_table
from ikbench.tables.trajectory import trajectory_joints_table, trajectory_mse_table, waypoints_table

__all__ = ["Table", "Inputs", "build_tables", "write_tables", "table_stems", "load_inputs"]


def build_tables(inputs: Inputs) -> list[Table]:
    """All tables in the paper's order."""
    tables = [dh_table(inputs), hyperparameter_table(inputs), poses_table(inputs),
              normality_table(inputs), levene_table(inputs), lm_table(inputs)]  # fmt: skip
    for pose in paper_poses():
        tables += [summary_table(inputs, pose), best_joints_table(inputs, pose)]
    tables += [mse_table(inputs), friedman_table(inputs), mean_rank_table(inputs),
               wilcoxon_table(inputs), execution_error_table(inputs), fk_check_table(inputs),
               waypoints_table(inputs), trajectory_mse_table(inputs),
               trajectory_joints_table(inputs)]  # fmt: skip
    return tables


def table_stems() -> list[str]:
    """File stems of every table build_tables makes (for the workflow's outputs)."""
    numbers = ["2", "3", "4", "5", "6", "7"]
    for i, _ in enumerate(paper_poses()):
        numbers += [str(8 + 2 * i), str(9 + 2 * i)]
    numbers += ["14", "15", "15b", "15c", "16", "17", "18", "19", "20"]
    return [Table(n, "", None, []).stem for n in numbers]


def write_tables(
    config: dict,
    outdir: str | os.PathLike,
    runs: str | os.PathLike | None,
    lm: str | os.PathLike | None = None,
    trajectory: str | os.PathLike | None = None,
    stats=(),
    tuning=(),
    study: str = "paper",
) -> list[Path]:
    """Load one study's results and write every table's CSV, LaTeX and HTML into outdir."""
    inputs = load_inputs(config, runs, lm=lm, trajectory=trajectory, stats=stats, tuning=tuning,
                         study=study)  # fmt: skip
    paths: list[Path] = []
    for table in build_tables(inputs):
        paths += write_table_files(table, outdir)
    return paths
