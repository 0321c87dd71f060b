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
