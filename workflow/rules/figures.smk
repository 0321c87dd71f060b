# Every report figure of the paper study as PNG (HTML report) and PDF (LaTeX report):
# paper figures 3-8, convergence, runtime-to-target ECDFs, CD diagram -> results/figures/.
# Rule figures draws those that read no statistics table, rule figures_stats those that do
# (report.figures.figure_catalog, FigureSpec.stats), so a statistics setting redraws these only.


rule figures:
    """Figures of the paper study drawn from its runs, curves, LM baseline and trajectory
    (Agg backend, in a process of its own)."""
    input:
        runs=f"{PAPER_ROOT}/runs.parquet",
        curves=f"{PAPER_ROOT}/curves.parquet",
        lm=f"{PAPER_ROOT}/lm.parquet",
        trajectory=paper_trajectory,
    output:
        **figure_outputs(FIGURE_STEMS_RUNS),
    log:
        f"{PAPER_ROOT}/logs/figures.log",
    benchmark:
        f"{PAPER_ROOT}/benchmarks/figures.tsv"
    params:
        code=code_params("figures"),
        spec=job_spec("figures"),
    script:
        "../scripts/job.py"


rule figures_stats:
    """Figures of the paper study drawn from its statistics tables (the CD diagrams)."""
    input:
        runs=f"{PAPER_ROOT}/runs.parquet",
        stats=stats_files(PAPER_ROOT),
    output:
        **figure_outputs(FIGURE_STEMS_STATS),
    log:
        f"{PAPER_ROOT}/logs/figures_stats.log",
    benchmark:
        f"{PAPER_ROOT}/benchmarks/figures_stats.tsv"
    params:
        code=code_params("figures_stats"),
        spec=job_spec("figures_stats"),
    script:
        "../scripts/job.py"
