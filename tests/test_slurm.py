"""The workflow on a real SLURM cluster (the loopback cluster of .ci/slurm-up) gives the same run
table as a local run: seeds depend on (master seed, pose, run) only, never on the executor; and
it still does when a running Monte Carlo job is cancelled (scancel) and the node daemon (slurmd)
is killed mid-run, once the workflow is rerun as the README says (docs/slurm.md).

Without IKBENCH_SLURM=1 the cluster tests are skipped. With IKBENCH_SLURM=1 (CI sets it after
starting the cluster) a cluster must answer: no ``sinfo``, a failing probe or no idle node is a
test failure naming the cause, never a skip. Each SLURM job costs a Snakemake start-up inside
the job and up to tens of seconds of the executor's polling (:data:`ON_SLURM` starts it at 1 s
instead of the profile's 5 s), so both tests build results/runs.parquet of
config/test.yaml with protocol.runs 4 (one shard per solver: poses, compile, 5 Monte Carlo
shards, gather) and compare with one local run of that config, made once per module. The fault
test needs root (it kills and restarts slurmd, through .ci/slurm-up).
"""

from __future__ import annotations

import contextlib
import os
import re
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import pandas as pd
import pytest
import yaml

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


RUNS = 4  # protocol.runs of both SLURM tests: one shard per solver (config/test.yaml: 4 per shard)
# The executor checks on its jobs this many seconds after a submission or a finished job, then
# 10 s later each time, plus 10 s after every check that finds nothing finished (the plugin's
# back-off). The profile's 5 s suits a real cluster; on the loopback cluster 1 s saves ~4 s a
# check, and the tests wait on ~20 checks (squeue stays valid: MinJobAge 600 >= 3 x 1 s).
ON_SLURM = ["--profile", str(REPO / "profiles" / "slurm"),
            "--slurm-init-seconds-before-status-checks", "1"]  # fmt: skip


def workflow_copy(path: Path) -> Path:
    """A copy of the workflow in path, config/test.yaml's protocol.runs set to RUNS."""
    path.mkdir(parents=True)
    shutil.copy(REPO / "Snakefile", path / "Snakefile")
    for folder in ("workflow", "config", "profiles"):
        shutil.copytree(REPO / folder, path / folder)
    config = path / "config" / "test.yaml"
    cfg = yaml.safe_load(config.read_text())
    cfg["protocol"]["runs"] = RUNS
    config.write_text(yaml.safe_dump(cfg, sort_keys=False))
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


@pytest.fixture(scope="module")
def local_runs(tmp_path_factory) -> pd.DataFrame:
    """The run table (time aside) of one local run of the tests' workflow copy; made only where
    a cluster answers (require_cluster first), so no local run is made without one."""
    require_cluster()
    local = workflow_copy(tmp_path_factory.mktemp("slurm") / "local")
    snakemake(local, "-c2", "--scheduler", "greedy", timeout=600)
    return pd.read_parquet(local / TARGET).drop(columns=WALL_TIME_COLUMNS)


def submitted_rules(workdir: Path) -> list[list[str]]:
    """The rule of every SLURM submission, one list per Snakemake run (log) in time order."""
    logs = sorted((workdir / ".snakemake" / "log").glob("*.snakemake.log"))
    pattern = r"has been submitted with SLURM jobid \d+ \(log: \S+/rule_(\w+)/"
    return [re.findall(pattern, log.read_text()) for log in logs]


@pytest.mark.slurm
@pytest.mark.workflow
def test_slurm_run_table_equals_the_local_one(tmp_path, local_runs):
    require_cluster()
    cluster = workflow_copy(tmp_path / "slurm")
    snakemake(cluster, *ON_SLURM, timeout=900)
    (submitted,) = submitted_rules(cluster)  # one Snakemake run
    assert submitted.count("montecarlo") == 5, submitted  # every shard ran as a SLURM job
    assert {"compile", "poses", "gather"} <= set(submitted), submitted
    slurm_runs = pd.read_parquet(cluster / TARGET).drop(columns=WALL_TIME_COLUMNS)
    assert len(slurm_runs) == 5 * 3 * RUNS
    pd.testing.assert_frame_equal(slurm_runs, local_runs)


# ---------------------------------------------------------------------------- faults
SLURMD_PID = Path("/run/slurm/slurmd.pid")


def running_jobs(rule: str = "") -> list[str]:
    """SLURM ids of the RUNNING jobs of ``rule`` (the plugin's comment is rule_<rule>_...),
    of every rule by default."""
    out = subprocess.run(["squeue", "-h", "-t", "RUNNING", "-o", "%i %k"], capture_output=True,
                         text=True, timeout=30).stdout  # fmt: skip
    return [job for job, comment in (line.split(maxsplit=1) for line in out.splitlines())
            if comment.startswith(f"rule_{rule}_" if rule else "rule_")]  # fmt: skip


