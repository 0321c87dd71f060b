"""The facts behind the "paper vs reproduction" section, computed from our statistics and the
paper's numbers; the template (comparison.txt.j2) only words them.

Every value is a plain number, string, bool or list, so tests can compare the rendered
sentences with the statistics they came from.
"""

from __future__ import annotations

import math

import numpy as np
import pandas as pd
from scipy import stats

from ikbench.paper.numbers import (
    load_paper,
    paper_number,
    paper_poses,
    paper_solvers,
    paper_summary,
    pose_label,
)
from ikbench.report.inputs import Inputs
from ikbench.report.tables.performance import best_runs
from ikbench.report.tables.ranking import METRICS

__all__ = ["comparison_context", "kendall_tau"]


def kendall_tau(order_a: list[str], order_b: list[str]) -> float:
    """Kendall's tau between two rank orders over their common solvers (NaN if < 2)."""
    common = [s for s in order_a if s in order_b]
    if len(common) < 2:
        return float("nan")
    rank_b = [order_b.index(s) for s in common]
    return float(stats.kendalltau(list(range(len(common))), rank_b).statistic)


def _order(ranks: pd.DataFrame, pose: str) -> tuple[list[str], dict[str, float]]:
    rows = ranks[ranks["pose"] == pose].dropna(subset=["mean_rank"]) if not ranks.empty else ranks
    if rows.empty:
        return [], {}
    rows = rows.sort_values(["mean_rank", "solver"], kind="stable")
    return list(rows["solver"]), dict(zip(rows["solver"], rows["mean_rank"], strict=True))


def _first(frame: pd.DataFrame, pose: str, column: str, default=np.nan):
    rows = frame[frame["pose"] == pose] if not frame.empty else frame
    return rows[column].iloc[0] if len(rows) and column in rows else default


def _ranking(inputs: Inputs) -> list[dict]:
    paper = load_paper()["friedman"]
    pairs_paper = load_paper()["report"]["wilcoxon_pairs_significant"]
    pairs_paper_total = math.comb(len(paper_solvers()), 2)  # every pair of the paper's solvers
    out = []
    for pose in paper_poses():
        for metric in METRICS:
            ranks = inputs.stat(f"ranks_{metric}")
            friedman = inputs.stat(f"friedman_{metric}")
            pairs = inputs.stat(f"wilcoxon_{metric}")
            ours, our_ranks = _order(ranks, pose)
            theirs_ranks = paper.get(pose, {}).get(metric, {}).get("ranks", {})
            theirs = sorted(theirs_ranks, key=lambda s: (theirs_ranks[s], s))
            pose_pairs = pairs[pairs["pose"] == pose] if not pairs.empty else pairs
            out.append({
                "pose": pose, "label": pose_label(pose), "metric": metric,
                "ours_order": ours, "paper_order": theirs,
                "ours_ranks": our_ranks, "paper_ranks": theirs_ranks,
                "same_order": bool(ours) and ours == theirs,
                "same_best": bool(ours) and bool(theirs) and ours[0] == theirs[0],
                "ours_best": ours[0] if ours else "", "paper_best": theirs[0] if theirs else "",
                "tau": kendall_tau(ours, theirs),
                "ours_chi2": float(_first(friedman, pose, "chi2")),
                "paper_chi2": float(paper.get(pose, {}).get(metric, {}).get("chi2", np.nan)),
                "ours_p": float(_first(friedman, pose, "p")),
                "paper_p": paper_number(paper.get(pose, {}).get(metric, {}).get("p")),
                "ours_significant": bool(_first(friedman, pose, "significant", False)),
                "ours_w": float(_first(friedman, pose, "kendall_w")),
                "ours_cd": float(_first(friedman, pose, "nemenyi_cd")),
                "ours_blocks": int(_first(friedman, pose, "n_blocks", 0)),
                "ours_sig_pairs": int(pose_pairs["significant"].sum()) if len(pose_pairs) else 0,
                "ours_pairs": len(pose_pairs),
                "paper_sig_pairs": pairs_paper,
                "paper_pairs": pairs_paper_total,
            })  # fmt: skip
    return out


def _extreme(frame: pd.DataFrame, column: str, largest: bool = False) -> tuple[str, float]:
    """(solver, value) of the row with the smallest (or largest) finite ``column``."""
    finite = frame.dropna(subset=[column]) if not frame.empty else frame
    if finite.empty:
        return "", float("nan")
    row = finite.loc[finite[column].idxmax() if largest else finite[column].idxmin()]
    return str(row["solver"]), float(row[column])


def _argmin(frame: pd.DataFrame, column: str) -> tuple[str, float]:
    return _extreme(frame, column)


def _argmax(frame: pd.DataFrame, column: str) -> tuple[str, float]:
    return _extreme(frame, column, largest=True)


