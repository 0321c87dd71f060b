# Helpers shared by all stages: paths, wildcard constraints, targets, params and code digests.
# All logic lives in the package (ikbench.pipeline.rule_specs builds every job spec); the
# functions here only look things up for a job's wildcards. No rule is defined in this file.
# Every rule runs its job the same way, script workflow/scripts/job.py -> the function the rule
# table names (ikbench.pipeline.rules.RULES), called as function(spec, inputs, outputs), with
# params.spec = job_spec(<rule>) where the job reads a spec.
#
# Layout (root = "results" for the paper reproduction, "results/<study>" for a study):
#   {root}/poses.yaml                                   pose set of the study (rule poses)
#   {root}/shards/{solver}/{block}/{shard}.parquet      one Monte Carlo job's run table
#   {root}/shards/{solver}/{block}/{shard}.curves.parquet   ... and its best-so-far curves
#   {root}/runs.parquet, {root}/curves.parquet          all shards (rule gather)
#   {root}/lm.parquet                                   LM baseline on the study's poses
#   results/tuning/{solver}.yaml, .trace.csv            wrapper-PSO tuning (rule tune)
#   results/trajectory/{solver}.parquet -> results/trajectory.parquet
#   {root}/logs/..., {root}/benchmarks/...              one log / benchmark file per job
#
# The final outputs are listed in one place, targets.smk (paper_targets for rule all,
# study_targets for rule studies); a new stage adds its outputs there.

from pathlib import Path

from snakemake.logging import logger

from ikbench.pipeline import rule_specs as ikrule
from ikbench.paper import studies as ikstudy
from ikbench.pipeline import code_fingerprints as ikcode
from ikbench.paper import shards as ikshards
from ikbench.storage import integrity as ikintegrity
from ikbench.solvers.registry import base_solver
from ikbench.league import settings as league_spec
from ikbench.discrepancy.hypotheses import hypothesis_studies
from ikbench.discrepancy.heldaside import HELDASIDE, heldaside_study
from ikbench.discrepancy.replayable import replayed_hypotheses
from ikbench.statistics.table_names import STATS_TABLES

# The hypotheses that change nothing but the stop rule are replayed from the paper study's
# curves (discrepancy.smk, discrepancy_replay: results/discrepancy/<h>/replayed.parquet); no
# study of theirs runs. The studies: the paper, the extra studies, the other hypotheses
# (results/discrepancy/<h>) and the calibration's held-aside runs (results/discrepancy/_heldaside).
REPLAYED = replayed_hypotheses(config)
STUDIES = {
    **ikstudy.studies(config),
    **{name: s for name, s in hypothesis_studies(config).items() if name not in REPLAYED},
    HELDASIDE: heldaside_study(config),
}
ROOTS = {s.root: name for name, s in STUDIES.items()}
EXTRA_STUDIES = ikstudy.study_names(config, include_paper=False)
PAPER_ROOT = ikstudy.study_root(ikstudy.PAPER)
TUNING_SOLVERS = list(config["tuning"]["solvers"])
TRAJECTORY_SOLVERS = (
    list(config["trajectory"]["solvers"]) if config["trajectory"]["waypoints"] else []
)
COMPILED = f"{PAPER_ROOT}/compile/numba.txt"

ALL_SOLVERS = sorted(
    {s for st in STUDIES.values() for s in st.solvers}
    | set(TUNING_SOLVERS)
    | set(TRAJECTORY_SOLVERS)
)
ALL_BLOCKS = sorted({b for st in STUDIES.values() for b in st.blocks()})


wildcard_constraints:
    root=ikrule.name_regex(ROOTS),
    solver=ikrule.name_regex(ALL_SOLVERS),
    block=ikrule.name_regex(ALL_BLOCKS),
    shard=rf"\d{{{ikstudy.SHARD_WIDTH}}}",


# ------------------------------------------------------------------------------ lookups
def study_of(wildcards):
    """The study name of a job's {root}."""
    return ROOTS[wildcards.root]


def shard_files(root, suffix=".parquet"):
    """Every shard output of the study at root, in (solver, block, shard) order."""
    shards = ikshards.shards_of(STUDIES[ROOTS[root]])
    return [s.curves if suffix == ".curves.parquet" else s.runs for s in shards]


def study_outputs(name):
    root = ikstudy.study_root(name)
    return [f"{root}/poses.yaml", f"{root}/runs.parquet", f"{root}/curves.parquet",
            f"{root}/lm.parquet"]  # fmt: skip


def batch_ik_outputs(name):
    """The batch-IK table of study name, if it has a batch_ik section (rule batch_ik)."""
    if STUDIES[name].batch_ik is None:
        return []
    return [f"{ikstudy.study_root(name)}/batch_ik.parquet"]


def tuning_file(solver):
    return f"{PAPER_ROOT}/tuning/{base_solver(solver)}.yaml"


# ------------------------------------------------------------------------------ inputs
def code_params(job, solver_wildcard=None, solvers=()):
    """params.code of a rule's jobs: the digest of the code each job runs
    (ikbench.pipeline.code_fingerprints.job_code; changed by code, not by docstrings or
    comments): the import closure of the module that holds the job of rule ``job`` in the rule
    table (ikbench.pipeline.code_inputs), plus the modules of ``solvers`` and of the solver
    named by the wildcard ``solver_wildcard`` (the registry imports a solver's module only when
    a job asks for it), plus the robot (URDF, xacro) files the job's spec names. Snakemake's
    params trigger reruns a job when it changes; no code file is an input, so the scheduler has
    none to check."""

    def code(wildcards):
        names = [*solvers, *([wildcards[solver_wildcard]] if solver_wildcard else [])]
        spec = None
        if job in SPEC_RULES:
            spec = ikrule.job_spec(config, job, dict(wildcards.items()))
        return ikcode.job_code(job, names, spec)

    return code


