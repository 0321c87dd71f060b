# All shards of a study into one run table and one curve table.


rule gather:
    """{root}/runs.parquet (one row per solver x pose x run, checked complete) and
    {root}/curves.parquet."""
    input:
        runs=gather_runs,
        curves=gather_curves,
    output:
        runs="{root}/runs.parquet",
        curves="{root}/curves.parquet",
    log:
        "{root}/logs/gather.log",
    benchmark:
        "{root}/benchmarks/gather.tsv"
    params:
        code=code_params("gather"),
        spec=job_spec("gather"),
    script:
        "../scripts/job.py"
