"""Every rule's job: ikbench.jobs.<rule>.run(spec, inputs, outputs) with the rule's params.spec
and its named input and output files, logged to the rule's log (ikbench.pipeline.entry)."""

from ikbench.pipeline.entry import run_rule

run_rule(snakemake)
