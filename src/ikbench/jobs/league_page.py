"""Rule league_page (script: workflow/scripts/league_page.py): the league table, goal check,
paired tests, ECDF figure and report/league.html."""

from __future__ import annotations

from collections.abc import Mapping

from ikbench.analysis.league.page import write_league
from ikbench.runs.parquet_read import read_parquet

__all__ = ["run"]


def run(spec: Mapping, runs: str, out_dir: str, html: str) -> None:
    """spec: league.spec.summary_spec; runs: the gathered runs (results/league/runs.parquet)."""
    write_league(spec, read_parquet(runs), out_dir, html)
