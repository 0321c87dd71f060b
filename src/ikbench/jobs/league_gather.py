"""Rule league_gather: every league shard, checked complete -> results/league/runs.parquet."""

from __future__ import annotations

from collections.abc import Mapping

from ikbench.league.collect import gather
from ikbench.storage.atomic import write_frame

__all__ = ["run"]


def run(spec: Mapping, inputs: Mapping, outputs: Mapping) -> None:
    """spec: setup.league_spec.gather_spec; inputs["shards"]; outputs["runs"]."""
    write_frame(gather(spec, inputs["shards"]), outputs["runs"])
