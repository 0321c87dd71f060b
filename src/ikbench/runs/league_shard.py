"""One league shard: a solver on a range of the paired queries.

Every query is solved from the league's start configuration (``start``: "nominal" = midway
between the joint limits, TRAC-IK's protocol, or "home"), passed as ``initial_points`` (the
warm start of :mod:`ikbench.solvers.base`), under ``Budget(time_limit=time_limit_s)``, with the
generator ``seeding.run_generator(master_seed, "league:<robot>:<pose>", run)`` (the same for
every solver on that robot: paired queries, common random numbers). A solver with an
``epsilon`` hyperparameter (TRAC-IK, LSQ-LM, LSQ-LM-jit, LM-restarts) stops at the league's
``epsilon`` unless its entry sets another. Python's garbage collector is paused during each
solve (it runs between queries), so that a collection of the process's heap is never charged to
a solver. Success is judged here, the same way for every solver: both per-axis errors
(:func:`ikbench.kinematics.pose_error.axis_errors`) of the answer <= ``epsilon``.

Row columns (:data:`RUN_COLUMNS`): robot (its registry name), solver, set, pose, run, query
(index in the solver's list), success, time_s (wall time of the whole ``solver.solve`` call),
search_s (the search alone, as the solver reports it), evaluations (NaN where the solver does
not count them), iterations, stop_reason, position_error_m, orientation_error_rad (per-axis
maxima), f_pose, load_1min (the machine's 1-minute load average when the shard started: times
depend on it), and how usable the answer q is on a redundant arm (where a pose has infinitely
many solutions): start_distance (the Euclidean norm of q - q_start, rad; m for prismatic
joints) and centre_distance (the largest |q_i - c_i| / h_i over the joints, c the joint-limit
centre and h the half range: 0 at the centre, 1 on a limit).

The jobs: :mod:`ikbench.jobs.league_queries`, :mod:`ikbench.jobs.league_shard` and
:mod:`ikbench.jobs.league_gather`.
"""

from __future__ import annotations

import gc
import logging
import math
import os
from collections.abc import Mapping

import numpy as np
import pandas as pd

from ikbench.kinematics import pose_error
from ikbench.kinematics.objective import PoseProblem
from ikbench.kinematics.robots import load_robot
from ikbench.runs import seeding
from ikbench.runs.league_queries import RANDOM, query_poses
from ikbench.runs.redundancy import solution_distances
from ikbench.runs.warmup import warm_up_all
from ikbench.solvers import Budget, get_solver

__all__ = ["RUN_COLUMNS", "solver_queries", "solve_queries"]

log = logging.getLogger("ikbench.analysis.league")

RUN_COLUMNS = [
    "robot", "solver", "set", "pose", "run", "query", "success", "time_s", "search_s",
    "evaluations", "iterations", "stop_reason", "position_error_m", "orientation_error_rad",
    "f_pose", "load_1min", "start_distance", "centre_distance",
]  # fmt: skip


def solver_queries(queries: pd.DataFrame, random_queries: int) -> pd.DataFrame:
    """The solver's query list: every non-random query, then its first random ones."""
    random = queries["set"] == RANDOM
    chosen = queries[~random.to_numpy()]
    return pd.concat([chosen, queries[random.to_numpy()].iloc[:random_queries]], ignore_index=True)


def _start(spec: Mapping, robot) -> np.ndarray:
    if spec["start"] == "home":
        return np.array(robot.home, dtype=np.float64)
    return 0.5 * (np.asarray(robot.lower) + np.asarray(robot.upper))


def solve_queries(spec: Mapping, queries: pd.DataFrame, progress_every: int = 0) -> pd.DataFrame:
    """Rows of the shard spec's queries [start, stop) (module docstring)."""
    robot = load_robot(spec["robot"])
    start, stop = spec["queries"]
    chosen = solver_queries(queries, int(spec["random_queries"])).iloc[start:stop]
    solver = get_solver(spec["solver"])
    hp = dict(spec["hyperparameters"])
    if "epsilon" in solver.defaults:
        hp.setdefault("epsilon", float(spec["epsilon"]))
    hp = solver.resolve(hp)
    budget = Budget(**spec["budget"])
    q_start = _start(spec, robot)[None, :]
    epsilon = float(spec["epsilon"])
    poses = query_poses(chosen)
    load = os.getloadavg()[0] if hasattr(os, "getloadavg") else math.nan
    rows = []
    for k, (row, pose) in enumerate(zip(chosen.itertuples(index=False), poses, strict=True)):
        problem = PoseProblem.from_config(robot, pose, spec["objective"])
        if k == 0:  # kernels, caches (TRAC-IK's chain) and first calls: outside any timing
            warm_up_all(problem)
            solver.solve(problem, hp, budget, seeding.run_generator(0, "warm-up", 0),
                         initial_points=q_start)  # fmt: skip
            gc.collect()
            gc.freeze()  # the modules' objects: never scanned again
        key = f"league:{robot.name}:{row.pose}"
        rng = seeding.run_generator(int(spec["master_seed"]), key, int(row.run))
        gc.disable()
        try:
            result = solver.solve(problem, hp, budget, rng, initial_points=q_start)
        finally:
            gc.enable()
        position, orientation = pose_error.axis_errors(pose.matrix, robot.fk(result.q))
        counted = result.info.get("evaluations_counted", True)
        from_start, from_centre = solution_distances(result.q, q_start, robot.lower, robot.upper)
        rows.append({
            "robot": str(robot.name), "solver": solver.name, "set": row.set, "pose": row.pose,
            "run": int(row.run), "query": start + k,
            "success": bool(position <= epsilon and orientation <= epsilon),
            "time_s": float(result.time_s), "search_s": float(result.search_s),
            "evaluations": float(result.evaluations) if counted else math.nan,
            "iterations": int(result.iterations), "stop_reason": result.stop_reason,
            "position_error_m": float(position), "orientation_error_rad": float(orientation),
            "f_pose": float(result.f_pose), "load_1min": load,
            "start_distance": from_start, "centre_distance": from_centre,
        })  # fmt: skip
        if progress_every and (k + 1) % progress_every == 0:
            log.info("%s: %d / %d queries", solver.name, k + 1, len(chosen))
    return pd.DataFrame.from_records(rows, columns=RUN_COLUMNS)
