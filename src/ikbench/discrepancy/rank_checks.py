"""Held-out rank and verdict statistics of one run table against the paper's: Table 5 normality
verdicts, Table 6 Levene verdicts, Table 15 Friedman order and mean ranks (Kendall's tau), and
the Wilcoxon-Holm significance pattern (the paper: all 10 pairs significant on every pose).

None of these enters a budget fit, so for a fitted row they are held out. Computed with
:mod:`ikbench.statistics` on the run table (columns solver, pose, run, f_pose).
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np
import pandas as pd
from scipy import stats as sps

from ikbench.paper.numbers import load_paper
from ikbench.statistics import diagnostics
from ikbench.statistics import ranks as rank_tests

__all__ = ["rank_agreement", "rank_checks"]


def rank_agreement(ours: Mapping[str, float], paper: Mapping[str, float]) -> float:
    """Kendall's tau-b between two solver -> mean rank mappings over their common solvers."""
    solvers = sorted(set(ours) & set(paper))
    if len(solvers) < 2:
        raise ValueError(f"rank_agreement needs >= 2 common solvers, got {solvers}")
    return float(sps.kendalltau([ours[s] for s in solvers], [paper[s] for s in solvers]).statistic)


def rank_checks(runs: pd.DataFrame, alpha: float, zero_method: str) -> dict:
    """Counts of agreement with the paper: normality_equal / normality_compared (cells),
    levene_equal / poses, order_equal / poses (Friedman order of the objective), tau (mean
    Kendall tau of the mean ranks), wilcoxon_equal / wilcoxon_pairs (pairs whose Holm verdict
    equals the paper's: significant)."""
    paper = load_paper()
    poses = sorted(runs["pose"].unique())
    normality = diagnostics.normality(runs, "f_pose", alpha)
    ours = {(r.solver, r.pose): r.verdict for r in normality.itertuples()}
    theirs = {(s, p): v[2] for p in poses for s, v in paper["normality"].get(p, {}).items()}
    common = sorted(set(ours) & set(theirs))
    levene = diagnostics.levene(runs, "f_pose", alpha).set_index("pose")
    ranks = rank_tests.mean_ranks(runs, "f_pose")
    pairs = rank_tests.wilcoxon_holm(runs, "f_pose", alpha, zero_method)
    levene_equal = order_equal = 0
    taus = []
    for pose in poses:
        levene_equal += levene.loc[pose, "verdict"] == "rejected"  # the paper: p < 1e-180
        rows = ranks[ranks["pose"] == pose]
        if rows["mean_rank"].isna().all():
            continue
        mine = dict(zip(rows["solver"], rows["mean_rank"], strict=True))
        reference = paper["friedman"][pose]["objective"]["ranks"]
        order = sorted(mine, key=mine.get)
        order_equal += order == sorted(reference, key=reference.get)
        taus.append(rank_agreement(mine, reference))
    return {
        "normality_equal": sum(ours[k] == theirs[k] for k in common),
        "normality_compared": len(common),
        "levene_equal": int(levene_equal),
        "order_equal": int(order_equal),
        "poses": len(poses),
        "tau": float(np.mean(taus)) if taus else float("nan"),
        "wilcoxon_equal": int(pairs["significant"].sum()),
        "wilcoxon_pairs": len(pairs),
    }
