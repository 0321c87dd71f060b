"""End to end, the minimal reruns: what a config key, a source edit, a prose edit, a solver
edit or a hyperparameter reruns (exactly those jobs, dry runs), a finished checkout moved or
run again with nothing to do, and the discrepancy stage's hypotheses as the paper DAG ran them.

Every test reads the paper DAG alone, so the module works in a copy of the session's shared run
as it was after its `all` step (`paper_complete`, tests/conftest.py): ready minutes before the
whole run, so these tests go on beside its `studies` and `league` steps. Helpers are
test_workflow's.
"""

from __future__ import annotations

import math
import re
from pathlib import Path

import pandas as pd
import pytest
import yaml

import snakemake_runs
from shared_checkout import (
    TEST_CONFIG,
    complete_after_all,  # noqa: F401 (`complete`: the copy after `all`)
    copy_checkout,
)
from test_workflow import (  # noqa: F401 (package_snapshot: the module's autouse fixture)
    POSES,
    REPORT,
    SOLVERS,
    dry_run,
    dry_run_jobs,
    package_snapshot,
    set_key,
    snakemake,
)

pytestmark = pytest.mark.workflow


def test_moved_checkout_has_nothing_to_do(complete, tmp_path):
    """A finished checkout copied elsewhere is up to date there: no recorded path is absolute."""
    moved, env = copy_checkout(complete, tmp_path / "elsewhere" / "ikbench")
    proc = snakemake_runs.run(["-n", "--configfile", TEST_CONFIG], cwd=moved, timeout=300,
                              env=env)  # fmt: skip
    assert proc.returncode == 0, proc.stdout + proc.stderr
    assert "Nothing to be done" in proc.stdout + proc.stderr, proc.stdout + proc.stderr


# ---------------------------------------------------------------------------- minimal reruns
def _rerun_rules(workdir: Path, env=None, config: str = TEST_CONFIG) -> set[str]:
    return {job["rule"] for job in dry_run(workdir, config=config, env=env)}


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
    set_key(key, value)(cfg)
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
def test_solver_edit_reruns_that_solvers_jobs_and_the_report(complete, package_snapshot,  # noqa: F811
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
