"""The paper's conclusions under one variant: its Tables 5, 6, 8/10/12 and 15 recomputed with
ikbench.analysis.stats on that variant's runs, and whether the paper's claims then hold.

The claims (Sections 5-6 and the abstract): GA has the lowest Friedman mean rank of the
objective on every pose, ALO the highest, and all 10 Wilcoxon-Holm pairs are significant.
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from ikbench.analysis import stats
from ikbench.analysis.discrepancy.score_table import paper_cells, paper_ranks
from ikbench.analysis.paper import load_paper, paper_number

__all__ = ["conclusions"]


def _ranked(ranks: pd.DataFrame, pose: str) -> list[str]:
    rows = ranks[ranks["pose"] == pose].sort_values("mean_rank", kind="stable")
    return [str(s) for s in rows["solver"]]


def _per_pose(runs, pose, metric, column, alpha, zero_method) -> dict:
    ranks = stats.mean_ranks(runs, column)
    if ranks["mean_rank"].isna().all():
        return {}
    friedman = stats.friedman(runs, column, alpha).set_index("pose")
    pairs = stats.wilcoxon_holm(runs, column, alpha, zero_method)
    counts = stats.significant_pair_counts(pairs).set_index("pose")
    paper = load_paper()["friedman"][pose][metric]
    order = _ranked(ranks, pose)
    paper_order = sorted(paper["ranks"], key=paper["ranks"].get)
    return {
        "order": order,
        "paper_order": paper_order,
        "chi2": float(friedman.loc[pose, "chi2"]),
        "paper_chi2": float(paper["chi2"]),
        "wilcoxon_significant": int(counts.loc[pose, "n_significant"]),
        "wilcoxon_pairs": int(counts.loc[pose, "n_pairs"]),
        "mean_ranks": {
            s: float(r)
            for s, r in zip(
                ranks.loc[ranks["pose"] == pose, "solver"],
                ranks.loc[ranks["pose"] == pose, "mean_rank"],
                strict=True,
            )
        },  # fmt: skip
        "paper_mean_ranks": {s: float(r) for s, r in paper_ranks(pose, metric).items()},
    }


def conclusions(runs: pd.DataFrame, name: str, best_of: int, alpha: float = 0.05,
                zero_method: str = "wilcox") -> dict:  # fmt: skip
    """Per pose: Table 5 verdicts, Table 6 Levene, Table 8/10/12 summary, Table 15 orders and
    Wilcoxon counts (objective, and time when the runs have times) of ``runs``, beside the
    paper's; plus ``claims``: whether GA is best, ALO worst and 10/10 pairs significant on
    every pose for the objective. Plain JSON-able values."""
    from ikbench.analysis.discrepancy.score_table import summarise

    paper = load_paper()
    normality = stats.normality(runs, "f_pose", alpha)
    levene = stats.levene(runs, "f_pose", alpha).set_index("pose")
    summary = summarise(runs, best_of)
    reference = paper_cells(sorted(runs["pose"].unique()))
    poses = {}
    for pose in sorted(runs["pose"].unique()):
        cells = summary[summary["pose"] == pose].merge(
            reference[reference["pose"] == pose], on=["solver", "pose"],
            suffixes=("", "_paper"))  # fmt: skip
        poses[pose] = {
            "normality": {
                r.solver: r.verdict for r in normality[normality["pose"] == pose].itertuples()
            },  # fmt: skip
            "paper_normality": {s: v[2] for s, v in paper["normality"][pose].items()},
            "levene": float(levene.loc[pose, "statistic"]),
            "levene_p": float(levene.loc[pose, "p"]),
            "paper_levene": paper_number(paper["levene_median"][pose][0]),
            "summary": cells[
                ["solver", "mean", "std", "best", "mean_paper", "std_paper", "best_paper"]
            ].to_dict(orient="records"),  # fmt: skip
            "objective": _per_pose(runs, pose, "objective", "f_pose", alpha, zero_method),
            "time": (
                _per_pose(runs, pose, "time", "time_s", alpha, zero_method)
                if np.isfinite(runs["time_s"]).any()
                else {}
            ),  # fmt: skip
        }
    objective = [p["objective"] for p in poses.values()]
    claims = {
        "ga_best": all(o and o["order"][0] == "GA" for o in objective),
        "alo_worst": all(o and o["order"][-1] == "ALO" for o in objective),
        "all_pairs_significant": all(
            o and o["wilcoxon_significant"] == o["wilcoxon_pairs"] == 10 for o in objective
        ),
    }
    return {"hypothesis": name, "poses": poses, "claims": claims}
