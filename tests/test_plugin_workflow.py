"""End to end with the example solver plugin DE (examples/ikbench-de): config/test.yaml plus
config/plugin-test.yaml through Snakemake (the paper DAG, the studies and the league) in a
temporary copy of the workflow. The module's run starts from a copy of the session's shared run
on config/test.yaml alone (tests/shared_checkout.py), so it runs the DE jobs and what reads
them. The jobs import snapshots of src/ikbench and of the plugin's package, first on
PYTHONPATH, so that editing a snapshot is editing the plugin (its entry point stays the
installed one)."""

from __future__ import annotations

import os
import re
import shutil
from pathlib import Path

import pandas as pd
import pytest

import snakemake_runs
from shared_checkout import copy_checkout
from test_workflow import REPO, WALL, parse_jobs

pytestmark = pytest.mark.workflow

CONFIGS = ["config/test.yaml", "config/plugin-test.yaml"]
TARGETS = ["all", "studies", "league"]
PLUGIN = "plugin/ikbench_de/__init__.py"  # the snapshot of the plugin's module, in a checkout


def _environment(root: Path) -> dict:
    path = [str(root / "src"), str(root / "plugin"), *filter(None, [os.environ.get("PYTHONPATH")])]
    return {**os.environ, "PYTHONPATH": os.pathsep.join(path)}


def snakemake(workdir: Path, *args: str, configs=CONFIGS, timeout: float = 1800):
    """snakemake ARGS --configfile CONFIGS in workdir (the configfiles last: the option takes
    every word after it); AssertionError with the output's tail when it fails."""
    proc = snakemake_runs.run(["--scheduler", "greedy", *args, "--configfile", *configs],
                              cwd=workdir, timeout=timeout, env=_environment(workdir))  # fmt: skip
    assert proc.returncode == 0, f"{proc.stdout[-4000:]}\n{proc.stderr[-6000:]}"
    return proc


def make_checkout(root: Path) -> Path:
    """The workflow, src/ikbench and the plugin's package copied into root (mtimes kept)."""
    root.mkdir(parents=True, exist_ok=True)
    shutil.copy(REPO / "Snakefile", root / "Snakefile")
    for folder in ("workflow", "config", "profiles"):
        shutil.copytree(REPO / folder, root / folder, dirs_exist_ok=True)
    shutil.copytree(REPO / "src" / "ikbench", root / "src" / "ikbench", ignore=IGNORE)
    copy_plugin(root)
    return root


IGNORE = shutil.ignore_patterns("*.tmp", "*.egg-info")


def copy_plugin(root: Path) -> None:
    """The plugin's package copied into root/plugin (mtimes kept)."""
    shutil.copytree(REPO / "examples" / "ikbench-de" / "src" / "ikbench_de",
                    root / "plugin" / "ikbench_de", ignore=IGNORE)  # fmt: skip


@pytest.fixture(scope="module")
def complete(shared_run, tmp_path_factory) -> Path:
    """The paper DAG, the studies and the league of the plugin test config, run in a copy of
    the shared run on config/test.yaml (which has all three), with the plugin added; what the
    run printed is beside the checkout (run.out)."""
    root = tmp_path_factory.mktemp("plugin")
    workdir, _ = copy_checkout(shared_run.checkout, root / "ikbench")
    copy_plugin(workdir)
    proc = snakemake(workdir, "-c2", *TARGETS)
    (root / "run.out").write_text(proc.stdout + proc.stderr)
    return workdir


def test_the_plugin_runs_beside_the_builtin_solvers(complete):
    """DE in the paper's runs, tables, trajectory and report, DE+LM in the studies and the
    league (from the shared run: only the plugin's solver jobs ran)."""
    ran = parse_jobs((complete.parent / "run.out").read_text())
    for job in ran:
        if job["rule"] in SOLVER_JOBS:
            assert re.search(r"solver=DE(\+LM)?(,|$)", job["wildcards"]), job
    runs = pd.read_parquet(complete / "results" / "runs.parquet")
    de = runs[runs["solver"] == "DE"]
    assert len(de) == 8 * 3 and set(de["pose"]) == {"home", "industrial_painting", "near_singular"}
    for table in ("table-05", "table-08", "table-15"):  # statistics and rankings beside the rest
        text = (complete / "results" / "tables" / f"{table}.csv").read_text(encoding="utf-8")
        assert re.search(r"(^|,)DE,", text, re.M), table
    used = pd.read_csv(complete / "results" / "tables" / "table-03.csv")
    assert {"F", "CR"} <= set(used.loc[used["solver"] == "DE", "parameter"])
    trajectory = pd.read_parquet(complete / "results" / "trajectory.parquet")
    assert "DE" in set(trajectory["solver"])
    html = (complete / "report" / "report.html").read_text(encoding="utf-8")
    assert "<h4>DE</h4>" in html
    assert "From the solver plugin ikbench-de 0.1.0 (entry point DE = " in html
    assert "ikbench-de (solver plugin DE, entry point ikbench_de:DifferentialEvolution)" in html
    tiny = pd.read_parquet(complete / "results" / "tiny" / "runs.parquet")
    assert "DE+LM" in set(tiny["solver"])
    league = pd.read_parquet(complete / "results" / "league" / "runs.parquet")
    for robot in ("UR3", "iiwa14"):
        assert {"DE", "DE+LM"} <= set(league.loc[league["robot"] == robot, "solver"])
    assert "DE+LM" in (complete / "report" / "league.html").read_text(encoding="utf-8")


