"""Rule discrepancy_score: the run variants of config key discrepancy.hypotheses scored beside
the protocol on the same run indices, paired, with their per-cell table."""

from __future__ import annotations

import logging
from collections.abc import Mapping

from ikbench.analysis.discrepancy import variants
from ikbench.analysis.discrepancy.paired import MATCHED
from ikbench.analysis.discrepancy.verdict_tables import variant_tables
from ikbench.runs.atomic import write_csv
from ikbench.runs.parquet_read import read_parquet

__all__ = ["run"]

log = logging.getLogger("ikbench.jobs.discrepancy_score")


def run(spec: Mapping, inputs: Mapping, outputs: Mapping) -> None:
    """The paired table of the protocol and every hypothesis, and its per-cell table. spec:
    setup.hypotheses.stage_spec (``hypotheses``: their names in the order of
    inputs["hypotheses"], plus titles, where, sweeps, parts and combines keyed by name);
    inputs: runs (the paper study's), hypotheses (their run tables); outputs: scores, cells."""
    hypotheses = dict(zip(spec["hypotheses"], inputs["hypotheses"], strict=True))
    paper_runs = read_parquet(inputs["runs"])
    by_variant = {"protocol": variants.baseline_runs(paper_runs)}
    for name, path in hypotheses.items():
        by_variant[name] = variants.hypothesis_runs(read_parquet(path), paper_runs, name)
    rows, cells = variant_tables(by_variant, spec)
    titles = {"protocol": "The protocol as printed",
              MATCHED: "The protocol rescaled to the paper's means (one factor per cell, fitted)",
              **spec.get("titles", {})}  # fmt: skip
    rows.insert(1, "title", rows["variant"].map(titles).fillna(rows["variant"]))
    for column, key in (("where", "where"), ("sweep", "sweeps")):
        rows[column] = rows["variant"].map(lambda v, key=key: spec.get(key, {}).get(v, ""))
    rows["parts"] = rows["variant"].map(lambda v: "; ".join(spec.get("parts", {}).get(v, [])))
    rows["combines"] = rows["variant"].map(
        lambda v: " + ".join(spec.get("combines", {}).get(v, []))
    )
    write_csv(rows, outputs["scores"])
    write_csv(cells, outputs["cells"])
    log.info("paired table:\n%s", rows[["variant", "n", "score", "delta", "delta_high",
                                        "delta_matched_high", "explained",
                                        "supported"]])  # fmt: skip
