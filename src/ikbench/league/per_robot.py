"""The league across robots: per-robot tables and TRAC-IK's published numbers beside ours.

Every function takes the gathered runs of all robots (a ``robot`` column,
:data:`ikbench.league.query_shard.RUN_COLUMNS`) and works on each robot's rows alone, so numbers
never mix robots. Times are ``time_s``, the wall time of the whole solve call.

* :func:`random_table`: per robot and solver on the random queries (TRAC-IK's protocol, the
  same on every robot): queries, success rate, mean / median / p99 call time (ms, a miss at the
  time it used).
* :func:`pivot`: one of its columns as a robots x solvers table.
* :func:`per_robot`: any per-robot frame (goal, tests) stacked with a ``robot`` column.
* :func:`load_published`: TRAC-IK's published success and mean time per robot (package data
  ``tracik_published.yaml``, transcribed from the TRAC-IK README, source stated there).
* :func:`published_comparison`: for each robot the published evaluation also covers, the
  published success and mean time beside TRAC-IK's measured here, the machine ratio (mean here
  / published mean: their machine differs), and the best ikbench solver here with its mean time
  as a ratio to TRAC-IK's mean here (the comparison that does not depend on the machine).
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from functools import lru_cache

import numpy as np
import pandas as pd

from ikbench.config import package_yaml
from ikbench.league.queries import RANDOM

# The package data this module reads (ikbench.pipeline.code_inputs).
DATA_FILES = ("tracik_published.yaml",)

__all__ = [
    "RANDOM_COLUMNS", "random_table", "pivot", "per_robot", "load_published", "best_solver",
    "published_comparison",
]  # fmt: skip

RANDOM_COLUMNS = [
    "robot", "solver", "queries", "success_rate", "time_mean_ms", "time_median_ms",
    "time_p99_ms",
]  # fmt: skip


def random_table(runs: pd.DataFrame, robots: Sequence[str], solvers: Sequence[str]):
    """One row per robot and solver that ran there, in the given orders (module docstring)."""
    records = []
    random = runs[runs["set"] == RANDOM]
    for robot in robots:
        on_robot = random[random["robot"] == robot]
        for solver in solvers:
            rows = on_robot[on_robot["solver"] == solver]
            if rows.empty:
                continue
            ms = 1e3 * rows["time_s"].to_numpy(dtype=float)
            records.append({
                "robot": robot, "solver": solver, "queries": len(rows),
                "success_rate": float(rows["success"].mean()), "time_mean_ms": float(ms.mean()),
                "time_median_ms": float(np.median(ms)),
                "time_p99_ms": float(np.quantile(ms, 0.99)),
            })  # fmt: skip
    return pd.DataFrame.from_records(records, columns=RANDOM_COLUMNS)


def pivot(table: pd.DataFrame, value: str, robots: Sequence[str], solvers: Sequence[str]):
    """``table[value]`` as rows = robots, columns = solvers (NaN: the solver did not run on
    that robot); a ``robot`` column first."""
    wide = table.pivot(index="robot", columns="solver", values=value)
    wide = wide.reindex(index=[r for r in robots if r in wide.index],
                        columns=[s for s in solvers if s in wide.columns])  # fmt: skip
    wide.columns.name = None
    return wide.reset_index()


def per_robot(runs: pd.DataFrame, robots: Sequence[str], build: Callable[[pd.DataFrame], object]):
    """``build(robot's runs)`` for each robot, a frame or a dict of frames, stacked with a
    ``robot`` column first (a dict: each entry stacked)."""
    parts = {robot: build(runs[runs["robot"] == robot]) for robot in robots}

    def stack(frames):
        return pd.concat([f.assign(robot=r)[["robot", *f.columns]] for r, f in frames.items()],
                         ignore_index=True)  # fmt: skip

    first = next(iter(parts.values()))
    if isinstance(first, Mapping):
        return {key: stack({r: p[key] for r, p in parts.items()}) for key in first}
    return stack(parts)


@lru_cache(maxsize=1)
def load_published() -> dict:
    """The parsed tracik_published.yaml: ``source``, ``version`` and ``robots`` (robot ->
    chain, dofs, success (fraction), mean_ms). Cached; do not mutate."""
    return package_yaml(f"data/{DATA_FILES[0]}")


def best_solver(rows: pd.DataFrame, rate: float) -> pd.Series | None:
    """Among one robot's rows of :func:`random_table`: the fastest (median) solver with success
    >= rate, else the most successful (then fastest); None for no rows."""
    if rows.empty:
        return None
    meeting = rows[rows["success_rate"] >= rate]
    if not meeting.empty:
        return meeting.sort_values("time_median_ms", kind="stable").iloc[0]
    return rows.sort_values(["success_rate", "time_median_ms"], ascending=[False, True],
                            kind="stable").iloc[0]  # fmt: skip


def published_comparison(table: pd.DataFrame, published: Mapping, reference: str,
                         contenders: Sequence[str], rate: float) -> pd.DataFrame:  # fmt: skip
    """One row per robot of ``table`` (:func:`random_table`) that ``published`` (robot ->
    entry of :func:`load_published`) covers and where ``reference`` ran (module docstring)."""
    records = []
    for robot in dict.fromkeys(table["robot"]):
        entry = published.get(robot)
        rows = table[table["robot"] == robot]
        ours = rows[rows["solver"] == reference]
        if entry is None or ours.empty:
            continue
        ours = ours.iloc[0]
        best = best_solver(rows[rows["solver"].isin(contenders)], rate)
        records.append({
            "robot": robot, "chain": entry["chain"],
            "published_success": float(entry["success"]),
            "published_mean_ms": float(entry["mean_ms"]),
            "reference_success": float(ours["success_rate"]),
            "reference_mean_ms": float(ours["time_mean_ms"]),
            "machine_ratio": float(ours["time_mean_ms"]) / float(entry["mean_ms"]),
            "best": None if best is None else best["solver"],
            "best_success": np.nan if best is None else float(best["success_rate"]),
            "best_mean_ms": np.nan if best is None else float(best["time_mean_ms"]),
            "best_to_reference": (np.nan if best is None
                                  else float(best["time_mean_ms"]) / float(ours["time_mean_ms"])),
        })  # fmt: skip
    columns = ["robot", "chain", "published_success", "published_mean_ms", "reference_success",
               "reference_mean_ms", "machine_ratio", "best", "best_success", "best_mean_ms",
               "best_to_reference"]  # fmt: skip
    return pd.DataFrame.from_records(records, columns=columns)
