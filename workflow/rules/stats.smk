# Statistics of every study's run table: normality, Levene, Friedman, mean ranks,
# Wilcoxon-Holm, summaries -> {root}/stats/<name>.csv and .parquet (ikbench.statistics).


rule stats:
    """compute_all(runs, alpha, zero_method) plus the summary with the configured success
    thresholds."""
    input:
        runs="{root}/runs.parquet",
    output:
        parquet=[f"{{root}}/stats/{name}.parquet" for name in STATS_TABLES],
        csv=[f"{{root}}/stats/{name}.csv" for name in STATS_TABLES],
    log:
        "{root}/logs/stats.log",
    benchmark:
        "{root}/benchmarks/stats.tsv"
    params:
        code=code_params("stats"),
        spec=job_spec("stats"),
    script:
        "../scripts/job.py"
