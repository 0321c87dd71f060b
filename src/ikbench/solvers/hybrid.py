"""Levenberg-Marquardt as a registered solver, and "X+LM" hybrids (metaheuristic, then LM polish).

Both wrap :func:`ikbench.lm.solve_lm` and need a problem with ``robot`` and ``target``
(:class:`ikbench.objective.PoseProblem`).

LM ("LM"):
    One solve from ``q0``: None = ``robot.home`` (the paper's non-singular seed), "random" = the
    first row of the common initial population (``seeding.initial_population(rng, 1, ...)``, the
    run's first draw), or n joint values (rad); ``initial_points[0]`` (clipped into the bounds),
    when given, replaces q0 (the warm start of :mod:`ikbench.solvers.base`). The other
    hyperparameters are the fields of :class:`ikbench.lm.LMSettings` with its defaults (those of
    config.yaml's ``lm`` section). The budget is not used (LM has its own ``max_iterations``;
    ``budget.population`` only bounds k of ``initial_points``). iterations, evaluations (FK +
    Jacobian) and time_s are LM's own. LM exposes only its seed and final iterate: ``best_fitness``
    and ``best_f_pose`` hold the seed's values up to the last entry, which is the final iterate's
    (LM's answer, even in the rare case that its search fitness is above the seed's). The fitness of
    both is computed after the solve for the report (not timed, not counted).
    stop_reason: LM's "tolerance" and "max_iterations" map to themselves, "stalled" (the step no
    longer changes q) and "orientation_flip" (||e|| ~ 0 at a 180 deg flip) to "stagnation";
    ``info["lm_stop_reason"]`` keeps LM's word.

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
    polish; ``time_s`` = X's search + all polishes (LM, evaluations, draws). stop_reason is the
    last polish's (mapped as above). ``info``: X's info, ``search_iterations``,
    ``search_evaluations``, ``search_stop_reason``, ``search_f_pose``, ``polishes`` (LM solves
    run), ``polish_restarts_run`` (of them from fresh points), ``polish_converged``,
    ``polish_kept`` (the answer is a polished point), ``lm_iterations`` and ``lm_evaluations``
    (sums over the polishes), ``lm_stop_reason`` (the last polish's). ``polish_candidates = 1``
    with ``polish_restarts = 0`` is the single polish from X's best.

    Measured (JADE+LM, paper budget, master seed 2026, runs 0-299 per pose): the polish from JADE's
    best converges in 100% / 67% / 72% of the runs on home / industrial_painting / near_singular
    (JADE's population has collapsed onto a stretched, near-barrier local minimum in the others, so
    step 2 adds nothing there); with the restarts 100% of the runs on every pose reach f_pose <=
    1e-9, the worst needing 23 restarts (LM converges from ~20-30% of uniform starts on these poses,
    so a run that needs restarts misses all 50 with probability about 0.8^50 ~ 1e-5). PSO+LM,
    GWO+LM, GA+LM and ALO+LM reach 100% as well (runs 0-59), the population steps saving PSO and GA
    a few restarts. Runs whose first polish converges are unchanged by steps 2 and 3, so the median
    run is too (10.1 ms before and after, 15,032 evaluations); the worst rescued run used 818 more
    evaluations. An unreachable pose pays every restart (~1,400 evaluations, ~10 ms more per run).
"""

from __future__ import annotations

import dataclasses
import time

import numpy as np

from ikbench import lm
from ikbench.angles import wrap_angles
from ikbench.seeding import initial_population
from ikbench.solvers.base import (
    Budget,
    Metaheuristic,
    Solver,
    SolverResult,
    as_generator,
    check_initial_points,
    problem_bounds,
)

__all__ = ["LMSolver", "Hybrid", "map_lm_stop"]

_LM_DEFAULTS = {f.name: f.default for f in dataclasses.fields(lm.LMSettings)}


def map_lm_stop(reason: str) -> str:
    """LM's stop reason in the run table's vocabulary (max_iterations | stagnation | tolerance)."""
    return reason if reason in ("tolerance", "max_iterations") else "stagnation"


def _pose_parts(problem, who: str):
    if not (hasattr(problem, "robot") and hasattr(problem, "target")):
        raise TypeError(f"{who} needs a PoseProblem (with robot and target), got {problem!r}")
    return problem.robot, problem.target


def _settings(name: str, values: dict) -> lm.LMSettings:
    try:
        return lm.LMSettings(**values)
    except ValueError as exc:
        raise ValueError(f"{name}: {exc}") from None


