"""ikbench.paper.shards: the shard layout of a study and the content check that decides which shard
files the workflow rebuilds (damaged: unreadable, wrong schema, wrong row count; missing while
the study's runs.parquet exists)."""

from __future__ import annotations

import copy
import os
from pathlib import Path

import pandas as pd
import pyarrow as pa
import pyarrow.parquet as pq
import pytest
import yaml

from ikbench import config as ikc
from ikbench.paper import shards
from ikbench.paper import studies as ikstudy
from ikbench.storage import integrity, records

REPO = Path(__file__).resolve().parents[1]


@pytest.fixture(scope="module")
def test_cfg() -> dict:
    return ikc.validate_config(yaml.safe_load((REPO / "config" / "test.yaml").read_text()))


def _runs_frame(rows: int) -> pd.DataFrame:
    return pd.DataFrame(
        {
            "study": ["paper"] * rows, "solver": ["GA"] * rows, "pose": ["home"] * rows,
            "run": list(range(rows)), "seed": [1] * rows, "hyperparameters": ["{}"] * rows,
            **{k: [0.5] * rows for k in ("f_pose", "fitness", "position_mm", "rotation_deg",
                                          "mse", "sigma_min", "time_s", "search_s",
                                          "ik_distance_rad", "start_distance",
                                          "centre_distance")},
            "q": [[0.0] * 6] * rows, "evaluations": [10] * rows, "iterations": [2] * rows,
            "stop_reason": ["max_iterations"] * rows, "branch": ["b"] * rows,
        }
    )  # fmt: skip


def _curves_frame(rows: int) -> pd.DataFrame:
    return pd.DataFrame(
        {
            "study": ["paper"] * rows, "solver": ["GA"] * rows, "pose": ["home"] * rows,
            "run": list(range(rows)), "best_fitness": [[1.0, 0.5]] * rows,
            "best_f_pose": [[1.0, 0.5]] * rows, "evaluations": [[10, 20]] * rows,
        }
    )  # fmt: skip


def _write_shard(shard: shards.Shard, rows: int | None = None) -> None:
    rows = shard.rows if rows is None else rows
    os.makedirs(os.path.dirname(shard.runs), exist_ok=True)
    records.write_table(_runs_frame(rows), shard.runs, records.RUNS_SCHEMA)
    records.write_table(_curves_frame(rows), shard.curves, records.CURVES_SCHEMA)


# ---------------------------------------------------------------------------- layout
def test_shards_of_the_test_study(test_cfg):
    found = shards.shards_of(ikstudy.study(test_cfg, "paper"))
    # 5 solvers x 1 block of 3 poses x 2 shards of 4 runs: 12 rows each
    assert len(found) == 10 and {s.rows for s in found} == {12}
    assert found[0] == shards.Shard("results/shards/PSO/home-near_singular/0000.parquet",
                                    "results/shards/PSO/home-near_singular/0000.curves.parquet",
                                    12)  # fmt: skip
    tiny = shards.shards_of(ikstudy.study(test_cfg, "tiny"))
    # 2 solvers x 2 blocks of 2 poses x 1 shard of 2 runs: 4 rows each
    assert [s.runs for s in tiny][:2] == [
        "results/tiny/shards/GWO/tw000-tw001/0000.parquet",
        "results/tiny/shards/GWO/tw002-tw003/0000.parquet",
    ]
    assert len(tiny) == 4 and {s.rows for s in tiny} == {4}


def test_shards_of_raised_runs_keep_the_old_names(test_cfg):
    cfg = copy.deepcopy(test_cfg)
    cfg["protocol"]["runs"] = 12
    old = shards.shards_of(ikstudy.study(test_cfg, "paper"))
    new = shards.shards_of(ikstudy.study(cfg, "paper"))
    assert set(old) < set(new) and len(new) == 15


# ---------------------------------------------------------------------------- content check
def test_good_shard_passes(tmp_path):
    shard = shards.Shard(str(tmp_path / "a.parquet"), str(tmp_path / "a.curves.parquet"), 6)
    _write_shard(shard)
    assert integrity.file_problem(shard.runs, records.RUNS_SCHEMA, 6) is None
    assert integrity.file_problem(shard.curves, records.CURVES_SCHEMA, 6) is None


def test_truncated_shard_is_unreadable(tmp_path):
    shard = shards.Shard(str(tmp_path / "a.parquet"), str(tmp_path / "a.curves.parquet"), 6)
    _write_shard(shard)
    data = Path(shard.runs).read_bytes()
    Path(shard.runs).write_bytes(data[: len(data) // 2])
    problem = integrity.file_problem(shard.runs, records.RUNS_SCHEMA, 6)
    assert problem.startswith("unreadable (ArrowInvalid")


def test_wrong_row_count_and_schema(tmp_path):
    shard = shards.Shard(str(tmp_path / "a.parquet"), str(tmp_path / "a.curves.parquet"), 6)
    _write_shard(shard, rows=5)
    assert integrity.file_problem(shard.runs, records.RUNS_SCHEMA, 6) == "5 rows, 6 expected"
    # the curves file where the runs file should be
    problem = integrity.file_problem(shard.curves, records.RUNS_SCHEMA, 5)
    assert problem.startswith("wrong schema (missing [('branch', 'string')")
    # a column of another type
    table = pq.read_table(shard.runs).set_column(3, "run", pa.array(range(5), pa.int64()))
    pq.write_table(table, shard.runs)
    assert "('run', 'int32')" in integrity.file_problem(shard.runs, records.RUNS_SCHEMA, 5)


# ---------------------------------------------------------------------------- plan
def _study_shards(tmp_path, n=3) -> list[shards.Shard]:
    return [
        shards.Shard(str(tmp_path / f"{k}.parquet"), str(tmp_path / f"{k}.curves.parquet"), 4)
        for k in range(n)
    ]


def test_plan_sets_damaged_files_aside(tmp_path):
    study = _study_shards(tmp_path)
    for shard in study:
        _write_shard(shard)
    Path(study[1].curves).write_bytes(b"PAR1 not a parquet file")
    plan = shards.plan_rebuild(study, tmp_path / "runs.parquet")
    assert plan.targets == [study[1].curves]
    assert not os.path.exists(study[1].curves)
    assert Path(study[1].curves + ".damaged").read_bytes() == b"PAR1 not a parquet file"
    assert len(plan.messages) == 1 and study[1].curves in plan.messages[0]
    assert "set aside as 1.curves.parquet.damaged" in plan.messages[0]
    assert all(os.path.exists(s.runs) for s in study)  # the good files stay


def test_plan_rebuilds_missing_shards_only_once_gathered(tmp_path):
    study = _study_shards(tmp_path)
    _write_shard(study[0])
    assert shards.plan_rebuild(study, tmp_path / "runs.parquet") == integrity.Rebuild([], [])
    (tmp_path / "runs.parquet").write_bytes(b"")
    plan = shards.plan_rebuild(study, tmp_path / "runs.parquet")
    assert plan.targets == [study[1].runs, study[1].curves, study[2].runs, study[2].curves]
    assert plan.messages[0] == f"shard {study[1].runs} is missing: it will be recomputed"


def test_plan_on_good_shards_changes_nothing(tmp_path):
    study = _study_shards(tmp_path)
    for shard in study:
        _write_shard(shard)
    before = {p: p.stat().st_mtime_ns for p in tmp_path.iterdir()}
    (tmp_path / "runs.parquet").write_bytes(b"")
    assert shards.plan_rebuild(study, tmp_path / "runs.parquet") == integrity.Rebuild([], [])
    assert {p: p.stat().st_mtime_ns for p in before} == before
