"""``solve_batch(targets, solver=NAME)``: any registered solver, built-in or from a plugin
(:mod:`ikbench.solvers.plugins`), over many targets, one target at a time in this process.

The compiled batch path (:mod:`ikbench.solvers.batch`) runs LSQ-LM-jit's method inside one
numba call; a solver written in Python (a metaheuristic, a plugin, a peer) cannot enter it. Here
each valid target becomes a :class:`~ikbench.kinematics.objective.PoseProblem` with the given
objective, and the solver runs once on it with the given hyperparameters and budget, warm-started
at ``start``. Query k's random stream is ``seeding.run_generator(seed, "batch", first_index +
k)``: its answer depends on its target, its index and the settings only, so
``solve_batch(T[k:k + 1], first_index=k, solver=NAME)`` gives row k of ``solve_batch(T,
solver=NAME)`` exactly. Success is ikbench's per-axis test on ikbench's FK (both errors <=
``epsilon``), never the solver's own flag; ``attempts`` is 1 (a solver's restarts are its own)
and ``evaluations`` the solver's count.
"""

from __future__ import annotations

import time
from collections.abc import Mapping

import numpy as np

from ikbench.config import schema_default
from ikbench.kinematics import pose_error
from ikbench.kinematics.objective import PoseProblem
from ikbench.kinematics.pose import Pose
from ikbench.solvers import seeding
from ikbench.solvers.base import Budget
from ikbench.solvers.batch_targets import BatchResult, batch_result, start_configuration
from ikbench.solvers.registry import get_solver
from ikbench.solvers.warmup import warm_up_solver

__all__ = ["STREAM", "default_budget", "solve_each"]

STREAM = "batch"  # the pose key of the queries' random streams (seeding.run_generator)


def default_budget() -> Budget:
    """The paper protocol's budget from the config schema (N 30, T_max 500, stagnation 300)."""
    keys = ("population", "max_iterations", "stagnation")
    return Budget.from_mapping({key: schema_default("protocol", key) for key in keys})


def solve_each(T: np.ndarray, messages: np.ndarray, robot, solver_name: str, *, epsilon: float,
               seed: int, first_index: int, start, budget: Mapping | None = None,
               hyperparameters: Mapping | None = None,
               objective: Mapping | None = None) -> BatchResult:  # fmt: skip
    """Solve the (M, 4, 4) transforms ``T`` whose ``messages`` entry is "" (the others stay
    "invalid"), one at a time with solver ``solver_name`` (ValueError naming it if unknown);
    ``budget`` / ``hyperparameters`` / ``objective``: a job spec's mappings (defaults: the
    schema's protocol budget, the solver's defaults, the plain objective)."""
    called = time.perf_counter()
    solver = get_solver(solver_name)
    hp = solver.resolve(dict(hyperparameters or {}))
    plan = default_budget() if budget is None else Budget.from_mapping(budget)
    objective = dict(objective or {})
    q_start = start_configuration(robot, start)[None, :]
    M, n = T.shape[0], robot.n_joints
    q = np.full((M, n), np.nan)
    errors = np.full((M, 2), np.nan)
    evaluations, seconds = np.zeros(M, dtype=np.int64), np.zeros(M)
    valid = messages == ""
    warmed = False
    for k in np.flatnonzero(valid):
        problem = PoseProblem.from_config(
            robot, Pose.from_transform(f"target {k}", T[k]), objective
        )
        if not warmed:  # kernels and caches: outside every query's time
            warm_up_solver(solver, problem)
            warmed = True
        rng = seeding.run_generator(int(seed), STREAM, int(first_index) + int(k))
        result = solver.solve(problem, hp, plan, rng, initial_points=q_start)
        q[k], evaluations[k], seconds[k] = result.q, result.evaluations, result.time_s
    if valid.any():
        rows = np.flatnonzero(valid)
        errors[rows] = pose_error.axis_errors(T[rows], robot.fk(q[rows])).reshape(-1, 2)
    return batch_result(q, errors, valid, epsilon, attempts=valid.astype(np.int64),
                        evaluations=evaluations, seconds=seconds, messages=messages,
                        first_index=first_index, called=called, workers=1)  # fmt: skip
