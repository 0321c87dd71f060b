# Every report figure of the paper study as PNG (HTML report) and PDF (LaTeX report):
# paper figures 3-8, convergence, runtime-to-target ECDFs, CD diagram -> results/figures/.


rule figures:
    """Figures of the paper study (Agg backend, in a process of its own)."""
    input:
        runs=f"{PAPER_ROOT}/runs.parquet",
        curves=f"{PAPER_ROOT}/curves.parquet",
        lm=f"{PAPER_ROOT}/lm.parquet",
        trajectory=paper_trajectory,
        stats=stats_files(PAPER_ROOT),
    output:
        png=[
            report(
                f"{PAPER_ROOT}/figures/{s}.png",
                caption=f"../report/{s}.rst",
                category="Figures",
                labels={"figure": s},
            )
            for s in FIGURE_STEMS
        ],
        # fmt: skip
        pdf=[f"{PAPER_ROOT}/figures/{s}.pdf" for s in FIGURE_STEMS],
    log:
        f"{PAPER_ROOT}/logs/figures.log",
    benchmark:
        f"{PAPER_ROOT}/benchmarks/figures.tsv"
    params:
        code=code_params("figures"),
        spec=job_spec("figures"),
    script:
        "../scripts/job.py"
