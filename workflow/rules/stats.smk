# Statistics of every study's run table: normality, Levene, Friedman, mean ranks,
# Wilcoxon-Holm, summaries -> {root}/stats/<name>.csv and .parquet (ikbench.analysis.stats).


rule stats:
    """compute_all(runs, alpha, zero_method) plus the summary with the configured success
    thresholds."""
    input:
        runs="{root}/runs.parquet",
        src=iksrc.job_sources("stats"),
    output:
        parquet=[f"{{root}}/stats/{name}.parquet" for name in STATS_TABLES],
        csv=[f"{{root}}/stats/{name}.csv" for name in STATS_TABLES],
    log:
        "{root}/logs/stats.log",
    benchmark:
        "{root}/benchmarks/stats.tsv"
    params:
        alpha=config["statistics"]["alpha"],
        zero_method=config["statistics"]["zero_method"],
        success_mm=config["statistics"]["success_position_mm"],
        success_deg=config["statistics"]["success_rotation_deg"],
    shell:
        "{PYTHON:q} -m ikbench.jobs.stats --runs {input.runs:q} --outdir {wildcards.root}/stats"
        " --alpha {params.alpha} --zero-method {params.zero_method}"
        " --success-mm {params.success_mm} --success-deg {params.success_deg} > {log:q} 2>&1"
