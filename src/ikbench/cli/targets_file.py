"""The targets file of ``ikbench solve --targets``, read with bounds: (M, 4, 4) transforms.

A ``.npy`` array of (M, 4, 4) transforms or (M, 6) rows [x, y, z, rx, ry, rz] (m, rad, UR's
p[...]), or a Parquet table with list columns ``position`` (3,) and ``rotation`` (9,
row-major; the league's query table) or with number columns x, y, z, rx, ry, rz.

A file may come from anyone, so what it says about itself is checked before anything is
allocated: a ``.npy`` header is read first (numpy's own ``numpy.lib.format`` readers), and
its dtype must be real numbers (integers or floats: complex values are refused rather than
cast to real, strings and objects are refused), its shape one of the two above with at most
MAX_TARGETS rows, and the data it announces exactly the bytes the file holds (a forged header
asking for 4.37 TiB is refused, not allocated); the data are then read through a memory map.
A Parquet file's footer is read first (row count, column types), then only the columns used.
The file must be a regular file of at most MAX_TARGET_FILE_BYTES. Every problem is a
ValueError in one line naming the file (and the column) and the problem.
"""

from __future__ import annotations

import math
import os
from pathlib import Path

import numpy as np

from ikbench.solvers import batch
from ikbench.untrusted import clipped, open_regular, os_reason, size_text

__all__ = ["MAX_TARGETS", "MAX_TARGET_FILE_BYTES", "ROTATION_VECTOR_COLUMNS", "read_targets"]

ROTATION_VECTOR_COLUMNS = ("x", "y", "z", "rx", "ry", "rz")
# A million targets are 128 MB of transforms and a few minutes of batch IK on two cores.
MAX_TARGETS = 1_000_000
MAX_TARGET_FILE_BYTES = 1 * 2**30
_SHAPES = "(M, 4, 4) (transforms) or (M, 6) (x, y, z, rx, ry, rz)"


def _check_file(path: Path) -> None:
    """ValueError unless ``path`` is a regular file of at most MAX_TARGET_FILE_BYTES."""
    try:
        fd = open_regular(path)
    except FileNotFoundError:
        raise ValueError(f"targets file not found: {path}") from None
    except OSError as exc:
        raise ValueError(f"{path}: cannot read the targets file ({os_reason(exc)})") from None
    size = os.fstat(fd).st_size
    os.close(fd)
    if size > MAX_TARGET_FILE_BYTES:
        raise ValueError(f"{path}: the targets file is larger than the limit of "
                         f"{size_text(MAX_TARGET_FILE_BYTES)}")  # fmt: skip


def _check_rows(path: Path, rows: int) -> None:
    if rows > MAX_TARGETS:
        raise ValueError(f"{path}: {rows:,} targets, more than the limit of {MAX_TARGETS:,} "
                         "(ikbench.cli.targets_file.MAX_TARGETS)")  # fmt: skip


def _real_dtype_problem(dtype: np.dtype) -> str | None:
    if dtype.kind == "c":
        return f"complex values ({dtype}); targets must be real numbers"
    if dtype.fields is not None or dtype.subdtype is not None or dtype.kind not in "fiu":
        return f"values of type {dtype}; targets must be real numbers (integers or floats)"
    return None


def _npy_header(path: Path) -> tuple[tuple, np.dtype, int]:
    """(shape, dtype, data offset) of a .npy file, read with numpy's header readers."""
    from numpy.lib import format as npy

    readers = {(1, 0): npy.read_array_header_1_0, (2, 0): npy.read_array_header_2_0}
    with os.fdopen(open_regular(path), "rb") as handle:
        try:
            version = npy.read_magic(handle)
            if version not in readers:
                raise ValueError(f"format version {version} is not supported")
            shape, _, dtype = readers[version](handle)
        except (ValueError, SyntaxError, OSError) as exc:  # numpy quotes the header: not shown
            reason = clipped(str(exc).split(":")[0], 60)
            raise ValueError(f"{path}: not a .npy array ({reason})") from None
        return shape, dtype, handle.tell()


