"""Random restarts of a local IK method inside a time or attempt limit (the peers' shared loop).

An *attempt* is one local solve from a start point, ``attempt(q0 (n,)) -> (q (n,),
evaluations)``. The first start is the seed (``initial_points[0]`` if given, else the
hyperparameter ``q0``: "home" = ``robot.home``, "nominal" = the midpoint of the joint limits,
"random" = a uniform draw); every later start is a fresh uniform draw in the bounds from the
run's generator (``seeding.initial_population(rng, 1, ...)``), except that a solver may name
*restart seeds*: a function giving m starts (m, n) for attempts 1..m, called once after the
first attempt missed (LSQ-LM-jit's seed library, :mod:`ikbench.solvers.peers.seed_library`);
the uniform draws follow them. After each attempt its answer is
moved into the joint limits (by whole turns where possible, else clipped), evaluated once by the
problem (counted) and checked: **success** = both per-axis Cartesian errors
(:func:`ikbench.kinematics.pose_error.axis_errors`, compiled) <= ``epsilon``. The loop stops at the
first success (stop_reason "tolerance"), when ``budget.time_limit`` (s) has elapsed since the start
("time_limit"; an attempt is never cut short, so the overshoot is below one attempt's time:
< 0.3 ms for LSQ-LM-jit on the shipped arms; a call well past the limit is the process being
descheduled by the OS under load, which no clock check inside the attempt would avoid), or
after ``max_attempts`` attempts ("max_iterations"). The answer is the attempt with the smallest
largest per-axis error, with its measures (``problem.measures``, once, after the search).
Curves: one entry per attempt (best so far), so ``iterations`` = the restarts run (attempts -
1); ``search_s`` covers the attempts, the draws and the checks, not the answer's measures
(``time_s``, as for every solver, the whole call). LSQ-LM-jit runs this loop compiled
(:func:`ikbench.solvers.peers.least_squares.restart_run`: the first attempt and the library's
in one call), the same numbers.

A peer is a :class:`RestartSolver`: it names its attempt (:meth:`RestartSolver.attempt`) and
inherits the checks of ``epsilon`` and ``max_attempts`` and the solve path above.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable

import numpy as np
from numba import njit

from ikbench.kinematics import chain_kernels, linalg_kernels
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
    "SEEDS",
    "RESTART_DEFAULTS",
    "RESTART_HYPERPARAMETERS",
    "into_limits",
    "target_frame",
    "start_point",
    "point_result",
    "checked",
    "restart_search",
    "RestartSolver",
]

SEEDS = ("home", "nominal", "random")
RESTART_HYPERPARAMETERS = (
    Hyperparameter("q0", "home", "First start: home (robot.home), nominal (the joint-limit "
                   "midpoint) or random (a uniform draw); initial_points replace it.",
                   choices=SEEDS),
    Hyperparameter("epsilon", 1e-5, "Success and stop: both per-axis errors (m, rad) within "
                   "this.", exclusive_minimum=0.0),
    Hyperparameter("max_attempts", 1000, "Attempts (the first and the restarts) at most.",
                   minimum=1),
)  # fmt: skip
# for a subclass written with a plain `defaults` dict (it inherits the declarations above)
RESTART_DEFAULTS = {h.name: h.default for h in RESTART_HYPERPARAMETERS}

Attempt = Callable[[np.ndarray], tuple[np.ndarray, int]]
Step = Callable[[np.ndarray], tuple[np.ndarray, int, float, float, float, object]]
Seeds = Callable[[], np.ndarray]  # the starts (m, n) of attempts 1..m


def into_limits(q: np.ndarray, lower: np.ndarray, upper: np.ndarray) -> np.ndarray:
    """q (n,) rad shifted by whole turns into [lower, upper] where that is possible, else
    clipped (joint ranges shorter than a turn)."""
    shifted = lower + np.mod(q - lower, 2.0 * math.pi)
    return np.clip(np.where(shifted <= upper, shifted, q), lower, upper)


def warm_up() -> None:
    """Compile (or load) the error kernel, the target frame and the seed-row check outside any
    timing."""
    T = np.eye(4)
    _axis_errors(np.zeros(1), *chain_kernels.tiny_chain(1), T, np.empty((4, 4)), np.empty((6, 1)))
    target_frame(np.zeros(3), np.eye(3).ravel())
    seed_rows_ok(np.zeros((1, 2)), 1, 2)


@njit(cache=True)
def seed_rows_ok(starts, population, n):
    """Whether the seed points ``starts`` are 1 to ``population`` rows of n finite values (the
    compiled runs' check of their caller's initial points: LSQ-LM-jit's and the floor's)."""
    if not 1 <= starts.shape[0] <= population or starts.shape[1] != n:
        return False
    for r in range(starts.shape[0]):
        for i in range(n):
            if not math.isfinite(starts[r, i]):
                return False
    return True


def start_point(
    seed: str, problem, rng, initial_points, budget: Budget | None, bounds=None
) -> np.ndarray:
    """The first start (module docstring): ``initial_points[0]`` or the named seed; ``bounds``
    = (lower, upper) of :func:`problem_bounds` when the caller has them."""
    lower, upper = problem_bounds(problem) if bounds is None else bounds
    population = (Budget() if budget is None else budget).population
    points = check_initial_points(initial_points, population, lower, upper)
    if points is not None and points.shape[0] > 0:
        return points[0]
    if seed == "home":
        return np.array(problem.robot.home, dtype=np.float64)
    if seed == "nominal":
        return 0.5 * (lower + upper)
    return initial_population(rng, 1, lower, upper)[0]


def point_result(
    name: str, problem, q, stop_reason: str, search_s: float, evaluations: int, info: dict
) -> SolverResult:
    """The SolverResult of a one-shot solver answering q (n,): one curve entry, the problem's
    fitness and f_pose of q (evaluated here, outside ``search_s``)."""
    fitness, f_pose = np.empty(1), np.empty(1)
    problem.evaluate(np.ascontiguousarray(q[None, :]), fitness, f_pose)
    return SolverResult(
        q=q,
        fitness=float(fitness[0]),
        f_pose=float(f_pose[0]),
        measures=problem.measures(q.copy()) if hasattr(problem, "measures") else None,
        best_fitness=fitness,
        best_f_pose=f_pose,
        evaluations_curve=np.array([evaluations], dtype=np.int64),
        evaluations=int(evaluations),
        iterations=0,
        stop_reason=stop_reason,
        search_s=float(search_s),
        solver=name,
        info=info,
    )


@njit(cache=True)
def target_frame(p_target, R_target):
    """The target as a homogeneous transform T_d (4, 4) from its position p_target (3,) m and
    row-major rotation R_target (9,): what :func:`_axis_errors` compares against."""
    T_d = np.zeros((4, 4))
    for i in range(3):
        T_d[i, 3] = p_target[i]
        for j in range(3):
            T_d[i, j] = R_target[3 * i + j]
    T_d[3, 3] = 1.0
    return T_d


@njit(cache=True)
def _axis_errors(q, codes, axes, origins, tip, T_d, T, J):
    """Largest per-axis position (m) and rotation-vector (rad) error of FK(q) against T_d
    (the compiled :func:`ikbench.kinematics.pose_error.axis_errors`); T (4, 4), J (6, n) are
    scratch. Within 1e-9 of a half turn the rotation angle stands for the per-axis error (a miss
    either way)."""
    chain_kernels.fk_jacobian(q, codes, axes, origins, tip, T, J)
    position = 0.0
    for i in range(3):
        position = max(position, abs(T_d[i, 3] - T[i, 3]))
    E = np.zeros((3, 3))  # R_d R^T
    for i in range(3):
        for j in range(3):
            for k in range(3):
                E[i, j] += T_d[i, k] * T[j, k]
    c = min(1.0, max(-1.0, 0.5 * (E[0, 0] + E[1, 1] + E[2, 2] - 1.0)))
    angle = math.acos(c)
    sine = math.sin(angle)
    if sine < 1e-9 and angle > 1.0:
        return position, angle
    scale = angle / sine if angle > 1e-4 else 1.0 + angle * angle / 6.0
    v0, v1, v2 = E[2, 1] - E[1, 2], E[0, 2] - E[2, 0], E[1, 0] - E[0, 1]
    return position, 0.5 * scale * max(abs(v0), abs(v1), abs(v2))


class _Checker:
    """The per-axis errors of q against one problem's target (compiled)."""

    def __init__(self, problem) -> None:
        n = problem.robot.n_joints
        chain = problem.kernel_args[:4] if hasattr(problem, "kernel_args") else None
        chain = chain_kernels.chain_arrays(problem.robot) if chain is None else chain
        self.args = (*chain, linalg_kernels.kernel_array(problem.target.matrix))
        self.T, self.J, self.q = np.empty((4, 4)), np.empty((6, n)), np.empty(n)

    def __call__(self, q: np.ndarray) -> float:
        self.q[:] = q
        return max(_axis_errors(self.q, *self.args, self.T, self.J))


