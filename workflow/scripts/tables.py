"""Rule tables: ikbench.jobs.tables with the rule's params, inputs and outputs (log: its log)."""

import json

from ikbench.jobs import tables
from ikbench.jobs.entry import logged_to, optional_file

with logged_to(snakemake.log[0], "tables"):
    tables.run(
        json.loads(snakemake.params.config),
        snakemake.params.outdir,
        snakemake.input.runs,
        snakemake.input.lm,
        optional_file(snakemake.input.trajectory),
        snakemake.input.stats,
        snakemake.input.tuning,
    )
