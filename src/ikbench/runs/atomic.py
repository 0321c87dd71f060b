"""Atomic file output: a killed writer never leaves a file that looks complete.

Every writer in the package goes through :func:`atomic_output`: it writes a temporary file in
the target's directory (same file system, so the final rename is atomic on POSIX) and renames
it into place only when the write finished without error.
"""

from __future__ import annotations

import os
import tempfile
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path

__all__ = ["atomic_output", "write_text_atomic", "write_arrow", "write_frame", "write_csv"]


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
    """Write a pyarrow Table to Parquet atomically."""
    import pyarrow.parquet as pq

    with atomic_output(path) as tmp:
        pq.write_table(table, tmp)


def write_frame(frame, path: str | os.PathLike) -> None:
    """Write a pandas DataFrame (index dropped) to Parquet atomically."""
    import pyarrow as pa

    write_arrow(pa.Table.from_pandas(frame, preserve_index=False), path)


def write_csv(frame, path: str | os.PathLike) -> None:
    """Write a pandas DataFrame (index dropped) to CSV atomically."""
    with atomic_output(path) as tmp:
        frame.to_csv(tmp, index=False)
