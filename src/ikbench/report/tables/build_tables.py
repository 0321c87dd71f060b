"""All paper tables of one study, built in the paper's order
(ikbench.report.tables.table_registry.TABLES) and written as CSV, booktabs LaTeX and an HTML
fragment each."""

from __future__ import annotations

import logging
import os
from collections.abc import Mapping
from pathlib import Path

from ikbench.rendering.table_model import Table
from ikbench.rendering.table_output import write_table_files
from ikbench.report.inputs import Inputs, load_inputs
from ikbench.report.tables.table_registry import TABLES

__all__ = ["build_tables", "write_tables", "run"]

log = logging.getLogger(__name__)


def build_tables(inputs: Inputs) -> list[Table]:
    """All tables in the paper's order (ikbench.report.tables.table_registry.TABLES)."""
    return [spec.build(inputs) for spec in TABLES]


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


def run(spec: Mapping, inputs: Mapping, outputs: Mapping) -> None:
    """Rule tables: every paper table of the paper study as CSV, booktabs LaTeX and an HTML
    fragment -> results/tables/. spec: the config sections the tables read; inputs: runs, lm,
    trajectory (or None), stats, tuning; outputs: csv, tex, html (written into their folder)."""
    outdir = Path(outputs["csv"][0]).parent
    for path in write_tables(dict(spec), outdir, inputs["runs"], inputs["lm"],
                             inputs["trajectory"], list(inputs["stats"]),
                             list(inputs["tuning"] or [])):  # fmt: skip
        log.info("wrote %s", path)