def checked(problem, attempt: Attempt, bounds=None) -> Step:
    """The step of ``attempt`` (module docstring): its answer moved into the limits, evaluated
    once by the problem (counted) and checked: ``q0 -> (q, evaluations, error, fitness,
    f_pose, None)`` (None: the measures are left to :func:`restart_search`); ``bounds`` =
    (lower, upper) of :func:`problem_bounds` when known."""
    lower, upper = problem_bounds(problem) if bounds is None else bounds
    check = _Checker(problem)
    one_f, one_p = np.empty(1), np.empty(1)

    def step(q0):
        q, used = attempt(q0)
        q = into_limits(q, lower, upper)
        problem.evaluate(np.ascontiguousarray(q[None, :]), one_f, one_p)
        return q, used + 1, check(q), float(one_f[0]), float(one_p[0]), None

    return step


def restart_search(
    name: str, problem, hp: dict, budget: Budget | None, rng, initial_points, step, bounds=None,
    seeds: Seeds | None = None,
) -> SolverResult:  # fmt: skip
    """Run ``step`` (a :data:`Step`) from the seed, then from the restart ``seeds`` if given,
    then from random restarts (module docstring); ``bounds`` = (lower, upper) of
    :func:`problem_bounds` when known."""
    rng = as_generator(rng)
    lower, upper = problem_bounds(problem) if bounds is None else bounds
    time_limit = None if budget is None else budget.time_limit
    q0 = start_point(hp["q0"], problem, rng, initial_points, budget, (lower, upper))
    best_q, best_error, best, best_measures = q0.copy(), math.inf, (math.inf, math.inf), None
    curve_f, curve_p, curve_e = [], [], []
    evaluations, stop_reason = 0, "max_iterations"
    epsilon, attempts = hp["epsilon"], hp["max_attempts"]
    started = time.perf_counter()
    library = None
    for k in range(attempts):
        if k > 0 and library is None:
            library = np.empty((0, len(lower))) if seeds is None else seeds()
        if k > 0:
            drawn = k > library.shape[0]
            q0 = initial_population(rng, 1, lower, upper)[0] if drawn else library[k - 1]
        q, used, error, fitness, f_pose, measures = step(q0)
        evaluations += used
        if error < best_error:
            best_q, best_error, best, best_measures = q, error, (fitness, f_pose), measures
        curve_f.append(best[0])
        curve_p.append(best[1])
        curve_e.append(evaluations)
        if error <= epsilon:
            stop_reason = "tolerance"
            break
        if time_limit is not None and time.perf_counter() - started >= time_limit:
            stop_reason = "time_limit"
            break
    elapsed = time.perf_counter() - started
    if best_measures is None and hasattr(problem, "measures"):
        best_measures = problem.measures(best_q)
    return SolverResult(
        q=best_q,
        fitness=best[0],
        f_pose=best[1],
        measures=best_measures,
        best_fitness=np.array(curve_f),
        best_f_pose=np.array(curve_p),
        evaluations_curve=np.array(curve_e, dtype=np.int64),
        evaluations=int(evaluations),
        iterations=len(curve_f) - 1,
        stop_reason=stop_reason,
        search_s=elapsed,
        solver=name,
        info={"attempts": len(curve_f)},
    )


