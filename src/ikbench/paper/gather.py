"""All shards of a study into one run table and one curve table, checked complete.

:func:`gather` concatenates the shards' Parquet tables (records.RUNS_SCHEMA and CURVES_SCHEMA),
checks that every (solver, pose, run) of the gather spec (ikbench.paper.specs.gather_spec)
appears exactly once, sorts by the key columns and writes both tables atomically, with the
joint units the shards record (:func:`ikbench.storage.records.with_joint_units`).
"""

from __future__ import annotations

import logging
import os
from collections.abc import Mapping, Sequence

import pandas as pd

from ikbench.storage import records
from ikbench.storage.atomic import write_arrow
from ikbench.storage.parquet_read import read_arrow

__all__ = ["gather", "run"]

log = logging.getLogger("ikbench.paper.gather")


def _check_complete(table, spec: Mapping, what: str) -> None:
    keys = table.select(["solver", "pose", "run"]).to_pandas()
    expected = pd.MultiIndex.from_product(
        [spec["solvers"], spec["poses"], range(int(spec["runs"]))], names=["solver", "pose", "run"]
    )
    got = pd.MultiIndex.from_frame(keys)
    if got.has_duplicates:
        dup = got[got.duplicated()][:5].tolist()
        raise ValueError(f"{what}: duplicate (solver, pose, run) keys, e.g. {dup}")
    missing = expected.difference(got)
    extra = got.difference(expected)
    if len(missing) or len(extra):
        raise ValueError(
            f"{what}: {len(missing)} missing and {len(extra)} unexpected (solver, pose, run) "
            f"keys, e.g. missing {missing[:3].tolist()} unexpected {extra[:3].tolist()}"
        )


def gather(
    spec: Mapping,
    shard_runs: Sequence[str | os.PathLike],
    shard_curves: Sequence[str | os.PathLike],
    out_runs: str | os.PathLike,
    out_curves: str | os.PathLike,
) -> None:
    """Concatenate a study's shards (pyarrow, no pandas round trip), check that every
    (solver, pose, run) appears exactly once, sort by the key columns, write atomically."""
    import pyarrow as pa

    order = [(k, "ascending") for k in records.KEY_COLUMNS]
    for paths, out, schema, what in (
        (shard_curves, out_curves, records.CURVES_SCHEMA, "curves"),
        (shard_runs, out_runs, records.RUNS_SCHEMA, "runs"),
    ):  # each shard checked (digest, page checksums) as it is read
        if paths and "q" in schema.names:  # the shards' joint units (one per joint, or rad)
            first = read_arrow(paths[0], columns=["q"])
            schema = records.with_joint_units(schema, records.joint_units(first.schema))
        tables = [read_arrow(p, schema=schema) for p in paths]
        table = pa.concat_tables(tables) if tables else schema.empty_table()
        _check_complete(table, spec, f"{spec['study']} {what}")
        write_arrow(table.sort_by(order), out)
        log.info("%s: %d rows from %d shards -> %s", what, table.num_rows, len(tables), out)


def run(spec: Mapping, inputs: Mapping, outputs: Mapping) -> None:
    """Rule gather: all shards of a study -> {root}/runs.parquet and {root}/curves.parquet.
    spec: ikbench.paper.specs.gather_spec; inputs: runs, curves (the shard files); outputs:
    runs, curves."""
    gather(spec, inputs["runs"], inputs["curves"], outputs["runs"], outputs["curves"])
