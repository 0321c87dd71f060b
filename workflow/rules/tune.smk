# The paper's wrapper PSO (Table 3): one job per solver, on validation poses (not the test poses).


rule tune:
    """Tuned hyperparameters of one solver and the trace of every candidate evaluated."""
    input:
        compiled=COMPILED,
        src=tune_sources,
    output:
        yaml=f"{PAPER_ROOT}/tuning/{{solver}}.yaml",
        trace=f"{PAPER_ROOT}/tuning/{{solver}}.trace.csv",
    log:
        f"{PAPER_ROOT}/logs/tune/{{solver}}.log",
    benchmark:
        f"{PAPER_ROOT}/benchmarks/tune/{{solver}}.tsv"
    params:
        spec=tune_params,
    shell:
        "{PYTHON:q} -m ikbench.jobs.tune --spec {params.spec:q} --out {output.yaml:q}"
        " --trace {output.trace:q} > {log:q} 2>&1"
