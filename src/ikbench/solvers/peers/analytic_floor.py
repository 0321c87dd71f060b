"""The closed-form UR inverse kinematics as a solver ("Analytic"): the league's floor.

One run computes every exact solution within the joint limits (the compiled closed form,
:func:`ikbench.kinematics.analytic_kernels.ur_solutions`, without the labels; the same solutions as
:func:`ikbench.kinematics.analytic.analytic_solutions`) and answers the one nearest to the seed
(``initial_points[0]`` if given, else ``q0`` as in :mod:`ikbench.solvers.peers._restarts`) in
wrapped joint distance (the first of equals); ``search_s`` is the time to all solutions plus
that choice. stop_reason "tolerance" when a solution exists, "max_iterations" when the pose is
unreachable (q is then the seed). ``evaluations`` is the number of solutions found (each a
candidate configuration); ``info["solutions"]`` the same. An arm without the UR structure
raises ValueError (:class:`ikbench.kinematics.analytic.NotAnalyticError`); the problem must be
a :class:`ikbench.kinematics.objective.PoseProblem`. The Monte Carlo's solvers never call it.

The closed form, the choice, the answer's fitness and f_pose (the population kernel's per-row
step, ``linalg_kernels.row_fitness``: ``PoseProblem.evaluate``'s bits) and its measures
(``measure_kernels.frame_measures``: ``PoseProblem.measures``'s bits) run in one compiled call
(:func:`floor_call`) on one FK and Jacobian of the answer, as LSQ-LM-jit's attempts do. The
robot's constants (closed-form geometry, limits, chain) reach that call as one array built once
per robot (:func:`floor_constants`): numba's dispatch checks and unboxes every argument of every
call, ~45 ns each, and the call took 21 of them.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from ikbench.kinematics import chain_kernels, linalg_kernels, measure_kernels
from ikbench.kinematics.analytic_kernels import (
    MAX_SOLUTIONS,
    _nearest_row,
    _unique_solutions,
)
from ikbench.kinematics.objective import PoseMeasures, PoseProblem
from ikbench.solvers._clock import monotonic_ns
from ikbench.solvers.base import Budget, Solver, SolverResult, as_generator
from ikbench.solvers.peers import _restarts
from ikbench.solvers.peers._restarts import RESTART_HYPERPARAMETERS, seed_rows_ok, start_point
from ikbench.solvers.peers.floor_constants import floor_constants, pack_constants, robot_arrays
from ikbench.solvers.peers.least_squares import _is_seed_array, _raise_bad_start

__all__ = ["AnalyticFloor", "floor_call"]

_POPULATION = Budget().population  # the bound on initial points' rows without a budget
_TARGET_ARGS = 6  # PoseProblem.run_args: lower, upper, 4 chain arrays, then p_target, R_target, ...
_WORK_SIZE = linalg_kernels.workspace_size(6)  # the answer's FK, Jacobian and penalty scratch
_COUNTS = tuple(np.array([k], dtype=np.int64) for k in range(MAX_SOLUTIONS + 1))  # copied per run
_new_tuple = tuple.__new__


@njit(cache=True)
def floor_call(
    starts, seeded, population, constants, p_target, R_target, penalty_code, eta, eps,
    residual_code, length_scale, root_form, q_out, state,
):  # fmt: skip
    """One Analytic run (module docstring) in one call.

    ``starts`` (m, 6): the seed in row 0 (with ``seeded``: the caller's initial points, checked
    as :func:`ikbench.solvers.base.check_initial_points` checks them, at most ``population``
    finite rows, row 0 clipped into the box); ``constants`` (133,) the robot's
    :func:`floor_constants`; then ``PoseProblem.run_args`` after the chain (the target and the
    objective's parameters). Writes the answer into q_out (6,) and state (8,) = [fitness,
    f_pose, the six :data:`ikbench.kinematics.measure_kernels.MEASURES`]. Returns (solutions
    found, search ns), or (-1, 0) when the box is not finite with lower < upper and (-2, 0) when
    the seed points are bad (nothing done; the caller raises)."""
    geometry, lower, upper, codes, axes, origins, tip = robot_arrays(constants)
    n = lower.shape[0]
    for i in range(n):
        if not (math.isfinite(lower[i]) and math.isfinite(upper[i]) and lower[i] < upper[i]):
            return -1, 0
    if not seed_rows_ok(starts, population if seeded else 1, n):
        return -2, 0
    q0 = starts[0].copy()
    if seeded:  # numpy's clip: min(max(x, lower), upper)
        for i in range(n):
            q0[i] = min(max(q0[i], lower[i]), upper[i])
    started = monotonic_ns()
    T = _restarts.target_frame(p_target, R_target)
    Q = np.empty((MAX_SOLUTIONS, 6))
    count = _unique_solutions(geometry, lower, upper, T, Q)
    best, _ = _nearest_row(Q, count, q0, False)
    q_out[:] = Q[best] if best >= 0 else q0
    search = monotonic_ns() - started
    T_q, J_q, W, scratch, G = linalg_kernels._split_work(np.empty(_WORK_SIZE), n)
    chain_kernels.fk_jacobian(q_out, codes, axes, origins, tip, T_q, J_q)
    fitness, f_pose = linalg_kernels.row_fitness(T_q, J_q, W, scratch, G, p_target, R_target,
                                          penalty_code, eta, eps, residual_code, length_scale,
                                          penalty_code != linalg_kernels.PENALTY_NONE)  # fmt: skip
    if root_form:  # as PoseProblem.evaluate: the matrix residual f_pose^2 swapped for f_pose
        fitness += f_pose - f_pose * f_pose
    state[0], state[1] = fitness, f_pose
    measure_kernels.frame_measures(T_q, J_q, p_target, R_target, penalty_code, eta, eps,
                                   residual_code, length_scale, root_form, state[2:])  # fmt: skip
    return count, search


class AnalyticFloor(Solver):
    name = "Analytic"
    HYPERPARAMETERS = RESTART_HYPERPARAMETERS[:1]  # q0: the start the nearest solution is to

    def solve(self, problem, hyperparameters=None, budget=None, rng=None, *, initial_points=None):
        """One run (module docstring). Initial points given as a C-contiguous float64 (k >= 1,
        6) array are checked and clipped by the compiled call; anything else as
        :func:`ikbench.solvers.base.check_initial_points`."""
        if not isinstance(problem, PoseProblem):
            raise ValueError(f"{self.name} needs a PoseProblem (a robot and a target pose), "
                             f"got {type(problem).__name__}")  # fmt: skip
        hp = self._settings(hyperparameters)
        rng = as_generator(rng)
        constants = floor_constants(problem.robot)
        population = _POPULATION if budget is None else budget.population
        seeded = _is_seed_array(initial_points)
        starts = initial_points if seeded else start_point(
            hp["q0"], problem, rng, initial_points, budget, (problem.lower, problem.upper)
        )[None]  # fmt: skip
        q, state = np.empty(6), np.empty(8)
        count, search = floor_call(starts, seeded, population, constants,
                                   *problem.run_args[_TARGET_ARGS:], q, state)  # fmt: skip
        if count < 0:
            _raise_bad_start(problem, initial_points, population)
        values = state.tolist()
        # positional, in SolverResult's field order: its keyword form costs ~1 us more, 10 % of
        # this call (q, fitness, f_pose, measures, best_fitness, best_f_pose (views of this
        # call's own state array), evaluations_curve, evaluations, iterations, stop_reason,
        # time_s (set by the timed call), search_s, solver, info)
        # PoseMeasures by tuple.__new__ (a NamedTuple's own __new__ costs 0.2 us more)
        return SolverResult(
            q, values[0], values[1], _new_tuple(PoseMeasures, values[2:]), state[0:1],
            state[1:2], _COUNTS[count].copy(), int(count), 0,
            "tolerance" if count else "max_iterations", math.nan, 1e-9 * search, self.name,
            {"solutions": int(count)},
        )  # fmt: skip

    def _settings(self, hyperparameters) -> dict:
        """:meth:`resolve` of ``hyperparameters``, the last call's dict again when given the
        same mapping unchanged (a league shard passes one dict to every call)."""
        last = self.__dict__.get("_last_resolved")
        if last is not None and last[0] is hyperparameters and last[1] == hyperparameters:
            return last[2]
        hp = self.resolve(hyperparameters)
        copy = None if hyperparameters is None else dict(hyperparameters)
        self._last_resolved = (hyperparameters, copy, hp)
        return hp

    @staticmethod
    def warm_up() -> None:
        """Compile (or load) the closed form and the run's kernel outside any timing."""
        from ikbench.kinematics import analytic_kernels

        analytic_kernels.warm_up()
        geometry = linalg_kernels.kernel_array([0.15, -0.24, -0.21, 0.11, 0.085, 0.08])
        lower, upper = np.full(6, -math.pi), np.full(6, math.pi)
        constants = pack_constants(geometry, lower, upper, *chain_kernels.tiny_chain(6))
        floor_call(np.zeros((1, 6)), True, 30, constants, np.zeros(3), np.eye(3).ravel(), 1,
                   1000.0, 1e-4, 0, 0.25, False, np.empty(6), np.empty(8))  # fmt: skip
