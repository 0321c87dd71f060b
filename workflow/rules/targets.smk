# The final outputs, listed once: paper_targets (rule all) and study_targets (rule studies).
# Input functions, so they may name what any included rule file defines; a new stage adds its
# outputs here. No rule is defined in this file.

import shutil


def paper_targets(wildcards):
    """Every final output of the paper reproduction, the inputs of `all`. Runs, curves, LM,
    tuning, trajectory, statistics, tables, figures, the discrepancy stage and the report."""
    targets = study_outputs(ikstudy.PAPER) + [tuning_file(s) for s in TUNING_SOLVERS]
    if TRAJECTORY_SOLVERS:
        targets.append(f"{PAPER_ROOT}/trajectory.parquet")
    targets += stats_files(PAPER_ROOT)
    targets += [
        f"{PAPER_ROOT}/tables/{s}.{ext}" for s in TABLE_STEMS for ext in ("csv", "tex", "html")
    ]
    targets += [f"{PAPER_ROOT}/figures/{s}.{ext}" for s in FIGURE_STEMS for ext in ("png", "pdf")]
    targets += DISCREPANCY_TARGETS
    targets += ["report/report.html", "report/report.tex"]
    if shutil.which("pdflatex"):  # else the report job's HTML and LaTeX are the report
        targets.append("report/report.pdf")
    return targets + REBUILD_TARGETS["paper"]


def study_targets(wildcards):
    """Every final output of the extra studies, the inputs of `studies`. Each study's pose set,
    runs, curves, LM, statistics and batch IK, and the studies report."""
    targets = [f for name in EXTRA_STUDIES for f in study_outputs(name)]
    targets += [f for name in EXTRA_STUDIES for f in stats_files(ikstudy.study_root(name))]
    targets += [f for name in EXTRA_STUDIES for f in batch_ik_outputs(name)]
    if EXTRA_STUDIES:
        targets += ["report/studies.html", "report/studies.tex"]
        if shutil.which("pdflatex"):  # else the studies job's HTML and LaTeX are the report
            targets.append("report/studies.pdf")
    return targets + REBUILD_TARGETS["studies"]