def _fitness(problem, points: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Search fitness and f_pose of points (m, n) by the problem (one evaluation per row)."""
    points = np.ascontiguousarray(points, dtype=np.float64)
    fitness, f_pose = np.empty(points.shape[0]), np.empty(points.shape[0])
    problem.evaluate(points, fitness, f_pose)
    return fitness, f_pose


def _measures(problem, q):
    return problem.measures(q.copy()) if hasattr(problem, "measures") else None


class LMSolver(Solver):
    name = "LM"
    defaults = {"q0": None, **_LM_DEFAULTS}

    def check(self, hp):
        q0 = hp["q0"]
        named = isinstance(q0, str)
        if not (q0 is None or (named and q0 == "random") or (not named and np.ndim(q0) == 1)):
            raise ValueError(f"LM hyperparameter 'q0' must be None, 'random' or a list, got {q0!r}")
        _settings(self.name, {k: v for k, v in hp.items() if k != "q0"})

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
        robot, target = _pose_parts(problem, self.name)
        q0 = self._seed(hp["q0"], problem, rng, initial_points, budget)
        settings = _settings(self.name, {k: v for k, v in hp.items() if k != "q0"})
        res = lm.solve_lm(robot, target, q0=q0, settings=settings)
        fitness, f_pose = _fitness(problem, np.stack([q0, res.q]))
        n = res.iterations + 1
        curve_f, curve_p = np.full(n, fitness[0]), np.full(n, f_pose[0])
        curve_f[-1], curve_p[-1] = fitness[1], f_pose[1]
        curve_e = np.minimum(np.arange(1, n + 1), res.evaluations).astype(np.int64)
        curve_e[-1] = res.evaluations
        return SolverResult(
            q=res.q.copy(),
            fitness=float(fitness[1]),
            f_pose=float(f_pose[1]),
            measures=_measures(problem, res.q),
            best_fitness=curve_f,
            best_f_pose=curve_p,
            evaluations_curve=curve_e,
            evaluations=int(res.evaluations),
            iterations=int(res.iterations),
            stop_reason=map_lm_stop(res.stop_reason),
            time_s=float(res.time_s),
            solver=self.name,
            info={
                "lm_stop_reason": res.stop_reason,
                "converged": bool(res.converged),
                "residual": float(res.residual),
            },
        )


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
        fitness, f_pose = _fitness(self.problem, res.q[None, :])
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


def _joint_distance(points: np.ndarray, q: np.ndarray) -> np.ndarray:
    """Euclidean norm (rad) of the per-joint differences wrapped into [-pi, pi), (m, n) -> (m,)."""
    return np.linalg.norm(wrap_angles(points - q), axis=-1)


class Hybrid(Solver):
    """A metaheuristic followed by the LM polish; ``Hybrid(PSO())`` is registered as "PSO+LM"."""

    polish_defaults = {
        "polish_tolerance": 1e-12,
        "polish_max_iterations": 100,
        "polish_candidates": 3,
        "polish_separation": 0.1,
        "polish_restarts": 50,
        "search_time_share": 0.5,
    }

    def __init__(self, base: Metaheuristic) -> None:
        self.base = base
        self.name = f"{base.name}+LM"
        self.defaults = {**base.defaults, **self.polish_defaults}
        self.choices = dict(base.choices)

    def check(self, hp):
        base_hp = {k: hp[k] for k in self.base.defaults}
        self.base.check(base_hp)
        self._polish_settings(hp)
        self.require(hp["polish_candidates"] >= 1, "polish_candidates", "must be >= 1", hp)
        self.require(hp["polish_separation"] >= 0.0, "polish_separation", "must be >= 0", hp)
        self.require(hp["polish_restarts"] >= 0, "polish_restarts", "must be >= 0", hp)
        share = hp["search_time_share"]
        self.require(0 < share <= 1, "search_time_share", "must be in (0, 1]", hp)

    def _polish_settings(self, hp) -> lm.LMSettings:
        return _settings(
            self.name,
            {
                **_LM_DEFAULTS,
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
        for k in np.argsort(fitness, kind="stable"):
            if len(starts) >= hp["polish_candidates"]:
                break
            if np.all(_joint_distance(np.array(starts), points[k]) > hp["polish_separation"]):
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
        _pose_parts(problem, self.name)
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
            if limit is not None and first.time_s + time.perf_counter() - started >= limit:
                timed_out = True
                break
        elapsed = time.perf_counter() - started
        last = polish.last
        return SolverResult(
            q=polish.q,
            fitness=polish.fitness,
            f_pose=polish.f_pose,
            measures=_measures(problem, polish.q),
            best_fitness=np.append(first.best_fitness, polish.curve_fitness),
            best_f_pose=np.append(first.best_f_pose, polish.curve_f_pose),
            evaluations_curve=np.append(first.evaluations_curve, polish.curve_evaluations),
            evaluations=int(polish.evaluations),
            iterations=first.iterations + polish.runs,
            stop_reason="time_limit" if timed_out else map_lm_stop(last.stop_reason),
            time_s=first.time_s + elapsed,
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
