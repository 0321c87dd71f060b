"""Rule league_shard: one solver on one range of the league's queries."""

from __future__ import annotations

from collections.abc import Mapping

from ikbench.league.query_shard import solve_queries
from ikbench.storage.atomic import write_frame
from ikbench.storage.parquet_read import read_parquet

__all__ = ["run"]

PROGRESS_EVERY = 1000  # queries between progress lines (a league shard is long and fast)


def run(spec: Mapping, inputs: Mapping, outputs: Mapping) -> None:
    """spec: setup.league_spec.shard_spec; inputs["queries"]; outputs["shard"]."""
    queries = read_parquet(inputs["queries"])
    write_frame(solve_queries(spec, queries, PROGRESS_EVERY), outputs["shard"])
