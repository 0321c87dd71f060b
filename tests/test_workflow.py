"""End to end: the Snakemake workflow on config/test.yaml, run as a subprocess in temporary
copies of the workflow (Snakefile, workflow/, config/; the jobs import the installed package).

The complete run (the paper DAG, then the extra study, then the league) is the session's
shared run (tests/shared_checkout.py); this module builds it (its first test) and checks what
only the whole run shows, in its own copy (`complete`): the from-scratch DAG, the recorded
code digests and logs, the extra study leaving the paper untouched. The minimal reruns are in
test_workflow_reruns.py (on a copy of the run after its `all` step), the refused configs in
test_workflow_config.py, the damaged and killed runs in test_workflow_recovery.py; they import
this module's helpers. The jobs import a snapshot of the package (src/ikbench copied once per
session, numba cache included, first on PYTHONPATH), so that edits to the working tree during
the session do not make Snakemake rerun jobs for code changes.
"""

from __future__ import annotations

import base64
import json
import re
import shutil
from pathlib import Path

import pandas as pd
import pytest
import yaml

import snakemake_runs
from shared_checkout import (
    REPO,
    TEST_CONFIG,
    copy_workflow,
    digest_tree,
    jobs_environment,
)
from shared_checkout import package_snapshot as session_package

pytestmark = pytest.mark.workflow

SOLVERS = ["PSO", "GWO", "GA", "JADE", "ALO"]
POSES = ["home", "industrial_painting", "near_singular"]
WALL = ["time_s", "search_s"]


ENV: dict[str, str] = {}


@pytest.fixture(scope="module", autouse=True)
def package_snapshot(tmp_path_factory):
    """The session's snapshot of src/ikbench (with its __pycache__: numba's cache stays valid,
    mtimes are kept; shared_checkout.package_snapshot), first on PYTHONPATH of every snakemake
    subprocess. The shared run's checkout holds a copy of the same snapshot in its src/ (its
    jobs record relative paths)."""
    src = session_package(tmp_path_factory)
    ENV.clear()
    ENV.update(jobs_environment(src))
    yield src
    ENV.clear()


def make_workdir(path: Path, edit=None) -> Path:
    """A copy of the workflow in ``path`` (with the workflow profile, which makes a --configfile
    replace config/config.yaml); ``edit(config_dict)`` changes config/test.yaml."""
    copy_workflow(path)
    if edit is not None:
        cfg_path = path / TEST_CONFIG
        cfg = yaml.safe_load(cfg_path.read_text())
        edit(cfg)
        cfg_path.write_text(yaml.safe_dump(cfg, sort_keys=False))
    return path


def snakemake(workdir: Path, *args: str, check: bool = True, timeout: float = 900, env=None):
    proc = snakemake_runs.run(["--configfile", TEST_CONFIG, "--scheduler", "greedy", *args],
                              cwd=workdir, timeout=timeout, env=env or ENV)  # fmt: skip
    if check and proc.returncode != 0:
        raise AssertionError(
            f"snakemake {' '.join(args)} failed ({proc.returncode}):\n{proc.stdout[-4000:]}\n"
            f"{proc.stderr[-6000:]}"
        )
    return proc


def dry_run_jobs(workdir: Path, *targets: str, config: str = TEST_CONFIG) -> list[tuple]:
    """(rule, wildcards) of every job a dry run would execute."""
    return [
        (job["rule"], job.get("wildcards", "")) for job in dry_run(workdir, *targets, config=config)
    ]


def dry_run(workdir: Path, *targets: str, config: str = TEST_CONFIG, env=None) -> list[dict]:
    """Every job a dry run would execute: {rule, wildcards, input, ...} as printed."""
    proc = snakemake_runs.run(["-n", "--configfile", config, *targets], cwd=workdir,
                              timeout=300, env=env or ENV)  # fmt: skip
    assert proc.returncode == 0, proc.stdout + proc.stderr
    return parse_jobs(proc.stdout + proc.stderr)


def parse_jobs(text: str) -> list[dict]:
    """Every job of a dry run's output: {rule, wildcards, input, reason, ...} as printed."""
    jobs: list[dict] = []
    for line in text.splitlines():
        match = re.match(r"^(?:local)?rule (\w+):$", line.strip())
        if match:
            jobs.append({"rule": match.group(1)})
        elif jobs and re.match(r"^    (\w+): ", line):
            key, value = line.strip().split(":", 1)
            jobs[-1].setdefault(key, value.strip())
    return jobs


def read_runs(path: Path) -> pd.DataFrame:
    return pd.read_parquet(path).drop(columns=WALL)


