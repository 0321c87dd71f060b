"""The atomic writers: the bytes of the plain pandas / pyarrow writers (Parquet with page
checksums, its SHA-256 beside it), and no file on failure."""

from __future__ import annotations

import hashlib
from pathlib import Path

import pandas as pd
import pyarrow as pa
import pyarrow.parquet as pq
import pytest

from ikbench.storage.atomic import write_arrow, write_csv, write_frame

FRAME = pd.DataFrame({"solver": ["PSO", "GWO"], "time_s": [0.25, 1.5]}, index=[7, 9])


def test_parquet_of_a_frame_and_of_a_table_are_the_plain_writers_bytes(tmp_path):
    reference = tmp_path / "reference.parquet"
    table = pa.Table.from_pandas(FRAME, preserve_index=False)
    pq.write_table(table, reference, write_page_checksum=True)
    write_frame(FRAME, tmp_path / "frame.parquet")
    write_arrow(table, tmp_path / "t.parquet")
    assert (tmp_path / "frame.parquet").read_bytes() == reference.read_bytes()
    assert (tmp_path / "t.parquet").read_bytes() == reference.read_bytes()
    assert pq.read_table(tmp_path / "frame.parquet").column_names == ["solver", "time_s"]
    # the digest record is sha256sum's line for the file
    digest = hashlib.sha256(reference.read_bytes()).hexdigest()
    assert (tmp_path / "t.parquet.sha256").read_text() == f"{digest}  t.parquet\n"
    assert sorted(p.name for p in tmp_path.iterdir()) == [
        "frame.parquet", "frame.parquet.sha256", "reference.parquet", "t.parquet",
        "t.parquet.sha256",
    ]  # fmt: skip


def test_only_flat_columns_are_dictionary_encoded(tmp_path):
    """Strings, counts and floats are dictionary-encoded (pyarrow's default); nested lists
    (curves, q) are not, and every value reads back."""
    from ikbench.storage.atomic import dictionary_columns
    from ikbench.storage.records import CURVES_SCHEMA, RUNS_SCHEMA

    assert dictionary_columns(CURVES_SCHEMA) == ["study", "solver", "pose", "run"]
    assert dictionary_columns(RUNS_SCHEMA) == [name for name in RUNS_SCHEMA.names if name != "q"]
    table = pa.table({"solver": ["PSO", "GWO", "PSO"], "run": [0, 1, 2],
                      "f_pose": [0.5, 0.25, 0.125],
                      "curve": [[1.0, 0.5], [2.0], [0.25, 0.125, 0.0]]})  # fmt: skip
    write_arrow(table, tmp_path / "t.parquet")
    column = pq.ParquetFile(tmp_path / "t.parquet").metadata.row_group(0).column
    encodings = {column(i).path_in_schema: column(i).encodings for i in range(4)}
    assert "RLE_DICTIONARY" in encodings["solver"] and "RLE_DICTIONARY" in encodings["run"]
    assert "RLE_DICTIONARY" in encodings["f_pose"]
    assert "RLE_DICTIONARY" not in encodings["curve.list.element"]
    assert pq.read_table(tmp_path / "t.parquet").equals(table)


def test_csv_has_no_index_column(tmp_path):
    write_csv(FRAME, tmp_path / "sub" / "f.csv")
    assert (tmp_path / "sub" / "f.csv").read_text() == "solver,time_s\nPSO,0.25\nGWO,1.5\n"


class HalfWriter:
    """A frame whose CSV writer dies after writing part of the file."""

    def to_csv(self, path, index):
        Path(path).write_text("solver,ti")
        raise OSError("disk full")


def test_a_failed_write_leaves_no_file(tmp_path):
    with pytest.raises(OSError, match="disk full"):
        write_csv(HalfWriter(), tmp_path / "f.csv")
    assert list(tmp_path.iterdir()) == []
