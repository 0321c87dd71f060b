"""Atomic file output: a killed writer never leaves a file that looks complete.

Every writer in the package goes through :func:`atomic_output`: it writes a temporary file in
the target's directory (same file system, so the final rename is atomic on POSIX) and renames
it into place only when the write finished without error.

Parquet (:func:`write_arrow`, :func:`write_frame`) is written with Parquet's page checksums (a
CRC-32 of every data page, which readers check with ``page_checksum_verification``: see
:mod:`ikbench.storage.parquet_read`) and its SHA-256 recorded beside it (``<file>.sha256``,
:mod:`ikbench.storage.digests`) before the rename: a complete file always has its digest, and
a write that fails leaves no digest without its file. Dictionary encoding is asked for the flat
columns only (:func:`dictionary_columns`): pyarrow tries it on every column by default, and on
the float lists of a curves table (one value per iteration, nearly all distinct) that attempt
made a Monte Carlo shard's write 2.4x slower and its file 30 % larger, for nothing.
"""

from __future__ import annotations

import os
import tempfile
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path

from ikbench.storage import digests

__all__ = ["atomic_output", "write_text_atomic", "write_arrow", "dictionary_columns", "write_frame",
           "write_csv"]  # fmt: skip


@contextmanager
def atomic_output(path: str | os.PathLike, mode: int = 0o644) -> Iterator[Path]:
    """Yield a temporary path beside ``path``; rename it to ``path`` on success, delete it on
    error. The temporary name keeps the suffix (``.name.XXXX.png``) so that writers which infer
    the format from it (matplotlib) keep working. Creates the parent directory."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp_name = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=path.suffix)
    os.close(fd)
    tmp = Path(tmp_name)
    try:
        yield tmp
        os.chmod(tmp, mode)  # mkstemp creates 0600
        os.replace(tmp, path)
    except BaseException:
        tmp.unlink(missing_ok=True)
        raise


def write_text_atomic(text: str, path: str | os.PathLike) -> None:
    """Write ``text`` (UTF-8) to ``path`` atomically."""
    with atomic_output(path) as tmp:
        tmp.write_text(text, encoding="utf-8")


def write_arrow(table, path: str | os.PathLike) -> None:
    """Write a pyarrow Table to Parquet atomically, with page checksums, and record its SHA-256
    in ``<path>.sha256`` (written before the file is renamed into place; a writer killed in
    between leaves a new digest beside an old or no file, which reads as damaged or missing,
    never as good). IsADirectoryError, before anything is written, when ``path`` is a
    directory; when the file cannot be renamed into place the new digest is removed again, so
    a failed write leaves no digest without its file."""
    import pyarrow.parquet as pq

    path, sidecar = Path(path), digests.digest_path(path)
    if path.is_dir():
        raise IsADirectoryError(f"{path}: is a directory, not a file to write")
    placed = False
    try:
        with atomic_output(path) as tmp:
            pq.write_table(table, tmp, write_page_checksum=True,
                           use_dictionary=dictionary_columns(table.schema))  # fmt: skip
            write_text_atomic(digests.digest_line(path, digests.file_sha256(tmp)), sidecar)
            placed = True
    except BaseException:
        if placed:
            sidecar.unlink(missing_ok=True)
        raise


def dictionary_columns(schema) -> list[str]:
    """The columns of a pyarrow ``schema`` to dictionary-encode: the flat ones (names, labels
    and counts repeat), not the nested lists (a run's curve, its q)."""
    import pyarrow as pa

    return [field.name for field in schema if not pa.types.is_nested(field.type)]


def write_frame(frame, path: str | os.PathLike) -> None:
    """Write a pandas DataFrame (index dropped) to Parquet atomically (:func:`write_arrow`)."""
    import pyarrow as pa

    write_arrow(pa.Table.from_pandas(frame, preserve_index=False), path)


def write_csv(frame, path: str | os.PathLike) -> None:
    """Write a pandas DataFrame (index dropped) to CSV atomically."""
    with atomic_output(path) as tmp:
        frame.to_csv(tmp, index=False)
