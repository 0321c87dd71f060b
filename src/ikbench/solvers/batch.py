"""Batch IK: M targets in one call, compiled across queries and solved on every core.

    from ikbench import solve_batch
    result = solve_batch(transforms)          # (M, 4, 4) targets, the packaged UR3
    result.q[result.success]                  # (k, n) joint vectors, rad

Each query runs LSQ-LM-jit's method (:mod:`ikbench.solvers.peers.least_squares`: the compiled
Levenberg-Marquardt on the 12-residual and the joint-limit rows, a stalled attempt cut short,
its answer moved into the joint limits by whole turns, success = both per-axis errors <=
``epsilon``) with restarts, entirely in compiled code: attempt 0 starts at ``start``
(default: the nominal configuration midway between the joint limits, TRAC-IK's protocol),
attempts 1..``library_seeds`` at LSQ-LM-jit's restart seeds (the robot's seed library's
configurations nearest the target, :mod:`ikbench.solvers.peers.seed_library`), every later
attempt at a uniform draw within the limits, until a success or ``max_attempts`` attempts (no
time limit: a query's answer never depends on the machine's speed or load). The answer is the
attempt with the smallest largest per-axis error.

Seeds and cores. Query k of a call has index ``first_index + k``; its restarts draw from a
xoshiro256** stream (:mod:`ikbench.solvers._random`) seeded by splitmix64 from (``seed``,
index) alone, so a query's answer depends on its target, its index and the settings, never on
the other queries, the number of workers or the schedule (queries are handed to the workers in
chunks, numba ``prange``). ``solve_batch(T[k:k + 1], first_index=k)`` gives row k of
``solve_batch(T)`` exactly. The first attempt is LSQ-LM-jit's own first attempt from the same
start, and the library attempts are its library attempts, so a query solved by one of them
has the solver's answer bit for bit (only the uniform draws come from other streams).

Bad targets are reported per query, the rest solved: a target with a NaN or inf, a rotation
part that is not a rotation (max |R^T R - I| > 1e-6 or det R < 0) or a bottom row other than
[0, 0, 0, 1] gets status "invalid" (q NaN, message saying what is wrong); an unreachable target
ends "unsolved" after ``max_attempts`` with its best errors.
"""

from __future__ import annotations

import math
import os
import time
from collections.abc import Mapping

import numba
import numpy as np
from numba import njit, prange

from ikbench.kinematics import chain_kernels, linalg_kernels
from ikbench.kinematics.robot import DHRobot
from ikbench.solvers import _random
from ikbench.solvers._clock import monotonic_ns
from ikbench.solvers.batch_targets import (
    STATUS,
    BatchResult,
    as_transforms,
    batch_result,
    check_targets,
    packaged_robot,
    positive_int,
    start_configuration,
)
from ikbench.solvers.peers import _restarts
from ikbench.solvers.peers.least_squares import (
    LIMIT_STALL_STEPS,
    LIMIT_WEIGHT,
    STALL_STEPS,
    compiled_lm,
    into_limits_inplace,
)
from ikbench.solvers.peers.seed_library import DIVERSITY, LIBRARY_SEEDS, library_for, library_seeds

__all__ = ["BatchResult", "solve_batch", "as_transforms", "warm_up", "STATUS"]

CHUNK = 16  # queries handed to a worker at a time
_GOLDEN = np.uint64(0x9E3779B97F4A7C15)


# ---------------------------------------------------------------------------- targets


# ---------------------------------------------------------------------------- kernels
@njit(cache=True, inline="always")
def _splitmix64(x):
    """(next state, output) of splitmix64 (Vigna 2015), uint64."""
    x = x + _GOLDEN
    z = x
    z = (z ^ (z >> np.uint64(30))) * np.uint64(0xBF58476D1CE4E5B9)
    z = (z ^ (z >> np.uint64(27))) * np.uint64(0x94D049BB133111EB)
    return x, z ^ (z >> np.uint64(31))


@njit(cache=True)
def seed_stream(seed, index, state):
    """The xoshiro256** state (4,) of query ``index`` under ``seed`` (uint64 both): four
    splitmix64 outputs from splitmix64(seed) + index."""
    x, mixed = _splitmix64(seed)
    x = mixed + index
    nonzero = False
    for k in range(4):
        x, state[k] = _splitmix64(x)
        nonzero = nonzero or state[k] != np.uint64(0)
    if not nonzero:
        state[0] = np.uint64(1)


