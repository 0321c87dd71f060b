"""End to end: the paper's study, unchanged, on a 7-joint arm (config/iiwa14.yaml: the KUKA LBR
iiwa 14 from its URDF), and its URDF file as a code input of exactly the jobs that load it.

The run uses a copy of rtb-data's iiwa URDF inside the workflow directory (robot.urdf edited to
point at it), so that the rerun test can edit the file; the unit tests check that a package
resource resolves to the same file (tests/test_seven_joint_study.py).
"""

from __future__ import annotations

import re
import shutil
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
import yaml

import snakemake_runs
from ikbench.config import load_config
from ikbench.pipeline.code_inputs import robot_files
from ikbench.pipeline.rule_specs import job_spec, rules_with_spec
from ikbench.report.figures.figure_catalog import figure_stems
from ikbench.report.tables.table_registry import table_stems
from test_workflow import ENV, REPO, REPORT, dry_run, package_snapshot  # noqa: F401

pytestmark = pytest.mark.workflow
pytest.importorskip("rtbdata")  # the robots extra (CI installs it)

CONFIG = "config/iiwa14.yaml"
URDF = "config/lbr_iiwa_14_r820.urdf"
SOLVERS = ["PSO", "GWO", "GA", "JADE", "ALO"]
POSES = ["home", "industrial_painting", "near_singular"]


@pytest.fixture(scope="module")
def iiwa_run(tmp_path_factory) -> Path:
    """The whole default DAG of config/iiwa14.yaml from scratch (-c2), the URDF a local copy."""
    from ikbench.kinematics.urdf_load import resolve_source

    workdir = tmp_path_factory.mktemp("iiwa")
    shutil.copy(REPO / "Snakefile", workdir / "Snakefile")
    for folder in ("workflow", "config", "profiles"):
        shutil.copytree(REPO / folder, workdir / folder, dirs_exist_ok=True)
    cfg = yaml.safe_load((workdir / CONFIG).read_text())
    shutil.copy(resolve_source(cfg["robot"]["urdf"]), workdir / URDF)
    cfg["robot"]["urdf"] = URDF
    (workdir / CONFIG).write_text(yaml.safe_dump(cfg, sort_keys=False))
    proc = snakemake_runs.run(["-c2", "--configfile", CONFIG, "--scheduler", "greedy"],
                              cwd=workdir, timeout=1500, env=ENV)  # fmt: skip
    assert proc.returncode == 0, proc.stdout[-4000:] + proc.stderr[-6000:]
    return workdir


def test_the_study_runs_on_seven_joints(iiwa_run):
    results = iiwa_run / "results"
    runs = pd.read_parquet(results / "runs.parquet")
    assert len(runs) == len(SOLVERS) * len(POSES) * 8
    assert set(runs["solver"]) == set(SOLVERS) and set(runs["pose"]) == set(POSES)
    assert {len(q) for q in runs["q"]} == {7}
    home = np.radians([0.0, 25.0, 0.0, -65.0, 0.0, 85.0, 0.0])  # robot.home_deg
    distance = [np.linalg.norm(np.asarray(q) - home) for q in runs["q"]]
    np.testing.assert_allclose(runs["start_distance"], distance, rtol=1e-12)
    assert ((runs["centre_distance"] >= 0) & (runs["centre_distance"] <= 1 + 1e-12)).all()
    assert (runs["branch"] == "").all() and runs["ik_distance_rad"].isna().all()
    lm = pd.read_parquet(results / "lm.parquet")
    assert lm["pose"].tolist() == POSES and lm["converged"].all()
    trajectory = pd.read_parquet(results / "trajectory.parquet")
    assert len(trajectory) == 6 * 2 * 4  # solvers (LM included) x runs x waypoints


def test_every_table_and_figure_is_produced(iiwa_run):
    results = iiwa_run / "results"
    for stem in table_stems():
        for ext in ("csv", "tex", "html"):
            assert (results / "tables" / f"{stem}.{ext}").is_file(), (stem, ext)
    for stem in figure_stems():
        for ext in ("png", "pdf"):
            assert (results / "figures" / f"{stem}.{ext}").is_file(), (stem, ext)
    joints = pd.read_csv(results / "tables" / "table-02.csv")
    assert joints["name"].tolist() == [f"joint_a{i}" for i in range(1, 8)]
    best = (results / "tables" / "table-09.html").read_text()
    assert "q7 (deg)" in best and "limit use" in best and "Branch: not applicable" in best
    assert not re.search(r"<th>paper</th>|<th>Δ</th>", best)


def test_what_has_no_meaning_says_why(iiwa_run):
    """Table 17 (the UR geometry's second FK), the comparison with the paper and its
    discrepancy section: "not applicable" with the reason, in the HTML and in the LaTeX."""
    tables = iiwa_run / "results" / "tables"
    for ext in ("html", "tex"):
        text = (tables / f"table-17.{ext}").read_text()
        assert "Not applicable: the second forward kinematics" in text, ext
    html = (iiwa_run / "report" / "report.html").read_text()
    tex = (iiwa_run / "report" / "report.tex").read_text()
    for text in (html, tex):
        assert "Not applicable: the paper" in text
        assert "this study" in text and "iiwa14 (7 joints)" in text
    assert 'id="why-differ"' not in html
    assert not (iiwa_run / "results" / "discrepancy").exists()


def test_editing_the_urdf_reruns_exactly_the_jobs_that_load_it(iiwa_run, tmp_path, monkeypatch):
    """A joint limit of the URDF changed: every job whose spec names the robot has the file in
    its code digest (params.code) and reruns, and the jobs downstream of them (gather, stats:
    as consumers only); compile, which does not load it, stays."""
    workdir = tmp_path / "edited"
    shutil.copytree(iiwa_run, workdir, symlinks=True)
    urdf = workdir / URDF
    text = urdf.read_text()
    assert text.count('upper="3.0541"') == 1  # joint_a7's upper limit
    urdf.write_text(text.replace('upper="3.0541"', 'upper="3.05"'))
    jobs = dry_run(workdir, config=CONFIG)
    loading = {"poses", "montecarlo", "lm", "tune", "trajectory", "tables", "figures",
               "figures_stats", "report"}  # fmt: skip
    consumers = {"gather", "trajectory_gather", "stats", "all"} | (REPORT - {"report"})
    assert {j["rule"] for j in jobs} == loading | consumers
    cfg = load_config(workdir / CONFIG)
    monkeypatch.chdir(workdir)  # the config names the URDF relative to the workflow
    for job in jobs:
        assert ".snakemake" not in job.get("input", ""), job  # no code file is an input
        if job["rule"] == "all":
            continue
        wildcards = dict(w.split("=", 1) for w in job.get("wildcards", "").split(", ") if w)
        spec = job_spec(cfg, job["rule"], wildcards) if job["rule"] in rules_with_spec() else {}
        names = [name for name, _ in robot_files(spec)]
        assert (names == [URDF]) == (job["rule"] in loading), job
        if job["rule"] in ("poses", "tune"):  # (the others: "updated by another job")
            assert "Params have changed since last execution" in job["reason"], job
