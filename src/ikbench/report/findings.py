"""The facts of the "Key findings" block at the top of the report, from our statistics and the
paper's numbers (the template findings.txt.j2 words them and links each to its table).

The best solver is judged per pose by its success rate (position and rotation within the
statistics' thresholds) and its median f_pose: the final f_pose of a metaheuristic is often
bimodal (runs that converge and runs that stall), so the mean says little about either.
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from ikbench.config import success_limits
from ikbench.paper.numbers import paper_poses, pose_label
from ikbench.report.inputs import Inputs
from ikbench.report.tables.table_registry import summary_numbers

__all__ = ["findings_context"]


def _ranked(rows: pd.DataFrame, column: str, ascending: bool) -> list[tuple[str, float]]:
    finite = rows.dropna(subset=[column])
    finite = finite.sort_values([column, "solver"], ascending=[ascending, True], kind="stable")
    return list(zip(finite["solver"], finite[column].astype(float), strict=True))


def _per_pose(summary: pd.DataFrame) -> list[dict]:
    out, numbers = [], summary_numbers()
    for pose in paper_poses():
        rows = summary[summary["pose"] == pose] if not summary.empty else summary
        if rows.empty:
            continue
        success = _ranked(rows, "success_rate", ascending=False)
        median = _ranked(rows, "median", ascending=True)
        out.append({
            "pose": pose, "label": pose_label(pose), "table": numbers[pose],
            "best_success": success[0], "next_success": success[1] if len(success) > 1 else None,
            "best_median": median[0], "next_median": median[1] if len(median) > 1 else None,
            "medians": median,
        })  # fmt: skip
    return out


def _overall(per_pose: list[dict]) -> dict:
    """The solver best by success rate on the most poses, with its range and the runner-up's."""
    if not per_pose:
        return {}
    winners = [p["best_success"][0] for p in per_pose]
    solver = max(dict.fromkeys(winners), key=winners.count)
    mine = [p for p in per_pose if p["best_success"][0] == solver]
    rates = [p["best_success"][1] for p in mine]
    others = [p["next_success"][1] for p in mine if p["next_success"]]
    medians = [p["best_median"][1] for p in mine if p["best_median"][0] == solver]
    other_medians = [v for p in mine for s, v in p["medians"] if s != solver]
    return {
        "solver": solver, "poses": len(mine), "total": len(per_pose),
        "success_min": min(rates), "success_max": max(rates),
        "others_max": max(others) if others else np.nan,
        "median_best_on": len(medians),
        "median_max": max(medians) if medians else np.nan,
        "others_median_min": min(other_medians) if other_medians else np.nan,
    }  # fmt: skip


def _lm(inputs: Inputs, overall: dict, summary: pd.DataFrame) -> dict:
    lm = inputs.lm
    if lm.empty:
        return {}
    best_time = summary[summary["solver"] == overall.get("solver")]["time_mean"]
    return {
        "converged": int(lm["converged"].astype(bool).sum()), "poses": len(lm),
        "iterations_max": int(lm["iterations"].max()),
        "f_pose_max": float(lm["f_pose"].max()), "time_max": float(lm["time_s"].max()),
        "speedup": float(best_time.mean() / lm["time_s"].mean()) if len(best_time) else np.nan,
    }  # fmt: skip


def findings_context(
    inputs: Inputs, comparison: dict, why_differ: bool | dict | None = None
) -> dict:
    """Every fact of the Key findings block; `comparison` is comparison_context(inputs);
    why_differ: falsy when the report has no "Why the numbers differ" section, else the facts of
    its finding ({best: hypothesis title, score, baseline: the protocol's score}) or True."""
    summary = inputs.stat("summary")
    per_pose = _per_pose(summary)
    overall = _overall(per_pose)
    objective = [r for r in comparison["ranking"] if r["metric"] == "objective"]
    accuracy = comparison["accuracy"]
    return {
        "per_pose": per_pose,
        "overall": overall,
        "lm": _lm(inputs, overall, summary) if overall else {},
        "summary_tables": [p["table"] for p in per_pose],
        "objective_same_best": sum(r["same_best"] for r in objective),
        "objective_total": len(objective),
        "paper_best": sorted({r["paper_best"] for r in objective if r["paper_best"]}),
        "ours_best": sorted({r["ours_best"] for r in objective if r["ours_best"]}),
        "success_mm": success_limits(inputs.config)[0],
        "success_deg": success_limits(inputs.config)[1],
        "same_order": comparison["ranking_same_order"],
        "ranking_total": comparison["ranking_total"],
        "lower_mean": sum(a["lower_mean_count"] for a in accuracy),
        "compared": sum(a["compared"] for a in accuracy),
        "runs": comparison["runs_min"], "paper_runs": comparison["paper_runs"],
        "why_differ": why_differ,
        "paper_robot": inputs.paper_robot(),
    }  # fmt: skip
