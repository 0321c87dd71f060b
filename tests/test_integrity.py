"""Results that cannot rot silently: every Parquet file the package writes carries page
checksums and a SHA-256 record (ikbench.storage.atomic, ikbench.storage.digests); the
DAG-build check (ikbench.paper.shards) finds every single-bit flip, the one reader
(ikbench.storage.parquet_read) never returns the numbers of a flipped file, a shard set aside is
rebuilt to the same numbers, and ``ikbench verify`` lists what is damaged or missing."""

from __future__ import annotations

import hashlib
import io
import struct
from pathlib import Path

import numpy as np
import pandas as pd
import pyarrow as pa
import pyarrow.parquet as pq
import pytest

from ikbench import config as ikc
from ikbench.cli import dispatch as cli
from ikbench.cli.verify_command import verify_command
from ikbench.paper import montecarlo as montecarlo_job
from ikbench.paper import pose_sets as study_poses
from ikbench.paper import shards
from ikbench.paper import specs as ikspec
from ikbench.pipeline.rule_specs import any_study
from ikbench.storage import digests, integrity, records
from ikbench.storage.atomic import write_frame
from ikbench.storage.parquet_read import DamagedFileError, read_arrow, read_parquet

REPO = Path(__file__).resolve().parents[1]
ROWS = 4


def _runs_frame(rows: int = ROWS) -> pd.DataFrame:
    """A run table with distinct numbers in every float column (a flip changes a value)."""
    values = np.linspace(0.1, 0.9, rows)
    return pd.DataFrame(
        {
            "study": ["paper"] * rows, "solver": ["GA"] * rows, "pose": ["home"] * rows,
            "run": np.arange(rows, dtype=np.int32), "seed": np.arange(rows, dtype=np.uint64) + 7,
            "hyperparameters": ['{"pc": 0.85}'] * rows,
            **{k: values + i for i, k in enumerate(("f_pose", "fitness", "position_mm",
                                                    "rotation_deg", "mse", "sigma_min", "time_s",
                                                    "search_s", "ik_distance_rad", "start_distance",
                                                    "centre_distance"))},
            "q": [list(np.linspace(-1, 1, 6) * v) for v in values],
            "evaluations": np.arange(rows) * 10 + 30, "iterations": np.arange(rows, dtype=np.int32),
            "stop_reason": ["max_iterations"] * rows, "branch": ["shoulder=left"] * rows,
        }
    )  # fmt: skip


def _curves_frame(rows: int = ROWS) -> pd.DataFrame:
    return pd.DataFrame(
        {
            "study": ["paper"] * rows, "solver": ["GA"] * rows, "pose": ["home"] * rows,
            "run": np.arange(rows, dtype=np.int32),
            "best_fitness": [[2.0 + r, 1.0 + r, 0.5 + r] for r in range(rows)],
            "best_f_pose": [[1.5 + r, 0.75 + r, 0.25 + r] for r in range(rows)],
            "evaluations": [[10, 20, 30 + r] for r in range(rows)],
        }
    )  # fmt: skip


@pytest.fixture
def shard(tmp_path) -> shards.Shard:
    """A small shard on disk, written as the Monte Carlo job writes one."""
    shard = shards.Shard(str(tmp_path / "0000.parquet"), str(tmp_path / "0000.curves.parquet"),
                         ROWS)  # fmt: skip
    records.write_table(_curves_frame(), shard.curves, records.CURVES_SCHEMA)
    records.write_table(_runs_frame(), shard.runs, records.RUNS_SCHEMA)
    return shard


def _flip(data: bytes, position: int, bit: int) -> bytes:
    flipped = bytearray(data)
    flipped[position] ^= 1 << bit
    return bytes(flipped)


def _footer_start(data: bytes) -> int:
    """Offset of the Parquet footer (thrift FileMetaData), whose length precedes 'PAR1'."""
    return len(data) - 8 - int.from_bytes(data[-8:-4], "little")


# ---------------------------------------------------------------------------- writers
def test_written_parquet_has_page_checksums_and_its_digest(shard):
    data = Path(shard.runs).read_bytes()
    recorded = Path(shard.runs + ".sha256").read_text()
    assert recorded == f"{hashlib.sha256(data).hexdigest()}  0000.parquet\n"
    # every page carries a CRC: a flipped bit of an f_pose value fails the checked read, while
    # the unchecked read returns another number
    value = data.index(struct.pack("<d", 0.9))  # f_pose of run 3, stored as is
    flipped = _flip(data, value + 2, 0)
    with pytest.raises(OSError, match="CRC"):
        pq.read_table(pa.BufferReader(flipped), page_checksum_verification=True)
    f_pose = pq.read_table(pa.BufferReader(flipped))["f_pose"].to_pylist()
    assert f_pose[:3] == list(np.linspace(0.1, 0.9, 4)[:3]) and f_pose[3] != 0.9