SPEC_RULES = set(ikrule.rules_with_spec())


def job_spec(rule):
    """params.spec of a rule's jobs: the canonical JSON of ikbench.pipeline.rule_specs.job_spec
    (sorted keys). Snakemake records it, so changing any value a job uses reruns that job, and
    only the jobs using it."""
    return lambda wildcards: ikrule.to_json(ikrule.job_spec(config, rule, dict(wildcards.items())))


def montecarlo_tuned(wildcards):
    """The tuning result a shard waits for (hyperparameters: tuned), else nothing."""
    if STUDIES[study_of(wildcards)].hyperparameters == "tuned":
        return tuning_file(wildcards.solver)
    return []


def trajectory_tuned(wildcards):
    if config["protocol"]["hyperparameters"] == "tuned" and wildcards.solver != "LM":
        return tuning_file(wildcards.solver)
    return []


def gather_runs(wildcards):
    return shard_files(wildcards.root, ".parquet")


def gather_curves(wildcards):
    return shard_files(wildcards.root, ".curves.parquet")


def trajectory_parts(wildcards):
    return [f"{PAPER_ROOT}/trajectory/{solver}.parquet" for solver in TRAJECTORY_SOLVERS]


# ------------------------------------------------------------------------------ league
LEAGUE = league_spec.ROOT
LEAGUE_ROBOTS = league_spec.league_robots(config)
LEAGUE_SOLVERS = league_spec.league_solvers(config)
# A league solver whose optional package is missing is left out (and the page lists it).
for _solver, _why in league_spec.left_out_solvers(config).items():
    logger.warning(f"league: solver {_solver} left out: it {_why}")
# A shard job of an exclusive solver (league.exclusive_solvers: TRAC-IK, which runs two threads
# per query, and LSQ-LM-jit, the goal's solver) claims both cores (capped by -c), so no other
# league job runs beside it; every other shard job claims one, two side by side on two cores.
LEAGUE_CORES = 2


def league_shard_threads(wildcards):
    return league_spec.shard_threads(config, wildcards.league_solver, LEAGUE_CORES)


LEAGUE_SHARDS = [
    f"{LEAGUE}/{robot}/shards/{solver}/{shard}.parquet"
    for robot, solver, shard in league_spec.shard_keys(config)
]


def league_shards(wildcards):
    return LEAGUE_SHARDS


LEAGUE_THROUGHPUT_ROBOTS = league_spec.throughput_robots(config)
# one process (TRAC-IK) or numba thread (solve_batch) per core, capped by -c
LEAGUE_THROUGHPUT_WORKERS = (config["league"]["throughput"] or {}).get("workers", 1)


def league_throughputs(wildcards):
    return [f"{LEAGUE}/{robot}/throughput.parquet" for robot in LEAGUE_THROUGHPUT_ROBOTS]


# ------------------------------------------------------------------------------ integrity
# Every existing Parquet file the workflow wrote is checked when the DAG is built
# (ikbench.paper.shards): its SHA-256 against the digest recorded when it was written
# (<file>.sha256), its footer, and for a shard its schema and row count. A damaged file is named,
# set aside as <file>.damaged and, like a missing shard of a study already gathered, becomes a
# target of `all`, `studies` or `league`, so that only it and what reads it are rebuilt. Only the
# main Snakemake process checks (a job process, e.g. on SLURM, parses this file again while
# other jobs write files), and only when no other Snakemake holds this directory's lock: a dry
# run or a lint beside a running workflow must not set aside the files it is writing.
ANOTHER_RUN = any(Path(".snakemake/locks").glob("*.lock"))
if ANOTHER_RUN and workflow.is_main_process:
    logger.warning(
        "another Snakemake holds this directory's lock: the check of existing results is "
        "skipped (run `snakemake --unlock` if none is running)"
    )


def gathered_files(root):
    """The Parquet files of the study at root that some rule gathers or computes from its
    shards: runs, curves, LM and statistics."""
    names = ["runs", "curves", "lm"] + [f"stats/{name}" for name in STATS_TABLES]
    return [f"{root}/{name}.parquet" for name in names]


def rebuild_group(name):
    """The aggregate rule whose targets rebuild the files of study name."""
    return "studies" if name in EXTRA_STUDIES else "paper"


REBUILD_TARGETS = {"paper": [], "studies": [], "league": []}
if workflow.is_main_process and not ANOTHER_RUN:
    _plans = []
    for _name, _study in STUDIES.items():
        _shards = ikshards.shards_of(_study)
        _plans.append((rebuild_group(_name),
                       ikshards.plan_rebuild(_shards, f"{_study.root}/runs.parquet")))  # fmt: skip
        _computed = gathered_files(_study.root) + batch_ik_outputs(_name)
        _plans.append((rebuild_group(_name), ikintegrity.plan_rebuild_files(_computed)))
    _trajectory = [f"{PAPER_ROOT}/trajectory/{s}.parquet" for s in TRAJECTORY_SOLVERS]
    _replayed = [f"{ikstudy.study_root(name)}/replayed.parquet" for name in REPLAYED]
    _plans.append(("paper", ikintegrity.plan_rebuild_files(
        _trajectory + [f"{PAPER_ROOT}/trajectory.parquet"] + _replayed)))  # fmt: skip
    _league = [f"{LEAGUE}/{robot}/queries.parquet" for robot in LEAGUE_ROBOTS]
    _league += [*league_shards(None), f"{LEAGUE}/runs.parquet"]
    _plans.append(("league", ikintegrity.plan_rebuild_files(_league)))
    for _group, _plan in _plans:
        for _line in _plan.messages:
            logger.warning(_line)
        REBUILD_TARGETS[_group] += _plan.targets
