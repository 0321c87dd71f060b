"""Rule league_throughput: TRAC-IK's and solve_batch's throughput on one robot ->
results/league/<robot>/throughput.parquet."""

from __future__ import annotations

from collections.abc import Mapping

from ikbench.league.throughput import measure
from ikbench.storage.atomic import write_frame
from ikbench.storage.parquet_read import read_parquet

__all__ = ["run"]


def run(spec: Mapping, inputs: Mapping, outputs: Mapping) -> None:
    """spec: setup.league_spec.throughput_spec; inputs["queries"]; outputs["throughput"]."""
    write_frame(measure(spec, read_parquet(inputs["queries"])), outputs["throughput"])
