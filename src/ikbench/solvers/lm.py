"""Levenberg-Marquardt as a registered solver ("LM"):
:func:`ikbench.solvers.levenberg_marquardt.solve_lm` behind the Solver interface. It needs a problem
with ``robot`` and ``target`` (:class:`ikbench.kinematics.objective.PoseProblem`).

One solve from ``q0``: None = ``robot.home`` (the paper's non-singular seed), "random" = the
first row of the common initial population (``seeding.initial_population(rng, 1, ...)``, the
run's first draw), or n joint values (rad); ``initial_points[0]`` (clipped into the bounds),
when given, replaces q0 (the warm start of :mod:`ikbench.solvers.base`). The other
hyperparameters are the fields of :class:`ikbench.solvers.levenberg_marquardt.LMSettings` with its
defaults (those of config.yaml's ``lm`` section). The budget is not used (LM has its own
``max_iterations``; ``budget.population`` only bounds k of ``initial_points``). iterations,
evaluations (FK + Jacobian) and search_s (LM's own time_s) are LM's own. LM exposes only its seed
and final iterate: ``best_fitness`` and ``best_f_pose`` hold the seed's values up to the last
entry, which is the final iterate's (LM's answer, even in the rare case that its search fitness
is above the seed's). The fitness of both is computed after the solve for the report (inside
time_s, not search_s; not counted).
stop_reason: LM's "tolerance" and "max_iterations" map to themselves, "stalled" (the step no
longer changes q) and "orientation_flip" (||e|| ~ 0 at a 180 deg flip) to "stagnation";
``info["lm_stop_reason"]`` keeps LM's word.
"""

from __future__ import annotations

import numpy as np

from ikbench.solvers import levenberg_marquardt as lm
from ikbench.solvers.base import (
    Budget,
    Solver,
    SolverResult,
    as_generator,
    check_initial_points,
    problem_bounds,
)
from ikbench.solvers.hyperparameters import Hyperparameter
from ikbench.solvers.seeding import initial_population

__all__ = [
    "LMSolver",
    "LM_DEFAULTS",
    "LM_HYPERPARAMETERS",
    "map_lm_stop",
    "evaluate_points",
    "problem_measures",
    "lm_settings",
    "pose_parts",
]

LM_DEFAULTS, LM_HYPERPARAMETERS = lm.LM_DEFAULTS, lm.LM_HYPERPARAMETERS


def map_lm_stop(reason: str) -> str:
    """LM's stop reason in the run table's vocabulary (max_iterations | stagnation | tolerance)."""
    return reason if reason in ("tolerance", "max_iterations") else "stagnation"


def pose_parts(problem, who: str):
    """(robot, target) of a PoseProblem; TypeError naming `who` for any other problem."""
    if not (hasattr(problem, "robot") and hasattr(problem, "target")):
        raise TypeError(f"{who} needs a PoseProblem (with robot and target), got {problem!r}")
    return problem.robot, problem.target


def lm_settings(name: str, values: dict) -> lm.LMSettings:
    """LMSettings(**values); a bad value raises ValueError prefixed with the solver name."""
    try:
        return lm.LMSettings(**values)
    except ValueError as exc:
        raise ValueError(f"{name}: {exc}") from None


def evaluate_points(problem, points: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Search fitness and f_pose of points (m, n) by the problem (one evaluation per row)."""
    points = np.ascontiguousarray(points, dtype=np.float64)
    fitness, f_pose = np.empty(points.shape[0]), np.empty(points.shape[0])
    problem.evaluate(points, fitness, f_pose)
    return fitness, f_pose


def problem_measures(problem, q):
    """The problem's error measures of q (n,), or None for a problem without them."""
    return problem.measures(q.copy()) if hasattr(problem, "measures") else None


class LMSolver(Solver):
    name = "LM"
    HYPERPARAMETERS = (
        Hyperparameter("q0", None, "Start: None (robot.home), 'random' (the run's first draw) "
                       "or n joint values (rad).", kind="any"),
        *LM_HYPERPARAMETERS,
    )  # fmt: skip

    @staticmethod
    def warm_up() -> None:
        """Compile (or load from numba's cache) LM's kernels outside any timing."""
        lm.warm_up()

    def check(self, hp):
        q0 = hp["q0"]
        named = isinstance(q0, str)
        if not (q0 is None or (named and q0 == "random") or (not named and np.ndim(q0) == 1)):
            raise ValueError(f"LM hyperparameter 'q0' must be None, 'random' or a list, got {q0!r}")
        lm_settings(self.name, {k: v for k, v in hp.items() if k != "q0"})

    def _seed(self, q0, problem, rng, initial_points, budget) -> np.ndarray:
        robot = problem.robot
        population = (Budget() if budget is None else budget).population
        points = check_initial_points(initial_points, population, *problem_bounds(problem))
        if points is not None and points.shape[0] > 0:
            return points[0]
        if q0 is None:
            return np.array(robot.home, dtype=np.float64)
        if isinstance(q0, str):
            return initial_population(as_generator(rng), 1, problem.lower, problem.upper)[0]
        q = np.asarray(q0, dtype=np.float64)
        if q.shape != (robot.n_joints,):
            raise ValueError(f"LM hyperparameter 'q0' needs {robot.n_joints} values, got {q0!r}")
        return q

    def solve(
        self,
        problem,
        hyperparameters=None,
        budget: Budget | None = None,
        rng=None,
        *,
        initial_points=None,
    ):
        hp = self.resolve(hyperparameters)
        robot, target = pose_parts(problem, self.name)
        q0 = self._seed(hp["q0"], problem, rng, initial_points, budget)
        settings = lm_settings(self.name, {k: v for k, v in hp.items() if k != "q0"})
        res = lm.solve_lm(robot, target, q0=q0, settings=settings)
        fitness, f_pose = evaluate_points(problem, np.stack([q0, res.q]))
        n = res.iterations + 1
        curve_f, curve_p = np.full(n, fitness[0]), np.full(n, f_pose[0])
        curve_f[-1], curve_p[-1] = fitness[1], f_pose[1]
        curve_e = np.minimum(np.arange(1, n + 1), res.evaluations).astype(np.int64)
        curve_e[-1] = res.evaluations
        return SolverResult(
            q=res.q.copy(),
            fitness=float(fitness[1]),
            f_pose=float(f_pose[1]),
            measures=problem_measures(problem, res.q),
            best_fitness=curve_f,
            best_f_pose=curve_p,
            evaluations_curve=curve_e,
            evaluations=int(res.evaluations),
            iterations=int(res.iterations),
            stop_reason=map_lm_stop(res.stop_reason),
            search_s=float(res.time_s),
            solver=self.name,
            info={
                "lm_stop_reason": res.stop_reason,
                "converged": bool(res.converged),
                "residual": float(res.residual),
            },
        )
