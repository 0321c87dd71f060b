"""Batch closed-form IK of a UR-type arm: M targets in one compiled call, on every core.

    from ikbench import solve_batch
    result = solve_batch(transforms, method="analytic")   # the exact solution nearest the start
    every = all_solutions(transforms)                      # every exact solution of each target

Each query runs the compiled closed form (:func:`ikbench.kinematics.analytic_kernels.ur_solutions`,
the solutions of :func:`ikbench.kinematics.analytic.analytic_solutions`: every one within the
joint limits, distinct, in that module's order). :func:`solve_analytic` (``solve_batch(...,
method="analytic")``) answers, per query, the solution nearest to ``start`` in wrapped joint
distance (the first of equals), judged as ``solve_batch`` judges its answers (both per-axis
errors <= ``epsilon``, on our FK); its :class:`~ikbench.solvers.batch.BatchResult` has
``attempts`` 1 and ``evaluations`` = the number of exact solutions of a valid target. An
unreachable target (no exact solution within the limits) is "unsolved" with q and its errors
NaN and the message "unreachable: ...". Invalid targets are reported as ``solve_batch`` reports
them. :func:`all_solutions` returns every solution with its branch label. A query's answer
depends on its target and ``start`` alone (no random numbers), so the workers never change it.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass

import numba
import numpy as np
from numba import njit, prange

from ikbench.kinematics import chain_kernels
from ikbench.kinematics.analytic_kernels import (
    BRANCH_LABELS,
    MAX_SOLUTIONS,
    _nearest_row,
    _unique_solutions,
    ur_arrays,
    ur_solutions,
)
from ikbench.solvers._clock import monotonic_ns
from ikbench.solvers.batch_targets import (
    as_transforms,
    batch_result,
    check_targets,
    packaged_robot,
    positive_int,
    start_configuration,
)
from ikbench.solvers.peers._restarts import _axis_errors

__all__ = ["AllSolutions", "all_solutions", "solve_analytic", "warm_up"]

UNREACHABLE = "unreachable: no exact solution within the joint limits"


@dataclass(frozen=True)
class AllSolutions:
    """Every exact solution of M targets: ``q`` (M, 8, 6) rad (the first ``count[m]`` rows of
    target m, NaN after them), ``count`` (M,) int (0: unreachable or invalid), ``branch`` (M, 8)
    str (labels of :mod:`ikbench.kinematics.analytic`, "" after the solutions), ``message``
    (M,) str ("" unless the target is invalid)."""

    q: np.ndarray
    count: np.ndarray
    branch: np.ndarray
    message: np.ndarray


@njit(cache=True, parallel=True)
def _solve_all(
    T, valid, q_start, geometry, lower, upper, codes, axes, origins, tip, labels, Q_out,
    branches_out, counts_out, q_out, errors_out, seconds_out,
):  # fmt: skip
    """Every valid target i of T (M, 4, 4), in parallel: its solutions into Q_out (M, 8, 6)
    and, with ``labels``, their branch codes into branches_out (M, 8), their number into
    counts_out (M,), the one nearest q_start (6,)
    into q_out (M, 6) with its [position m, orientation rad] per-axis errors into errors_out
    (M, 2) (left as they are for an unreachable target), the query's time into seconds_out."""
    for i in prange(T.shape[0]):
        if not valid[i]:
            continue
        started = monotonic_ns()
        if labels:
            count = ur_solutions(geometry, lower, upper, T[i], Q_out[i], branches_out[i])
        else:
            count = _unique_solutions(geometry, lower, upper, T[i], Q_out[i])
        counts_out[i] = count
        Q_out[i, count:, :] = np.nan  # rows past the count held candidates dropped as duplicates
        best, _ = _nearest_row(Q_out[i], count, q_start, False)
        if best >= 0:
            q_out[i, :] = Q_out[i, best]
            scratch_T, scratch_J = np.empty((4, 4)), np.empty((6, 6))
            position, orientation = _axis_errors(q_out[i], codes, axes, origins, tip, T[i],
                                                 scratch_T, scratch_J)  # fmt: skip
            errors_out[i, 0] = position
            errors_out[i, 1] = orientation
        seconds_out[i] = 1e-9 * (monotonic_ns() - started)


