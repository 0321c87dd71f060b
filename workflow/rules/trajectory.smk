# The sequential trajectory task (Table 18) for every configured solver, LM included.


rule trajectory:
    """All runs of the task for one solver, each waypoint warm-started from the previous one."""
    input:
        compiled=COMPILED,
        tuned=trajectory_tuned,
    output:
        trajectory=f"{PAPER_ROOT}/trajectory/{{solver}}.parquet",
    log:
        f"{PAPER_ROOT}/logs/trajectory/{{solver}}.log",
    benchmark:
        f"{PAPER_ROOT}/benchmarks/trajectory/{{solver}}.tsv"
    params:
        code=code_params("trajectory", "solver"),
        spec=job_spec("trajectory"),
    script:
        "../scripts/job.py"


rule trajectory_gather:
    """results/trajectory.parquet: one row per solver x run x waypoint."""
    input:
        parts=trajectory_parts,
    output:
        trajectory=f"{PAPER_ROOT}/trajectory.parquet",
    log:
        f"{PAPER_ROOT}/logs/trajectory_gather.log",
    params:
        code=code_params("trajectory_gather"),
    script:
        "../scripts/job.py"
