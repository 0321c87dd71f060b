# ikbench: `snakemake -c2` reproduces the paper's study (results/ and the report);
# `snakemake -c2 studies` runs the extra studies of config key `studies` (results/<study>/).
# Another config: `snakemake -c2 --configfile config/test.yaml` (the file replaces
# config/config.yaml entirely). Rules only wire files to the package: see workflow/rules/.

from snakemake.utils import validate

if not workflow.overwrite_configfiles:

    configfile: "config/config.yaml"


# Every key described, typed and defaulted; an unknown key stops here, naming it.
validate(config, "workflow/schemas/config.schema.yaml")


include: "workflow/rules/common.smk"
include: "workflow/rules/tune.smk"
include: "workflow/rules/montecarlo.smk"
include: "workflow/rules/gather.smk"
include: "workflow/rules/lm.smk"
include: "workflow/rules/trajectory.smk"
include: "workflow/rules/studies.smk"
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
