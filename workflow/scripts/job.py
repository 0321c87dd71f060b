"""Every rule's job: the function the rule table names (ikbench.pipeline.rules.RULES), called
with the rule's params.spec and its named input and output files, logged to the rule's log
(ikbench.pipeline.entry.run_rule)."""

from ikbench.pipeline.entry import run_rule

run_rule(snakemake)
