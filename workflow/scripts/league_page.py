"""Rule league_page: ikbench.jobs.league_page with the rule's params, inputs and outputs (log:
its log)."""

import json

from ikbench.jobs import league_page
from ikbench.jobs.entry import logged_to

with logged_to(snakemake.log[0], "league_page"):
    league_page.run(
        json.loads(snakemake.params.spec),
        snakemake.input.runs,
        snakemake.params.outdir,
        snakemake.output.html,
    )
