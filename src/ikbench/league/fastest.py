"""Who is fastest: per robot, the fastest peer from another library beside ikbench's best.

On the random queries of one robot (rows of :func:`ikbench.league.per_robot.random_table`):

* the **fastest peer** is the peer (a solver of another library: TRAC-IK, ikpy, the Robotics
  Toolbox's RTB-*, Pinocchio-CLIK) with the smallest median call time among those that ran
  there, whatever its success rate (the strictest reference: a peer that fails fast is not let
  off; its success rate stands beside it);
* **ikbench's best** is :func:`ikbench.league.per_robot.best_solver` of ikbench's own
  solvers: the fastest (median) with success >= ``rate``, else the most successful;
* ``median_ratio`` = ikbench's median / the peer's median and ``p99_to_peer_median`` = ikbench's
  p99 / the peer's median; ``meets_goal`` when ikbench's success >= ``rate``, its median <=
  :data:`GOAL_MEDIAN_RATIO` x the peer's median and its p99 <= the peer's median (the goal of the
  league page); ``unloaded_peers`` lists the peers that could not load the robot.

Times are ms of ``time_s`` (the whole solve call), as everywhere in the league.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import numpy as np
import pandas as pd

from ikbench.league.per_robot import best_solver

__all__ = ["GOAL_MEDIAN_RATIO", "FASTEST_COLUMNS", "fastest_table"]

GOAL_MEDIAN_RATIO = 0.5  # ikbench's median call <= this x the fastest peer's median
FASTEST_COLUMNS = [
    "robot", "peer", "peer_success", "peer_median_ms", "peer_p99_ms", "ours", "ours_success",
    "ours_median_ms", "ours_p99_ms", "median_ratio", "p99_to_peer_median", "meets_goal",
    "unloaded_peers",
]  # fmt: skip


def _fastest_peer(rows: pd.DataFrame) -> pd.Series | None:
    if rows.empty:
        return None
    return rows.sort_values("time_median_ms", kind="stable").iloc[0]


def fastest_table(table: pd.DataFrame, robots: Sequence[str], peers: Sequence[str],
                  ours: Sequence[str], rate: float,
                  unloaded: Mapping[tuple[str, str], str]) -> pd.DataFrame:  # fmt: skip
    """One row per robot of ``robots`` that has rows in ``table`` (module docstring); a side
    with no solver there is NaN (and the goal unmet)."""
    records = []
    for robot in robots:
        rows = table[table["robot"] == robot]
        if rows.empty:
            continue
        peer = _fastest_peer(rows[rows["solver"].isin(peers)])
        best = best_solver(rows[rows["solver"].isin(ours)], rate)
        record = {
            "robot": robot,
            "unloaded_peers": ", ".join(s for s in peers if (robot, s) in unloaded) or None,
        }
        for side, row in (("peer", peer), ("ours", best)):
            record[side] = None if row is None else row["solver"]
            for column, source in (("success", "success_rate"), ("median_ms", "time_median_ms"),
                                   ("p99_ms", "time_p99_ms")):  # fmt: skip
                record[f"{side}_{column}"] = np.nan if row is None else float(row[source])
        reference = record["peer_median_ms"]
        record["median_ratio"] = record["ours_median_ms"] / reference
        record["p99_to_peer_median"] = record["ours_p99_ms"] / reference
        record["meets_goal"] = bool(
            record["ours_success"] >= rate
            and record["median_ratio"] <= GOAL_MEDIAN_RATIO
            and record["ours_p99_ms"] <= reference
        )
        records.append(record)
    return pd.DataFrame.from_records(records, columns=FASTEST_COLUMNS)