@njit(cache=True)
def _solve_query(
    p_target, R_target, q_start, lower, upper, codes, axes, origins, tip, tolerance,
    max_iterations, limit_weight, stall_steps, limit_stall_steps, epsilon, max_attempts, seed,
    index, library, seeds, q_best,
):  # fmt: skip
    """One query (module docstring) into q_best (n,); ``library`` is the seed library's
    :meth:`~ikbench.solvers.peers.seed_library.SeedLibrary.lookup_args`, ``seeds`` (m, n)
    scratch for its seeds (m = 0: none); returns (attempts, evaluations, position error m,
    orientation error rad) of the answer."""
    n = q_start.shape[0]
    state = np.empty(4, dtype=np.uint64)
    seed_stream(seed, index, state)
    q, T, J = np.empty(n), np.empty((4, 4)), np.empty((6, n))
    T_d = _restarts.target_frame(p_target, R_target)
    best, best_position, best_orientation = np.inf, np.inf, np.inf
    evaluations, attempts, found = 0, 0, -1
    q_best[:] = q_start
    for k in range(max_attempts):
        if k == 1 and seeds.shape[0] > 0:
            found = library_seeds(p_target, R_target, *library, lower, upper, DIVERSITY, seeds)
        if k == 0:
            q[:] = q_start
        elif k <= found:
            q[:] = seeds[k - 1]
        else:
            for i in range(n):
                q[i] = lower[i] + (upper[i] - lower[i]) * _random.uniform(state)
        evaluations += compiled_lm(q, codes, axes, origins, tip, p_target, R_target, tolerance,
                                   max_iterations, lower, upper, limit_weight,
                                   stall_steps, limit_stall_steps)  # fmt: skip
        into_limits_inplace(q, lower, upper)
        position, orientation = _restarts._axis_errors(q, codes, axes, origins, tip, T_d, T, J)
        evaluations += 1
        attempts += 1
        error = max(position, orientation)
        if error < best:
            best, best_position, best_orientation = error, position, orientation
            q_best[:] = q
        if position <= epsilon and orientation <= epsilon:
            break
    return attempts, evaluations, best_position, best_orientation


@njit(cache=True, parallel=True)
def _solve_all(
    T, valid, q_start, lower, upper, codes, axes, origins, tip, tolerance, max_iterations,
    limit_weight, stall_steps, limit_stall_steps, epsilon, max_attempts, seed, first_index,
    library, library_size,
    q_out, errors_out, counts_out, seconds_out,
):  # fmt: skip
    """Every valid query i of the targets T (M, 4, 4), in parallel; ``library`` as
    :func:`_solve_query` takes it and ``library_size`` its seeds per query; q_out (M, n),
    errors_out (M, 2) = [position m, orientation rad], counts_out (M, 2) = [attempts,
    evaluations], seconds_out (M,)."""
    for i in prange(T.shape[0]):
        if not valid[i]:
            continue
        started = monotonic_ns()
        seeds = np.empty((library_size, q_start.shape[0]))
        p_target, R_target = np.empty(3), np.empty(9)
        for r in range(3):
            p_target[r] = T[i, r, 3]
            for c in range(3):
                R_target[3 * r + c] = T[i, r, c]
        attempts, evaluations, position, orientation = _solve_query(
            p_target, R_target, q_start, lower, upper, codes, axes, origins, tip, tolerance,
            max_iterations, limit_weight, stall_steps, limit_stall_steps, epsilon, max_attempts,
            seed, np.uint64(first_index + i), library, seeds, q_out[i],
        )  # fmt: skip
        errors_out[i, 0] = position
        errors_out[i, 1] = orientation
        counts_out[i, 0] = attempts
        counts_out[i, 1] = evaluations
        seconds_out[i] = 1e-9 * (monotonic_ns() - started)


# ---------------------------------------------------------------------------- the call


