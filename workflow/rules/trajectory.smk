# The sequential trajectory task (Table 18) for every configured solver, LM included.


rule trajectory:
    """All runs of the task for one solver, each waypoint warm-started from the previous one."""
    input:
        compiled=COMPILED,
        tuned=trajectory_tuned,
        src=trajectory_sources,
    output:
        f"{PAPER_ROOT}/trajectory/{{solver}}.parquet",
    log:
        f"{PAPER_ROOT}/logs/trajectory/{{solver}}.log",
    benchmark:
        f"{PAPER_ROOT}/benchmarks/trajectory/{{solver}}.tsv"
    params:
        spec=trajectory_params,
        tuned=tuned_option,
    shell:
        "{PYTHON:q} -m ikbench.jobs.trajectory --spec {params.spec:q} {params.tuned}"
        " --out {output:q} > {log:q} 2>&1"


rule trajectory_gather:
    """results/trajectory.parquet: one row per solver x run x waypoint."""
    input:
        parts=trajectory_parts,
        src=iksrc.job_sources("trajectory_gather"),
    output:
        f"{PAPER_ROOT}/trajectory.parquet",
    log:
        f"{PAPER_ROOT}/logs/trajectory_gather.log",
    shell:
        "{PYTHON:q} -m ikbench.jobs.trajectory_gather {input.parts:q} --out {output:q} > {log:q} 2>&1"
