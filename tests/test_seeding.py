"""Seeds depend on (master seed, pose, run) only; the run table schema round-trips atomically."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest

from ikbench.solvers.seeding import (
    initial_population,
    pose_key,
    run_generator,
    run_seed,
    run_stream,
)
from ikbench.storage.records import CURVES_SCHEMA, write_table


def test_same_key_same_stream_and_distinct_keys_differ():
    a = run_generator(7, "home", 3).random(5)
    b = run_generator(7, "home", 3).random(5)
    assert np.array_equal(a, b)
    assert not np.array_equal(a, run_generator(7, "home", 4).random(5))
    assert not np.array_equal(a, run_generator(7, "near_singular", 3).random(5))
    assert not np.array_equal(a, run_generator(8, "home", 3).random(5))


def test_pose_key_is_crc32_and_run_seed_is_stable():
    assert pose_key("home") == 1909853392  # CRC-32 of b"home": stable across processes
    assert run_seed(7, "home", 3) == run_seed(7, "home", 3)
    assert run_seed(7, "home", 3) != run_seed(7, "home", 2)


def test_run_stream_is_the_runs_seed_and_generator():
    """One SeedSequence for both: numpy's own SeedSequence state and PCG64 stream, computed
    here independently."""
    for master, pose, run in ((7, "home", 3), (0, "trajectory:w1", 0), (2**40, "near", 999)):
        seed, rng = run_stream(master, pose, run)
        sequence = np.random.SeedSequence(entropy=master, spawn_key=(pose_key(pose), run))
        assert seed == run_seed(master, pose, run) == int(sequence.generate_state(1, np.uint64)[0])
        reference = np.random.Generator(np.random.PCG64(sequence))
        assert np.array_equal(rng.random(7), reference.random(7))
        assert np.array_equal(rng.random(3), run_generator(master, pose, run).random(10)[7:])


def test_initial_population_in_bounds_and_first_draw():
    lower, upper = np.full(6, -np.pi), np.full(6, np.pi)
    pop = initial_population(run_generator(1, "home", 0), 30, lower, upper)
    assert pop.shape == (30, 6)
    assert np.all((pop >= lower) & (pop < upper))
    expected = lower + (upper - lower) * run_generator(1, "home", 0).random((30, 6))
    assert np.array_equal(pop, expected)


def test_negative_run_rejected():
    with pytest.raises(ValueError, match="run index must be >= 0"):
        run_generator(1, "home", -1)


def test_write_table_is_atomic_and_checks_columns(tmp_path):
    path = tmp_path / "c.parquet"
    with pytest.raises(KeyError, match="best_f_pose"):
        write_table(pd.DataFrame({"study": ["s"]}), path, CURVES_SCHEMA)
    assert list(tmp_path.iterdir()) == []  # nothing half written
    frame = pd.DataFrame(
        dict(
            study=["s"],
            solver=["PSO"],
            pose=["home"],
            run=[0],
            best_fitness=[[2.0, 1.0]],
            best_f_pose=[[1.5, 1.0]],
            evaluations=[[30, 60]],
        )
    )
    write_table(frame, path, CURVES_SCHEMA)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["c.parquet", "c.parquet.sha256"]
    import pyarrow.parquet as pq

    schema = pq.read_schema(path)
    assert schema.field("evaluations").metadata[b"unit"] == b"1"


def _curve_rows():
    evaluations = [np.array([30, 60], dtype=np.int64), np.array([], dtype=np.int64),
                   np.array([30], dtype=np.int64)]  # fmt: skip
    return [
        {"study": "s", "solver": "PSO", "pose": "home", "run": k, "best_fitness": e * 0.5,
         "best_f_pose": e * 0.25, "evaluations": e}
        for k, e in enumerate(evaluations)
    ]  # fmt: skip


def test_write_rows_writes_the_table_write_table_writes(tmp_path):
    """The pandas-free writer of a Monte Carlo job: the same Arrow table, field by field, as
    the frame writer's (lists of every length, an empty one included; non-ASCII strings;
    64-bit seeds above 2^63; a null in the nullable field); a missing field is a KeyError
    naming it, and nothing is written."""
    import pyarrow.parquet as pq

    from ikbench.storage.records import RUNS_SCHEMA, write_rows

    curves = _curve_rows()
    with pytest.raises(KeyError, match="best_f_pose"):
        write_rows([{"study": "s"}], tmp_path / "x.parquet", CURVES_SCHEMA)
    assert list(tmp_path.iterdir()) == []
    write_rows(curves, tmp_path / "rows.parquet", CURVES_SCHEMA)
    write_table(pd.DataFrame(curves), tmp_path / "frame.parquet", CURVES_SCHEMA)
    assert pq.read_table(tmp_path / "rows.parquet").equals(
        pq.read_table(tmp_path / "frame.parquet")
    )

    run = dict(study="s", solver="PSO", pose="pose é", run=0, seed=2**64 - 5, hyperparameters="{}",
               f_pose=0.5, fitness=0.5, position_mm=1.0, rotation_deg=2.0, mse=0.1,
               sigma_min=0.2, q=[0.1, -0.2], evaluations=15030, iterations=500,
               stop_reason="max_iterations", time_s=0.01, search_s=0.009, branch="",
               ik_distance_rad=None, start_distance=1.0, centre_distance=2.0)  # fmt: skip
    rows = [run, {**run, "run": 1, "ik_distance_rad": 0.25, "branch": "s+e-w+"}]
    frame = pd.DataFrame(rows)
    frame["seed"] = np.array([r["seed"] for r in rows], dtype=np.uint64)
    write_rows(rows, tmp_path / "runs.parquet", RUNS_SCHEMA)
    write_table(frame, tmp_path / "runs-frame.parquet", RUNS_SCHEMA)
    table = pq.read_table(tmp_path / "runs.parquet")
    assert table.equals(pq.read_table(tmp_path / "runs-frame.parquet"))
    assert table["seed"].to_pylist() == [2**64 - 5] * 2
    assert table["ik_distance_rad"].to_pylist() == [None, 0.25]


def test_a_monte_carlo_job_writes_its_tables_without_importing_pandas(tmp_path):
    """pandas' import is ~0.4 s of a job's ~2 s fixed cost: the job's modules and its writer
    must not import it (pyarrow's own converters would: records.write_rows avoids them)."""
    import subprocess
    import sys

    code = (
        "import sys, numpy as np\n"
        "import ikbench.pipeline.entry, ikbench.paper.montecarlo\n"
        "from ikbench.storage.records import CURVES_SCHEMA, write_rows\n"
        "e = np.array([30], dtype=np.int64)\n"
        "write_rows([dict(study='s', solver='PSO', pose='home', run=0, best_fitness=e * 1.0,\n"
        "                 best_f_pose=e * 1.0, evaluations=e)], sys.argv[1], CURVES_SCHEMA)\n"
        "print(sorted(m for m in sys.modules if m.split('.')[0] == 'pandas'))\n"
    )
    out = subprocess.run([sys.executable, "-c", code, str(tmp_path / "c.parquet")],
                         capture_output=True, text=True, check=True)  # fmt: skip
    assert out.stdout.strip() == "[]"