def solve_batch(
    targets,
    robot: DHRobot | None = None,
    *,
    epsilon: float = 1e-5,
    start=None,
    seed: int = 0,
    max_attempts: int = 100,
    solver_tolerance: float = 1e-10,
    max_iterations: int = 50,
    limit_weight: float = LIMIT_WEIGHT,
    stall_steps: int = STALL_STEPS,
    limit_stall_steps: int = LIMIT_STALL_STEPS,
    library_seeds: int = LIBRARY_SEEDS,
    workers: int | None = None,
    first_index: int = 0,
    method: str = "lm",
    solver: str | None = None,
    budget: Mapping | None = None,
    hyperparameters: Mapping | None = None,
    objective: Mapping | None = None,
) -> BatchResult:
    """Solve every target (module docstring) and report each query.

    Args:
        targets: (M, 4, 4) transforms or (M, 6) [x, y, z, rx, ry, rz] rows (m, rad).
        robot: the arm (default: the packaged UR3).
        epsilon: success when both per-axis errors are <= epsilon (m and rad).
        start: attempt 0's configuration: None or "nominal" (midway between the limits),
            "home", or n joint values (rad, clipped into the limits).
        seed, first_index: the restart streams' seed and the first query's index (uint64).
        max_attempts: attempts per query (1 = no restarts).
        solver_tolerance, max_iterations, limit_weight, stall_steps, limit_stall_steps: one LM
            attempt's settings (LSQ-LM-jit's, with its defaults: the joint-limit rows' weight,
            0 = none, the stall window in accepted steps, 0 = never, and the window while a
            joint is beyond its limits, 0 = stall_steps).
        library_seeds: restarts from the seed library before the uniform draws (LSQ-LM-jit's
            ``library_seeds``; 0 = uniform draws only).
        workers: cores (numba threads; default all of numba's).
        method: "lm" (the module docstring) or "analytic": a UR-type arm's compiled closed form,
            the exact solution nearest ``start`` (:mod:`ikbench.solvers.analytic_batch`; the
            restart and LM settings then do not apply).
        solver, budget, hyperparameters, objective: any registered solver (built-in or a
            plugin's) instead, run on one target at a time with that budget, hyperparameters
            and objective (:mod:`ikbench.solvers.batch_solver`; method, restarts, LM settings
            and workers then do not apply).
    """
    if solver is not None and method != "lm":
        raise ValueError(f"give method or solver, not both (method {method!r}, solver {solver!r})")
    if method == "analytic":
        from ikbench.solvers.analytic_batch import solve_analytic

        return solve_analytic(targets, robot, epsilon=epsilon, start=start, workers=workers,
                              first_index=first_index)  # fmt: skip
    if method != "lm":
        raise ValueError(f"method must be 'lm' or 'analytic', got {method!r}")
    called = time.perf_counter()
    robot = packaged_robot() if robot is None else robot
    if not (isinstance(epsilon, int | float) and 0 < epsilon < math.inf):
        raise ValueError(f"epsilon must be a finite number > 0, got {epsilon!r}")
    if not (isinstance(solver_tolerance, int | float) and 0 < solver_tolerance < math.inf):
        raise ValueError(f"solver_tolerance must be a finite number > 0, got {solver_tolerance!r}")
    max_attempts = positive_int("max_attempts", max_attempts)
    max_iterations = positive_int("max_iterations", max_iterations)
    if not (isinstance(limit_weight, int | float) and 0 <= limit_weight < math.inf):
        raise ValueError(f"limit_weight must be a finite number >= 0, got {limit_weight!r}")
    for key, value in (("stall_steps", stall_steps), ("limit_stall_steps", limit_stall_steps),
                       ("library_seeds", library_seeds)):  # fmt: skip
        if isinstance(value, bool) or int(value) != value or value < 0:
            raise ValueError(f"{key} must be an integer >= 0, got {value!r}")
    workers = numba.config.NUMBA_NUM_THREADS if workers is None else workers
    workers = min(positive_int("workers", workers), numba.config.NUMBA_NUM_THREADS)
    if (
        int(seed) != seed
        or not 0 <= seed < 2**64
        or int(first_index) != first_index
        or not (0 <= first_index < 2**63)
    ):
        raise ValueError(f"seed and first_index must be integers >= 0, got {seed!r}, "
                         f"{first_index!r}")  # fmt: skip
    T = as_transforms(targets)
    messages = check_targets(T)
    if solver is not None:
        from ikbench.solvers.batch_solver import solve_each

        return solve_each(T, messages, robot, solver, epsilon=float(epsilon), seed=int(seed),
                          first_index=int(first_index), start=start, budget=budget,
                          hyperparameters=hyperparameters, objective=objective)  # fmt: skip
    valid = messages == ""
    M, n = T.shape[0], robot.n_joints
    lower, upper = (linalg_kernels.kernel_array(x) for x in (robot.lower, robot.upper))
    q_out = np.full((M, n), np.nan)
    errors, counts = np.full((M, 2), np.nan), np.zeros((M, 2), dtype=np.int64)
    seconds = np.zeros(M)
    library = library_for(robot).lookup_args
    previous = numba.get_num_threads()
    numba.set_num_threads(workers)
    try:
        with numba.parallel_chunksize(CHUNK):
            _solve_all(T, valid, start_configuration(robot, start), lower, upper,
                       *chain_kernels.chain_arrays(robot), float(solver_tolerance), max_iterations,
                       float(limit_weight), int(stall_steps), int(limit_stall_steps),
                       float(epsilon), max_attempts,
                       np.uint64(seed), np.uint64(first_index), library, int(library_seeds),
                       q_out, errors, counts, seconds)  # fmt: skip
    finally:
        numba.set_num_threads(previous)
    return batch_result(q_out, errors, valid, epsilon, attempts=counts[:, 0],
                        evaluations=counts[:, 1], seconds=seconds, messages=messages,
                        first_index=first_index, called=called, workers=workers)  # fmt: skip


def warm_up() -> None:
    """Compile (or load from numba's cache) the batch kernels outside any timing."""
    robot = DHRobot(a=[0.1, 0.1], alpha=[0.0, 0.0], d=[0.0, 0.0], lower=[-3.0] * 2,
                    upper=[3.0] * 2, home=[0.1, 0.2], name="warm-up")  # fmt: skip
    solve_batch(np.eye(4)[None], robot, max_attempts=2, max_iterations=2, workers=1)
    if os.cpu_count() and os.cpu_count() > 1:
        solve_batch(np.eye(4)[None], robot, max_attempts=2, max_iterations=2)
