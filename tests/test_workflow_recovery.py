"""End to end, what a damaged or interrupted checkout does: damaged and missing shards and
gathered tables rebuilt alone with the same numbers, a killed run resumed to the same table,
and the numbers independent of cores and shard size. In copies of the session's shared run as
it was after its `all` step (`paper_complete`, tests/conftest.py: these tests read the paper
DAG alone, and that copy is ready before the whole run) or fresh partial runs; a module of its
own so that these runs, the longest after the shared run, go on beside test_workflow's (make
test gives each module to one worker)."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pandas as pd
import pytest

from shared_checkout import (
    TEST_CONFIG,
    complete_after_all,  # noqa: F401 (`complete`: the copy after `all`)
    copy_checkout,
)
from test_workflow import (  # noqa: F401 (package_snapshot: the module's autouse fixture)
    ENV,
    POSES,
    SOLVERS,
    dry_run,
    make_workdir,
    package_snapshot,
    read_runs,
    snakemake,
)

pytestmark = pytest.mark.workflow


def flip_bit(path: Path, offset: int, bit: int = 0) -> None:
    """Flip one bit of the file at path in place, keeping its mtime (bit rot, a bad copy)."""
    stamp = path.stat().st_mtime_ns
    data = bytearray(path.read_bytes())
    data[offset] ^= 1 << bit
    path.write_bytes(bytes(data))
    os.utime(path, ns=(stamp, stamp))


def test_damaged_and_missing_shards_are_recomputed_alone(complete, tmp_path):
    """A truncated shard, one with too few rows (both with their old mtime), one with a bit
    flipped in its f_pose column chunk (footer intact: only the digest finds it) and a deleted
    one, while runs.parquet exists: each is named, only those four jobs and the gather rerun,
    the rebuilt shard has the numbers of the original and the tables come out as before."""
    import pyarrow.parquet as pq

    workdir, env = copy_checkout(complete, tmp_path / "checkout")
    block = workdir / "results" / "shards" / "{}" / "home-near_singular"
    truncated = Path(str(block).format("GA")) / "0001.parquet"
    short = Path(str(block).format("JADE")) / "0000.curves.parquet"
    deleted = Path(str(block).format("PSO")) / "0000.parquet"
    flipped = Path(str(block).format("GWO")) / "0001.parquet"
    stamp = truncated.stat().st_mtime_ns
    truncated.write_bytes(truncated.read_bytes()[:-200])
    pq.write_table(pq.read_table(short).slice(0, 5), short)
    for path in (truncated, short):
        os.utime(path, ns=(stamp, stamp))
    deleted.unlink()
    f_pose = pq.read_metadata(flipped).row_group(0).column(6)
    assert f_pose.path_in_schema == "f_pose"
    flip_bit(flipped, f_pose.data_page_offset + f_pose.total_compressed_size - 3, 4)
    jobs = dry_run(workdir, env=env)
    shards = sorted(job["wildcards"] for job in jobs if job["rule"] == "montecarlo")
    assert shards == [
        f"root=results, solver={s}, block=home-near_singular, shard={k}"
        for s, k in (("GA", "0001"), ("GWO", "0001"), ("JADE", "0000"), ("PSO", "0000"))
    ]
    assert {"gather", "all"} <= {job["rule"] for job in jobs}
    assert not {"poses", "lm", "tune", "trajectory", "compile"} & {job["rule"] for job in jobs}
    assert (workdir / "results" / "runs.parquet").is_file()  # the good tables are kept
    assert Path(f"{truncated}.damaged").is_file() and Path(f"{short}.damaged").is_file()
    assert Path(f"{flipped}.damaged").is_file()
    gathered = (workdir / "results" / "runs.parquet").stat().st_mtime_ns
    # the targets `all` gets from the check, without the rest of `all`
    rebuilt = [str(p.relative_to(workdir)) for p in (truncated, short, deleted, flipped)]
    proc = snakemake(workdir, "-c2", "results/runs.parquet", "results/curves.parquet", *rebuilt,
                     env=env)  # fmt: skip
    output = proc.stdout + proc.stderr
    assert f"shard {deleted.relative_to(workdir)} is missing" in output
    assert (workdir / "results" / "runs.parquet").stat().st_mtime_ns > gathered  # gathered again
    original = complete / flipped.relative_to(workdir)
    pd.testing.assert_frame_equal(read_runs(flipped), read_runs(original))
    pd.testing.assert_frame_equal(read_runs(workdir / "results" / "runs.parquet"),
                                  read_runs(complete / "results" / "runs.parquet"))  # fmt: skip
    pd.testing.assert_frame_equal(
        pd.read_parquet(workdir / "results" / "curves.parquet"),
        pd.read_parquet(complete / "results" / "curves.parquet"),
    )


def test_damaged_gathered_files_are_rebuilt_from_their_inputs(complete, tmp_path):
    """A bit flipped in results/lm.parquet's footer and one in a statistics table's pages
    (mtimes kept): both are named and set aside when the DAG is built, only their jobs and
    what reads them rerun (no Monte Carlo, no gather), and they come back with the same
    numbers (LM times aside)."""
    workdir, env = copy_checkout(complete, tmp_path / "checkout")
    lm, summary = (
        workdir / "results" / "lm.parquet",
        workdir / "results" / "stats" / "summary.parquet",
    )
    flip_bit(lm, lm.stat().st_size - 100, 2)
    flip_bit(summary, 40, 6)
    named = snakemake(workdir, "-n", env=env)
    for path in (lm, summary):
        relative = path.relative_to(workdir)
        assert f"{relative} is damaged (" in named.stdout + named.stderr
        assert Path(f"{path}.damaged").is_file() and not path.exists()
    rules = {job["rule"] for job in dry_run(workdir, env=env)}
    assert {"lm", "stats", "tables", "figures", "report", "all"} <= rules
    assert not {"montecarlo", "gather", "poses", "tune", "trajectory", "compile"} & rules
    snakemake(workdir, "-c2", "results/lm.parquet", "results/stats/summary.parquet", env=env)
    lm_times = ["time_s", "time_first_s"]
    pd.testing.assert_frame_equal(
        pd.read_parquet(lm).drop(columns=lm_times),
        pd.read_parquet(complete / "results" / "lm.parquet").drop(columns=lm_times),
    )
    pd.testing.assert_frame_equal(
        pd.read_parquet(summary),
        pd.read_parquet(complete / "results" / "stats" / "summary.parquet"),
    )


# ---------------------------------------------------------------------------- invariance
def test_cores_and_shard_size_do_not_change_numbers(complete, tmp_path):
    """-c1 with 2 runs per shard (4 shards per solver and pose) equals -c2 with 4."""
    workdir = make_workdir(tmp_path, edit=lambda cfg: cfg["protocol"].update(runs_per_shard=2))
    snakemake(workdir, "-c1", "results/runs.parquet")
    assert len(list((workdir / "results" / "shards" / "GA").rglob("*.curves.parquet"))) == 4
    pd.testing.assert_frame_equal(
        read_runs(workdir / "results" / "runs.parquet"),
        read_runs(complete / "results" / "runs.parquet"),
    )


def test_killed_run_resumes_to_the_same_table(complete, tmp_path):
    workdir = make_workdir(tmp_path)
    cmd = [sys.executable, "-m", "snakemake", "--configfile", TEST_CONFIG, "--scheduler",
           "greedy", "-c2", "results/runs.parquet"]  # fmt: skip
    proc = subprocess.Popen(cmd, cwd=workdir, stdout=subprocess.DEVNULL, env=ENV,
                            stderr=subprocess.DEVNULL, start_new_session=True)  # fmt: skip
    shards = workdir / "results" / "shards"
    deadline = time.monotonic() + 300
    try:
        while time.monotonic() < deadline and proc.poll() is None:
            if len(list(shards.rglob("*.curves.parquet"))) >= 3:
                break
            time.sleep(0.2)
    finally:
        if proc.poll() is None:
            os.killpg(proc.pid, signal.SIGKILL)
        proc.wait(timeout=60)
    done = len(list(shards.rglob("*.curves.parquet")))
    assert 3 <= done < 2 * len(SOLVERS), f"kill came too late or too early ({done} shards)"
    assert not (workdir / "results" / "runs.parquet").exists()
    # every shard that exists is complete (atomic writes): it reads back with all its rows
    for path in shards.rglob("*.curves.parquet"):
        assert len(pd.read_parquet(path)) == 4 * len(POSES)
    snakemake(workdir, "--unlock")
    snakemake(workdir, "-c2", "--rerun-incomplete", "results/runs.parquet")
    pd.testing.assert_frame_equal(
        read_runs(workdir / "results" / "runs.parquet"),
        read_runs(complete / "results" / "runs.parquet"),
    )
