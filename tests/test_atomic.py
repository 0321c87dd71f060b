"""The atomic writers: the bytes of the plain pandas / pyarrow writers, and no file on failure."""

from __future__ import annotations

from pathlib import Path

import pandas as pd
import pyarrow as pa
import pyarrow.parquet as pq
import pytest

from ikbench.runs.atomic import write_arrow, write_csv, write_frame

FRAME = pd.DataFrame({"solver": ["PSO", "GWO"], "time_s": [0.25, 1.5]}, index=[7, 9])


def test_parquet_of_a_frame_and_of_a_table_are_the_plain_writers_bytes(tmp_path):
    reference = tmp_path / "reference.parquet"
    pq.write_table(pa.Table.from_pandas(FRAME, preserve_index=False), reference)
    write_frame(FRAME, tmp_path / "frame.parquet")
    write_arrow(pa.Table.from_pandas(FRAME, preserve_index=False), tmp_path / "t.parquet")
    assert (tmp_path / "frame.parquet").read_bytes() == reference.read_bytes()
    assert (tmp_path / "t.parquet").read_bytes() == reference.read_bytes()
    assert pq.read_table(tmp_path / "frame.parquet").column_names == ["solver", "time_s"]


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
