"""End to end: the Snakemake workflow on config/test.yaml, run as a subprocess in temporary
copies of the workflow (Snakefile, workflow/, config/; the jobs import the installed package).

The complete run (the paper DAG, then the extra study, then the league) is the session's
shared run (tests/shared_checkout.py, built once for this module and the plugin and league
modules); the module works in its own copy of it (`complete`). The other checks use dry runs
or partial runs (target results/runs.parquet) in their own directories. The jobs import a
snapshot of the package (src/ikbench copied once per session, numba cache included, first on
PYTHONPATH), so that edits to the working tree during the session do not make Snakemake rerun
jobs for code changes.
"""

from __future__ import annotations

import base64
import json
import math
import re
import shutil
import subprocess
import sys
import time
from pathlib import Path

import pandas as pd
import pytest
import yaml

from shared_checkout import (
    REPO,
    TEST_CONFIG,
    copy_checkout,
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
    cmd = [sys.executable, "-m", "snakemake", "--configfile", TEST_CONFIG, "--scheduler",
           "greedy", *args]  # fmt: skip
    proc = subprocess.run(
        cmd, cwd=workdir, capture_output=True, text=True, timeout=timeout, env=env or ENV
    )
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
    cmd = [sys.executable, "-m", "snakemake", "-n", "--configfile", config, *targets]
    proc = subprocess.run(cmd, cwd=workdir, capture_output=True, text=True, timeout=300,
                          env=env or ENV)  # fmt: skip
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


def test_moved_checkout_has_nothing_to_do(complete, tmp_path):
    """A finished checkout copied elsewhere is up to date there: no recorded path is absolute."""
    moved, env = copy_checkout(complete, tmp_path / "elsewhere" / "ikbench")
    cmd = [sys.executable, "-m", "snakemake", "-n", "--configfile", TEST_CONFIG]
    proc = subprocess.run(cmd, cwd=moved, capture_output=True, text=True, timeout=300, env=env)
    assert proc.returncode == 0, proc.stdout + proc.stderr
    assert "Nothing to be done" in proc.stdout + proc.stderr, proc.stdout + proc.stderr


# ---------------------------------------------------------------------------- minimal reruns
def _rerun_rules(workdir: Path, env=None, config: str = TEST_CONFIG) -> set[str]:
    return {job["rule"] for job in dry_run(workdir, config=config, env=env)}


# The report's jobs: report/report.pdf is a target (rule report_pdf) only where pdflatex exists.
REPORT = {"report", "report_pdf"} if shutil.which("pdflatex") else {"report"}
RERUNS_BY_KEY = {
    "report.title": ("a new title", {*REPORT, "all"}),
    "protocol.progress_every": (1, set()),
    # the discrepancy stage's intervals and rank checks are at that alpha
    "statistics.alpha": (
        0.01,
        {
            "stats",
            "tables",
            "figures_stats",  # the CD diagrams; the other figures read no statistics
            "discrepancy_heldout",
            "discrepancy_score",
            "discrepancy_calibration",
            "discrepancy_figure",
            *REPORT,
            "all",
        },
    ),  # fmt: skip
    "lm.timing_repeats": (2, {"lm", "tables", "figures", *REPORT, "all"}),
    # a replayed hypothesis' window: its replay and what reads it, no Monte Carlo
    "discrepancy.hypotheses.stagnation_evaluations.stagnation": (
        20,
        {"discrepancy_replay", "discrepancy_score", "discrepancy_calibration", *REPORT, "all"},
    ),
}


@pytest.mark.parametrize("key", sorted(RERUNS_BY_KEY))
def test_config_key_reruns_exactly_its_jobs(complete, key):
    value, expected = RERUNS_BY_KEY[key]
    cfg = yaml.safe_load((complete / TEST_CONFIG).read_text())
    _set(key, value)(cfg)
    name = f"config/test_{key.replace('.', '_')}.yaml"
    (complete / name).write_text(yaml.safe_dump(cfg, sort_keys=False))
    assert _rerun_rules(complete, config=name) == expected


# The discrepancy jobs read the paper's numbers through ikbench.paper.numbers and test with
# ikbench.statistics (not through the table builders); the budget figure draws with
# ikbench.rendering.figure_style alone. Downstream jobs rerun too (their inputs change).
DISCREPANCY_JOBS = {"discrepancy_heldout", "discrepancy_score", "discrepancy_calibration",
                    "discrepancy_figure"}  # fmt: skip
RERUNS_BY_FILE = {
    "src/ikbench/rendering/templates/studies.html.j2": set(),  # the studies report only
    "src/ikbench/rendering/templates/report.html.j2": {*REPORT, "all"},
    # both figure rules run one job module (report.figures.build_figures), so its code is theirs
    "src/ikbench/report/figures/arm.py": {"figures", "figures_stats", *REPORT, "all"},
    "src/ikbench/rendering/formatting.py": {"tables", "figures", "figures_stats", *REPORT, "all"},
    "src/ikbench/statistics/ranks.py": {"stats", "tables", "figures_stats", *REPORT, "all"}
    | DISCREPANCY_JOBS,
}


def test_source_edit_reruns_exactly_its_jobs(complete, tmp_path):
    """Each edit in its own copy of the finished checkout: the jobs whose code inputs hold
    the file (directly, or through a template that a module names), and their consumers."""
    for k, (path, expected) in enumerate(sorted(RERUNS_BY_FILE.items())):
        workdir, env = copy_checkout(complete, tmp_path / f"edit{k}")
        (_append_template_comment if path.endswith(".j2") else _append_code)(workdir / path)
        assert _rerun_rules(workdir, env) == expected, path


def _append_template_comment(path: Path) -> None:
    with open(path, "a", encoding="utf-8") as fh:
        fh.write("\n{# edited #}\n")


def _append_code(path: Path) -> None:
    with open(path, "a", encoding="utf-8") as fh:
        fh.write("\n_EDITED = True\n")


def _edit_prose(path: Path) -> None:
    """A docstring and a comment changed, no code: the module behaves as before."""
    text = path.read_text(encoding="utf-8")
    path.write_text(text.replace('"""', '"""Edited. ', 1) + "\n# edited\n", encoding="utf-8")


def test_docstring_and_comment_edits_rerun_nothing(complete, tmp_path):
    """A job's code digest covers its code, not its prose (ikbench.pipeline.code_fingerprints):
    prose edits in a solver module, in a module every job imports and in a report module rerun
    nothing."""
    workdir, env = copy_checkout(complete, tmp_path / "prose")
    for path in ("src/ikbench/solvers/gwo.py", "src/ikbench/pipeline/entry.py",
                 "src/ikbench/report/methods.py"):  # fmt: skip
        _edit_prose(workdir / path)
    assert _rerun_rules(workdir, env) == set()


# solver module edited, how, and per rule the solvers of the jobs that rerun for it (the wrapper
# PSO tunes every solver, so editing PSO reruns every tuning job)
SOLVER_EDITS = {
    "src/ikbench/solvers/pso.py": {"montecarlo": {"PSO"}, "trajectory": {"PSO"},
                                   "tune": set(SOLVERS)},
    "src/ikbench/solvers/gwo.py": {"montecarlo": {"GWO"}, "trajectory": {"GWO"}, "tune": {"GWO"}},
}  # fmt: skip


@pytest.mark.parametrize("path", sorted(SOLVER_EDITS))
def test_solver_edit_reruns_that_solvers_jobs_and_the_report(complete, package_snapshot,
                                                             tmp_path, path):  # fmt: skip
    """A solver's module is in the code digest (params.code) of its own shards, trajectory and
    tuning jobs (not of another solver's) and of the report, which documents its defaults and
    design choices."""
    from ikbench.pipeline.code_fingerprints import job_code, job_code_files

    expected = SOLVER_EDITS[path]
    workdir, env = copy_checkout(complete, tmp_path / "checkout")
    _append_code(workdir / path)
    jobs = dry_run(workdir, env=env)
    roots = package_snapshot / "ikbench", workdir / "src" / "ikbench"  # before, after the edit
    for rule, solvers in expected.items():
        found = {re.search(r"solver=([^,]+)", j["wildcards"]).group(1)
                 for j in jobs if j["rule"] == rule}  # fmt: skip
        assert found == solvers, rule
        for solver in solvers:  # the reason names the job's code digest, before and now
            before, now = (repr(job_code(rule, [solver], root=root)) for root in roots)
            reasons = [j["reason"] for j in jobs if j["rule"] == rule and f"solver={solver}" in
                       j["wildcards"]]  # fmt: skip
            assert reasons and before != now
            for reason in reasons:
                assert "Params have changed since last execution" in reason, reason
                assert f"before: {before} now: {now}" in reason, reason
    # the report documents every solver of the study: its code covers the module, no peer's
    module = path.removeprefix("src/ikbench/")
    files = job_code_files("report", SOLVERS, root=roots[1])
    assert module in files and "solvers/peers/tracik.py" not in files
    assert len({job_code("report", SOLVERS, root=root) for root in roots}) == 2
    assert "report" in {j["rule"] for j in jobs}


def test_second_invocation_has_nothing_to_do(complete):
    proc = snakemake(complete, "-n")
    assert "Nothing to be done" in proc.stdout + proc.stderr


def test_hyperparameter_change_reruns_only_its_jobs(complete):
    cfg = yaml.safe_load((complete / TEST_CONFIG).read_text())
    cfg["solvers"]["GA"].setdefault("hyperparameters", {})["pm"] = 0.07  # default 0.05
    (complete / "config" / "test_ga.yaml").write_text(yaml.safe_dump(cfg, sort_keys=False))
    jobs = dry_run_jobs(complete, config="config/test_ga.yaml")
    by_rule: dict[str, list[str]] = {}
    for rule, wildcards in jobs:
        by_rule.setdefault(rule, []).append(wildcards)
    # the paper's GA shards and the held-aside runs' (wrap_bounds runs PSO only; the stop-rule
    # hypotheses are replayed from the paper's curves)
    assert sorted(by_rule["montecarlo"]) == [
        f"root=results, solver=GA, block=home-near_singular, shard={k}" for k in ("0000", "0001")
    ] + ["root=results/discrepancy/_heldaside, solver=GA, block=home-near_singular,"
         " shard=0000"]  # fmt: skip
    assert by_rule["tune"] == ["solver=GA"] and by_rule["trajectory"] == ["solver=GA"]
    assert {"gather", "trajectory_gather", "all"} <= set(by_rule)
    assert not {"compile", "poses", "lm"} & set(by_rule)
    # every other job is downstream of the GA jobs (statistics, tables, figures, report)
    assert set(by_rule) <= {"montecarlo", "tune", "trajectory", "gather", "trajectory_gather",
                            "stats", "tables", "figures", "figures_stats", "report",
                            "report_pdf", "all",
                            "discrepancy_heldout", "discrepancy_replay", "discrepancy_score",
                            "discrepancy_calibration", "discrepancy_figure"}  # fmt: skip


def test_tuned_hyperparameters_make_the_monte_carlo_wait_for_tuning(complete):
    cfg = yaml.safe_load((complete / TEST_CONFIG).read_text())
    cfg["protocol"]["hyperparameters"] = "tuned"
    (complete / "config" / "test_tuned.yaml").write_text(yaml.safe_dump(cfg, sort_keys=False))
    jobs = dry_run(complete, config="config/test_tuned.yaml")
    shards = [j for j in jobs if j["rule"] == "montecarlo"]
    paper = [j for j in shards if "root=results," in j["wildcards"]]
    assert len(paper) == len(SOLVERS) * 2  # the hyperparameter source changed: all rerun
    # the hypotheses and the held-aside runs inherit the protocol's source: their shards rerun
    # and wait too (held-aside 5, wrap_bounds' PSO shard, and stagnation_evaluations_100's: with
    # tuned hyperparameters, m unknown, its 100 evaluations bound a window of up to 100 > 30
    # iterations, so it is run; stagnation_evaluations' 30 evaluations are still replayed)
    heldaside = [j for j in shards if "root=results/discrepancy/_heldaside," in j["wildcards"]]
    assert len(heldaside) == len(SOLVERS)
    hypotheses = sorted(j["wildcards"] for j in shards if j not in paper and j not in heldaside)
    assert hypotheses == [
        f"root=results/discrepancy/{h}, solver=PSO, block=home-near_singular, shard=0000"
        for h in ("stagnation_evaluations_100", "wrap_bounds")
    ]
    for job in shards:
        solver = re.search(r"solver=(\w+)", job["wildcards"]).group(1)
        assert f"results/tuning/{solver}.yaml" in job["input"]
    tuned_paths = [j for j in jobs if j["rule"] == "trajectory" and "tuning/" in j["input"]]
    assert len(tuned_paths) == len(SOLVERS)  # LM's trajectory has no tuning input
    assert not [j for j in jobs if j["rule"] in ("tune", "compile", "lm")]
    # the one new study's pose set (it was replayed, so it had none)
    poses = [j["output"] for j in jobs if j["rule"] == "poses"]
    assert poses == ["results/discrepancy/stagnation_evaluations_100/poses.yaml"]


def test_discrepancy_stage_runs_its_hypotheses(complete):
    results = complete / "results" / "discrepancy"
    scores = pd.read_csv(results / "paired.csv")
    assert set(scores["variant"]) == {"protocol", "protocol_matched", "stagnation_evaluations",
                                      "stagnation_evaluations_100", "wrap_bounds"}  # fmt: skip
    assert (scores["n"] == 4).all()  # the protocol on the hypotheses' 4 runs per cell
    heldout = pd.read_csv(results / "heldout.csv")
    assert heldout["k"].tolist()[:4] == [0, 1, 5, 15]
    wrapped = pd.read_parquet(results / "wrap_bounds" / "runs.parquet")
    assert set(wrapped["solver"]) == {"PSO"} and len(wrapped) == 3 * 4
    assert (wrapped["study"] == "discrepancy/wrap_bounds").all()
    assert '"boundary": "wrap"' in wrapped["hyperparameters"].iloc[0]
    # the stop-rule hypotheses are replayed from the paper study's curves, no shard of theirs:
    # a window of 30 evaluations is ceil(30 / m) iterations (m candidates per iteration), so a
    # replayed run that stops before T_max = 40 has not improved during exactly that many last
    # iterations of the paper run's curve, and its f_pose is the curve's there
    assert not (results / "stagnation_evaluations" / "shards").exists()
    replayed = pd.read_parquet(results / "stagnation_evaluations" / "replayed.parquet")
    assert len(replayed) == len(SOLVERS) * len(POSES) * 4
    assert (replayed["study"] == "discrepancy/stagnation_evaluations").all()
    curves = pd.read_parquet(complete / "results" / "curves.parquet").set_index(
        ["solver", "pose", "run"])  # fmt: skip
    early = 0
    for row in replayed.itertuples():
        paper = curves.loc[(row.solver, row.pose, row.run)]
        best, evaluations = paper["best_fitness"][: row.iterations + 1], paper["evaluations"]
        window = math.ceil(30 / (evaluations[1] - evaluations[0]))
        assert row.f_pose == paper["best_f_pose"][row.iterations]
        assert row.evaluations == evaluations[row.iterations]
        if row.iterations < 40:
            early += 1
            assert len(set(best[-window - 1 :])) == 1
            assert len(best) == window + 1 or best[-window - 2] > best[-window - 1]
    assert early > 0
    assert (results / "budget.png").is_file() and (results / "calibration.csv").is_file()
    # the calibration's held-aside runs are a study of their own, run by the same rules
    aside = pd.read_parquet(results / "_heldaside" / "runs.parquet")
    assert (aside["study"] == "discrepancy/_heldaside").all() and len(aside) == 5 * 3 * 8
    ours = pd.read_parquet(complete / "results" / "runs.parquet")
    assert not set(aside["seed"]) & set(ours["seed"])
    html = (complete / "report" / "report.html").read_text(encoding="utf-8")
    assert 'id="why-differ"' in html and 'href="#why-differ"' in html
    # the two settings of the evaluation sweep make a range: the report states its outcome
    sweep = scores[scores["sweep"] == "stagnation window in evaluations"]
    opening = "Over the swept stagnation window in evaluations, "
    assert len(sweep) == 2
    supported = int(sweep["supported"].sum())
    if supported:
        verb = "is" if supported == 1 else "are"
        assert f"{opening}{supported} of 2 settings {verb} supported" in html
    else:
        assert (f"{opening}none of the 2 settings is supported: the mechanism is rejected over "
                "the swept range") in html  # fmt: skip
        # with what the calibration says of such a rejection (both settings are stop rules)
        assert re.search(
            r"of its 2 settings comes? out supported when", html.split(opening)[1][:300]
        )
        assert html.count("rejected over the swept range</td>") == 2


def test_bad_config_key_fails_fast(tmp_path):
    workdir = make_workdir(tmp_path, edit=lambda cfg: cfg["protocol"].update(runz=3))
    started = time.perf_counter()
    proc = snakemake(workdir, "-n", check=False, timeout=120)
    assert proc.returncode != 0
    assert "runz" in proc.stdout + proc.stderr
    assert time.perf_counter() - started < 60
    assert not (workdir / "results").exists()


def _set(path: str, value):
    def edit(cfg):
        *parents, last = path.split(".")
        node = cfg
        for key in parents:  # a mapping the config leaves out (a declared default) is made
            node = node[int(key)] if isinstance(node, list) else node.setdefault(key, {})
        node[int(last) if isinstance(node, list) else last] = value

    return edit


BAD_CONFIGS = {
    "short_dh": (_set("robot.dh.a", [0.0, -0.24365, -0.21325, 0.0, 0.0]),
                 "config key robot.dh.a has 5 entries"),
    "inverted_limit": (_set("robot.joint_limits.lower.2", 4.0),
                       "config key robot.joint_limits: joint 3 has lower 4.0"),
    "reflection": (_set("poses.home.rotation", [[1, 0, 0], [0, 1, 0], [0, 0, -1]]),
                   "config key poses.home: pose 'home': rotation is not a rotation"),
    "pso_c1": (_set("solvers.PSO.hyperparameters.c1", -5),
               "config key solvers.PSO.hyperparameters.c1: -5 is less than the minimum of 0"),
    "ga_elites": (_set("solvers.GA.hyperparameters.elites", 50),
                  "'elites' must be <= population - 2 (8), got 50"),
    "unreachable": (_set("poses.home.position", [2.0, 0.0, 0.3]),
                    "config key poses.home: position [2.0, 0.0, 0.3] is 2.005 m from the"),
    "study_paper": (_set("studies.paper", {"runs": 2, "runs_per_shard": 2}),
                    "config key studies.paper: the name is reserved"),
    "unknown_key": (_set("protocol.runz", 3), "config key protocol.runz: unknown key"),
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
    cmd = [sys.executable, "-m", "snakemake", "-n", "studies", "--configfile", TEST_CONFIG]
    proc = subprocess.run(cmd, cwd=workdir, capture_output=True, text=True, timeout=300, env=ENV)
    output = proc.stdout + proc.stderr
    assert proc.returncode == 0, output
    assert "results/tiny/runs.parquet" in output and "penalty_none" not in output, output
    cmd[3:3] = ["--workflow-profile", "none"]
    proc = subprocess.run(cmd, cwd=workdir, capture_output=True, text=True, timeout=300, env=ENV)
    output = proc.stdout + proc.stderr
    assert proc.returncode == 0, output
    assert "results/tiny/runs.parquet" in output and "penalty_none" not in output, output
    alone = [sys.executable, "-m", "snakemake", "-n", "--config", "report={title: Changed}"]
    proc = subprocess.run(alone, cwd=workdir, capture_output=True, text=True, timeout=300, env=ENV)
    output = proc.stdout + proc.stderr
    assert (
        proc.returncode == 0 and "results/shards/PSO/home-near_singular/0000.parquet" in output
    ), output


def test_syntax_error_in_the_default_config_names_file_and_line(tmp_path):
    workdir = make_workdir(tmp_path)
    (workdir / "config" / "config.yaml").write_text("robot:\n  name: [UR3\nposes: {}\n")
    cmd = [sys.executable, "-m", "snakemake", "-n"]
    proc = subprocess.run(cmd, cwd=workdir, capture_output=True, text=True, timeout=120, env=ENV)
    assert proc.returncode != 0
    output = proc.stdout + proc.stderr
    assert "config/config.yaml:3:6: not valid YAML" in output, output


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
