"""Rule report: ikbench.jobs.report with the rule's params, inputs and outputs (log: its log)."""

import json

from ikbench.jobs import report
from ikbench.jobs.entry import logged_to, optional_file

with logged_to(snakemake.log[0], "report"):
    report.run(
        json.loads(snakemake.params.config),
        snakemake.output.html,
        snakemake.output.tex,
        snakemake.params.tables,
        snakemake.params.figures,
        snakemake.input.runs,
        snakemake.input.lm,
        optional_file(snakemake.input.trajectory),
        snakemake.input.stats,
        snakemake.input.benchmarks,
        snakemake.params.benchmarks,
        snakemake.params.discrepancy,
    )
