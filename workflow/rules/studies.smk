# Studies beyond the paper (config key `studies`): the rules above serve every study through
# the {root} wildcard, so a study needs no rule of its own; this file only holds the target.


rule studies:
    """Every extra study: its pose set, runs, curves, LM baseline, statistics and the studies
    report (common.smk: study_targets). Run with `snakemake -c2 studies`."""
    default_target: False
    input:
        study_targets,
