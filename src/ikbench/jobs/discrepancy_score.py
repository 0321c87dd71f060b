"""Rule discrepancy_score (script: workflow/scripts/discrepancy_score.py): the hypothesis x score
table, its per-cell table, and the paper's statistics under the best-scoring hypothesis."""

from __future__ import annotations

import json
import logging
from collections.abc import Mapping

import pandas as pd

from ikbench.analysis.discrepancy import variants
from ikbench.analysis.discrepancy.conclusions import conclusions
from ikbench.analysis.discrepancy.score_table import score_table
from ikbench.runs.atomic import atomic_output, write_csv
from ikbench.runs.parquet_read import read_parquet

__all__ = ["run", "BUDGET_VARIANTS"]

log = logging.getLogger("ikbench.jobs.discrepancy_score")

# Score-table rows of the effective budgets (no runs of their own: the paper study's curves).
BUDGET_VARIANTS = {
    "budget_common": "Effective budget, one for all solvers (curves cut at the best common budget)",
    "budget_per_solver": "Effective budget per solver (curves cut at each solver's best budget)",
}


def _variants(runs_path, curves_path, shared_path, hypotheses: Mapping[str, str]) -> dict:
    paper_runs = read_parquet(runs_path)
    curves = read_parquet(curves_path, columns=["solver", "pose", "run", "best_f_pose",
                                                "evaluations"])  # fmt: skip
    shared = pd.read_csv(shared_path).set_index("scope")
    solvers = sorted(paper_runs["solver"].unique())
    common = int(shared.loc["common", "evaluations"])
    out = {
        "protocol": variants.baseline_runs(paper_runs),
        "budget_common": variants.truncated_runs(
            curves, dict.fromkeys(solvers, common), "budget_common"
        ),  # fmt: skip
        "budget_per_solver": variants.truncated_runs(
            curves, {s: int(shared.loc[s, "evaluations"]) for s in solvers}, "budget_per_solver"
        ),
    }
    for name, path in hypotheses.items():
        out[name] = variants.hypothesis_runs(read_parquet(path), paper_runs, name)
    return out


def run(spec: Mapping, runs_path: str, curves_path: str, shared_path: str,
              hypotheses: Mapping[str, str], scores_out: str, cells_out: str,
              conclusions_out: str) -> None:  # fmt: skip
    """The score table of every variant, its per-cell table, and the paper's statistics under
    the best-scoring variant (conclusions)."""
    by_variant = _variants(runs_path, curves_path, shared_path, hypotheses)
    titles = {"protocol": "The protocol as printed (our full run)", **BUDGET_VARIANTS,
              **spec.get("titles", {})}  # fmt: skip
    scores, cells = score_table(by_variant, titles, spec["best_of"], spec["best_floor"],
                                spec["explained_factor"], spec["alpha"])  # fmt: skip
    scores["where"] = scores["hypothesis"].map(spec.get("where", {})).fillna("")
    best = str(scores.loc[scores["hypothesis"] != "protocol", "hypothesis"].iloc[0])
    result = conclusions(by_variant[best], best, spec["best_of"], spec["alpha"],
                         spec["zero_method"])  # fmt: skip
    result["settings"] = {
        k: spec.get(k)
        for k in ("best_of", "best_floor", "explained_factor", "max_iterations", "stagnation")
    }
    write_csv(scores, scores_out)
    write_csv(cells, cells_out)
    with atomic_output(conclusions_out) as tmp:
        with open(tmp, "w", encoding="utf-8") as fh:
            json.dump(result, fh, indent=1, sort_keys=True)
    log.info("scores:\n%s", scores[["hypothesis", "score", "cells_explained", "rejected"]])