# ---------------------------------------------------------------------------- DAG-build check
@pytest.mark.parametrize("which", ["runs", "curves"])
def test_every_single_bit_flip_is_found_at_dag_build(shard, which):
    """One bit of every byte of the file (data pages, page headers, footer, its length and the
    magic; bit = offset mod 8, so every bit position is flipped): each flipped file is named
    damaged by the DAG-build check."""
    path = getattr(shard, which)
    schema = records.RUNS_SCHEMA if which == "runs" else records.CURVES_SCHEMA
    data = Path(path).read_bytes()
    assert integrity.content_problem(path, data, schema, ROWS) is None
    missed = [
        position
        for position in range(len(data))
        if integrity.content_problem(path, _flip(data, position, position % 8), schema, ROWS)
        is None
    ]
    assert missed == []


def test_a_flipped_data_page_with_an_intact_footer_is_set_aside(shard, tmp_path):
    """The issue's case: one bit of the f_pose column chunk, footer intact."""
    chunk = pq.read_metadata(shard.runs).row_group(0).column(6)
    data = Path(shard.runs).read_bytes()
    Path(shard.runs).write_bytes(_flip(data, chunk.data_page_offset + 30, 3))
    assert pq.read_metadata(shard.runs).num_rows == ROWS  # the footer check alone passes
    plan = shards.plan_rebuild([shard], tmp_path / "runs.parquet")
    assert plan.targets == [shard.runs] and not Path(shard.runs).exists()
    assert plan.messages[0].startswith(f"shard {shard.runs} is damaged (SHA-256 ")
    assert "recorded in 0000.parquet.sha256 when it was written" in plan.messages[0]
    assert Path(shard.runs + ".damaged").read_bytes() != data


def test_a_shard_without_its_digest_record_is_damaged(shard, tmp_path):
    Path(shard.curves + ".sha256").unlink()
    plan = shards.plan_rebuild([shard], tmp_path / "runs.parquet")
    assert plan.targets == [shard.curves]
    assert "no recorded digest (0000.curves.parquet.sha256 is missing)" in plan.messages[0]
    Path(shard.runs + ".sha256").write_text("not a digest\n")
    assert integrity.file_problem(shard.runs, records.RUNS_SCHEMA, ROWS) == (
        f"digest record {shard.runs}.sha256 is not a sha256sum line"
    )


def test_gathered_files_are_checked_and_set_aside(tmp_path):
    good, bad, absent = tmp_path / "lm.parquet", tmp_path / "runs.parquet", tmp_path / "x.parquet"
    write_frame(_runs_frame(), good)
    write_frame(_runs_frame(), bad)
    data = bad.read_bytes()
    bad.write_bytes(_flip(data, _footer_start(data) + 5, 0))  # in the footer
    plan = integrity.plan_rebuild_files([good, bad, absent])
    assert plan.targets == [str(bad)] and good.exists() and not absent.exists()
    assert len(plan.messages) == 1 and plan.messages[0].startswith(f"{bad} is damaged (")
    assert plan.messages[0].endswith("set aside as runs.parquet.damaged, it will be recomputed")
    assert Path(f"{bad}.damaged").read_bytes() != data


