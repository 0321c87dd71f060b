"""Rule league_page: the league table, goal check, paired tests, ECDF figure and
report/league.html."""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path

import pandas as pd

from ikbench.league.page import write_league
from ikbench.storage.parquet_read import read_parquet

__all__ = ["run"]


def run(spec: Mapping, inputs: Mapping, outputs: Mapping) -> None:
    """spec: setup.league_spec.summary_spec; inputs["runs"]: results/league/runs.parquet,
    inputs["throughput"]: each robot's throughput.parquet (none: not measured); outputs: html,
    table (its folder receives every table and the figure), figure."""
    out_dir = str(Path(outputs["table"]).parent)
    paths = inputs.get("throughput") or []
    paths = [paths] if isinstance(paths, str) else paths
    throughput = pd.concat([read_parquet(p) for p in paths], ignore_index=True) if paths else None
    write_league(spec, read_parquet(inputs["runs"]), out_dir, outputs["html"], throughput)
