# Studies beyond the paper (config key `studies`): the rules above serve every study through
# the {root} wildcard, so a study needs no rule of its own. This file holds the target and
# the one stage only some studies have: batch IK on the study's poses (key `batch_ik`).
#   {root}/batch_ik.parquet    every pose solved once by ikbench.solve_batch (rule batch_ik)


rule batch_ik:
    """Every pose of a study with a batch_ik section solved in one batch-IK call."""
    input:
        poses="{root}/poses.yaml",
        compiled=COMPILED,
    output:
        batch="{root}/batch_ik.parquet",
    log:
        "{root}/logs/batch_ik.log",
    benchmark:
        "{root}/benchmarks/batch_ik.tsv"
    threads: 2
    params:
        code=code_params("batch_ik"),
        spec=job_spec("batch_ik"),
    script:
        "../scripts/job.py"


rule studies:
    """Every extra study: its pose set, runs, curves, LM baseline, statistics, batch IK where
    configured, and the studies report (targets.smk: study_targets). Run with
    `snakemake -c2 studies`."""
    default_target: False
    input:
        study_targets,
