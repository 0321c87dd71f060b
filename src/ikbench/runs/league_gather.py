"""All league shards in one run table, checked complete."""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import numpy as np
import pandas as pd

from ikbench.runs.parquet_read import read_parquet

__all__ = ["gather"]


def gather(spec: Mapping, shards: Sequence[str]) -> pd.DataFrame:
    """All shards in one table, checked: each solver has queries 0..n-1 exactly once
    (``spec["query_counts"]``: solver -> n)."""
    runs = pd.concat([read_parquet(path) for path in shards], ignore_index=True)
    for solver, n in spec["query_counts"].items():
        got = np.sort(runs.loc[runs["solver"] == solver, "query"].to_numpy())
        if not np.array_equal(got, np.arange(n)):
            raise ValueError(f"league runs of {solver}: expected queries 0..{n - 1}, "
                             f"got {len(got)} rows")  # fmt: skip
    return runs.sort_values(["solver", "query"], kind="stable").reset_index(drop=True)
