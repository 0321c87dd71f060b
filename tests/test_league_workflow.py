"""End to end: `snakemake -c2 league --configfile config/test.yaml` in a temporary copy of the
workflow (the jobs import a copy of the package). The league target's run is the session's
shared run's last step (tests/shared_checkout.py); what edits or reruns works in a copy of it."""

from __future__ import annotations

import os
import shutil
import subprocess
from pathlib import Path

import pandas as pd
import pytest

import snakemake_runs
from shared_checkout import copy_checkout
from test_workflow import parse_jobs

pytestmark = pytest.mark.workflow

REPO = Path(__file__).resolve().parents[1]


def snakemake(workdir: Path, *args: str, env: dict) -> subprocess.CompletedProcess:
    return snakemake_runs.run(["-c2", *args, "--configfile", "config/test.yaml"], cwd=workdir,
                              env=env, timeout=1200)  # fmt: skip


def workflow_copy(tmp_path: Path) -> dict:
    """The workflow and a copy of the package in tmp_path; the environment its jobs need."""
    shutil.copy(REPO / "Snakefile", tmp_path / "Snakefile")
    for folder in ("workflow", "config", "profiles"):
        shutil.copytree(REPO / folder, tmp_path / folder)
    src = tmp_path / "package"
    shutil.copytree(REPO / "src" / "ikbench", src / "ikbench", copy_function=shutil.copy2)
    return {**os.environ, "PYTHONPATH": str(src)}


def test_league_target(tmp_path, shared_run):
    """The shared run's league step (after `all` and `studies`), read in a copy of its checkout:
    the league's tables and page; the copy is up to date; a URDF repointed and edited there
    reruns that robot's jobs alone."""
    pytest.importorskip("pytracik")
    # after `all` and `studies`, the league step ran the league's jobs and nothing else
    ran = {job["rule"] for job in parse_jobs(shared_run.output("league"))}
    assert ran == {"league_queries", "league_shard", "league_throughput", "league_gather",
                   "league_page", "league"}  # fmt: skip
    workdir, env = copy_checkout(shared_run.checkout, tmp_path / "ikbench")
    runs = pd.read_parquet(workdir / "results" / "league" / "runs.parquet")
    # UR3 (the study robot): 1 paper pose + 4 workspace poses + 12 (peers) or 4 random queries;
    # iiwa14: random queries only, no closed form (no Analytic)
    counts = runs.groupby(["robot", "solver"]).size().to_dict()
    assert counts == {
        ("UR3", "TRAC-IK"): 17, ("UR3", "LSQ-LM-jit"): 17, ("UR3", "LM-restarts"): 17,
        ("UR3", "Analytic"): 17, ("UR3", "GWO"): 9, ("UR3", "JADE+LM"): 9,
        ("iiwa14", "TRAC-IK"): 12, ("iiwa14", "LSQ-LM-jit"): 12, ("iiwa14", "LM-restarts"): 12,
        ("iiwa14", "GWO"): 4, ("iiwa14", "JADE+LM"): 4,
    }  # fmt: skip
    assert runs.loc[runs["solver"] == "Analytic", "success"].all()
    shards = sorted(p.name for p in (workdir / "results/league/UR3/shards/LSQ-LM-jit").iterdir())
    assert shards == [
        "0000.parquet",
        "0000.parquet.sha256",
        "0001.parquet",
        "0001.parquet.sha256",
    ]  # each with its digest (storage.digests)
    html = (workdir / "report" / "league.html").read_text()
    assert "Tiny IK-solver league" in html and "data:image/png;base64," in html
    table = pd.read_csv(workdir / "results" / "league" / "robots_table.csv")
    assert set(table["robot"]) == {"UR3", "iiwa14"}
    published = pd.read_csv(workdir / "results" / "league" / "published.csv")
    assert list(published["robot"]) == ["UR3", "iiwa14"]  # both in TRAC-IK's evaluation
    again = snakemake(workdir, "league", "-n", env=env)
    assert again.returncode == 0 and "Nothing to be done" in again.stdout + again.stderr
    # editing the iiwa's URDF reruns its queries and shards, not the UR3's
    urdf = workdir / "iiwa14.urdf"
    shutil.copy(published_urdf(), urdf)
    config = (workdir / "config" / "test.yaml").read_text()
    (workdir / "config" / "test.yaml").write_text(
        config.replace(
            "rtbdata:xacro/kuka_description/kuka_lbr_iiwa/urdf/lbr_iiwa_14_r820.urdf", str(urdf)
        )
    )
    assert snakemake(workdir, "league", env=env).returncode == 0
    urdf.write_text(urdf.read_text() + "\n<!-- edited -->\n")
    plan = snakemake(workdir, "league", "-n", env=env)
    planned = plan.stdout + plan.stderr
    assert "results/league/iiwa14/queries.parquet" in planned
    assert "results/league/UR3/queries.parquet" not in planned


