"""Rule discrepancy_score: ikbench.jobs.discrepancy_score with the rule's params, inputs and
outputs (log: its log)."""

import json

from ikbench.jobs import discrepancy_score
from ikbench.jobs.entry import logged_to

with logged_to(snakemake.log[0], "discrepancy_score"):
    discrepancy_score.run(
        json.loads(snakemake.params.spec),
        snakemake.input.runs,
        snakemake.params.pairs,
        snakemake.output.scores,
        snakemake.output.cells,
    )