def _accuracy_and_time(inputs: Inputs) -> tuple[list[dict], list[dict]]:
    summary = inputs.stat("summary")
    accuracy, times = [], []
    for pose in paper_poses():
        ours = summary[summary["pose"] == pose] if not summary.empty else pd.DataFrame()
        theirs = paper_summary(pose)
        if ours.empty:
            ours = pd.DataFrame(columns=["solver", "mean", "best", "time_mean", "success_rate"])
        joined = ours.merge(theirs, on="solver", how="inner", suffixes=("", "_paper"))
        lower = int((joined["mean"] < joined["mean_paper"]).sum()) if len(joined) else 0
        ratio = (joined["mean"] / joined["mean_paper"]).median() if len(joined) else np.nan
        accuracy.append({
            "pose": pose, "label": pose_label(pose),
            "ours_mean_best": _argmin(ours, "mean"), "paper_mean_best": _argmin(theirs, "mean"),
            "ours_min": _argmin(ours, "best"), "paper_min": _argmin(theirs, "best"),
            "lower_mean_count": lower, "compared": len(joined), "median_mean_ratio": float(ratio),
            "ours_success_best": _argmax(ours, "success_rate"),
        })  # fmt: skip
        fast_ours, fast_paper = _argmin(ours, "time_mean"), _argmin(theirs, "time_mean")
        slow_ours, slow_paper = _argmax(ours, "time_mean"), _argmax(theirs, "time_mean")
        times.append({
            "pose": pose, "label": pose_label(pose),
            "ours_fastest": fast_ours, "paper_fastest": fast_paper,
            "ours_slowest": slow_ours, "paper_slowest": slow_paper,
            "ours_spread": slow_ours[1] / fast_ours[1] if fast_ours[1] else float("nan"),
            "paper_spread": slow_paper[1] / fast_paper[1] if fast_paper[1] else float("nan"),
            "same_fastest": bool(fast_ours[0]) and fast_ours[0] == fast_paper[0],
            "same_slowest": bool(slow_ours[0]) and slow_ours[0] == slow_paper[0],
        })  # fmt: skip
    return accuracy, times


def _diagnostics(inputs: Inputs) -> dict:
    normality = inputs.stat("normality")
    paper_normality = [
        (pose, solver, v[2]) for pose, rows in load_paper()["normality"].items()
        for solver, v in rows.items()
    ]  # fmt: skip
    ours = {(r.pose, r.solver): r.verdict for r in normality.itertuples()} if len(normality) else {}
    agree = sum(1 for pose, solver, v in paper_normality if ours.get((pose, solver)) == v)
    levene = inputs.stat("levene")
    alpha = float(levene["alpha"].iloc[0]) if len(levene) else 0.05
    paper_levene = [paper_number(v[1]) < alpha for v in load_paper()["levene_median"].values()]
    return {
        "ours_rejected": sum(v == "rejected" for v in ours.values()),
        "ours_tested": sum(v in ("rejected", "not rejected") for v in ours.values()),
        "ours_total": len(ours),
        "paper_rejected": sum(v == "rejected" for _, _, v in paper_normality),
        "paper_total": len(paper_normality),
        "agree": agree,
        "levene_ours_rejected": int((levene["verdict"] == "rejected").sum()) if len(levene) else 0,
        "levene_ours_total": len(levene),
        "levene_paper_rejected": sum(paper_levene),
        "levene_paper_total": len(paper_levene),
        "alpha": alpha,
    }


def _lm(inputs: Inputs) -> list[dict]:
    out = []
    for pose, paper in load_paper()["lm"]["results"].items():
        rows = inputs.lm[inputs.lm["pose"] == pose] if not inputs.lm.empty else inputs.lm
        row = rows.iloc[0] if len(rows) else {}
        out.append({
            "pose": pose, "label": pose_label(pose),
            "converged": bool(row.get("converged", False)) if len(rows) else None,
            "iterations": float(row.get("iterations", np.nan)) if len(rows) else np.nan,
            "paper_iterations": paper["iterations"],
            "residual": float(row.get("residual", np.nan)) if len(rows) else np.nan,
            "paper_residual": paper["residual"],
            "time_s": float(row.get("time_s", np.nan)) if len(rows) else np.nan,
            "paper_time_s": paper["time_s"],
        })  # fmt: skip
    return out


def _mse(inputs: Inputs) -> list[dict]:
    best = best_runs(inputs.runs)
    out = []
    for pose in paper_poses():
        rows = best[best["pose"] == pose] if not best.empty else pd.DataFrame(columns=["solver"])
        ours = _argmin(rows, "mse") if "mse" in rows else ("", float("nan"))
        paper = load_paper()["mse"].get(pose, {})
        solver = min(paper, key=paper.get) if paper else ""
        out.append({"pose": pose, "label": pose_label(pose), "ours": ours,
                    "paper": (solver, float(paper.get(solver, np.nan)))})  # fmt: skip
    return out


def comparison_context(inputs: Inputs) -> dict:
    """Every fact the comparison section states."""
    ranking = _ranking(inputs)
    accuracy, times = _accuracy_and_time(inputs)
    counts = inputs.runs.groupby(["pose", "solver"]).size() if not inputs.runs.empty else None
    return {
        "runs_min": int(counts.min()) if counts is not None else 0,
        "runs_max": int(counts.max()) if counts is not None else 0,
        "paper_runs": load_paper()["protocol"]["runs_per_solver_and_pose"],
        "solvers": inputs.solvers(),
        "missing_solvers": [
            s for s in load_paper()["report"]["solvers"] if s not in inputs.solvers()
        ],
        "ranking": ranking,
        "ranking_same_order": sum(r["same_order"] for r in ranking),
        "ranking_same_best": sum(r["same_best"] for r in ranking),
        "ranking_total": len(ranking),
        "accuracy": accuracy,
        "times": times,
        "diagnostics": _diagnostics(inputs),
        "lm": _lm(inputs),
        "mse": _mse(inputs),
    }
