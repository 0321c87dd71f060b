"""Throughput on one robot, measured in the league's run: TRAC-IK one call at a time, TRAC-IK with
one process per core, and ``ikbench.solve_batch`` (LSQ-LM-jit's method, compiled across queries,
on the same cores).

The queries are the robot's first ``queries`` random ones (:mod:`ikbench.runs.league_queries`).
TRAC-IK runs as in a league shard (:func:`ikbench.runs.league_shard.solve_queries`: the same
start, epsilon, time limit and seeds per query), in this process and split into
``workers`` contiguous chunks solved by ``workers`` processes at once (forked before this
process solves anything, each warmed up before the clock starts; each process's TRAC-IK runs
its two threads, KDL and SQP, itself).
``solve_batch`` gets the same targets in one call on ``workers`` numba threads (its own
protocol: restarts until success or ``max_attempts``, no time limit). A row's ``wall_s`` is the
wall time of the whole set (the parallel rows: from the first chunk handed out to the last
answer), ``queries_per_s`` = queries / wall_s; ``success_rate`` judged as in the league (both
per-axis errors <= epsilon). Columns: :data:`THROUGHPUT_COLUMNS`.
"""

from __future__ import annotations

import multiprocessing
import time
from collections.abc import Mapping

import numpy as np
import pandas as pd

from ikbench.kinematics.robots import load_robot
from ikbench.runs.league_queries import RANDOM
from ikbench.runs.league_shard import solve_queries

__all__ = ["THROUGHPUT_COLUMNS", "BATCH", "measure"]

THROUGHPUT_COLUMNS = ["robot", "method", "workers", "queries", "success_rate", "wall_s",
                      "queries_per_s"]  # fmt: skip
BATCH = "solve_batch"

_WORKER: dict = {}


def _prepare(spec: Mapping, queries: pd.DataFrame) -> None:
    """Pool initializer: warm TRAC-IK up on one query (kernels, its chain) outside the clock."""
    _WORKER["spec"], _WORKER["queries"] = spec, queries
    solve_queries({**spec, "queries": [0, 1]}, queries)


def _chunk(bounds: tuple[int, int]) -> int:
    """Successes of the worker's chunk [start, stop) of the random queries."""
    spec, queries = _WORKER["spec"], _WORKER["queries"]
    return int(solve_queries({**spec, "queries": list(bounds)}, queries)["success"].sum())


def _ready(_: int) -> int:
    time.sleep(0.2)  # every process takes one: all initializers have run
    return 0


def _row(spec: Mapping, method: str, workers: int, n: int, successes: int, wall: float) -> dict:
    return {"robot": spec["robot"]["name"], "method": method, "workers": workers, "queries": n,
            "success_rate": successes / n if n else np.nan, "wall_s": wall,
            "queries_per_s": n / wall if wall > 0 else np.nan}  # fmt: skip


def measure(spec: Mapping, queries: pd.DataFrame) -> pd.DataFrame:
    """The three rows (module docstring). spec: ``tracik`` (a league shard spec of TRAC-IK,
    its ``queries`` range ignored), ``queries``, ``workers``, ``batch`` (max_attempts)."""
    from ikbench.solvers.batch import solve_batch
    from ikbench.solvers.batch import warm_up as batch_warm_up

    random = queries[queries["set"] == RANDOM].reset_index(drop=True)
    n, workers = min(int(spec["queries"]), len(random)), int(spec["workers"])
    tracik = {**spec["tracik"], "random_queries": n}
    random = random.iloc[:n]
    edges = np.linspace(0, n, workers + 1).astype(int)
    # fork, before this process runs anything: a spawned child would rerun the job's script
    with multiprocessing.get_context("fork").Pool(
        workers, initializer=_prepare, initargs=(tracik, random)
    ) as pool:
        pool.map(_ready, range(workers), chunksize=1)
        started = time.perf_counter()
        solved = pool.map(_chunk, list(zip(edges[:-1], edges[1:], strict=True)), chunksize=1)
        parallel = _row(tracik, "TRAC-IK", workers, n, sum(solved), time.perf_counter() - started)
    _prepare(tracik, random)
    started = time.perf_counter()
    frame = solve_queries({**tracik, "queries": [0, n]}, random)
    rows = [_row(tracik, "TRAC-IK", 1, n, int(frame["success"].sum()),
                 time.perf_counter() - started), parallel]  # fmt: skip
    robot = load_robot(spec["tracik"]["robot"])
    T = np.zeros((n, 4, 4))
    T[:, :3, 3] = np.stack(random["position"].to_numpy()) if n else 0.0
    T[:, :3, :3] = np.stack(random["rotation"].to_numpy()).reshape(n, 3, 3) if n else 0.0
    T[:, 3, 3] = 1.0
    batch_warm_up()
    attempts = int(spec["batch"]["max_attempts"])
    result = solve_batch(T, robot, epsilon=float(tracik["epsilon"]), start=tracik["start"],
                         seed=int(tracik["master_seed"]), max_attempts=attempts,
                         workers=workers)  # fmt: skip
    rows.append(_row(tracik, BATCH, result.workers, n, int(result.success.sum()), result.wall_s))
    return pd.DataFrame.from_records(rows, columns=THROUGHPUT_COLUMNS)
