"""End to end, configs the workflow refuses: a bad key, value, duplicate key or YAML syntax
error stops Snakemake before any job with one line that names the file, key and value; a
--configfile replaces the default config rather than merging into it. Each in a fresh copy of
the workflow (no shared run). Helpers are test_workflow's.
"""

from __future__ import annotations

import time

import pytest

import snakemake_runs
from shared_checkout import TEST_CONFIG
from test_workflow import (  # noqa: F401 (package_snapshot: the module's autouse fixture)
    ENV,
    make_workdir,
    package_snapshot,
    set_key,
    snakemake,
)

pytestmark = pytest.mark.workflow


def test_bad_config_key_fails_fast(tmp_path):
    workdir = make_workdir(tmp_path, edit=lambda cfg: cfg["protocol"].update(runz=3))
    started = time.perf_counter()
    proc = snakemake(workdir, "-n", check=False, timeout=120)
    assert proc.returncode != 0
    assert "runz" in proc.stdout + proc.stderr
    assert time.perf_counter() - started < 60
    assert not (workdir / "results").exists()


BAD_CONFIGS = {
    "short_dh": (set_key("robot.dh.a", [0.0, -0.24365, -0.21325, 0.0, 0.0]),
                 "config key robot.dh.a has 5 entries"),
    "inverted_limit": (set_key("robot.joint_limits.lower.2", 4.0),
                       "config key robot.joint_limits: joint 3 has lower 4.0"),
    "reflection": (set_key("poses.home.rotation", [[1, 0, 0], [0, 1, 0], [0, 0, -1]]),
                   "config key poses.home: pose 'home': rotation is not a rotation"),
    "pso_c1": (set_key("solvers.PSO.hyperparameters.c1", -5),
               "config key solvers.PSO.hyperparameters.c1: -5 is less than the minimum of 0"),
    "ga_elites": (set_key("solvers.GA.hyperparameters.elites", 50),
                  "'elites' must be <= population - 2 (8), got 50"),
    "unreachable": (set_key("poses.home.position", [2.0, 0.0, 0.3]),
                    "config key poses.home: position [2.0, 0.0, 0.3] is 2.005 m from the"),
    "study_paper": (set_key("studies.paper", {"runs": 2, "runs_per_shard": 2}),
                    "config key studies.paper: the name is reserved"),
    "unknown_key": (set_key("protocol.runz", 3), "config key protocol.runz: unknown key"),
}  # fmt: skip


# Snakemake's own lines before the Snakefile's message: the workflow profile it reads and the
# config file that --configfile replaces.
SNAKEMAKE_INFO = ("Using workflow specific profile", "Config file config/config.yaml is replaced")


@pytest.mark.parametrize("case", sorted(BAD_CONFIGS))
def test_bad_config_stops_before_any_job(tmp_path, case):
    edit, message = BAD_CONFIGS[case]
    workdir = make_workdir(tmp_path, edit=edit)
    proc = snakemake(workdir, "-c1", check=False, timeout=120)
    output = proc.stdout + proc.stderr
    assert proc.returncode != 0
    assert message in output, output
    lines = [line for line in output.splitlines() if not line.startswith(SNAKEMAKE_INFO)]
    assert len(lines) <= 4, output  # the message, not the schema or a traceback
    assert "rule " not in output and not (workdir / "results").exists()


def test_duplicate_key_in_a_configfile_names_file_and_line(tmp_path):
    workdir = make_workdir(tmp_path)
    with open(workdir / TEST_CONFIG, "a", encoding="utf-8") as fh:
        fh.write("\nreport:\n  title: twice\n")
    lines = (workdir / TEST_CONFIG).read_text().splitlines()
    proc = snakemake(workdir, "-c1", check=False, timeout=120)
    first = next(i for i, line in enumerate(lines) if line.startswith("report:")) + 1
    assert proc.returncode != 0
    assert (
        f"{TEST_CONFIG}:{len(lines) - 1}: duplicate key 'report' (first given on line {first})"
        in proc.stdout + proc.stderr
    ), proc.stdout + proc.stderr
    assert not (workdir / "results").exists()


def test_a_configfile_replaces_the_default_config(tmp_path):
    """config/config.yaml's studies are not merged into config/test.yaml's, with or without
    the workflow profile; a --config value changes only its key."""
    workdir = make_workdir(tmp_path)
    args = ["-n", "studies", "--configfile", TEST_CONFIG]
    proc = snakemake_runs.run(args, cwd=workdir, timeout=300, env=ENV)
    output = proc.stdout + proc.stderr
    assert proc.returncode == 0, output
    assert "results/tiny/runs.parquet" in output and "penalty_none" not in output, output
    args[2:2] = ["--workflow-profile", "none"]
    proc = snakemake_runs.run(args, cwd=workdir, timeout=300, env=ENV)
    output = proc.stdout + proc.stderr
    assert proc.returncode == 0, output
    assert "results/tiny/runs.parquet" in output and "penalty_none" not in output, output
    alone = ["-n", "--config", "report={title: Changed}"]
    proc = snakemake_runs.run(alone, cwd=workdir, timeout=300, env=ENV)
    output = proc.stdout + proc.stderr
    assert (
        proc.returncode == 0 and "results/shards/PSO/home-near_singular/0000.parquet" in output
    ), output


def test_syntax_error_in_the_default_config_names_file_and_line(tmp_path):
    workdir = make_workdir(tmp_path)
    (workdir / "config" / "config.yaml").write_text("robot:\n  name: [UR3\nposes: {}\n")
    proc = snakemake_runs.run(["-n"], cwd=workdir, timeout=120, env=ENV)
    assert proc.returncode != 0
    output = proc.stdout + proc.stderr
    assert "config/config.yaml:3:6: not valid YAML" in output, output
