"""Is a file the one that was written? The checks the workflow runs on every Parquet file it
wrote when it builds its DAG, and what it does with a damaged one.

A file is good when its SHA-256 is the one recorded when it was written (``<file>.sha256``,
:mod:`ikbench.storage.digests`), its Parquet footer reads and, where they are known, its
columns and types are those of a schema and it holds the expected number of rows. The digest
finds any changed byte (a flipped bit in a data page or in the footer, a truncation, a partial
copy); the footer check says what is wrong when the file no longer parses. A damaged file is set
aside as ``<name>.damaged`` (so Snakemake sees it missing) and becomes a target of the run, so
that exactly it and what reads it are rebuilt (:func:`plan_rebuild_files`; the Monte Carlo
shards: :func:`ikbench.paper.shards.plan_rebuild`).
"""

from __future__ import annotations

import functools
import os
from collections.abc import Iterable
from dataclasses import dataclass
from pathlib import Path

from ikbench.storage import digests

__all__ = [
    "DAMAGED_SUFFIX",
    "MISSING",
    "Rebuild",
    "content_problem",
    "damaged_message",
    "file_problem",
    "file_problems",
    "plan_rebuild_files",
    "set_aside",
]

DAMAGED_SUFFIX = ".damaged"
MISSING = object()  # file_problems' mark of a file that does not exist


def _type_name(type_) -> str:
    """A column type's name, list types without their item's name (Parquet writes "element"
    where pyarrow says "item")."""
    import pyarrow as pa

    if pa.types.is_list(type_):
        return f"list<{_type_name(type_.value_type)}>"
    return str(type_)


def _columns(schema) -> list[tuple[str, str]]:
    return [(field.name, _type_name(field.type)) for field in schema]


@functools.lru_cache(maxsize=8)
def _parquet_schema(schema):
    """The Parquet schema a file written with the Arrow ``schema`` has (compared in well under
    a microsecond; converting a file's schema to Arrow costs ~0.1 ms)."""
    import io

    import pyarrow as pa
    import pyarrow.parquet as pq

    buffer = io.BytesIO()
    pq.write_table(schema.empty_table(), buffer)
    return pq.read_metadata(pa.BufferReader(buffer.getvalue())).schema


def file_problem(path: str | os.PathLike, schema=None, rows: int | None = None) -> str | None:
    """Why the Parquet file at ``path`` is not the complete file written (unreadable footer,
    other columns or types than ``schema``, not ``rows`` rows, a SHA-256 other than the one
    recorded or none recorded), or None when it is. ``schema`` and ``rows`` None: not checked.
    The file must exist; its footer is read, then the whole file is hashed in chunks."""
    return _footer_problem(path, schema, rows) or digests.digest_problem(path)


def content_problem(path: str | os.PathLike, data: bytes, schema=None, rows=None) -> str | None:
    """:func:`file_problem` of the bytes ``data`` of the file at ``path`` (its digest record is
    read from ``<path>.sha256``)."""
    import pyarrow as pa

    return _footer_problem(pa.BufferReader(data), schema, rows) or digests.digest_problem(
        path, data
    )


def _footer_problem(source, schema, rows) -> str | None:
    """The footer part of :func:`file_problem`; ``source`` a path or a pyarrow buffer."""
    import pyarrow.parquet as pq

    try:
        metadata = pq.read_metadata(source)
        same = schema is None or metadata.schema.equals(_parquet_schema(schema))
        columns = None if same else _columns(metadata.schema.to_arrow_schema())
    except Exception as exc:  # pyarrow raises many types: any reader error means a damaged file
        return f"unreadable ({type(exc).__name__}: {exc})"
    if not same:
        expected = _columns(schema)
        if columns != expected:
            missing = sorted(set(expected) - set(columns))
            extra = sorted(set(columns) - set(expected))
            return f"wrong schema (missing {missing}, unexpected {extra})"
    if rows is not None and metadata.num_rows != rows:
        return f"{metadata.num_rows} rows, {rows} expected"
    return None


def set_aside(path: str | os.PathLike) -> Path:
    """Rename ``path`` to ``<path>.damaged`` (replacing an older one); returns the new path.
    Its digest record stays: the rebuild rewrites it."""
    aside = Path(f"{os.fspath(path)}{DAMAGED_SUFFIX}")
    os.replace(path, aside)
    return aside


def damaged_message(path: str, problem: str) -> str:
    """Set ``path`` aside (:func:`set_aside`) and say so, with its ``problem``."""
    aside = set_aside(path)
    return f"{path} is damaged ({problem}): set aside as {aside.name}, it will be recomputed"


@dataclass(frozen=True)
class Rebuild:
    """What a rebuild plan found: files to rebuild (targets), and one line per problem."""

    targets: list[str]
    messages: list[str]


def file_problems(files: list[tuple[str, object, int | None]]) -> list:
    """:func:`file_problem` of each (path, schema, rows), or MISSING, in order. Hashing is most
    of the cost and hashlib releases the GIL, so a few threads share it (on 2 idle cores the
    check takes about half the time)."""
    from concurrent.futures import ThreadPoolExecutor

    def problem(item):
        path, schema, rows = item
        return file_problem(path, schema, rows) if os.path.exists(path) else MISSING

    with ThreadPoolExecutor(max_workers=min(4, os.cpu_count() or 1)) as pool:
        return list(pool.map(problem, files))


def plan_rebuild_files(paths: Iterable[str | os.PathLike]) -> Rebuild:
    """Check every existing file of ``paths`` (Parquet files some rule writes: gathered tables,
    statistics, league files) against its digest record and footer; set damaged ones aside.
    Targets: the files set aside (Snakemake would not rebuild a missing file whose consumers
    are up to date). Missing files are left to Snakemake."""
    files = [(os.fspath(path), None, None) for path in paths]
    targets: list[str] = []
    messages: list[str] = []
    for (path, _, _), problem in zip(files, file_problems(files), strict=True):
        if problem and problem is not MISSING:
            messages.append(damaged_message(path, problem))
            targets.append(path)
    return Rebuild(targets, messages)
