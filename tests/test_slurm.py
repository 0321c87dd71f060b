"""The workflow on a real SLURM cluster (the loopback cluster of .ci/slurm-up) gives the same run
table as a local run: seeds depend on (master seed, pose, run) only, never on the executor.

Without IKBENCH_SLURM=1 the cluster test is skipped. With IKBENCH_SLURM=1 (CI sets it after
starting the cluster) a cluster must answer: no ``sinfo``, a failing probe or no idle node is a
test failure naming the cause, never a skip. Each SLURM job costs ~15 s of submission and
polling, so the test builds results/runs.parquet of config/test.yaml only (compile, 10 Monte
Carlo shards, gather).
"""

from __future__ import annotations

import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

import pandas as pd
import pytest

REPO = Path(__file__).resolve().parents[1]
TARGET = "results/runs.parquet"
WALL_TIME_COLUMNS = ["time_s", "search_s"]
HOW = "start one with .ci/slurm-up, or unset IKBENCH_SLURM to skip the SLURM test"


def cluster_problem(probe_timeout: float = 30.0) -> str | None:
    """Why no SLURM cluster answers (a sentence), or None when ``sinfo`` lists an idle node."""
    if shutil.which("sinfo") is None:
        return "IKBENCH_SLURM=1 but sinfo is not on PATH"
    try:
        probe = subprocess.run(
            ["sinfo", "-h", "-o", "%T"], capture_output=True, text=True, timeout=probe_timeout
        )
    except subprocess.TimeoutExpired:
        return f"IKBENCH_SLURM=1 but sinfo did not answer within {probe_timeout:g} s"
    if probe.returncode != 0:
        return f"IKBENCH_SLURM=1 but sinfo failed ({probe.returncode}): {probe.stderr.strip()}"
    if "idle" not in probe.stdout:
        return f"IKBENCH_SLURM=1 but no SLURM node is idle (sinfo: {probe.stdout.split()})"
    return None


def require_cluster() -> None:
    """Skip without IKBENCH_SLURM=1; with it, fail (naming the cause) unless a cluster answers.
    Called inside the test, so a missing cluster is a test failure, not a setup error."""
    if os.environ.get("IKBENCH_SLURM") != "1":
        pytest.skip("no SLURM cluster requested (set IKBENCH_SLURM=1 after .ci/slurm-up)")
    problem = cluster_problem()
    if problem is not None:
        pytest.fail(f"{problem}; {HOW}", pytrace=False)


def test_requested_cluster_that_does_not_answer_is_a_failure(tmp_path, monkeypatch):
    """The guard itself (no cluster needed): a missing or failing sinfo is named."""
    monkeypatch.setenv("PATH", str(tmp_path))
    assert cluster_problem() == "IKBENCH_SLURM=1 but sinfo is not on PATH"
    sinfo = tmp_path / "sinfo"
    sinfo.write_text("#!/bin/sh\necho 'slurm_load_partitions: Unable to contact' >&2\nexit 1\n")
    sinfo.chmod(0o755)
    assert cluster_problem() == (
        "IKBENCH_SLURM=1 but sinfo failed (1): slurm_load_partitions: Unable to contact"
    )
    sinfo.write_text("#!/bin/sh\necho down\necho drained\n")
    assert (
        cluster_problem()
        == "IKBENCH_SLURM=1 but no SLURM node is idle (sinfo: ['down', 'drained'])"
    )
    sinfo.write_text("#!/bin/sh\necho mixed\necho idle\n")
    assert cluster_problem() is None


def workflow_copy(path: Path) -> Path:
    path.mkdir(parents=True)
    shutil.copy(REPO / "Snakefile", path / "Snakefile")
    for folder in ("workflow", "config", "profiles"):
        shutil.copytree(REPO / folder, path / folder)
    return path


def snakemake(workdir: Path, *args: str, timeout: float) -> None:
    env = dict(os.environ)
    # SLURM jobs inherit PATH (sbatch --export=ALL): the venv's python must come first
    env["PATH"] = os.pathsep.join([str(Path(sys.executable).parent), env.get("PATH", "")])
    cmd = [sys.executable, "-m", "snakemake", "--configfile", "config/test.yaml", *args, TARGET]
    proc = subprocess.run(
        ["timeout", "-k", "10", str(int(timeout)), *cmd],
        cwd=workdir,
        capture_output=True,
        text=True,
        env=env,
    )
    assert proc.returncode == 0, f"{' '.join(args)}:\n{proc.stdout[-3000:]}\n{proc.stderr[-5000:]}"


@pytest.mark.slurm
@pytest.mark.workflow
def test_slurm_run_table_equals_the_local_one(tmp_path):
    require_cluster()
    local = workflow_copy(tmp_path / "local")
    cluster = workflow_copy(tmp_path / "slurm")
    snakemake(local, "-c2", "--scheduler", "greedy", timeout=600)
    snakemake(cluster, "--profile", str(REPO / "profiles" / "slurm"), timeout=900)
    (log,) = (cluster / ".snakemake" / "log").glob("*.snakemake.log")
    submitted = re.findall(
        r"has been submitted with SLURM jobid \d+ \(log: \S+/rule_(\w+)/", log.read_text()
    )
    assert submitted.count("montecarlo") == 5 * 2, submitted  # every shard ran as a SLURM job
    local_runs = pd.read_parquet(local / TARGET).drop(columns=WALL_TIME_COLUMNS)
    slurm_runs = pd.read_parquet(cluster / TARGET).drop(columns=WALL_TIME_COLUMNS)
    assert len(slurm_runs) == 5 * 3 * 8
    pd.testing.assert_frame_equal(slurm_runs, local_runs)
