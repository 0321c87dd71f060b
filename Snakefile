# ikbench: `snakemake -c2` reproduces the paper's study (results/ and the report);
# `snakemake -c2 studies` runs the extra studies of config key `studies` (results/<study>/).
# Another config: `snakemake -c2 --configfile config/test.yaml`. The file replaces
# config/config.yaml entirely, it is not merged into it (config/config.yaml is read only when no
# --configfile is given); a `--config KEY=VALUE` changes only its keys, of config/config.yaml or
# of the --configfile. The config is validated against the package's schema
# (ikbench/data/config.schema.yaml, linked from workflow/schemas/). Rules only wire files to the
# package: see workflow/rules/.

import sys
from pathlib import Path

from snakemake.exceptions import WorkflowError

try:
    from ikbench.pipeline import checks as configcheck
except ImportError as exc:  # jobs run `python -m ikbench...`: the package must be installed
    raise WorkflowError(
        f"ikbench cannot be imported by {sys.executable} ({exc}); run `make setup` and use "
        ".venv/bin/snakemake (README)"
    ) from None

DEFAULT_CONFIG = "config/config.yaml"
# The --configfile files, from Snakemake's ConfigSettings. They replace the default file rather
# than being merged into it. (Snakemake's --replace-workflow-config would do the same for the
# main process, but the job processes it spawns, e.g. on SLURM, are not passed that flag and
# would rebuild a merged config; they are passed the --configfile files.)
GIVEN_CONFIGS = list(workflow.config_settings.configfiles)

# Before Snakemake reads them: YAML syntax errors (file:line) of the default config file and
# duplicate keys of every config file. (A --configfile is parsed by Snakemake itself before
# this file runs, so its syntax errors get Snakemake's own message.)
try:
    configcheck.check_files(GIVEN_CONFIGS or [DEFAULT_CONFIG])
except configcheck.ConfigError as exc:
    raise WorkflowError(str(exc)) from None

if not GIVEN_CONFIGS:

    configfile: DEFAULT_CONFIG


# The registry robots that loaded before, one marker each (ikbench.pipeline.checks.check_robots):
# a URDF robot is loaded again only when its entry, its files or the loader's code change.
ROBOTS_CHECKED = Path(".snakemake", "ikbench-robots-checked")

# The schema (every key described, typed and defaulted; defaults filled here), then every
# check the config alone allows: one short message naming the key, before any job runs. A
# process Snakemake starts to run one job (a SLURM job) fills the defaults only: its main
# process checked the same config.
try:
    configcheck.check_workflow_config(
        config, cross_checks=workflow.is_main_process, checked=ROBOTS_CHECKED
    )
except configcheck.ConfigError as exc:
    raise WorkflowError(str(exc)) from None


include: "workflow/rules/common.smk"
include: "workflow/rules/report_common.smk"
include: "workflow/rules/targets.smk"
include: "workflow/rules/tune.smk"
include: "workflow/rules/montecarlo.smk"
include: "workflow/rules/gather.smk"
include: "workflow/rules/lm.smk"
include: "workflow/rules/trajectory.smk"
include: "workflow/rules/studies.smk"
include: "workflow/rules/league.smk"
include: "workflow/rules/stats.smk"
include: "workflow/rules/tables.smk"
include: "workflow/rules/figures.smk"
include: "workflow/rules/discrepancy.smk"
include: "workflow/rules/report.smk"


rule all:
    """The paper reproduction: runs, curves, LM, trajectory, tuning (and the report)."""
    default_target: True
    input:
        paper_targets,
