"""Rule discrepancy_figure: ikbench.jobs.discrepancy_figure with the rule's inputs and outputs
(log: its log)."""

from ikbench.jobs import discrepancy_figure
from ikbench.jobs.entry import logged_to

with logged_to(snakemake.log[0], "discrepancy_figure"):
    discrepancy_figure.run(
        snakemake.input.bands,
        snakemake.input.cells,
        snakemake.params.outdir,
    )