def published_urdf() -> Path:
    from ikbench.kinematics.urdf_load import resolve_source

    return resolve_source("rtbdata:xacro/kuka_description/kuka_lbr_iiwa/urdf/lbr_iiwa_14_r820.urdf")


def test_league_with_the_library_peers_on_two_robots(tmp_path, config):
    """The league on a small config: the Kinova (continuous joints, from example-robot-data)
    and the KUKA KR 16 (whose mesh packages the toolbox's loader cannot find) with the four
    library peers beside LSQ-LM-jit: every robot runs, the toolbox's peers are "cannot load" on
    the KR 16 (no rate), and the page names the fastest peer per robot."""
    import yaml

    from ikbench.kinematics.urdf_load import source_installed

    pytest.importorskip("roboticstoolbox", reason="the peers extra is not installed")
    pytest.importorskip("pinocchio", reason="the test extra is not installed")
    robots = {name: config["robots"][name] for name in ("kinova", "kr16")}
    if not all(source_installed(entry["urdf"]) for entry in robots.values()):
        pytest.skip("the robots extra (rtb-data, example-robot-data) is not installed")
    env = workflow_copy(tmp_path)
    cfg = yaml.safe_load((tmp_path / "config" / "test.yaml").read_text())
    cfg["robots"] = robots
    peers = ["RTB-LM", "RTB-GN", "RTB-NR", "Pinocchio-CLIK"]
    cfg["league"].update({
        "robots": list(robots), "poses": [], "workspace_study": None, "random_queries": 6,
        "queries_per_shard": 6, "throughput": None,
        # 50 ms a query instead of 5: every query is solved whatever the machine's load (under
        # load ~9 one of LSQ-LM-jit's twelve once ran out of 5 ms); the speeds are not asserted
        "time_limit_s": 0.05,
        "solvers": {"LSQ-LM-jit": {}, **{p: {} for p in peers}},
    })  # fmt: skip
    (tmp_path / "config" / "test.yaml").write_text(yaml.safe_dump(cfg, sort_keys=False))
    done = snakemake(tmp_path, "league", env=env)
    assert done.returncode == 0, done.stderr[-3000:]
    runs = pd.read_parquet(tmp_path / "results" / "league" / "runs.parquet")
    assert runs.groupby(["robot", "solver"]).size().to_dict() == {
        (robot, solver): 6 for robot in robots for solver in ["LSQ-LM-jit", *peers]
    }
    unloaded = runs["stop_reason"].str.startswith("cannot load: ")
    assert set(map(tuple, runs.loc[unloaded, ["robot", "solver"]].drop_duplicates().values)) == {
        ("kr16", s) for s in peers[:3]
    }
    assert runs.loc[~unloaded & (runs["solver"] == "LSQ-LM-jit"), "success"].all()
    fastest = pd.read_csv(tmp_path / "results" / "league" / "fastest.csv").set_index("robot")
    assert fastest.loc["kr16", "peer"] == "Pinocchio-CLIK"  # the only peer that loads it
    assert fastest.loc["kinova", "peer"] in peers and fastest.loc["kinova", "ours"] == "LSQ-LM-jit"
    assert fastest.loc["kr16", "unloaded_peers"] == "RTB-LM, RTB-GN, RTB-NR"
    html = (tmp_path / "report" / "league.html").read_text()
    assert "Who is fastest" in html and html.count("cannot load: URDFError") == 9
