"""The Monte Carlo shards of a study on disk: where they live, and which must be rebuilt.

Layout: ``{root}/shards/{solver}/{block}/{shard}.parquet`` (the run table of one job) and
``... {shard}.curves.parquet`` (its best-so-far curves), for every solver x pose block x shard
of the study (:class:`ikbench.setup.studies.Study`).

Content check. A shard file is good when its Parquet footer reads, its columns and types are
those of the schema (:data:`ikbench.runs.records.RUNS_SCHEMA` / ``CURVES_SCHEMA``) and it holds one
row per (pose of the block, run of the shard). The footer is all that is read (a few kB), so
the check of every shard of the full study costs milliseconds; a truncated file loses its
footer and fails, whatever its mtime. The workflow runs :func:`plan_rebuild` when it builds
its DAG: a damaged file is set aside as ``<name>.damaged`` (so Snakemake sees it missing) and,
like a missing shard of a study whose ``runs.parquet`` already exists, becomes a target, so that
exactly those jobs and the study's gather rerun; the good shards and tables are reused.
"""

from __future__ import annotations

import os
from collections.abc import Iterable
from dataclasses import dataclass
from pathlib import Path

__all__ = ["Shard", "shards_of", "file_problem", "Rebuild", "plan_rebuild", "DAMAGED_SUFFIX"]

DAMAGED_SUFFIX = ".damaged"


@dataclass(frozen=True)
class Shard:
    """One Monte Carlo job's two files and the number of rows each must hold."""

    runs: str
    curves: str
    rows: int


def shards_of(study) -> list[Shard]:
    """Every shard of ``study`` (a :class:`ikbench.setup.studies.Study`) in (solver, block, shard)
    order."""
    out = []
    for solver in study.solvers:
        for block, poses in study.blocks().items():
            for shard in study.shards():
                start, stop = study.shard_runs(shard)
                stem = f"{study.root}/shards/{solver}/{block}/{shard}"
                out.append(Shard(f"{stem}.parquet", f"{stem}.curves.parquet",
                                 len(poses) * (stop - start)))  # fmt: skip
    return out


def _type_name(type_) -> str:
    """A column type's name, list types without their item's name (Parquet writes "element"
    where pyarrow says "item")."""
    import pyarrow as pa

    if pa.types.is_list(type_):
        return f"list<{_type_name(type_.value_type)}>"
    return str(type_)


def _columns(schema) -> list[tuple[str, str]]:
    return [(field.name, _type_name(field.type)) for field in schema]


def file_problem(path: str | os.PathLike, schema, rows: int) -> str | None:
    """Why the Parquet file at ``path`` is not a complete shard (unreadable, other columns or
    types than ``schema``, not ``rows`` rows), or None when it is one. The file must exist."""
    import pyarrow.parquet as pq

    try:
        metadata = pq.read_metadata(path)
        columns = _columns(metadata.schema.to_arrow_schema())
    except Exception as exc:  # pyarrow raises many types: any reader error means a damaged file
        return f"unreadable ({type(exc).__name__}: {exc})"
    expected = _columns(schema)
    if columns != expected:
        missing = sorted(set(expected) - set(columns))
        extra = sorted(set(columns) - set(expected))
        return f"wrong schema (missing {missing}, unexpected {extra})"
    if metadata.num_rows != rows:
        return f"{metadata.num_rows} rows, {rows} expected"
    return None


@dataclass(frozen=True)
class Rebuild:
    """What :func:`plan_rebuild` found: files to rebuild (targets), and one line per problem."""

    targets: list[str]
    messages: list[str]


def plan_rebuild(shards: Iterable[Shard], gathered: str | os.PathLike) -> Rebuild:
    """Check every existing shard file of one study; set damaged ones aside (renamed to
    ``<name>.damaged``). Targets: every file set aside, plus, while the study's gathered table
    ``gathered`` exists, every missing shard file (Snakemake would otherwise not rebuild a
    missing intermediate file whose consumer is up to date)."""
    from ikbench.runs.records import CURVES_SCHEMA, RUNS_SCHEMA

    gathered_exists = os.path.exists(gathered)
    targets: list[str] = []
    messages: list[str] = []
    for shard in shards:
        for path, schema in ((shard.runs, RUNS_SCHEMA), (shard.curves, CURVES_SCHEMA)):
            if not os.path.exists(path):
                if gathered_exists:
                    targets.append(path)
                    messages.append(f"shard {path} is missing: it will be recomputed")
                continue
            problem = file_problem(path, schema, shard.rows)
            if problem:
                aside = Path(f"{path}{DAMAGED_SUFFIX}")
                os.replace(path, aside)
                targets.append(path)
                messages.append(
                    f"shard {path} is damaged ({problem}): set aside as {aside.name}, it will "
                    "be recomputed"
                )
    return Rebuild(targets, messages)
