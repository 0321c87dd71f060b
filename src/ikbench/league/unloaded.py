"""Peers that could not load a robot: set apart from the runs, shown by their reason.

A shard of a peer whose library cannot load the robot holds one row per query with stop_reason
``cannot load: <reason>`` (:func:`ikbench.league.query_shard.unloaded_rows`) and nothing measured.
:func:`split_unloaded` takes those rows out before any statistic (no success rate, time or test
is ever computed from them) and keeps the reason per (robot, solver); :func:`mark_unloaded`
writes the reason into the cells of a robots x solvers table, where a number would stand.
"""

from __future__ import annotations

from collections.abc import Mapping

import pandas as pd

from ikbench.league.query_shard import CANNOT_LOAD

__all__ = ["split_unloaded", "mark_unloaded"]


def split_unloaded(runs: pd.DataFrame) -> tuple[pd.DataFrame, dict[tuple[str, str], str]]:
    """(the runs of every solver that loaded its robot, (robot, solver) -> the reason of each
    that could not)."""
    unloaded = runs["stop_reason"].astype(str).str.startswith(CANNOT_LOAD).to_numpy()
    rows = runs.loc[unloaded, ["robot", "solver", "stop_reason"]].drop_duplicates(
        ["robot", "solver"]
    )
    reasons = {(str(r), str(s)): str(why)[len(CANNOT_LOAD) :]
               for r, s, why in rows.itertuples(index=False)}  # fmt: skip
    return runs.loc[~unloaded].reset_index(drop=True), reasons


def mark_unloaded(wide: pd.DataFrame, reasons: Mapping[tuple[str, str], str]) -> pd.DataFrame:
    """A robots x solvers table (``robot`` column, one column per solver) with the cell of each
    (robot, solver) that could not load replaced by "cannot load: <reason>" (a column is added
    for a solver that loaded on no robot)."""
    marked = wide.astype({c: object for c in wide.columns if c != "robot"})
    for (robot, solver), reason in reasons.items():
        if solver not in marked:
            marked[solver] = None
        marked.loc[marked["robot"] == robot, solver] = CANNOT_LOAD + reason
    return marked