# ---------------------------------------------------------------------------- complete run
def test_whole_dag_from_scratch(complete, shared_run):
    # the first step ran every job of the DAG, the compile included, in an empty checkout
    log = shared_run.log("all")
    assert "rule compile:" in log and re.search(r"\b(\d+) of \1 steps \(100%\) done", log), log
    results = complete / "results"
    runs = pd.read_parquet(results / "runs.parquet")
    assert len(runs) == len(SOLVERS) * len(POSES) * 8
    assert set(runs["solver"]) == set(SOLVERS) and set(runs["pose"]) == set(POSES)
    for _, group in runs.groupby(["solver", "pose"]):
        assert sorted(group["run"]) == list(range(8))
    assert (runs["study"] == "paper").all()
    assert len(pd.read_parquet(results / "curves.parquet")) == len(runs)
    lm = pd.read_parquet(results / "lm.parquet")
    assert lm["pose"].tolist() == POSES and lm["converged"].all()
    trajectory = pd.read_parquet(results / "trajectory.parquet")
    assert len(trajectory) == 6 * 2 * 4  # solvers (LM included) x runs x waypoints
    for solver in SOLVERS:
        tuned = yaml.safe_load((results / "tuning" / f"{solver}.yaml").read_text())
        assert tuned["solver"] == solver and tuned["validation_poses"] == ["val000", "val001"]
        assert (results / "tuning" / f"{solver}.trace.csv").is_file()
    # two shards per solver and pose, each with its log (progress lines) and benchmark
    shards = sorted((results / "shards").rglob("*.curves.parquet"))
    assert len(shards) == len(SOLVERS) * 2
    log = (results / "logs" / "montecarlo" / "GA" / "home-near_singular" / "0001.log").read_text()
    assert "run 7 done" in log
    assert (
        results / "benchmarks" / "montecarlo" / "GA" / "home-near_singular" / "0001.tsv"
    ).is_file()
    assert (results / "compile" / "numba.txt").is_file()
    assert "numba" in (results / "logs" / "compile.log").read_text()


def snakemake_record(workdir: Path, output: str) -> dict:
    """Snakemake's metadata record of one output file (.snakemake/metadata/<base64 of path>)."""
    name = base64.urlsafe_b64encode(output.encode()).decode()
    return json.loads((workdir / ".snakemake" / "metadata" / name).read_text())


def test_jobs_depend_on_the_package_they_import(complete, package_snapshot, shared_run):
    """A shard records as a params value the digest of the snapshot's code it runs (the
    imported package's, ikbench.pipeline.code_fingerprints.job_code) and lists no code file as
    an input; no record and no log (of each of the shared run's steps) names a machine path."""
    from ikbench.pipeline.code_fingerprints import job_code

    record = snakemake_record(complete, "results/shards/ALO/home-near_singular/0000.parquet")
    code = job_code("montecarlo", ["ALO"], root=package_snapshot / "ikbench")
    assert repr(code) in record["params"]
    assert sorted(record["input"]) == ["results/compile/numba.txt", "results/poses.yaml"]
    logs = sorted((complete / ".snakemake" / "log").glob("*.log"))
    assert [log.name for log in logs] == sorted(
        Path(shared_run.step(step)["log"]).name for step in ("all", "studies", "league")
    )
    base_src = shared_run.checkout / "src"
    for log in logs:  # (Snakemake's log names itself by its absolute path)
        text = log.read_text()
        assert str(base_src) not in text and str(package_snapshot) not in text, log.name
        assert str(REPO / "src") not in text, log.name
    records = [record.read_text() for record in (complete / ".snakemake" / "metadata").iterdir()]
    machine = (str(complete), str(shared_run.checkout), str(REPO))
    assert len(records) > 40 and not [r for r in records if any(m in r for m in machine)]


# The report's jobs: report/report.pdf is a target (rule report_pdf) only where pdflatex exists.
REPORT = {"report", "report_pdf"} if shutil.which("pdflatex") else {"report"}


def set_key(path: str, value):
    """An edit of a config dict that sets the dotted key ``path`` (list indices as numbers) to
    ``value``, making the mappings on its way that the config leaves out."""

    def edit(cfg):
        *parents, last = path.split(".")
        node = cfg
        for key in parents:  # a mapping the config leaves out (a declared default) is made
            node = node[int(key)] if isinstance(node, list) else node.setdefault(key, {})
        node[int(last) if isinstance(node, list) else last] = value

    return edit


def test_extra_study_runs_and_leaves_the_paper_untouched(complete, shared_run):
    """The shared run's `studies` step, after `all`: the study's results, and no file of the
    paper's results/ changed by it (digests recorded between the steps) nor by the `league`
    step after it (the copy keeps the mtimes)."""
    before = shared_run.results_digest("all")
    study = complete / "results" / "tiny"
    runs = pd.read_parquet(study / "runs.parquet")
    assert set(runs["solver"]) == {"GWO", "JADE+LM"} and (runs["study"] == "tiny").all()
    assert sorted(set(runs["pose"])) == ["tw000", "tw001", "tw002", "tw003"]
    assert len(runs) == 2 * 4 * 2
    poses = yaml.safe_load((study / "poses.yaml").read_text())["poses"]
    assert [p["ill_conditioned"] for p in poses.values()] == [False, False, False, True]
    # under the smooth penalty (as printed) the polish is refused: the penalty dominates
    assert runs["f_pose"].notna().all() and (runs["evaluations"] > 0).all()
    assert (study / "lm.parquet").is_file()
    batch = pd.read_parquet(study / "batch_ik.parquet")  # every pose once, in pose-set order
    assert list(batch["pose"]) == list(poses) and list(batch["index"]) == [0, 1, 2, 3]
    assert (batch["attempts"] <= 20).all() and batch["success"].all()
    html = (complete / "report" / "studies.html").read_text()
    assert "Batch IK (ikbench.solve_batch: LSQ-LM" in html and "4 of 4 poses solved" in html
    again = snakemake(complete, "-n", "studies")
    assert "Nothing to be done" in again.stdout + again.stderr
    for after in (shared_run.results_digest("studies"), digest_tree(complete / "results", "tiny")):
        changed = sorted(k for k in before if before[k] != after.get(k))
        assert not changed, changed
    paper = snakemake(complete, "-n")
    assert "Nothing to be done" in paper.stdout + paper.stderr
