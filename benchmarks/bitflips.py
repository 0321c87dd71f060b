"""Single-bit flips in a small shard: what plain pyarrow, the page checksums and the DAG-build
check (digest) make of them. Counts, not times: deterministic.

    python benchmarks/bitflips.py

A run table of 4 runs (records.RUNS_SCHEMA, written by records.write_table: page checksums and
SHA-256 record). (1) One bit of every byte of the file (bit = offset mod 8) through
integrity.content_problem, the DAG-build check. (2) All 8 bits of every byte of the f_pose column
chunk (the issue's experiment), each read by plain pyarrow, by pyarrow with
page_checksum_verification, and checked by content_problem.
"""

from __future__ import annotations

import sys
import tempfile
from pathlib import Path

import numpy as np
import pandas as pd
import pyarrow as pa
import pyarrow.parquet as pq

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO / "src"))

from ikbench.storage import integrity, records  # noqa: E402

ROWS = 4
FLOATS = ("f_pose", "fitness", "position_mm", "rotation_deg", "mse", "sigma_min", "time_s",
          "ik_distance_rad")  # fmt: skip


def runs_frame() -> pd.DataFrame:
    """4 runs with distinct values in every float column (a flipped value is seen)."""
    values = np.linspace(0.1, 0.9, ROWS)
    return pd.DataFrame({
        "study": ["paper"] * ROWS, "solver": ["GA"] * ROWS, "pose": ["home"] * ROWS,
        "run": np.arange(ROWS, dtype=np.int32), "seed": np.arange(ROWS, dtype=np.uint64) + 7,
        "hyperparameters": ['{"pc": 0.85}'] * ROWS,
        **{name: values + i for i, name in enumerate(FLOATS)},
        "q": [list(np.linspace(-1, 1, 6) * v) for v in values],
        "evaluations": np.arange(ROWS) * 10 + 30, "iterations": np.arange(ROWS, dtype=np.int32),
        "stop_reason": ["max_iterations"] * ROWS, "branch": ["shoulder=left"] * ROWS,
    })  # fmt: skip


def flip(data: bytes, position: int, bit: int) -> bytes:
    out = bytearray(data)
    out[position] ^= 1 << bit
    return bytes(out)


def outcome(data: bytes, reference: pa.Table, **options) -> str:
    """'error', 'same' or 'DIFFERENT': how pyarrow reads ``data``."""
    try:
        table = pq.read_table(pa.BufferReader(data), **options)
    except Exception:  # any reader error is a detection
        return "error"
    return "same" if table.equals(reference) else "DIFFERENT"


def main() -> int:
    with tempfile.TemporaryDirectory() as tmp:
        path = f"{tmp}/0000.parquet"
        records.write_table(runs_frame(), path, records.RUNS_SCHEMA)
        data = Path(path).read_bytes()

        def found(bad: bytes) -> bool:
            return integrity.content_problem(path, bad, records.RUNS_SCHEMA, ROWS) is not None

        every = sum(found(flip(data, p, p % 8)) for p in range(len(data)))
        print(f"whole file, one bit per byte: DAG-build check found {every} of {len(data)}")
        chunk = pq.read_metadata(path).row_group(0).column(6)
        start = chunk.dictionary_page_offset or chunk.data_page_offset
        flips = [(p, b) for p in range(start, start + chunk.total_compressed_size)
                 for b in range(8)]  # fmt: skip
        reference = pq.read_table(path)
        readers = (("plain pyarrow", {}), ("page checksums", {"page_checksum_verification": True}))
        for name, options in readers:
            seen = [outcome(flip(data, *f), reference, **options) for f in flips]
            counts = ", ".join(f"{k} {seen.count(k)}" for k in ("error", "same", "DIFFERENT"))
            print(f"f_pose chunk, {len(flips)} flips, {name}: {counts}")
        digest = sum(found(flip(data, *f)) for f in flips)
        print(f"f_pose chunk, {len(flips)} flips, DAG-build check found {digest}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
