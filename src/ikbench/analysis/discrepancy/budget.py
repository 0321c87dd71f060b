"""Effective budget: where the paper's summary would fall on our best-so-far curves.

For one solver x pose cell, the best-so-far f_pose of every run after iteration t (a run that
stopped earlier keeps its final value) is a distribution of runs; truncating all runs at t gives
the summary (mean, std, best) the paper's Tables 8/10/12 would show had its runs stopped there.
:func:`cell_budget` finds the t whose summary is closest to the paper's, by the match statistic
of :mod:`ikbench.analysis.discrepancy.mismatch` (mean |ln(ours / paper)| over mean, std and, where
comparable, best), and converts t into evaluations with the cell's own evaluation count.
:func:`common_budget` and :func:`solver_budgets` ask the same question of one evaluation budget
shared by all cells, and of one per solver.

Shapes: a cell's curves are a (runs, T + 1) array, row r = run r's best-so-far after iterations
0 .. T; evaluations (T + 1,) is the evaluation count after each iteration of a run that did not
stop (N + t * m).
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np
import pandas as pd

from ikbench.analysis.discrepancy.mismatch import expected_minimum, mismatch

__all__ = [
    "padded_curves",
    "curve_cells",
    "truncated_summaries",
    "cell_mismatch",
    "cell_budget",
    "budget_table",
    "common_budget",
    "solver_budgets",
    "shared_budgets",
]


def padded_curves(
    curves: pd.DataFrame, column: str = "best_f_pose"
) -> tuple[np.ndarray, np.ndarray]:
    """Rows of one cell's curve table as (values (runs, T + 1), evaluations (T + 1,)).

    Curves shorter than the longest (early-stopped runs) are extended with their last value;
    evaluations come from the longest run (a run that stopped at t has used evaluations[t]).
    """
    lists = [np.asarray(v, dtype=np.float64) for v in curves[column]]
    evals = [np.asarray(v, dtype=np.int64) for v in curves["evaluations"]]
    if not lists:
        raise ValueError("padded_curves: no runs in the cell")
    length = max(len(v) for v in lists)
    values = np.empty((len(lists), length))
    for r, v in enumerate(lists):
        values[r, : len(v)] = v
        values[r, len(v) :] = v[-1]
    longest = max(evals, key=len)
    return values, longest.copy()


def curve_cells(curves: pd.DataFrame) -> dict[tuple[str, str], tuple[np.ndarray, np.ndarray]]:
    """(solver, pose) -> padded_curves of that cell, for every cell of a curve table."""
    return {
        (str(solver), str(pose)): padded_curves(rows.sort_values("run"))
        for (solver, pose), rows in curves.groupby(["solver", "pose"], sort=True)
    }


def truncated_summaries(values: np.ndarray, best_of: int) -> dict[str, np.ndarray]:
    """Mean, std (ddof 1) and expected best-of-``best_of`` of every column of values (runs, T+1).

    ``best`` is :func:`~ikbench.analysis.discrepancy.mismatch.expected_minimum` of the column (the
    expected minimum of ``best_of`` draws with replacement from our runs), each of shape (T + 1,).
    """
    return {
        "mean": values.mean(axis=0),
        "std": values.std(axis=0, ddof=1),
        "best": expected_minimum(values, best_of, axis=0),
    }


def cell_mismatch(
    values: np.ndarray, paper: Mapping[str, float], best_of: int, best_floor: float
) -> tuple[np.ndarray, dict[str, np.ndarray]]:
    """Mismatch (T + 1,) of the truncated summaries against the paper's {mean, std, best}.

    mismatch[t] = mean of |ln(ours / paper)| over mean, std, and best where our expected best at
    t is >= best_floor (below it our best is an exact solution and no ratio is meaningful).
    Returns (mismatch, summaries).
    """
    summaries = truncated_summaries(values, best_of)
    total = mismatch(summaries["mean"], summaries["std"], summaries["best"], paper, best_floor)
    return total, summaries


def cell_budget(
    values: np.ndarray,
    evaluations: np.ndarray,
    paper: Mapping[str, float],
    best_of: int,
    best_floor: float,
) -> dict:
    """The truncation iteration of one cell whose summary is closest to the paper's.

    Returns {iteration, evaluations, mismatch, mean, std, best, best_compared} at the first
    iteration of smallest mismatch (evaluations[t] = the cell's evaluation count there).
    """
    curve, summaries = cell_mismatch(values, paper, best_of, best_floor)
    t = int(np.argmin(curve))
    return {
        "iteration": t,
        "evaluations": int(evaluations[t]),
        "mismatch": float(curve[t]),
        "mean": float(summaries["mean"][t]),
        "std": float(summaries["std"][t]),
        "best": float(summaries["best"][t]),
        "best_compared": bool(summaries["best"][t] >= best_floor),
    }


def budget_table(
    cells: Mapping[tuple[str, str], tuple[np.ndarray, np.ndarray]],
    paper: pd.DataFrame,
    best_of: int,
    best_floor: float,
) -> pd.DataFrame:
    """One row per cell: solver, pose, the matched budget (cell_budget), the paper's mean, std
    and best, and the full-budget summary (final_mean, final_std, final_best, final_mismatch).

    ``paper`` has columns solver, pose, mean, std, best; cells missing from it are skipped.
    """
    records = []
    for (solver, pose), (values, evaluations) in cells.items():
        row = _paper_row(paper, solver, pose)
        if row is None:
            continue
        match = cell_budget(values, evaluations, row, best_of, best_floor)
        final, summaries = cell_mismatch(values, row, best_of, best_floor)
        records.append(
            {
                "solver": solver,
                "pose": pose,
                **match,
                "paper_mean": row["mean"],
                "paper_std": row["std"],
                "paper_best": row["best"],
                "final_mean": float(summaries["mean"][-1]),
                "final_std": float(summaries["std"][-1]),
                "final_best": float(summaries["best"][-1]),
                "final_mismatch": float(final[-1]),
                "final_evaluations": int(evaluations[-1]),
            }  # fmt: skip
        )
    return pd.DataFrame.from_records(records)


def _paper_row(paper: pd.DataFrame, solver: str, pose: str) -> dict | None:
    rows = paper[(paper["solver"] == solver) & (paper["pose"] == pose)]
    if rows.empty:
        return None
    return {k: float(rows.iloc[0][k]) for k in ("mean", "std", "best")}


def _mismatch_at_evaluations(
    cells: Mapping, paper: pd.DataFrame, grid: np.ndarray, best_of: int, best_floor: float
) -> dict[tuple[str, str], np.ndarray]:
    """Per cell, the mismatch at each evaluation budget of ``grid`` (the last iteration whose
    evaluation count is <= the budget; iteration 0 below N)."""
    out = {}
    for key, (values, evaluations) in cells.items():
        row = _paper_row(paper, *key)
        if row is None:
            continue
        cell, _ = cell_mismatch(values, row, best_of, best_floor)
        index = np.clip(np.searchsorted(evaluations, grid, side="right") - 1, 0, None)
        out[key] = cell[np.minimum(index, len(cell) - 1)]
    return out


def _grid(cells: Mapping) -> np.ndarray:
    return np.unique(np.concatenate([evaluations for _, evaluations in cells.values()]))


def common_budget(cells: Mapping, paper: pd.DataFrame, best_of: int, best_floor: float) -> dict:
    """One evaluation budget for every cell: the grid value minimising the mean mismatch over
    cells. Returns {evaluations, mismatch} (the mean over cells at that budget)."""
    grid = _grid(cells)
    per_cell = _mismatch_at_evaluations(cells, paper, grid, best_of, best_floor)
    mean = np.mean(np.vstack(list(per_cell.values())), axis=0)
    k = int(np.argmin(mean))
    return {"evaluations": int(grid[k]), "mismatch": float(mean[k])}


def solver_budgets(
    cells: Mapping, paper: pd.DataFrame, best_of: int, best_floor: float
) -> pd.DataFrame:
    """One evaluation budget per solver (shared by its poses): columns solver, evaluations,
    mismatch (mean over the solver's cells at that budget)."""
    grid = _grid(cells)
    per_cell = _mismatch_at_evaluations(cells, paper, grid, best_of, best_floor)
    records = []
    for solver in sorted({s for s, _ in per_cell}):
        mean = np.mean(np.vstack([m for (s, _), m in per_cell.items() if s == solver]), axis=0)
        k = int(np.argmin(mean))
        records.append({"solver": solver, "evaluations": int(grid[k]), "mismatch": float(mean[k])})
    return pd.DataFrame.from_records(records)


def shared_budgets(
    cells: Mapping, paper: pd.DataFrame, best_of: int, best_floor: float
) -> pd.DataFrame:
    """The common budget (scope "common") and the per-solver budgets in one table, with the
    paper's mean time per run of each solver (mean over its poses, s) and both as ratios to the
    paper's fastest solver: if the paper's runs stopped at these budgets, evaluation_ratio
    should follow time_ratio (up to each solver's cost per evaluation).

    ``paper`` needs columns solver, pose, mean, std, best, time_mean. Columns: scope,
    evaluations, mismatch, paper_time_s, evaluation_ratio, time_ratio (NaN for "common").
    """
    per_solver = solver_budgets(cells, paper, best_of, best_floor)
    times = paper.groupby("solver")["time_mean"].mean()
    per_solver["paper_time_s"] = per_solver["solver"].map(times)
    fastest = per_solver.loc[per_solver["paper_time_s"].idxmin()]
    per_solver["evaluation_ratio"] = per_solver["evaluations"] / fastest["evaluations"]
    per_solver["time_ratio"] = per_solver["paper_time_s"] / fastest["paper_time_s"]
    common = {"solver": "common", **common_budget(cells, paper, best_of, best_floor)}
    table = pd.concat([pd.DataFrame([common]), per_solver], ignore_index=True)
    return table.rename(columns={"solver": "scope"})
