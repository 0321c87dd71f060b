# The Levenberg-Marquardt baseline (Table 7, Section 6) on every pose of a study.


rule lm:
    """LM from the robot's home on each pose; time_s is the median of lm.timing_repeats solves."""
    input:
        poses="{root}/poses.yaml",
        compiled=COMPILED,
    output:
        lm="{root}/lm.parquet",
    log:
        "{root}/logs/lm.log",
    benchmark:
        "{root}/benchmarks/lm.tsv"
    params:
        code=code_params("lm"),
        spec=job_spec("lm"),
    script:
        "../scripts/job.py"
