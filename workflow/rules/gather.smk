# All shards of a study into one run table and one curve table.


rule gather:
    """{root}/runs.parquet (one row per solver x pose x run, checked complete) and
    {root}/curves.parquet."""
    input:
        runs=gather_runs,
        curves=gather_curves,
        src=iksrc.job_sources("gather"),
    output:
        runs="{root}/runs.parquet",
        curves="{root}/curves.parquet",
    log:
        "{root}/logs/gather.log",
    benchmark:
        "{root}/benchmarks/gather.tsv"
    params:
        spec=gather_params,
    shell:
        "{PYTHON:q} -m ikbench.jobs.gather --spec {params.spec:q} --runs {input.runs:q}"
        " --curves {input.curves:q} --out {output.runs:q} --curves-out {output.curves:q}"
        " > {log:q} 2>&1"
