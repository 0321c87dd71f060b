# Snakemake 9 profile: run every job as a SLURM batch job
# (snakemake-executor-plugin-slurm >= 2.8).
#   snakemake --profile profiles/slurm
# On a real cluster, change slurm_partition (and add slurm_account if your site
# requires one); see docs/slurm.md. profiles/default is also read (as the
# workflow profile) when snakemake runs from the repository root, and wins on
# any key both files set: keep the two disjoint except for harmless flags.
executor: slurm
# Jobs queued or running in SLURM at once. The CI node has 2 CPUs, so at most
# two run at a time; the rest wait in the queue. Raise this on a real cluster.
jobs: 4
printshellcmds: true
# A job that fails (cancelled, preempted, its node lost) is submitted again up to
# this many times before Snakemake gives up on it; every job's numbers depend on
# its seeds only, so a retried job gives the same table (docs/slurm.md).
retries: 2
# Seconds to wait for outputs to appear on a shared file system.
latency-wait: 30
# Without slurmdbd, sacct fails and the plugin hangs: ask squeue instead.
# squeue only sees finished jobs for MinJobAge seconds; the plugin falls back
# to sacct unless MinJobAge >= 3 x slurm-init-seconds-before-status-checks.
slurm-status-command: squeue
slurm-init-seconds-before-status-checks: 5
default-resources:
  slurm_partition: debug
  # runtime is in minutes, mem_mb in MB (per job).
  runtime: 10
  mem_mb: 500
# Every ikbench job is single-threaded Python. montecarlo and tune run
# ~1-60 s each; the others are short post-processing steps.
set-resources:
  tune:
    mem_mb: 1000
    runtime: 15
  montecarlo:
    mem_mb: 1000
    runtime: 15
  gather:
    mem_mb: 2000
    runtime: 10
  lm:
    mem_mb: 1000
    runtime: 10
  trajectory:
    mem_mb: 1000
    runtime: 10
  stats:
    mem_mb: 2000
    runtime: 10
  tables:
    mem_mb: 1000
    runtime: 5
  figures:
    mem_mb: 2000
    runtime: 10
  report:
    mem_mb: 1000
    runtime: 10
