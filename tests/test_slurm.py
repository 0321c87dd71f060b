"""The workflow on a real SLURM cluster (the loopback cluster of .ci/slurm-up) gives the same run
table as a local run: seeds depend on (master seed, pose, run) only, never on the executor.

Runs only where a cluster answers and IKBENCH_SLURM=1 (CI sets both); each SLURM job costs
~15 s of submission and polling, so the test builds results/runs.parquet of config/test.yaml only
(compile, 10 Monte Carlo shards, gather).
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

pytestmark = [pytest.mark.slurm, pytest.mark.workflow]

REPO = Path(__file__).resolve().parents[1]
TARGET = "results/runs.parquet"
WALL_TIME_COLUMNS = ["time_s"]


def cluster_is_up() -> bool:
    if os.environ.get("IKBENCH_SLURM") != "1" or shutil.which("sinfo") is None:
        return False
    probe = subprocess.run(["sinfo", "-h", "-o", "%T"], capture_output=True, text=True)
    return probe.returncode == 0 and "idle" in probe.stdout


if not cluster_is_up():
    pytest.skip(
        "no SLURM cluster (run .ci/slurm-up and set IKBENCH_SLURM=1)", allow_module_level=True
    )


def workflow_copy(path: Path) -> Path:
    path.mkdir(parents=True)
    shutil.copy(REPO / "Snakefile", path / "Snakefile")
    for folder in ("workflow", "config"):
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


def test_slurm_run_table_equals_the_local_one(tmp_path):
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
