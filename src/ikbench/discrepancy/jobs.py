"""The discrepancy stage's workflow jobs (workflow/rules/discrepancy.smk), one per rule:

    python -m ikbench.discrepancy.jobs budget --spec S --curves C --cells-out X --shared-out Y
    python -m ikbench.discrepancy.jobs score  --spec S --runs R --curves C --shared Y
        [--hypothesis NAME=RUNS ...] --scores-out Z --cells-out W --conclusions-out V
    python -m ikbench.discrepancy.jobs figure --spec S --curves C --cells X --outdir D

The spec is the JSON the rule records as a param: best_of, best_floor, explained_factor,
alpha, zero_method, titles and where (hypothesis name -> text).
"""

from __future__ import annotations

import argparse
import json
import logging
import sys
from collections.abc import Mapping, Sequence

import pandas as pd

from ikbench.atomic import atomic_output, write_csv_atomic
from ikbench.joblog import setup_logging

__all__ = ["budget_job", "score_job", "figure_job", "main", "BUDGET_VARIANTS"]

log = logging.getLogger("ikbench.discrepancy.jobs")

# Score-table rows of the effective budgets (no runs of their own: the paper study's curves).
BUDGET_VARIANTS = {
    "budget_common": "Effective budget, one for all solvers (curves cut at the best common budget)",
    "budget_per_solver": "Effective budget per solver (curves cut at each solver's best budget)",
}


def _paper(curves: pd.DataFrame) -> pd.DataFrame:
    from ikbench.discrepancy.scoring import paper_cells

    return paper_cells(sorted(curves["pose"].unique()))


def budget_job(spec: Mapping, curves_path: str, cells_out: str, shared_out: str) -> None:
    """Per-cell matched budgets and the common / per-solver budgets with the paper's times."""
    from ikbench.discrepancy import budget

    curves = pd.read_parquet(curves_path)
    cells = budget.curve_cells(curves)
    paper = _paper(curves)
    table = budget.budget_table(cells, paper, spec["best_of"], spec["best_floor"])
    shared = budget.shared_budgets(cells, paper, spec["best_of"], spec["best_floor"])
    write_csv_atomic(table, cells_out)
    write_csv_atomic(shared, shared_out)
    log.info("matched budgets of %d cells; common %s", len(table), shared.iloc[0].to_dict())


def _variants(runs_path, curves_path, shared_path, hypotheses: Mapping[str, str]) -> dict:
    from ikbench.discrepancy import variants

    paper_runs = pd.read_parquet(runs_path)
    curves = pd.read_parquet(curves_path, columns=["solver", "pose", "run", "best_f_pose",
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
        out[name] = variants.hypothesis_runs(pd.read_parquet(path), paper_runs, name)
    return out


def score_job(spec: Mapping, runs_path: str, curves_path: str, shared_path: str,
              hypotheses: Mapping[str, str], scores_out: str, cells_out: str,
              conclusions_out: str) -> None:  # fmt: skip
    """The score table of every variant, its per-cell table, and the paper's statistics under
    the best-scoring variant (conclusions)."""
    from ikbench.discrepancy.conclusions import conclusions
    from ikbench.discrepancy.scoring import score_table

    variants = _variants(runs_path, curves_path, shared_path, hypotheses)
    titles = {"protocol": "The protocol as printed (our full run)", **BUDGET_VARIANTS,
              **spec.get("titles", {})}  # fmt: skip
    scores, cells = score_table(variants, titles, spec["best_of"], spec["best_floor"],
                                spec["explained_factor"], spec["alpha"])  # fmt: skip
    scores["where"] = scores["hypothesis"].map(spec.get("where", {})).fillna("")
    best = str(scores.loc[scores["hypothesis"] != "protocol", "hypothesis"].iloc[0])
    result = conclusions(variants[best], best, spec["best_of"], spec["alpha"],
                         spec["zero_method"])  # fmt: skip
    result["settings"] = {
        k: spec.get(k)
        for k in ("best_of", "best_floor", "explained_factor", "max_iterations", "stagnation")
    }
    write_csv_atomic(scores, scores_out)
    write_csv_atomic(cells, cells_out)
    with atomic_output(conclusions_out) as tmp:
        with open(tmp, "w", encoding="utf-8") as fh:
            json.dump(result, fh, indent=1, sort_keys=True)
    log.info("scores:\n%s", scores[["hypothesis", "score", "cells_explained", "rejected"]])


def figure_job(spec: Mapping, curves_path: str, cells_path: str, outdir: str) -> None:
    """outdir/budget.png and .pdf: mean best-so-far f_pose against evaluations per solver and
    pose (discrepancy.figure)."""
    from ikbench.discrepancy.figure import budget_figure
    from ikbench.figures.style import save_figure

    curves = pd.read_parquet(curves_path)
    fig = budget_figure(curves, pd.read_csv(cells_path), _paper(curves))
    for path in save_figure(fig, outdir, "budget"):
        log.info("wrote %s", path)


def _parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="python -m ikbench.discrepancy.jobs")
    sub = parser.add_subparsers(dest="command", required=True)
    for name in ("budget", "score", "figure"):
        p = sub.add_parser(name)
        p.add_argument("--spec", required=True, help="the stage's settings as JSON text")
        p.add_argument("--curves", required=True)
    budget = sub.choices["budget"]
    budget.add_argument("--cells-out", required=True)
    budget.add_argument("--shared-out", required=True)
    score = sub.choices["score"]
    score.add_argument("--runs", required=True)
    score.add_argument("--shared", required=True)
    score.add_argument("--hypothesis", nargs="*", default=[], help="name=runs.parquet pairs")
    score.add_argument("--scores-out", required=True)
    score.add_argument("--cells-out", required=True)
    score.add_argument("--conclusions-out", required=True)
    figure = sub.choices["figure"]
    figure.add_argument("--cells", required=True)
    figure.add_argument("--outdir", required=True)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    setup_logging()
    args = _parser().parse_args(argv)
    spec = json.loads(args.spec)
    if args.command == "budget":
        budget_job(spec, args.curves, args.cells_out, args.shared_out)
    elif args.command == "score":
        pairs = dict(pair.split("=", 1) for pair in args.hypothesis)
        score_job(spec, args.runs, args.curves, args.shared, pairs, args.scores_out,
                  args.cells_out, args.conclusions_out)  # fmt: skip
    else:
        figure_job(spec, args.curves, args.cells, args.outdir)
    return 0


if __name__ == "__main__":
    sys.exit(main())
