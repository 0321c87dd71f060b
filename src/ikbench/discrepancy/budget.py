"""Our best-so-far curves as arrays, the raw material of every effective-budget cut.

For one solver x pose cell, the best-so-far f_pose of every run after iteration t (a run that
stopped earlier keeps its final value) is a distribution of runs; cutting all runs at t gives
the summary the paper's Tables 8/10/12 would show had its runs stopped there
(:mod:`ikbench.discrepancy.heldout` fits and judges such cuts).

Shapes: a cell's curves are a (runs, T + 1) array, row r = run r's best-so-far after iterations
0 .. T; evaluations (T + 1,) is the evaluation count after each iteration of a run that did not
stop (N + t * m).
"""

from __future__ import annotations

import numpy as np
import pandas as pd

__all__ = ["padded_curves", "curve_cells", "last_iterations"]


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


def curve_cells(curves: pd.DataFrame, column: str = "best_f_pose"
                ) -> dict[tuple[str, str], tuple[np.ndarray, np.ndarray]]:  # fmt: skip
    """(solver, pose) -> padded_curves of that cell, for every cell of a curve table."""
    return {
        (str(solver), str(pose)): padded_curves(rows.sort_values("run"), column)
        for (solver, pose), rows in curves.groupby(["solver", "pose"], sort=True)
    }


def last_iterations(curves: pd.DataFrame) -> dict[tuple[str, str], np.ndarray]:
    """(solver, pose) -> each run's own last iteration (runs, in run order): where a run
    stopped, before padded_curves extends it."""
    return {
        (str(solver), str(pose)): np.array([len(v) - 1 for v in rows.sort_values("run")[
            "best_f_pose"]])
        for (solver, pose), rows in curves.groupby(["solver", "pose"], sort=True)
    }  # fmt: skip
