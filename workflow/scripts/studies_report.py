"""Rule studies_report: ikbench.jobs.studies_report with the rule's params and outputs (log: its
log)."""

import json

from ikbench.jobs import studies_report
from ikbench.jobs.entry import logged_to

with logged_to(snakemake.log[0], "studies_report"):
    studies_report.run(
        json.loads(snakemake.params.config),
        snakemake.output.html,
        snakemake.output.tex,
        snakemake.params.roots,
    )
