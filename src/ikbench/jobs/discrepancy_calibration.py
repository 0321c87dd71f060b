"""Rule discrepancy_calibration: every decision of the discrepancy stage run on tables of known
truth (held-aside runs of the protocol), with its true- and false-positive rates."""

from __future__ import annotations

import logging
from collections.abc import Mapping

import pandas as pd

from ikbench.analysis.discrepancy import calibration, heldout, variants
from ikbench.analysis.discrepancy.budget import curve_cells, last_iterations
from ikbench.analysis.discrepancy.truths import known_truths
from ikbench.analysis.discrepancy.verdict_tables import (
    paper_targets,
    paper_times,
    seconds_per_evaluation,
    stage_families,
)
from ikbench.runs.atomic import write_csv
from ikbench.runs.parquet_read import read_parquet

__all__ = ["run"]

log = logging.getLogger("ikbench.jobs.discrepancy_calibration")
CURVE_COLUMNS = ["solver", "pose", "run", "best_f_pose", "best_fitness", "evaluations"]


def run(spec: Mapping, inputs: Mapping, outputs: Mapping) -> None:
    """spec: setup.heldaside.calibration_spec; inputs: curves, runs (the paper study's),
    heldaside (the held-aside runs' curves), hypotheses (their run tables, in the order of
    spec["hypotheses"]); outputs: rates, cells, trials, truths (CSV)."""
    alpha, n_paper = float(spec["alpha"]), int(spec["best_of"])
    replicates, seed = int(spec["replicates"]), int(spec["seed"])
    curves = read_parquet(inputs["curves"], columns=CURVE_COLUMNS[:4] + ["evaluations"])
    runs = read_parquet(inputs["runs"])
    ours = curve_cells(curves)
    poses = sorted({p for _, p in ours})
    ours = {k: v for k, v in ours.items() if k in paper_targets(poses)}
    prepared = heldout.prepare(ours, replicates, seed)  # the section's replicates
    families = stage_families(ours, runs)
    aside = read_parquet(inputs["heldaside"], columns=CURVE_COLUMNS)
    cells = {k: v for k, v in curve_cells(aside).items() if k in ours}
    fitness = {k: v[0] for k, v in curve_cells(aside, "best_fitness").items()}
    speed = seconds_per_evaluation(runs)
    times = paper_times(poses)
    rates = {k: times[k] / speed[k[0]] for k in cells} if speed else None
    truths = known_truths(cells, fitness, last_iterations(aside), spec, rates)
    log.info("%d known-truth tables: %s", len(truths),
             pd.Series([t.kind for t in truths]).value_counts().to_dict())  # fmt: skip
    trials = calibration.family_trials(truths, prepared, families, n_paper, alpha)
    by_variant = {"protocol": variants.baseline_runs(runs)}
    for name, path in zip(spec["hypotheses"], inputs["hypotheses"], strict=True):
        by_variant[name] = variants.hypothesis_runs(read_parquet(path), runs, name)
    supported = calibration.variant_trials(truths, by_variant, spec["parts"], replicates, seed,
                                           n_paper, alpha)  # fmt: skip
    trials = pd.concat([trials, supported], ignore_index=True)
    table = calibration.rates(trials, alpha)
    write_csv(table, outputs["rates"])
    write_csv(calibration.cell_rates(trials, alpha), outputs["cells"])
    write_csv(trials, outputs["trials"])
    held = min(v[0].shape[0] for v in cells.values())
    write_csv(pd.DataFrame([{"truth": t.name, "kind": t.kind, "variant": t.variant or "",
                             "runs": held} for t in truths]), outputs["truths"])  # fmt: skip
    log.info("calibration:\n%s", table[["decision", "family", "tp", "tp_trials", "fp",
                                        "fp_trials", "separates"]].to_string())  # fmt: skip
