"""The score table: every hypothesis' runs measured against the paper's numbers.

One row per hypothesis (:func:`score_runs`): the match score (mean cell mismatch, see
:mod:`ikbench.analysis.discrepancy.mismatch`) and its parts, Kendall's tau of the Friedman mean
ranks per pose for the objective and the time (Table 15), the number of Table 5 normality verdicts
equal to the paper's, and the cells it explains (mean and std both within ``explained_factor`` of
the paper's). :func:`score_table` marks a hypothesis *rejected* unless it lowers the protocol's
score and explains at least one cell.
"""

from __future__ import annotations

import math
from collections.abc import Mapping

import numpy as np
import pandas as pd

from ikbench.analysis import stats
from ikbench.analysis.discrepancy.mismatch import (
    cell_scores,
    expected_minimum,
    rank_agreement,
    verdict_agreement,
)
from ikbench.analysis.paper import load_paper, paper_summary

__all__ = ["paper_cells", "paper_ranks", "paper_verdicts", "summarise", "score_runs",
           "score_table"]  # fmt: skip

BASELINE = "protocol"


def paper_cells(poses) -> pd.DataFrame:
    """Tables 8/10/12 as rows solver, pose, mean, std, best (+ time_mean)."""
    frames = [paper_summary(p).assign(pose=p) for p in poses]
    return pd.concat(frames, ignore_index=True)[["solver", "pose", "mean", "std", "best",
                                                  "time_mean"]]  # fmt: skip


def paper_ranks(pose: str, metric: str) -> dict[str, float]:
    """Table 15 mean ranks of one pose; metric "objective" or "time"."""
    return dict(load_paper()["friedman"][pose][metric]["ranks"])


def paper_verdicts() -> dict[tuple[str, str], str]:
    """Table 5 verdicts keyed by (solver, pose)."""
    normality = load_paper()["normality"]
    return {(s, p): v[2] for p, rows in normality.items() for s, v in rows.items()}


def summarise(runs: pd.DataFrame, best_of: int) -> pd.DataFrame:
    """Per (solver, pose): n, mean, std (ddof 1) and expected best-of-``best_of`` of f_pose."""
    records = []
    for (solver, pose), rows in runs.groupby(["solver", "pose"], sort=True):
        f = rows["f_pose"].to_numpy(dtype=np.float64)
        best = float(expected_minimum(f, best_of))
        records.append({"solver": solver, "pose": pose, "n": len(f), "mean": f.mean(),
                        "std": f.std(ddof=1), "best": best})  # fmt: skip
    return pd.DataFrame.from_records(records)


def _taus(runs: pd.DataFrame, column: str, metric: str) -> dict[str, float]:
    if not np.isfinite(runs[column].to_numpy(dtype=np.float64)).any():
        return {}
    ranks = stats.mean_ranks(runs, column)
    return {
        pose: rank_agreement(dict(zip(rows["solver"], rows["mean_rank"], strict=True)),
                             paper_ranks(pose, metric))
        for pose, rows in ranks.groupby("pose", sort=True)
    }  # fmt: skip


def score_runs(
    runs: pd.DataFrame,
    best_of: int,
    best_floor: float,
    explained_factor: float,
    alpha: float = 0.05,
) -> tuple[dict, pd.DataFrame]:
    """(score row, per-cell table) of one hypothesis' run table (variants.RUN_COLUMNS)."""
    ours = summarise(runs, best_of)
    paper = paper_cells(sorted(ours["pose"].unique()))
    cells = cell_scores(ours, paper[["solver", "pose", "mean", "std", "best"]], best_floor)
    cells = cells.merge(ours, on=["solver", "pose"])
    limit = math.log(explained_factor)
    cells["explained"] = (cells["log_mean"].abs() <= limit) & (cells["log_std"].abs() <= limit)
    verdicts = stats.normality(runs, "f_pose", alpha)
    ours_verdicts = {(r.solver, r.pose): r.verdict for r in verdicts.itertuples()}
    equal, compared = verdict_agreement(ours_verdicts, paper_verdicts())
    tau_objective = _taus(runs, "f_pose", "objective")
    tau_time = _taus(runs, "time_s", "time")
    row = {
        "score": float(cells["mismatch"].mean()),
        "mean_abs_log_mean": float(cells["log_mean"].abs().mean()),
        "mean_abs_log_std": float(cells["log_std"].abs().mean()),
        "mean_abs_log_best": float(cells["log_best"].abs().mean()),
        "best_compared": int(cells["log_best"].notna().sum()),
        "tau_objective": float(np.mean(list(tau_objective.values()))),
        "tau_time": float(np.mean(list(tau_time.values()))) if tau_time else float("nan"),
        **{f"tau_objective_{p}": t for p, t in tau_objective.items()},
        **{f"tau_time_{p}": t for p, t in tau_time.items()},
        "normality_equal": equal,
        "normality_compared": compared,
        "cells_explained": int(cells["explained"].sum()),
        "cells": len(cells),
        "runs_per_cell": int(ours["n"].min()),
    }
    return row, cells


def score_table(
    variants: Mapping[str, pd.DataFrame],
    titles: Mapping[str, str],
    best_of: int,
    best_floor: float,
    explained_factor: float,
    alpha: float = 0.05,
) -> tuple[pd.DataFrame, pd.DataFrame]:
    """(scores, cells) of every variant; ``variants`` must hold the BASELINE ("protocol").

    scores: one row per hypothesis with title, the score_runs columns and ``rejected``, sorted
    by score (baseline included, never rejected); cells: hypothesis, solver, pose and the
    per-cell columns of score_runs.
    """
    if BASELINE not in variants:
        raise ValueError(f"score_table needs the baseline variant {BASELINE!r}")
    rows, cells = [], []
    for name, runs in variants.items():
        row, cell = score_runs(runs, best_of, best_floor, explained_factor, alpha)
        rows.append({"hypothesis": name, "title": titles.get(name, name), **row})
        cells.append(cell.assign(hypothesis=name))
    scores = pd.DataFrame.from_records(rows)
    baseline = float(scores.loc[scores["hypothesis"] == BASELINE, "score"].iloc[0])
    scores["rejected"] = (scores["hypothesis"] != BASELINE) & (
        (scores["score"] >= baseline) | (scores["cells_explained"] == 0)
    )
    scores = scores.sort_values("score", kind="stable").reset_index(drop=True)
    cells = pd.concat(cells, ignore_index=True)
    first = ["hypothesis", "solver", "pose"]
    return scores, cells[first + [c for c in cells.columns if c not in first]]
