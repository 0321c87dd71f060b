"""The one Parquet reader of the package: a file is checked before any of it is used.

:func:`read_arrow` (a pyarrow Table) and :func:`read_parquet` (a pandas DataFrame) read the
file's bytes once, compare their SHA-256 with the digest recorded when the file was written
(``<file>.sha256``, :mod:`ikbench.storage.digests`) and decode them with pyarrow's
``page_checksum_verification`` (each data page's CRC-32, written by
:func:`ikbench.storage.atomic.write_arrow`). A mismatch, a malformed digest record, a failed page
checksum or an undecodable file raises :class:`DamagedFileError` naming the file: a damaged
file is never read. A file without a digest record (written by another program) is read with
the page checksums alone; the workflow's own files always have one, and the check at DAG build
(:mod:`ikbench.paper.shards`) and ``ikbench verify`` count a missing record as damage.
"""

from __future__ import annotations

import os
from collections.abc import Sequence
from typing import TYPE_CHECKING

import pyarrow as pa
import pyarrow.parquet as pq

from ikbench.storage import digests
from ikbench.untrusted import open_regular, os_reason

if TYPE_CHECKING:  # no pandas for a reader of Arrow tables (a Monte Carlo job reads none)
    import pandas as pd

__all__ = ["DamagedFileError", "read_arrow", "read_parquet"]


class DamagedFileError(ValueError):
    """A file that is not the one written: ``path`` and the ``problem`` found."""

    def __init__(self, path: str | os.PathLike, problem: str):
        super().__init__(
            f"damaged file {os.fspath(path)}: {problem}; rebuild it (snakemake sets it aside and "
            "recomputes it on its next run) or check the folder with `ikbench verify`"
        )
        self.path = os.fspath(path)
        self.problem = problem


def read_arrow(
    path: str | os.PathLike, columns: Sequence[str] | None = None, schema: pa.Schema | None = None
) -> pa.Table:
    """The Parquet file at ``path`` as a pyarrow Table (``columns`` only, if given; read as
    ``schema``, if given), after its digest and page checksums were checked."""
    try:
        with os.fdopen(open_regular(path), "rb") as handle:
            data = handle.read()
    except OSError as exc:  # a FIFO or device is refused without blocking
        if isinstance(exc, FileNotFoundError):
            raise
        raise DamagedFileError(path, f"unreadable ({os_reason(exc)})") from None
    if os.path.lexists(digests.digest_path(path)):
        problem = digests.digest_problem(path, data)
        if problem is not None:
            raise DamagedFileError(path, problem)
    try:
        return pq.read_table(
            pa.BufferReader(data),
            columns=None if columns is None else list(columns),
            schema=schema,
            page_checksum_verification=True,
        )
    except (pa.ArrowException, OSError) as exc:  # CRC mismatch, bad thrift, bad compression
        raise DamagedFileError(path, f"unreadable ({type(exc).__name__}: {exc})") from None


def read_parquet(path: str | os.PathLike, columns: Sequence[str] | None = None) -> pd.DataFrame:
    """The Parquet file at ``path`` as a DataFrame (:func:`read_arrow`, then pandas)."""
    return read_arrow(path, columns).to_pandas()
