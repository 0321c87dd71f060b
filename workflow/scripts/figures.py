"""Rule figures: ikbench.jobs.figures with the rule's params, inputs and outputs (log: its log)."""

import json

from ikbench.jobs import figures
from ikbench.jobs.entry import logged_to, optional_file

with logged_to(snakemake.log[0], "figures"):
    figures.run(
        json.loads(snakemake.params.config),
        snakemake.params.outdir,
        snakemake.input.runs,
        snakemake.input.curves,
        snakemake.input.lm,
        optional_file(snakemake.input.trajectory),
        snakemake.input.stats,
        json.loads(snakemake.params.targets),
    )
