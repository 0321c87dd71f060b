"""Rule gather: all shards of a study -> {root}/runs.parquet and {root}/curves.parquet."""

from __future__ import annotations

from collections.abc import Mapping

from ikbench.paper.gather import gather

__all__ = ["run"]


def run(spec: Mapping, inputs: Mapping, outputs: Mapping) -> None:
    """spec: setup.jobspecs.gather_spec; inputs: runs, curves (the shard files); outputs: runs,
    curves."""
    gather(spec, inputs["runs"], inputs["curves"], outputs["runs"], outputs["curves"])
