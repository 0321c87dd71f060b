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
(:func:`ikbench.kinematics.pose_error.axis_errors`) of the answer <= ``epsilon``. A peer whose
library cannot load the robot (:class:`~ikbench.solvers.peers._loading.CannotLoadError`, raised by
the untimed first call) solves nothing: every row of its shard says ``cannot load: <reason>`` in
stop_reason (:func:`unloaded_rows`), and the league page shows that reason instead of a rate.

Row columns (:data:`RUN_COLUMNS`): robot (its registry name), solver, set, pose, run, query
(index in the solver's list), success, time_s (wall time of the whole ``solver.solve`` call),
search_s (the search alone, as the solver reports it), evaluations (NaN where the solver does
not count them), iterations, stop_reason, position_error_m, orientation_error_rad (per-axis
maxima), f_pose, load_1min (the machine's 1-minute load average when the shard started: times
depend on it), and how usable the answer q is on a redundant arm (where a pose has infinitely
many solutions): start_distance (the Euclidean norm of q - q_start, rad; m for prismatic
joints) and centre_distance (the largest |q_i - c_i| / h_i over the joints, c the joint-limit
centre and h the half range: 0 at the centre, 1 on a limit).

The jobs: :func:`ikbench.league.queries.run`, :func:`run` (rule league_shard) and
:func:`ikbench.league.collect.run`.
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
from ikbench.kinematics.objective import Penalty, PoseProblem, Residual
from ikbench.kinematics.robots import load_robot
from ikbench.league.queries import RANDOM, query_poses
from ikbench.paper.redundancy import solution_distances
from ikbench.solvers import Budget, get_solver, seeding
from ikbench.solvers.peers._loading import CannotLoadError
from ikbench.solvers.warmup import warm_up_solver
from ikbench.storage.atomic import write_frame
from ikbench.storage.parquet_read import read_parquet

__all__ = ["RUN_COLUMNS", "CANNOT_LOAD", "league_start", "solver_queries", "solve_queries",
           "unloaded_rows", "run"]  # fmt: skip

log = logging.getLogger("ikbench.league")

RUN_COLUMNS = [
    "robot", "solver", "set", "pose", "run", "query", "success", "time_s", "search_s",
    "evaluations", "iterations", "stop_reason", "position_error_m", "orientation_error_rad",
    "f_pose", "load_1min", "start_distance", "centre_distance",
]  # fmt: skip
CANNOT_LOAD = "cannot load: "  # stop_reason prefix of a solver that cannot load the robot


def solver_queries(queries: pd.DataFrame, random_queries: int) -> pd.DataFrame:
    """The solver's query list: every non-random query, then its first random ones."""
    random = queries["set"] == RANDOM
    chosen = queries[~random.to_numpy()]
    return pd.concat([chosen, queries[random.to_numpy()].iloc[:random_queries]], ignore_index=True)


def league_start(spec: Mapping, robot) -> np.ndarray:
    """The start (n,) rad of every query of a shard spec: the robot's home (``start: home``)
    or the middle of its joint limits (``start: nominal``)."""
    if spec["start"] == "home":
        return np.array(robot.home, dtype=np.float64)
    return 0.5 * (np.asarray(robot.lower) + np.asarray(robot.upper))


def _problems(robot, poses, objective: Mapping):
    """A :class:`PoseProblem` per pose, the objective's penalty and residual read once."""
    penalty, residual = Penalty.from_config(objective), Residual.from_config(objective)
    return (PoseProblem(robot, pose, penalty, residual) for pose in poses)


def _targets(poses) -> np.ndarray:
    """The poses' matrices, shape (m, 4, 4)."""
    T = np.zeros((len(poses), 4, 4))
    T[:, 3, 3] = 1.0
    for k, pose in enumerate(poses):
        T[k, :3, :3], T[k, :3, 3] = pose.rotation, pose.position
    return T


def unloaded_rows(robot: str, solver: str, chosen: pd.DataFrame, start: int, load: float,
                  reason: str) -> pd.DataFrame:  # fmt: skip
    """The rows of a solver that cannot load the robot: one per query, stop_reason
    :data:`CANNOT_LOAD` + the reason, success False and every measured column NaN (no query was
    solved: the league reports the reason, never a success rate)."""
    m = len(chosen)
    frame = pd.DataFrame({
        "robot": robot, "solver": solver, "set": chosen["set"].to_numpy(dtype=object),
        "pose": chosen["pose"].tolist(), "run": [int(r) for r in chosen["run"]],
        "query": np.arange(start, start + m), "success": np.zeros(m, dtype=bool),
        "iterations": np.zeros(m, dtype=np.int64), "stop_reason": CANNOT_LOAD + reason,
        "load_1min": load,
    })  # fmt: skip
    for column in RUN_COLUMNS:
        if column not in frame:
            frame[column] = np.nan
    return frame[RUN_COLUMNS]


def solve_queries(spec: Mapping, queries: pd.DataFrame, progress_every: int = 0) -> pd.DataFrame:
    """Rows of the shard spec's queries [start, stop) (module docstring).

    Only the solve calls run one query at a time; the answers' errors (one batched FK and
    :func:`pose_error.axis_errors` call) and the frame (built from columns) are computed once
    for the whole shard, so the harness around a sub-millisecond solve stays small."""
    robot = load_robot(spec["robot"])
    start, stop = spec["queries"]
    chosen = solver_queries(queries, int(spec["random_queries"])).iloc[start:stop]
    solver = get_solver(spec["solver"])
    hp = dict(spec["hyperparameters"])
    if "epsilon" in solver.defaults:
        hp.setdefault("epsilon", float(spec["epsilon"]))
    hp = solver.resolve(hp)
    budget = Budget.from_mapping(spec["budget"])
    q_start = league_start(spec, robot)[None, :]
    epsilon = float(spec["epsilon"])
    master_seed = int(spec["master_seed"])
    poses = query_poses(chosen)
    names, runs = chosen["pose"].tolist(), [int(r) for r in chosen["run"]]
    load = os.getloadavg()[0] if hasattr(os, "getloadavg") else math.nan
    m = len(poses)
    q = np.empty((m, robot.n_joints))
    columns = {name: np.empty(m) for name in ("time_s", "search_s", "evaluations", "f_pose")}
    iterations, stop_reasons = np.empty(m, dtype=np.int64), [""] * m
    for k, problem in enumerate(_problems(robot, poses, spec["objective"])):
        if k == 0:  # kernels, caches (TRAC-IK's chain) and first calls: outside any timing
            warm_up_solver(solver, problem)
            try:  # a peer's library loads its model of the robot here
                solver.solve(problem, hp, budget, seeding.run_generator(0, "warm-up", 0),
                             initial_points=q_start)  # fmt: skip
            except CannotLoadError as exc:
                log.warning("%s cannot load %s: %s", solver.name, robot.name, exc)
                return unloaded_rows(robot.name, solver.name, chosen, start, load, str(exc))
            gc.collect()
            gc.freeze()  # the modules' objects: never scanned again
        rng = seeding.run_generator(master_seed, f"league:{robot.name}:{names[k]}", runs[k])
        gc.disable()
        try:
            result = solver.solve(problem, hp, budget, rng, initial_points=q_start)
        finally:
            gc.enable()
        q[k] = result.q
        columns["time_s"][k], columns["search_s"][k] = result.time_s, result.search_s
        counted = result.info.get("evaluations_counted", True)
        columns["evaluations"][k] = result.evaluations if counted else math.nan
        columns["f_pose"][k] = result.f_pose
        iterations[k], stop_reasons[k] = result.iterations, result.stop_reason
        if progress_every and (k + 1) % progress_every == 0:
            log.info("%s: %d / %d queries", solver.name, k + 1, m)
    errors = pose_error.axis_errors(_targets(poses), robot.fk(q)).reshape(m, 2)
    distances = [solution_distances(x, q_start, robot.lower, robot.upper) for x in q]
    frame = pd.DataFrame({
        "robot": str(robot.name), "solver": solver.name,
        "set": chosen["set"].to_numpy(dtype=object), "pose": names, "run": runs,
        "query": np.arange(start, start + m),
        "success": (errors[:, 0] <= epsilon) & (errors[:, 1] <= epsilon),
        **columns, "iterations": iterations, "stop_reason": stop_reasons,
        "position_error_m": errors[:, 0], "orientation_error_rad": errors[:, 1],
        "load_1min": load,
        "start_distance": [d[0] for d in distances], "centre_distance": [d[1] for d in distances],
    })  # fmt: skip
    return frame[RUN_COLUMNS]


PROGRESS_EVERY = 1000  # queries between progress lines (a league shard is long and fast)


def run(spec: Mapping, inputs: Mapping, outputs: Mapping) -> None:
    """Rule league_shard: one solver on one range of a robot's queries. spec:
    ikbench.league.settings.shard_spec; inputs["queries"]; outputs["shard"]."""
    queries = read_parquet(inputs["queries"])
    write_frame(solve_queries(spec, queries, PROGRESS_EVERY), outputs["shard"])