def _copy(complete: Path, dest: Path) -> Path:
    """A copy of the finished checkout (mtimes and .snakemake records kept)."""
    shutil.copytree(complete, dest, symlinks=True)
    return dest


def _dry_run(workdir: Path) -> list[dict]:
    return parse_jobs(snakemake(workdir, "-n", *TARGETS).stdout)


# the rules that read what a solver's jobs write (and the aggregate targets)
DOWNSTREAM = {"gather", "stats", "tables", "figures", "figures_stats", "report", "report_pdf",
              "all",
              "discrepancy_calibration", "discrepancy_replay",
              "trajectory_gather", "discrepancy_heldout", "discrepancy_score",
              "discrepancy_figure", "studies_report", "studies_pdf", "studies",
              "league_gather", "league_page", "league"}  # fmt: skip
SOLVER_JOBS = {"montecarlo", "tune", "trajectory", "league_shard"}


def test_editing_the_plugin_reruns_exactly_its_jobs(complete, tmp_path):
    """A code edit of the plugin's module reruns its Monte Carlo shards (paper and study; the
    stop-rule hypothesis that runs DE is replayed from the paper's curves), its tuning,
    trajectory and league shards (DE and DE+LM) and what reads them, no built-in solver's job;
    a docstring edit reruns nothing."""
    workdir = _copy(complete, tmp_path / "code")
    with open(workdir / PLUGIN, "a", encoding="utf-8") as fh:
        fh.write("\n_EDITED = True\n")
    jobs = _dry_run(workdir)
    solvers = {}
    for job in jobs:
        if job["rule"] in SOLVER_JOBS:
            solver = re.search(r"(?:league_)?solver=([^,]+)", job["wildcards"]).group(1)
            solvers.setdefault(job["rule"], set()).add(solver)
            assert "Params have changed since last execution" in job["reason"], job  # its code
    assert solvers == {"montecarlo": {"DE", "DE+LM"}, "tune": {"DE"}, "trajectory": {"DE"},
                       "league_shard": {"DE", "DE+LM"}}  # fmt: skip
    assert {job["rule"] for job in jobs} - SOLVER_JOBS <= DOWNSTREAM
    prose = _copy(complete, tmp_path / "prose")
    text = (prose / PLUGIN).read_text(encoding="utf-8")
    (prose / PLUGIN).write_text(text.replace('"""', '"""Edited. ', 1) + "\n# edited\n")
    assert "Nothing to be done" in snakemake(prose, "-n", *TARGETS).stdout


def test_shard_size_and_cores_do_not_change_the_plugins_numbers(complete, tmp_path):
    """DE's runs in one shard per pose block on one core equal the complete run's two shards
    on two cores."""
    workdir = make_checkout(tmp_path / "ikbench")
    (workdir / "config" / "one_shard.yaml").write_text(
        "protocol: {solvers: [PSO, DE], runs_per_shard: 8}\n", encoding="utf-8"
    )
    snakemake(workdir, "-c1", "results/runs.parquet", configs=[*CONFIGS, "config/one_shard.yaml"])
    shards = list((workdir / "results" / "shards" / "DE").rglob("*.curves.parquet"))
    assert len(shards) == 1

    def de(root: Path) -> pd.DataFrame:
        runs = pd.read_parquet(root / "results" / "runs.parquet").drop(columns=WALL)
        return runs[runs["solver"] == "DE"].reset_index(drop=True)

    pd.testing.assert_frame_equal(de(workdir), de(complete))
