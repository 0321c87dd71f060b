"""The closed-form UR inverse kinematics as a solver ("Analytic"): the league's floor.

One run computes every exact solution within the joint limits
(:func:`ikbench.kinematics.analytic.analytic_solutions`) and answers the one nearest to the seed
(``initial_points[0]`` if given, else ``q0`` as in :mod:`ikbench.solvers.peers._restarts`) in
wrapped joint distance; ``search_s`` is the time to all solutions plus that choice. stop_reason
"tolerance" when a solution exists, "max_iterations" when the pose is unreachable (q is then
the seed). ``evaluations`` is the number of candidate configurations checked by FK (the
solutions found); ``info["solutions"]``. An arm without the UR structure raises ValueError
(:class:`ikbench.kinematics.analytic.NotAnalyticError`). The Monte Carlo's solvers never call it.
"""

from __future__ import annotations

import time

import numpy as np

from ikbench.kinematics import analytic
from ikbench.kinematics.angles import wrap_angles
from ikbench.solvers.base import Solver, as_generator
from ikbench.solvers.peers._restarts import RESTART_HYPERPARAMETERS, point_result, start_point

__all__ = ["AnalyticFloor"]


class AnalyticFloor(Solver):
    name = "Analytic"
    HYPERPARAMETERS = RESTART_HYPERPARAMETERS[:1]  # q0: the start the nearest solution is to

    def solve(self, problem, hyperparameters=None, budget=None, rng=None, *, initial_points=None):
        hp = self.resolve(hyperparameters)
        q0 = start_point(hp["q0"], problem, as_generator(rng), initial_points, budget)
        started = time.perf_counter()
        solutions = analytic.analytic_solutions(problem.robot, problem.target.matrix)
        if solutions:
            qs = np.array([s.q for s in solutions])
            distance = np.linalg.norm(wrap_angles(qs - q0), axis=1)
            q = qs[int(np.argmin(distance))].copy()
        else:
            q = q0.copy()
        elapsed = time.perf_counter() - started
        stop_reason = "tolerance" if solutions else "max_iterations"
        info = {"solutions": len(solutions)}
        return point_result(self.name, problem, q, stop_reason, elapsed, len(solutions), info)
