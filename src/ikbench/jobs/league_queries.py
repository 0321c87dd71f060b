"""Rule league_queries: the league's paired queries -> results/league/queries.parquet."""

from __future__ import annotations

from collections.abc import Mapping

from ikbench.league.queries import build_queries
from ikbench.storage.atomic import write_frame

__all__ = ["run"]


def run(spec: Mapping, inputs: Mapping, outputs: Mapping) -> None:
    """spec: setup.league_spec.queries_spec; outputs["queries"]."""
    write_frame(build_queries(spec), outputs["queries"])
