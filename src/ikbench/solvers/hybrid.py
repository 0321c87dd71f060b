"""The "X+LM" hybrids: a registered metaheuristic X, then the Levenberg-Marquardt polish
(:func:`ikbench.solvers.levenberg_marquardt.solve_lm`, as in :mod:`ikbench.solvers.lm`).

Hybrid ("X+LM", any registered metaheuristic X):
    X runs with its hyperparameters, the budget and ``initial_points``; then LM polishes, every
    solve with ``tolerance = polish_tolerance`` (default 1e-12, tighter than the baseline's 1e-8;
    converged then means f_pose <= ~1.5e-12) and ``max_iterations = polish_max_iterations``
    (100), the other LMSettings at their defaults. The polishes start from, in this order, until
    one converges (LM stop "tolerance"):

    1. X's best q;
    2. the next-best members of X's final population (:meth:`Metaheuristic.members`, by search
       fitness) whose wrapped joint distance to every earlier start exceeds
       ``polish_separation`` (0.1 rad), up to ``polish_candidates`` (3) starts from X in all;
    3. up to ``polish_restarts`` (50) fresh points, each drawn uniformly in the bounds from the
       run's generator after X's draws (``seeding.initial_population(rng, 1, ...)``), only when
       reached.

    With ``budget.time_limit`` (s), X runs under ``search_time_share`` (0.5) of it and the
    polishes stop once X's time plus theirs reaches the limit (stop_reason "time_limit" unless
    the last polish converged); without a limit ``search_time_share`` is unused.

    Each polished q is evaluated once by the problem and replaces the best point so far if its
    search fitness is not worse (X's best is the first "best so far"). Analytic IK is never used.
    Curves: X's, plus one entry per polish (best so far after it), so ``iterations`` = X's
    iterations + polishes; ``evaluations`` = X's + every polish's LM evaluations + one per
    polish; ``search_s`` = X's search + all polishes (LM, evaluations, draws). stop_reason is the
    last polish's (mapped as above). ``info``: X's info, ``search_iterations``,
    ``search_evaluations``, ``search_stop_reason``, ``search_f_pose``, ``polishes`` (LM solves
    run), ``polish_restarts_run`` (of them from fresh points), ``polish_converged``,
    ``polish_kept`` (the answer is a polished point), ``lm_iterations`` and ``lm_evaluations``
    (sums over the polishes), ``lm_stop_reason`` (the last polish's). ``polish_candidates = 1``
    with ``polish_restarts = 0`` is the single polish from X's best.
"""

from __future__ import annotations

import dataclasses
import time

import numpy as np

from ikbench.kinematics.angles import prismatic_mask, wrap_revolute
from ikbench.solvers import levenberg_marquardt as lm
from ikbench.solvers.base import Budget, Metaheuristic, Solver, SolverResult, as_generator
from ikbench.solvers.hyperparameters import Hyperparameter, declared
from ikbench.solvers.lm import (
    LM_DEFAULTS,
    evaluate_points,
    lm_settings,
    map_lm_stop,
    pose_parts,
    problem_measures,
)
from ikbench.solvers.seeding import initial_population

__all__ = ["Hybrid"]


class _Polish:
    """The polish stage's bookkeeping: every LM solve from a start point, counted and folded into
    the best point so far (search fitness), one curve entry per solve."""

    def __init__(self, problem, settings: lm.LMSettings, first: SolverResult) -> None:
        self.problem, self.settings = problem, settings
        self.q, self.fitness, self.f_pose = first.q.copy(), first.fitness, first.f_pose
        self.evaluations = first.evaluations
        self.curve_fitness, self.curve_f_pose, self.curve_evaluations = [], [], []
        self.runs = self.lm_iterations = self.lm_evaluations = 0
        self.kept = False
        self.last: lm.LMResult | None = None

    def run(self, q0: np.ndarray) -> bool:
        """One LM solve from q0 and one problem evaluation of its answer; True if LM converged."""
        res = lm.solve_lm(self.problem.robot, self.problem.target, q0=q0, settings=self.settings)
        fitness, f_pose = evaluate_points(self.problem, res.q[None, :])
        self.runs += 1
        self.lm_iterations += res.iterations
        self.lm_evaluations += res.evaluations
        self.evaluations += res.evaluations + 1
        if fitness[0] <= self.fitness:  # ties prefer the polished point
            self.q, self.fitness, self.f_pose = res.q.copy(), float(fitness[0]), float(f_pose[0])
            self.kept = True
        self.curve_fitness.append(self.fitness)
        self.curve_f_pose.append(self.f_pose)
        self.curve_evaluations.append(self.evaluations)
        self.last = res
        return bool(res.converged)


def _joint_distance(points: np.ndarray, q: np.ndarray, prismatic=None) -> np.ndarray:
    """Euclidean norm of the per-joint differences, (m, n) -> (m,): a revolute joint's wrapped
    into [-pi, pi) (rad), a prismatic one's (``prismatic`` (n,) bool) as it is (m)."""
    return np.linalg.norm(wrap_revolute(points - q, prismatic), axis=-1)