def wait_for_running(rule: str, skip: set[str], proc: subprocess.Popen, timeout: float) -> str:
    """The id of a RUNNING job of ``rule`` not in ``skip``, waiting up to ``timeout`` s."""
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        fresh = [job for job in running_jobs(rule) if job not in skip]
        if fresh:
            return fresh[0]
        assert proc.poll() is None, "snakemake ended before a job could be interrupted"
        time.sleep(0.5)
    raise AssertionError(f"no running {rule} job within {timeout:g} s")


PARTITION = "debug"  # .ci/slurm-up's one partition


def launched(job: str) -> bool:
    """Whether this node's slurmd runs SLURM job ``job`` (``scontrol listpids`` finds it)."""
    proc = subprocess.run(["scontrol", "listpids", job], capture_output=True, timeout=30)
    return proc.returncode == 0


def set_partition(state: str) -> None:
    subprocess.run(["scontrol", "update", f"PartitionName={PARTITION}", f"State={state}"],
                   check=True, capture_output=True, timeout=30)  # fmt: skip


@contextlib.contextmanager
def no_launch_in_flight(timeout: float = 60.0):
    """The partition DOWN for the block (running jobs go on, no job starts) once every RUNNING
    job has been launched on the node. Killing slurmd while slurmctld's launch of a job is in
    flight loses that launch, and SLURM 22.05 then reports the job RUNNING until its time limit:
    the restarted slurmd registers within the batch-start grace and not again (a CI run,
    2026-12-25: job 250 allocated 0.1 s before the kill, RUNNING for 15 min, the test's 900 s
    timeout hit). That is SLURM's fault, not the one this test plants."""
    set_partition("DOWN")
    try:
        deadline = time.monotonic() + timeout
        while not all(launched(job) for job in running_jobs()):
            assert time.monotonic() < deadline, f"a RUNNING job was not launched in {timeout:g} s"
            time.sleep(0.2)
        yield
    finally:
        set_partition("UP")


def restart_slurmd() -> None:
    """Start slurmd again and wait for the node to serve (.ci/slurm-up: idempotent, resumes a
    node that went DOWN)."""
    up = subprocess.run(["bash", str(REPO / ".ci" / "slurm-up")], capture_output=True, text=True,
                        timeout=120)  # fmt: skip
    assert up.returncode == 0, up.stderr


@pytest.mark.slurm
@pytest.mark.workflow
def test_cancelled_job_and_killed_node_daemon_leave_the_tables_unchanged(tmp_path, local_runs):
    """A running Monte Carlo job is cancelled (scancel: the profile's retries submit it again)
    and slurmd is killed (SIGKILL) while another runs, then started again; the workflow is then
    rerun with the same command, as the README says after a crash. It finishes, every shard
    exists once and the run table equals the local one. One shard per solver (protocol.runs
    4: 8 SLURM jobs, 9 with the retry) keeps it short."""
    require_cluster()
    if os.geteuid() != 0:
        pytest.fail("the fault test kills and restarts slurmd: run it as root", pytrace=False)
    cluster = workflow_copy(tmp_path / "slurm")
    env = dict(os.environ)
    env["PATH"] = os.pathsep.join([str(Path(sys.executable).parent), env.get("PATH", "")])
    cmd = ["timeout", "-k", "10", "900", sys.executable, "-m", "snakemake", "--configfile",
           "config/test.yaml", *ON_SLURM, TARGET]  # fmt: skip
    with open(tmp_path / "first.log", "w") as log:
        first = subprocess.Popen(cmd, cwd=cluster, stdout=log, stderr=subprocess.STDOUT, env=env)
    try:
        cancelled = wait_for_running("montecarlo", set(), first, timeout=300)
        subprocess.run(["scancel", cancelled], check=True, timeout=30)
        wait_for_running("montecarlo", {cancelled}, first, timeout=300)
        with no_launch_in_flight():  # slurmd is back before the partition is UP again
            os.kill(int(SLURMD_PID.read_text().strip()), signal.SIGKILL)
            time.sleep(5)
            restart_slurmd()
    except BaseException:
        restart_slurmd()  # whatever failed, the node serves the tests after this one
        raise
    first.wait(timeout=960)
    output = (tmp_path / "first.log").read_text()
    assert f"SLURM-job '{cancelled}' failed, SLURM status is: 'CANCELLED'" in output, output[-3000:]
    # the rerun as the README says: the same command (rerun-incomplete is in the profile)
    snakemake(cluster, *ON_SLURM, timeout=900)
    runs = submitted_rules(cluster)
    shards = sum(run.count("montecarlo") for run in runs)
    assert shards >= 5 + 1, runs  # every shard, and the cancelled one again
    slurm_runs = pd.read_parquet(cluster / TARGET).drop(columns=WALL_TIME_COLUMNS)
    assert len(slurm_runs) == 5 * 3 * RUNS
    pd.testing.assert_frame_equal(slurm_runs, local_runs)
