# The paper's wrapper PSO (Table 3): one job per solver, on validation poses (not the test poses).


rule tune:
    """Tuned hyperparameters of one solver and the trace of every candidate evaluated."""
    input:
        compiled=COMPILED,
    output:
        yaml=f"{PAPER_ROOT}/tuning/{{solver}}.yaml",
        trace=f"{PAPER_ROOT}/tuning/{{solver}}.trace.csv",
    log:
        f"{PAPER_ROOT}/logs/tune/{{solver}}.log",
    benchmark:
        f"{PAPER_ROOT}/benchmarks/tune/{{solver}}.tsv"
    # The longest single jobs and nothing waits on them but the tables: start them first so
    # they run beside the Monte Carlo shards, not alone at the end.
    priority: 10
    params:
        code=code_params("tune", "solver"),
        spec=job_spec("tune"),
    script:
        "../scripts/job.py"