class RestartSolver(Solver):
    """A local IK method under :func:`restart_search`; subclasses define :meth:`attempt` (or,
    for a compiled path, the whole :meth:`step`). Subclasses extend
    :data:`RESTART_HYPERPARAMETERS` with their own."""

    HYPERPARAMETERS = RESTART_HYPERPARAMETERS

    def attempt(self, problem, hp: dict) -> Attempt:
        """The attempt function ``q0 (n,) -> (q (n,), evaluations)`` for this problem."""
        raise NotImplementedError

    def restart_seeds(self, problem, hp: dict) -> Seeds | None:
        """The restart seeds of a run on ``problem`` (module docstring); None: uniform draws."""
        return None

    def step(self, problem, hp: dict, bounds=None) -> Step:
        """The checked step ``q0 -> (q, evaluations, error, fitness, f_pose, measures or None)``
        (a compiled step may report q's measures itself); by default :func:`checked` of
        :meth:`attempt`."""
        return checked(problem, self.attempt(problem, hp), bounds)

    def solve(self, problem, hyperparameters=None, budget=None, rng=None, *, initial_points=None):
        hp = self.resolve(hyperparameters)
        bounds = problem_bounds(problem)
        step = self.step(problem, hp, bounds)
        seeds = self.restart_seeds(problem, hp)
        return restart_search(self.name, problem, hp, budget, rng, initial_points, step, bounds,
                              seeds)  # fmt: skip
