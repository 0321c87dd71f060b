"""Rule discrepancy_budget: ikbench.jobs.discrepancy_budget with the rule's params, inputs and
outputs (log: its log)."""

import json

from ikbench.jobs import discrepancy_budget
from ikbench.jobs.entry import logged_to

with logged_to(snakemake.log[0], "discrepancy_budget"):
    discrepancy_budget.run(
        json.loads(snakemake.params.spec),
        snakemake.input.curves,
        snakemake.output.cells,
        snakemake.output.shared,
    )
