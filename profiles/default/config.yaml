# Workflow profile: Snakemake reads profiles/default/ automatically when run
# from the repository root, for local runs (snakemake -c2) and on top of
# --profile profiles/slurm alike; a key set here overrides the same key of
# --profile. So only settings that suit both belong here: no cores, jobs,
# executor or resources (give -c on the command line, e.g. make reproduce).
printshellcmds: true
rerun-incomplete: true
keep-going: false
# Greedy scheduling: the ILP scheduler needs an extra solver package and gains
# nothing for this DAG.
scheduler: greedy