# ---------------------------------------------------------------------------- the reader
def test_the_reader_refuses_a_file_that_differs_from_its_digest(shard):
    data = Path(shard.runs).read_bytes()
    footer = _footer_start(data)
    for position in (4, footer // 2, footer + 3, len(data) - 9):  # pages, footer, its length
        Path(shard.runs).write_bytes(_flip(data, position, 1))
        with pytest.raises(DamagedFileError, match=f"damaged file {shard.runs}: SHA-256"):
            read_arrow(shard.runs)
    Path(shard.runs).write_bytes(data)
    expected = pq.read_table(pa.BufferReader(data)).to_pandas()
    pd.testing.assert_frame_equal(read_parquet(shard.runs), expected)


def test_without_a_digest_page_checksums_never_let_a_flipped_f_pose_through(shard):
    """The issue's experiment on a Parquet file from elsewhere (no digest record): one bit of
    every byte of the f_pose column chunk (pages and their headers) flipped, footer intact.
    The reader fails (page CRC) or returns the original table (a header field it does not
    use); never other numbers."""
    data = Path(shard.runs).read_bytes()
    Path(shard.runs + ".sha256").unlink()
    original = read_arrow(shard.runs)
    chunk = pq.read_metadata(shard.runs).row_group(0).column(6)
    assert chunk.path_in_schema == "f_pose"
    start = chunk.dictionary_page_offset or chunk.data_page_offset
    raised = same = 0
    for position in range(start, start + chunk.total_compressed_size):
        Path(shard.runs).write_bytes(_flip(data, position, position % 8))
        try:
            table = read_arrow(shard.runs)
        except DamagedFileError:
            raised += 1
            continue
        assert table.equals(original), position
        same += 1
    assert raised > same > 0 and raised + same == chunk.total_compressed_size


# ---------------------------------------------------------------------------- rebuild
def test_a_rebuilt_shard_equals_the_original(tmp_path):
    """A real shard (test config, GWO), damaged, set aside and recomputed by the Monte Carlo
    job from the same spec: the same numbers (time_s aside) and a good digest."""
    cfg = ikc.load_config(REPO / "config" / "test.yaml")
    spec = ikspec.montecarlo_spec(cfg, any_study(cfg, "paper"), "GWO", "home-near_singular", "0000")
    poses = tmp_path / "poses.yaml"
    pose_set = study_poses.build_pose_set(ikspec.poses_spec(cfg, any_study(cfg, "paper")))
    study_poses.write_pose_set(pose_set, poses, "paper")
    shard = shards.Shard(str(tmp_path / "0000.parquet"), str(tmp_path / "0000.curves.parquet"), 12)
    inputs, outputs = (
        {"poses": str(poses), "tuned": None},
        {"runs": shard.runs, "curves": shard.curves},
    )
    montecarlo_job.run(spec, inputs, outputs)
    runs, curves = read_parquet(shard.runs), read_parquet(shard.curves)
    data = Path(shard.runs).read_bytes()
    Path(shard.runs).write_bytes(_flip(data, len(data) // 3, 5))
    assert shards.plan_rebuild([shard], tmp_path / "runs.parquet").targets == [shard.runs]
    montecarlo_job.run(spec, inputs, outputs)
    assert integrity.file_problem(shard.runs, records.RUNS_SCHEMA, 12) is None
    pd.testing.assert_frame_equal(
        read_parquet(shard.runs).drop(columns=["time_s", "search_s"]),
        runs.drop(columns=["time_s", "search_s"]),
    )
    pd.testing.assert_frame_equal(read_parquet(shard.curves), curves)


# ---------------------------------------------------------------------------- ikbench verify
def _verify(folder) -> tuple[int, list[str]]:
    out = io.StringIO()
    code = verify_command(cli.build_parser().parse_args(["verify", str(folder)]), out)
    return code, out.getvalue().splitlines()


def test_verify_a_clean_folder(shard, tmp_path):
    write_frame(_runs_frame(), tmp_path / "stats" / "summary.parquet")
    assert _verify(tmp_path) == (
        0, [f"{tmp_path}: 3 digest records and 3 Parquet files checked; all good"]
    )  # fmt: skip
    assert cli.main(["verify", str(tmp_path)]) == 0


def test_verify_lists_damaged_and_missing_files(shard, tmp_path):
    stats = tmp_path / "stats"
    flipped, gone, unrecorded, crc = (stats / f"{n}.parquet" for n in ("a", "b", "c", "d"))
    for path in (flipped, gone, unrecorded, crc):
        write_frame(_runs_frame(), path)
    data = flipped.read_bytes()
    flipped.write_bytes(_flip(data, 40, 2))
    gone.unlink()
    Path(f"{unrecorded}.sha256").unlink()
    # a page corrupted before its digest was taken: the digest matches, the page CRC does not
    data = crc.read_bytes()
    bad = _flip(data, data.index(struct.pack("<d", 0.9)) + 2, 0)
    crc.write_bytes(bad)
    Path(f"{crc}.sha256").write_text(digests.digest_line(crc, hashlib.sha256(bad).hexdigest()))
    integrity.set_aside(shard.curves)
    code, lines = _verify(tmp_path)
    assert code == 1
    assert (
        lines[0] == f"missing {shard.curves}: its digest is recorded in 0000.curves.parquet.sha256"
    )
    assert lines[1].startswith(f"damaged {flipped}: SHA-256 ")
    assert lines[2] == f"missing {gone}: its digest is recorded in b.parquet.sha256"
    assert lines[3] == f"damaged {unrecorded}: no recorded digest (c.parquet.sha256 is missing)"
    assert lines[4].startswith(f"damaged {crc}: unreadable (OSError: ") and "CRC" in lines[4]
    assert lines[5] == f"set aside earlier (not a result): {shard.curves}.damaged"
    assert lines[6] == (
        f"{tmp_path}: 5 digest records and 4 Parquet files checked; 5 damaged or missing"
    )
    assert len(lines) == 7
    with pytest.raises(SystemExit) as stop:
        cli.main(["verify", str(tmp_path / "nowhere")])
    assert stop.value.code == 2


def test_verify_refuses_a_folder_with_nothing_to_check(tmp_path, capsys):
    """A wrong folder (empty, or only files the workflow does not record) is not "all good"."""
    (tmp_path / "notes.txt").write_text("not a result")
    (tmp_path / "sub").mkdir()
    with pytest.raises(SystemExit) as stop:
        cli.main(["verify", str(tmp_path)])
    err = capsys.readouterr().err.splitlines()[-1]
    assert stop.value.code == 2
    assert f"{tmp_path}: no digest record or Parquet file in it, so nothing to verify" in err
    assert "all good" not in err