class Hybrid(Solver):
    """A metaheuristic followed by the LM polish; ``Hybrid(PSO())`` is registered as "PSO+LM"."""

    POLISH = declared((
        Hyperparameter("polish_tolerance", 1e-12, "LM polish tolerance on ||e|| (tighter than "
                       "the baseline's 1e-8).", exclusive_minimum=0.0),
        Hyperparameter("polish_max_iterations", 100, "Cap on LM polish steps.", minimum=0),
        Hyperparameter("polish_candidates", 3, "Distinct members of X's final population "
                       "polished before any restart (the best first).", minimum=1),
        Hyperparameter("polish_separation", 0.1, "Joint distance (rad) that makes two members "
                       "distinct polish starts.", minimum=0.0),
        Hyperparameter("polish_restarts", 50, "Fresh uniform starts from the run's generator "
                       "tried if no member's polish converges.", minimum=0),
        Hyperparameter("search_time_share", 0.5, "Share of a run's time limit given to X; the "
                       "polishes get the rest (unused without a time limit).",
                       exclusive_minimum=0.0, maximum=1.0),
    ), "Hybrid")  # fmt: skip

    def __init__(self, base: Metaheuristic) -> None:
        self.base = base
        self.name = f"{base.name}+LM"
        self.HYPERPARAMETERS = (*base.HYPERPARAMETERS, *self.POLISH)
        self.defaults = {h.name: h.default for h in self.HYPERPARAMETERS}
        self.choices = dict(base.choices)
        self.DESIGN_CHOICES = tuple(getattr(base, "DESIGN_CHOICES", ()))
        summary = getattr(base, "SUMMARY", "")
        self.SUMMARY = f"{summary} Then the Levenberg-Marquardt polish ({self.name}).".strip()

    def warm_up(self) -> None:
        """Compile (or load) the metaheuristic's kernels, then LM's (the polish)."""
        self.base.warm_up()
        lm.warm_up()

    def check(self, hp):
        base_hp = {k: hp[k] for k in self.base.defaults}
        self.base.check(base_hp)
        self._polish_settings(hp)

    def _polish_settings(self, hp) -> lm.LMSettings:
        return lm_settings(
            self.name,
            {
                **LM_DEFAULTS,
                "tolerance": hp["polish_tolerance"],
                "max_iterations": hp["polish_max_iterations"],
            },
        )

    @staticmethod
    def _starts(hp, first: SolverResult, points, fitness, problem, rng):
        """(is_restart, q0) of the polishes in order, lazily (restarts are drawn only when
        reached): X's best, the next-best members farther than polish_separation from every
        earlier start (up to polish_candidates starts from X in all), then polish_restarts
        uniform draws from ``rng``."""
        starts = [first.q]
        yield False, first.q
        prismatic = prismatic_mask(getattr(problem, "robot", None))
        for k in np.argsort(fitness, kind="stable"):
            if len(starts) >= hp["polish_candidates"]:
                break
            distances = _joint_distance(np.array(starts), points[k], prismatic)
            if np.all(distances > hp["polish_separation"]):
                starts.append(points[k])
                yield False, points[k]
        for _ in range(hp["polish_restarts"]):
            yield True, initial_population(rng, 1, problem.lower, problem.upper)[0]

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
        pose_parts(problem, self.name)
        settings = self._polish_settings(hp)
        rng = as_generator(rng)
        base_hp = {k: hp[k] for k in self.base.defaults}
        limit = None if budget is None else budget.time_limit
        search_budget = budget
        if limit is not None:
            search_budget = dataclasses.replace(budget, time_limit=hp["search_time_share"] * limit)
        first, points, fitness = self.base.search(
            problem, base_hp, search_budget, rng, initial_points=initial_points
        )
        started = time.perf_counter()
        polish = _Polish(problem, settings, first)
        restarts, timed_out = 0, False
        for is_restart, q0 in self._starts(hp, first, points, fitness, problem, rng):
            restarts += is_restart
            if polish.run(q0):
                break
            if limit is not None and first.search_s + time.perf_counter() - started >= limit:
                timed_out = True
                break
        elapsed = time.perf_counter() - started
        last = polish.last
        return SolverResult(
            q=polish.q,
            fitness=polish.fitness,
            f_pose=polish.f_pose,
            measures=problem_measures(problem, polish.q),
            best_fitness=np.append(first.best_fitness, polish.curve_fitness),
            best_f_pose=np.append(first.best_f_pose, polish.curve_f_pose),
            evaluations_curve=np.append(first.evaluations_curve, polish.curve_evaluations),
            evaluations=int(polish.evaluations),
            iterations=first.iterations + polish.runs,
            stop_reason="time_limit" if timed_out else map_lm_stop(last.stop_reason),
            search_s=first.search_s + elapsed,
            solver=self.name,
            info={
                **first.info,
                "search_iterations": first.iterations,
                "search_evaluations": first.evaluations,
                "search_stop_reason": first.stop_reason,
                "search_f_pose": first.f_pose,
                "polishes": polish.runs,
                "polish_restarts_run": restarts,
                "polish_converged": bool(last.converged),
                "polish_kept": polish.kept,
                "lm_iterations": polish.lm_iterations,
                "lm_evaluations": polish.lm_evaluations,
                "lm_stop_reason": last.stop_reason,
            },
        )
