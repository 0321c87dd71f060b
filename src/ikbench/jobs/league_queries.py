"""Rule league_queries: the league's paired queries -> results/league/queries.parquet."""

from __future__ import annotations

from collections.abc import Mapping

from ikbench.runs.atomic import write_frame
from ikbench.runs.league_queries import build_queries

__all__ = ["run"]


def run(spec: Mapping, inputs: Mapping, outputs: Mapping) -> None:
    """spec: setup.league_spec.queries_spec; outputs["queries"]."""
    write_frame(build_queries(spec), outputs["queries"])
