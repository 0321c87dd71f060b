"""Throughput on one robot, measured in the league's run: TRAC-IK one call at a time, TRAC-IK with
one process per core, and ``ikbench.solve_batch`` (LSQ-LM-jit's method, compiled across queries,
on the same cores).

The queries are the robot's first ``queries`` random ones (:mod:`ikbench.league.queries`).
TRAC-IK runs as in a league shard (:mod:`ikbench.league.query_shard`: the same start,
hyperparameters, time limit and generator per query; :class:`Queries`), the problems built and
the solver warmed up before the clock starts, the answers judged after it stops; in this
process, and split into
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

from ikbench.kinematics import pose_error
from ikbench.kinematics.objective import PoseProblem
from ikbench.kinematics.robots import load_robot
from ikbench.league.queries import RANDOM, query_poses
from ikbench.solvers import Budget, get_solver, seeding
from ikbench.solvers.warmup import warm_up_all
from ikbench.storage.atomic import write_frame
from ikbench.storage.parquet_read import read_parquet

__all__ = ["THROUGHPUT_COLUMNS", "BATCH", "Queries", "measure", "run"]

THROUGHPUT_COLUMNS = ["robot", "method", "workers", "queries", "success_rate", "wall_s",
                      "queries_per_s"]  # fmt: skip
BATCH = "solve_batch"


class Queries:
    """TRAC-IK on the queries as a league shard runs it (same start, hyperparameters, budget and
    per-query generator), everything but the solve calls prepared beforehand and warmed up."""

    def __init__(self, spec: Mapping, queries: pd.DataFrame):
        self.robot = load_robot(spec["robot"])
        self.solver = get_solver(spec["solver"])
        hp = {**spec["hyperparameters"]}
        hp.setdefault("epsilon", float(spec["epsilon"]))
        self.hp, self.epsilon = self.solver.resolve(hp), float(spec["epsilon"])
        self.budget = Budget.from_mapping(spec["budget"])
        lower, upper = np.asarray(self.robot.lower), np.asarray(self.robot.upper)
        start = self.robot.home if spec["start"] == "home" else 0.5 * (lower + upper)
        self.q_start = np.array(start, dtype=np.float64)[None, :]
        self.poses = query_poses(queries)
        self.problems = [PoseProblem.from_config(self.robot, p, spec["objective"])
                         for p in self.poses]  # fmt: skip
        seed = int(spec["master_seed"])
        self.keys = [(seed, f"league:{self.robot.name}:{row.pose}", int(row.run))
                     for row in queries.itertuples(index=False)]  # fmt: skip
        if self.problems:
            warm_up_all(self.problems[0])
            self.solve(0, 1)

    def solve(self, start: int, stop: int) -> list[np.ndarray]:
        """The answers q of queries [start, stop), one call at a time."""
        return [
            self.solver.solve(self.problems[k], self.hp, self.budget,
                              seeding.run_generator(*self.keys[k]),
                              initial_points=self.q_start).q
            for k in range(start, stop)
        ]  # fmt: skip

    def solved(self, start: int, answers: list[np.ndarray]) -> int:
        """How many answers of queries start, start + 1, ... meet epsilon on both axes."""
        count = 0
        for k, q in enumerate(answers, start):
            position, orientation = pose_error.axis_errors(self.poses[k].matrix, self.robot.fk(q))
            count += bool(position <= self.epsilon and orientation <= self.epsilon)
        return count


_WORKER: dict = {}


def _prepare(spec: Mapping, queries: pd.DataFrame) -> None:
    """Pool initializer: the worker's prepared, warmed-up queries."""
    _WORKER["queries"] = Queries(spec, queries)


def _chunk(bounds: tuple[int, int]) -> list[np.ndarray]:
    return _WORKER["queries"].solve(*bounds)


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
    tracik = spec["tracik"]
    random = random.iloc[:n]
    edges = np.linspace(0, n, workers + 1).astype(int)
    chunks = list(zip(edges[:-1], edges[1:], strict=True))
    # fork, before this process runs anything: a spawned child would rerun the job's script
    with multiprocessing.get_context("fork").Pool(
        workers, initializer=_prepare, initargs=(tracik, random)
    ) as pool:
        pool.map(_ready, range(workers), chunksize=1)
        started = time.perf_counter()
        answers = pool.map(_chunk, chunks, chunksize=1)
        wall = time.perf_counter() - started
    local = Queries(tracik, random)
    solved = sum(local.solved(int(a), q) for (a, _), q in zip(chunks, answers, strict=True))
    parallel = _row(tracik, "TRAC-IK", workers, n, solved, wall)
    started = time.perf_counter()
    answers = local.solve(0, n)
    wall = time.perf_counter() - started
    rows = [_row(tracik, "TRAC-IK", 1, n, local.solved(0, answers), wall), parallel]
    T = np.stack([p.matrix for p in local.poses]) if n else np.zeros((0, 4, 4))
    batch_warm_up()
    attempts = int(spec["batch"]["max_attempts"])
    result = solve_batch(T, local.robot, epsilon=local.epsilon, start=tracik["start"],
                         seed=int(tracik["master_seed"]), max_attempts=attempts,
                         workers=workers)  # fmt: skip
    rows.append(_row(tracik, BATCH, result.workers, n, int(result.success.sum()), result.wall_s))
    return pd.DataFrame.from_records(rows, columns=THROUGHPUT_COLUMNS)


def run(spec: Mapping, inputs: Mapping, outputs: Mapping) -> None:
    """Rule league_throughput: TRAC-IK's and solve_batch's throughput on one robot ->
    results/league/<robot>/throughput.parquet. spec: ikbench.league.settings.throughput_spec;
    inputs["queries"]; outputs["throughput"]."""
    write_frame(measure(spec, read_parquet(inputs["queries"])), outputs["throughput"])