def _run(T: np.ndarray, robot, q_start: np.ndarray, workers: int, labels: bool) -> dict:
    """The kernel's outputs on the checked targets T (M, 4, 4) (kernel arrays) of ``robot``
    (the branch codes only with ``labels``)."""

    geometry, lower, upper = ur_arrays(robot)
    messages = check_targets(T)
    valid = messages == ""
    M = T.shape[0]
    out = {
        "Q": np.full((M, MAX_SOLUTIONS, 6), np.nan),
        "branches": np.full((M, MAX_SOLUTIONS), -1, dtype=np.int64),
        "count": np.zeros(M, dtype=np.int64),
        "q": np.full((M, 6), np.nan),
        "errors": np.full((M, 2), np.nan),
        "seconds": np.zeros(M),
        "messages": messages,
        "valid": valid,
    }
    previous = numba.get_num_threads()
    numba.set_num_threads(workers)
    try:
        _solve_all(T, valid, q_start, geometry, lower, upper, *chain_kernels.chain_arrays(robot),
                   labels, out["Q"], out["branches"], out["count"], out["q"], out["errors"],
                   out["seconds"])  # fmt: skip
    finally:
        numba.set_num_threads(previous)
    return out


def _workers(workers) -> int:

    workers = numba.config.NUMBA_NUM_THREADS if workers is None else workers
    return min(positive_int("workers", workers), numba.config.NUMBA_NUM_THREADS)


def all_solutions(targets, robot=None, *, workers: int | None = None) -> AllSolutions:
    """Every exact solution (module docstring) of each target: (M, 4, 4) transforms or (M, 6)
    [x, y, z, rx, ry, rz] rows (m, rad); ``robot`` a UR-type arm (default the packaged UR3;
    NotAnalyticError, a ValueError, for any other arm); ``workers`` cores (default all)."""

    robot = packaged_robot() if robot is None else robot
    ur_arrays(robot)  # NotAnalyticError before any work
    out = _run(as_transforms(targets), robot, np.zeros(6), _workers(workers), True)
    labels = np.array(BRANCH_LABELS + ("",), dtype=object)
    return AllSolutions(q=out["Q"], count=out["count"], branch=labels[out["branches"]],
                        message=out["messages"])  # fmt: skip


def solve_analytic(
    targets, robot=None, *, epsilon: float = 1e-5, start=None, workers: int | None = None,
    first_index: int = 0,
):  # fmt: skip
    """``solve_batch(..., method="analytic")`` (module docstring): arguments as there (``start``
    "nominal" (default), "home" or 6 joint values, rad); a UR-type ``robot`` only."""

    called = time.perf_counter()
    robot = packaged_robot() if robot is None else robot
    ur_arrays(robot)  # NotAnalyticError before any work
    if not (isinstance(epsilon, int | float) and 0 < epsilon < math.inf):
        raise ValueError(f"epsilon must be a finite number > 0, got {epsilon!r}")
    if int(first_index) != first_index or not 0 <= first_index < 2**63:
        raise ValueError(f"first_index must be an integer >= 0, got {first_index!r}")
    workers = _workers(workers)
    out = _run(as_transforms(targets), robot, start_configuration(robot, start), workers, False)
    valid, errors = out["valid"], out["errors"]
    reached = valid & (out["count"] > 0)
    messages = out["messages"]
    messages[valid & ~reached] = UNREACHABLE
    return batch_result(out["q"], errors, valid, epsilon, attempts=valid.astype(np.int64),
                        evaluations=out["count"], seconds=out["seconds"], messages=messages,
                        first_index=first_index, called=called, workers=workers,
                        answered=reached)  # fmt: skip


def warm_up() -> None:
    """Compile (or load from numba's cache) the batch closed form outside any timing."""

    solve_analytic(np.eye(4)[None], packaged_robot(), workers=1)
