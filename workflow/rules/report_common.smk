# Helpers of the analysis and report stages (stats, tables, figures, discrepancy, report):
# file lists and code digests. Included from the Snakefile after common.smk; no rule is
# defined here.

from pathlib import Path

from ikbench.discrepancy.hypotheses import hypothesis_names
from ikbench.paper.numbers import is_paper_robot
from ikbench.kinematics.robots import load_robot
from ikbench.report.figures.figure_catalog import figure_stems
from ikbench.statistics.table_names import STATS_TABLES
from ikbench.report.tables.table_catalog import table_stems

TABLE_STEMS = table_stems()
FIGURE_STEMS = figure_stems()
FIGURE_STEMS_RUNS = figure_stems(stats=False)  # rule figures
FIGURE_STEMS_STATS = figure_stems(stats=True)  # rule figures_stats


def figure_png(stem):
    """A figure's PNG, with its caption in Snakemake's report (report/<stem>.rst)."""
    return report(
        f"{PAPER_ROOT}/figures/{stem}.png",
        caption=f"../report/{stem}.rst",
        category="Figures",
        labels={"figure": stem},
    )


def figure_outputs(stems):
    """The PNG and PDF outputs of the figures ``stems``."""
    return {
        "png": [figure_png(s) for s in stems],
        "pdf": [f"{PAPER_ROOT}/figures/{s}.pdf" for s in stems],
    }


# The report documents each solver the paper study runs (its defaults and choices): its code
# digest covers those solvers' modules (and the robot files it reads).
REPORT_CODE = ikcode.job_code(
    "report", STUDIES[ikstudy.PAPER].solvers, ikrule.job_spec(config, "report")
)


def stats_files(root, suffix=".parquet"):
    """The statistics files of the study at root."""
    return [f"{root}/stats/{name}{suffix}" for name in STATS_TABLES]


def paper_benchmarks(wildcards):
    """The benchmark files of the paper study's jobs (the report lists their wall times)."""
    bench = f"{PAPER_ROOT}/benchmarks"
    shards = ikshards.shards_of(STUDIES[ikstudy.PAPER])
    files = [
        f"{bench}/montecarlo/{Path(s.runs).relative_to(f'{PAPER_ROOT}/shards').with_suffix('.tsv')}"
        for s in shards
    ]
    files += [f"{bench}/{name}.tsv" for name in ("gather", "lm", "stats", "tables", "figures")]
    files += [f"{bench}/tune/{base_solver(s)}.tsv" for s in TUNING_SOLVERS]
    files += [f"{bench}/trajectory/{s}.tsv" for s in TRAJECTORY_SOLVERS]
    if not PAPER_ROBOT:  # no discrepancy stage (below)
        return files
    return files + [f"{bench}/discrepancy/{name}.tsv" for name in ("heldout", "score", "figure")]


def paper_trajectory(wildcards):
    """The trajectory table as one path (the jobs read one file), or no file."""
    return f"{PAPER_ROOT}/trajectory.parquet" if TRAJECTORY_SOLVERS else []


def paper_tuning(wildcards):
    return [tuning_file(s) for s in TUNING_SOLVERS]


def studies_report_inputs(wildcards):
    """Run, curve, statistics, pose-set and batch-IK files of every extra study."""
    files = []
    for name in EXTRA_STUDIES:
        root = ikstudy.study_root(name)
        files += [
            f"{root}/runs.parquet",
            f"{root}/curves.parquet",
            f"{root}/poses.yaml",
        ]
        files += stats_files(root) + batch_ik_outputs(name)
    return files


# ------------------------------------------------------------------------------ discrepancy
DISCREPANCY = f"{PAPER_ROOT}/discrepancy"
HYPOTHESES = hypothesis_names(config)
DISCREPANCY_OUT = {
    "heldout": f"{DISCREPANCY}/heldout.csv",
    "heldout_cells": f"{DISCREPANCY}/heldout_cells.csv",
    "bands": f"{DISCREPANCY}/bands.csv",
    "scores": f"{DISCREPANCY}/paired.csv",
    "score_cells": f"{DISCREPANCY}/paired_cells.csv",
    "calibration": f"{DISCREPANCY}/calibration.csv",
    "calibration_cells": f"{DISCREPANCY}/calibration_cells.csv",
    "calibration_trials": f"{DISCREPANCY}/calibration_trials.csv",
    "calibration_truths": f"{DISCREPANCY}/calibration_truths.csv",
    "png": f"{DISCREPANCY}/budget.png",
    "pdf": f"{DISCREPANCY}/budget.pdf",
}
# The stage explains our numbers against the paper's: for the paper's UR3 only (another robot's
# report says why it has no such section).
PAPER_ROBOT = is_paper_robot(load_robot(config["robot"]))
DISCREPANCY_TARGETS = list(DISCREPANCY_OUT.values()) if PAPER_ROBOT else []


def hypothesis_runs(wildcards):
    """Each hypothesis' run table: replayed (rule discrepancy_replay) or gathered."""
    return [f"{ikstudy.study_root(name)}/{'replayed' if name in REPLAYED else 'runs'}.parquet"
            for name in HYPOTHESES]  # fmt: skip
