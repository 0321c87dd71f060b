# Every paper table (2-20, 15b, 15c) of the paper study as CSV, booktabs LaTeX and an HTML
# fragment with the paper's values beside ours (ikbench.report.tables) -> results/tables/.


rule tables:
    """Tables 2-20 of the paper study."""
    input:
        runs=f"{PAPER_ROOT}/runs.parquet",
        lm=f"{PAPER_ROOT}/lm.parquet",
        trajectory=paper_trajectory,
        tuning=paper_tuning,
        stats=stats_files(PAPER_ROOT),
    output:
        csv=[f"{PAPER_ROOT}/tables/{s}.csv" for s in TABLE_STEMS],
        tex=[f"{PAPER_ROOT}/tables/{s}.tex" for s in TABLE_STEMS],
        html=[
            report(
                f"{PAPER_ROOT}/tables/{s}.html",
                caption="../report/table.rst",
                category="Tables",
                labels={"table": s},
            )
            for s in TABLE_STEMS
        ],
        # fmt: skip
    log:
        f"{PAPER_ROOT}/logs/tables.log",
    benchmark:
        f"{PAPER_ROOT}/benchmarks/tables.tsv"
    params:
        code=code_params("tables"),
        spec=job_spec("tables"),
    script:
        "../scripts/job.py"
