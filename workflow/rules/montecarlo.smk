# The Monte Carlo: one job per solver x pose block x shard (runs [k*S, (k+1)*S)), any study.


rule compile:
    """Compile the kernels the jobs need (kinematics, LM, every metaheuristic; not the league's
    peers) into the on-disk cache once, before the first jobs start in parallel: its units in
    as many processes at once as it has threads, each once the units whose kernels it calls
    are done (ikbench.solvers.compile_groups), holding the warm-up lock. It has no
    code digest on purpose: each consumer has its own (so a code change reruns exactly the
    jobs that import the changed module), and a job whose kernels are stale or not compiled
    here compiles them under a file lock (ikbench.solvers.warmup.warm_up_lock), one process at a
    time. (A compile rule rerun by every code change would rerun every consumer; ancient()
    avoids that but makes Snakemake 9.27 skip consumers whose outputs are missing whenever
    compile itself must run.)"""
    output:
        flag=COMPILED,
    log:
        f"{PAPER_ROOT}/logs/compile.log",
    threads: 2
    script:
        "../scripts/job.py"


rule poses:
    """The study's pose set: configured poses with their analytic-IK certificate, or a
    generated workspace set (names known from the config)."""
    output:
        poses="{root}/poses.yaml",
    log:
        "{root}/logs/poses.log",
    params:
        code=code_params("poses"),
        spec=job_spec("poses"),
    script:
        "../scripts/job.py"


rule montecarlo:
    """Runs of one shard: one row per (pose, run), seeds from (master seed, pose, run)."""
    input:
        poses="{root}/poses.yaml",
        compiled=COMPILED,
        tuned=montecarlo_tuned,
    output:
        runs="{root}/shards/{solver}/{block}/{shard}.parquet",
        curves="{root}/shards/{solver}/{block}/{shard}.curves.parquet",
    log:
        "{root}/logs/montecarlo/{solver}/{block}/{shard}.log",
    benchmark:
        "{root}/benchmarks/montecarlo/{solver}/{block}/{shard}.tsv"
    params:
        code=code_params("montecarlo", "solver"),
        spec=job_spec("montecarlo"),
    script:
        "../scripts/job.py"