def _read_npy(path: Path) -> np.ndarray:
    shape, dtype, offset = _npy_header(path)
    problem = _real_dtype_problem(dtype)
    if problem:
        raise ValueError(f"{path}: {problem}")
    if not (len(shape) == 3 and shape[1:] == (4, 4) or len(shape) == 2 and shape[1] == 6):
        raise ValueError(f"{path}: targets must have shape {_SHAPES}, got {shape}")
    _check_rows(path, shape[0])
    announced = math.prod(shape) * dtype.itemsize
    held = path.stat().st_size - offset
    if announced != held:
        raise ValueError(f"{path}: the .npy header announces {announced:,} bytes of data, the "
                         f"file holds {held:,}")  # fmt: skip
    if announced == 0:
        return np.zeros(shape)
    return np.array(np.load(path, mmap_mode="r", allow_pickle=False), dtype=np.float64)


def _number_column(path: Path, schema, name: str, lists: bool = False) -> None:
    import pyarrow as pa

    kind = schema.field(name).type
    value = kind.value_type if lists and pa.types.is_list(kind) else kind
    if (lists and not pa.types.is_list(kind)) or not (
        pa.types.is_floating(value) or pa.types.is_integer(value)
    ):
        what = "lists of numbers" if lists else "numbers"
        raise ValueError(f"{path}: column {name!r} must hold {what}, not {kind}")


def _list_column(path: Path, table, name: str, length: int) -> np.ndarray:
    import pyarrow.compute as pc

    column = table.column(name).combine_chunks()
    lengths = pc.list_value_length(column)
    if column.null_count or pc.any(pc.not_equal(lengths, length)).as_py():
        raise ValueError(f"{path}: column {name!r} must hold {length} values in every row")
    return column.flatten().to_numpy(zero_copy_only=False).astype(np.float64).reshape(-1, length)


def _read_parquet(path: Path) -> np.ndarray:
    import pyarrow as pa
    import pyarrow.parquet as pq

    try:
        parquet = pq.ParquetFile(path)
        schema, rows = parquet.schema_arrow, parquet.metadata.num_rows
    except (pa.ArrowException, OSError) as exc:
        raise ValueError(f"{path}: not a readable Parquet file ({clipped(str(exc))})") from None
    _check_rows(path, rows)
    names = set(schema.names)
    if {"position", "rotation"} <= names:
        columns = ("position", "rotation")
    elif set(ROTATION_VECTOR_COLUMNS) <= names:
        columns = ROTATION_VECTOR_COLUMNS
    else:
        raise ValueError(f"{path}: needs columns position and rotation, or "
                         f"{', '.join(ROTATION_VECTOR_COLUMNS)}; has {sorted(names)}")  # fmt: skip
    for name in columns:
        _number_column(path, schema, name, lists=columns[0] == "position")
    try:
        table = parquet.read(columns=list(columns))
    except (pa.ArrowException, OSError) as exc:
        raise ValueError(f"{path}: unreadable ({clipped(str(exc))})") from None
    if columns[0] != "position":
        return np.column_stack([table.column(c).to_numpy(zero_copy_only=False).astype(float)
                                for c in columns])  # fmt: skip
    position, rotation = (
        _list_column(path, table, "position", 3),
        _list_column(path, table, "rotation", 9),
    )
    array = np.zeros((len(position), 4, 4))
    array[:, :3, :3] = rotation.reshape(-1, 3, 3)
    array[:, :3, 3], array[:, 3, 3] = position, 1.0
    return array


def read_targets(path: str | Path) -> np.ndarray:
    """(M, 4, 4) targets of a .npy or .parquet file (module docstring); ValueError naming the
    file for anything else."""
    path = Path(path)
    _check_file(path)
    if path.suffix == ".npy":
        array = _read_npy(path)
    elif path.suffix == ".parquet":
        array = _read_parquet(path)
    else:
        raise ValueError(f"{path}: targets must be a .npy or .parquet file")
    try:
        return batch.as_transforms(array)
    except ValueError as exc:
        raise ValueError(f"{path}: {exc}") from None
