# The discrepancy stage (report section "Why the numbers differ"): the effective budget read off
# the paper study's curves, the hypotheses of config key discrepancy.hypotheses (each a study
# discrepancy/<h> run by the Monte Carlo and gather rules under results/discrepancy/<h>/), their
# score table, the paper's statistics under the best one, and the budget figure.


rule discrepancy_budget:
    """Per solver x pose, the truncation of our curves that best matches the paper's summary;
    one common and one per-solver evaluation budget, beside the paper's times per run.
    """
    input:
        curves=f"{PAPER_ROOT}/curves.parquet",
        src=code_inputs("discrepancy_budget"),
    output:
        cells=DISCREPANCY_OUT["cells"],
        shared=DISCREPANCY_OUT["shared"],
    log:
        f"{PAPER_ROOT}/logs/discrepancy/budget.log",
    benchmark:
        f"{PAPER_ROOT}/benchmarks/discrepancy/budget.tsv"
    params:
        spec=job_spec("discrepancy_budget"),
    script:
        "../scripts/job.py"


rule discrepancy_score:
    """The hypothesis x score table, its per-cell table, and Tables 5, 6, 8/10/12 and 15 under
    the best-scoring hypothesis."""
    input:
        runs=f"{PAPER_ROOT}/runs.parquet",
        curves=f"{PAPER_ROOT}/curves.parquet",
        shared=DISCREPANCY_OUT["shared"],
        hypotheses=hypothesis_runs,
        src=code_inputs("discrepancy_score"),
    output:
        scores=DISCREPANCY_OUT["scores"],
        cells=DISCREPANCY_OUT["score_cells"],
        conclusions=DISCREPANCY_OUT["conclusions"],
    log:
        f"{PAPER_ROOT}/logs/discrepancy/score.log",
    benchmark:
        f"{PAPER_ROOT}/benchmarks/discrepancy/score.tsv"
    params:
        spec=job_spec("discrepancy_score"),
    script:
        "../scripts/job.py"


rule discrepancy_figure:
    """Mean best-so-far f_pose against evaluations with the paper's mean and best and the
    matched budget."""
    input:
        curves=f"{PAPER_ROOT}/curves.parquet",
        cells=DISCREPANCY_OUT["cells"],
        src=code_inputs("discrepancy_figure"),
    output:
        png=DISCREPANCY_OUT["png"],
        pdf=DISCREPANCY_OUT["pdf"],
    log:
        f"{PAPER_ROOT}/logs/discrepancy/figure.log",
    benchmark:
        f"{PAPER_ROOT}/benchmarks/discrepancy/figure.tsv"
    script:
        "../scripts/job.py"
