# The Monte Carlo: one job per solver x pose block x shard (runs [k*S, (k+1)*S)), any study.


rule compile:
    """Compile (or load from numba's cache) every kernel once, before jobs start in parallel.
    Consumers take it as ancient(): recompiling after a code change reruns only the jobs whose
    own sources changed."""
    input:
        src=ikc.rule_sources("compile"),
    output:
        COMPILED,
    log:
        f"{PAPER_ROOT}/logs/compile.log",
    shell:
        "{PYTHON:q} -m ikbench.runner compile --out {output:q} > {log:q} 2>&1"


rule poses:
    """The study's pose set: configured poses with their analytic-IK certificate, or a
    generated workspace set (names known from the config)."""
    input:
        src=ikc.rule_sources("poses"),
    output:
        "{root}/poses.yaml",
    params:
        spec=poses_params,
    log:
        "{root}/logs/poses.log",
    shell:
        "{PYTHON:q} -m ikbench.posesets --spec {params.spec:q} --out {output:q} > {log:q} 2>&1"


rule montecarlo:
    """Runs of one shard: one row per (pose, run), seeds from (master seed, pose, run)."""
    input:
        poses="{root}/poses.yaml",
        compiled=ancient(COMPILED),
        tuned=montecarlo_tuned,
        src=montecarlo_sources,
    output:
        runs="{root}/shards/{solver}/{block}/{shard}.parquet",
        curves="{root}/shards/{solver}/{block}/{shard}.curves.parquet",
    params:
        spec=montecarlo_params,
        tuned=tuned_option,
    log:
        "{root}/logs/montecarlo/{solver}/{block}/{shard}.log",
    benchmark:
        "{root}/benchmarks/montecarlo/{solver}/{block}/{shard}.tsv"
    shell:
        "{PYTHON:q} -m ikbench.runner montecarlo --spec {params.spec:q} --poses {input.poses:q}"
        " {params.tuned} --out {output.runs:q} --curves {output.curves:q} > {log:q} 2>&1"
