"""All league shards, every robot, in one run table (a ``robot`` column), checked complete."""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import numpy as np
import pandas as pd

from ikbench.storage.atomic import write_frame
from ikbench.storage.parquet_read import read_parquet

__all__ = ["gather", "run"]


def gather(spec: Mapping, shards: Sequence[str]) -> pd.DataFrame:
    """All shards of every robot in one table, checked: each robot's solver has queries 0..n-1
    exactly once and no other solver ran there (``spec["query_counts"]``: robot -> solver ->
    n). Rows sorted by robot (spec order), solver, query."""
    runs = pd.concat([read_parquet(path) for path in shards], ignore_index=True)
    expected = spec["query_counts"]
    for robot, counts in expected.items():
        on_robot = runs[runs["robot"] == robot]
        extra = sorted(set(on_robot["solver"]) - set(counts))
        if extra:
            raise ValueError(f"league runs of {robot}: unexpected solvers {extra}")
        for solver, n in counts.items():
            got = np.sort(on_robot.loc[on_robot["solver"] == solver, "query"].to_numpy())
            if not np.array_equal(got, np.arange(n)):
                raise ValueError(f"league runs of {solver} on {robot}: expected queries "
                                 f"0..{n - 1}, got {len(got)} rows")  # fmt: skip
    others = sorted(set(runs["robot"]) - set(expected))
    if others:
        raise ValueError(f"league runs: unexpected robots {others}")
    order = {robot: k for k, robot in enumerate(expected)}
    runs = runs.assign(_order=runs["robot"].map(order))
    runs = runs.sort_values(["_order", "solver", "query"], kind="stable")
    return runs.drop(columns="_order").reset_index(drop=True)


def run(spec: Mapping, inputs: Mapping, outputs: Mapping) -> None:
    """Rule league_gather: every league shard, checked complete ->
    results/league/runs.parquet. spec: ikbench.league.settings.gather_spec; inputs["shards"];
    outputs["runs"]."""
    write_frame(gather(spec, inputs["shards"]), outputs["runs"])
