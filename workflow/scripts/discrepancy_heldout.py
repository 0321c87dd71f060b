"""Rule discrepancy_heldout: ikbench.jobs.discrepancy_heldout with the rule's params, inputs and
outputs (log: its log)."""

import json

from ikbench.jobs import discrepancy_heldout
from ikbench.jobs.entry import logged_to

with logged_to(snakemake.log[0], "discrepancy_heldout"):
    discrepancy_heldout.run(
        json.loads(snakemake.params.spec),
        snakemake.input.curves,
        snakemake.input.runs,
        dict(snakemake.output.items()),
    )
