"""The solver protocol: problems, budgets, results and the one search loop every metaheuristic runs.

A *problem* is any object with ``lower`` (n,), ``upper`` (n,) and
``evaluate(population (m, n), fitness_out (m,), f_pose_out (m,)) -> None``;
:class:`ikbench.kinematics.objective.PoseProblem` is one, :class:`FunctionProblem` wraps a plain
function. If it also has ``measures(q)``, the result carries the measures of the best q; if it
has ``evaluate_buffers`` (same arguments, no Python checks), the shared loop calls that on its
own writable C-contiguous float64 buffers.

Iterations, evaluations and the stop rule (shared by PSO, GWO, GA, JADE and ALO)
--------------------------------------------------------------------------------
* The run's generator ``rng`` is used first for ``seeding.initial_population(rng, N, lower,
  upper)`` (the same N x n population for every solver: common random numbers), then once to seed
  the kernels' random stream (:mod:`ikbench.solvers._random`).
* **Iteration 0** evaluates the initial population: N evaluations. The best-so-far starts there.
* **Iteration t = 1, 2, ..., T_max** is one update step: the solver proposes m candidates
  (m = N for PSO, GWO, JADE and ALO; m = N - elites for GA, whose elites keep their known
  fitness), the problem evaluates them (m evaluations), and the solver applies its selection.
  After iteration t the run has used ``N + t * m`` evaluations (``evaluations_curve[t]``); a full
  run uses N + T_max * m (15,030 for N = 30, T_max = 500, m = 30).
* The best-so-far is the candidate of lowest search fitness among everything evaluated so far;
  it changes only on a *strict* improvement (ties keep the older point). ``best_fitness[t]`` and
  ``best_f_pose[t]`` are its fitness and f_pose after iteration t, so both curves have
  ``iterations + 1`` entries and ``best_fitness`` is non-increasing.
* **Stop rule.** With stagnation window S, the run stops at the end of the first iteration t at
  which the best-so-far has not strictly improved during the last S iterations (t - S + 1 .. t);
  stop_reason "stagnation". Otherwise it ends after iteration T_max, stop_reason "max_iterations"
  (when both happen at t = T_max, "stagnation" is reported). ``Budget.stagnation = None`` turns
  the early stop off. With ``Budget.time_limit`` (s) the run also stops at the end of the first
  iteration at which that much wall time has passed since the search started (stop_reason
  "time_limit"; checked after the stagnation test). A constant function improves only at
  iteration 0, so it stops at iteration
  t = S with ``N + S * m`` evaluations: for the paper's protocol (N 30, S 300) iteration 300 and
  9,030 evaluations (GA with 2 elites: 30 + 300 * 28 = 8,430). Counting the initial population as
  iteration 1, as the MATLAB originals do, this is "iteration 301".
* **Stop rule options** (``Budget``; the defaults are the rule above). ``stagnation_unit =
  "evaluations"`` reads S as evaluations: the window is ceil(S / m) iterations (S 300, m 30: 10
  iterations). ``tolerance = tau > 0`` also stops, with stop_reason "tolerance", at the first
  iteration t >= S (the window in iterations) at which the best-so-far fitness improved over
  the last S iterations by at most tau times its value S iterations earlier:
  ``best[t - S] - best[t] <= tau * |best[t - S]|`` (tau = 0 is the strict rule above).
* **Schedules** (PSO's w, GWO's a, ALO's ratio I and walk index) are functions of t and T_max
  only, never of the iteration at which a run happens to stop. Each solver maps t to the loop
  counter of its original code: the step that produces iteration t's population follows the
  original's evaluation of its (t - 1)-th population (see each solver's docstring).
* Two clocks (``time.perf_counter``). ``time_s`` is the wall time of the whole ``solve`` call,
  what a caller waits for: hyperparameter checks, the draw of the initial population, the
  search, ``measures`` and the result's assembly (every solver's ``solve``, peers included, is
  timed by :class:`Solver` itself, see :meth:`Solver.__init_subclass__`). ``search_s`` is the
  search alone: for the metaheuristics the evaluation of the initial population, the solver's
  set-up and the iteration loop; each solver's docstring says what its search covers. So
  ``search_s <= time_s``, and ``time_s - search_s`` is the call's overhead. Each solver's numba
  kernels are compiled (or loaded from the cache) by a tiny warm-up run the first time the solver
  is used in a process, outside any timing; the problem's own kernels are warmed by
  :func:`ikbench.solvers.warmup.warm_up_solver`.

Warm start
----------
Every solver's ``solve(problem, hyperparameters, budget, rng, *, initial_points=None)`` takes
optional start points, an array (k, n) with 0 <= k <= N (N = ``budget.population``); anything
else (another shape, k > N, NaN or inf) is a ValueError naming ``initial_points``. The points are
clipped into [lower, upper]. The metaheuristics still draw the initial population from ``rng``
first, exactly as without a warm start, and then replace its first k rows by the points (so the
rest of the population and every later draw are those of the cold run: common random numbers are
kept); iteration 0 evaluates them with the rest, so the best-so-far is never worse than the best
given point. ``initial_points=None`` (or k = 0) is the cold run, bit for bit. LM starts from
``initial_points[0]`` instead of its ``q0``; a hybrid "X+LM" passes the points to X.
"""

from __future__ import annotations

import functools
import math
import time
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from typing import Any, ClassVar

import numpy as np
from numba import njit

from ikbench.solvers._random import new_stream
from ikbench.solvers.hyperparameters import Hyperparameter, declared, design_choices, from_defaults
from ikbench.solvers.seeding import initial_population

__all__ = [
    "Budget",
    "SolverResult",
    "FunctionProblem",
    "Solver",
    "Metaheuristic",
    "problem_bounds",
    "check_initial_points",
    "as_generator",
    "STOP_REASONS",
    "STAGNATION_UNITS",
    "stall_window",
]

STOP_REASONS = ("max_iterations", "stagnation", "tolerance", "time_limit")
STAGNATION_UNITS = ("iterations", "evaluations")


_BUDGET_FIELDS = ("population", "max_iterations", "stagnation", "stagnation_unit",
                  "tolerance", "time_limit")  # fmt: skip


@dataclass(frozen=True)
class Budget:
    """Population size N, iteration limit T_max, stagnation window S (None = no early stop) in
    iterations or evaluations, the relative tolerance of the stop rule (module docstring), and
    an optional wall-time limit of the search in s (None = none; results then depend on the
    machine's speed)."""

    population: int = 30
    max_iterations: int = 500
    stagnation: int | None = 300
    stagnation_unit: str = "iterations"
    tolerance: float = 0.0
    time_limit: float | None = None

    def __post_init__(self) -> None:
        if self.stagnation_unit not in STAGNATION_UNITS:
            raise ValueError(
                f"Budget.stagnation_unit must be one of {list(STAGNATION_UNITS)}, "
                f"got {self.stagnation_unit!r}"
            )
        if not (math.isfinite(self.tolerance) and self.tolerance >= 0.0):
            raise ValueError(f"Budget.tolerance must be a finite number >= 0, got {self.tolerance}")
        if self.tolerance > 0.0 and self.stagnation is None:
            raise ValueError("Budget.tolerance needs a stagnation window (stagnation not None)")
        if int(self.population) != self.population or self.population < 4:
            raise ValueError(f"Budget.population must be an integer >= 4, got {self.population}")
        if int(self.max_iterations) != self.max_iterations or self.max_iterations < 0:
            raise ValueError(
                f"Budget.max_iterations must be an integer >= 0, got {self.max_iterations}"
            )
        if self.stagnation is not None and (
            int(self.stagnation) != self.stagnation or self.stagnation < 1
        ):
            raise ValueError(
                f"Budget.stagnation must be None or an integer >= 1, got {self.stagnation}"
            )
        if self.time_limit is not None and not (
            isinstance(self.time_limit, int | float) and 0 < self.time_limit < math.inf
        ):
            raise ValueError(f"Budget.time_limit must be None or > 0 s, got {self.time_limit}")

    @classmethod
    def from_mapping(cls, values: Mapping, **overrides) -> Budget:
        """The budget of a job spec's or config's budget keys (population, max_iterations,
        stagnation, and optionally stagnation_unit, tolerance, time_limit; other keys are
        ignored), with ``overrides`` replacing any of them. The one place a budget is built
        from configuration."""
        given = {name: values[name] for name in _BUDGET_FIELDS if name in values}
        given.update(overrides)
        for name in ("population", "max_iterations"):
            if name in given:
                given[name] = int(given[name])
        if given.get("stagnation") is not None:
            given["stagnation"] = int(given["stagnation"])
        return cls(**given)


@dataclass(slots=True)
class SolverResult:
    """The outcome of one run (a plain record: the frozen dataclass's per-field
    ``object.__setattr__`` cost ~2 us per result, 5 % of an LSQ-LM-jit call).

    Attributes:
        q: best point found, shape (n,).
        fitness: its search fitness; f_pose: its reported objective (f_pose_out of evaluate).
        measures: ``problem.measures(q)`` when the problem has it (PoseMeasures), else None.
        best_fitness, best_f_pose: best-so-far after each iteration, shape (iterations + 1,).
        evaluations_curve: objective evaluations used after each iteration, (iterations + 1,).
        evaluations: total objective evaluations (initial population included).
        iterations: update iterations run (iteration 0, the initial population, not counted).
        stop_reason: one of STOP_REASONS ("max_iterations", "stagnation", "tolerance",
            "time_limit").
        time_s: wall time of the whole ``solve`` call, s (set by :class:`Solver` when the call
            returns; NaN on a result that did not come out of ``solve``).
        search_s: wall time of the search alone, s (see the module docstring).
        solver: the registry name; info: solver-specific diagnostics (plain floats, ints, bools
            and strings).
    """

    q: np.ndarray
    fitness: float
    f_pose: float
    measures: Any
    best_fitness: np.ndarray
    best_f_pose: np.ndarray
    evaluations_curve: np.ndarray
    evaluations: int
    iterations: int
    stop_reason: str
    time_s: float = math.nan
    search_s: float = math.nan
    solver: str = ""
    info: dict = field(default_factory=dict)


class FunctionProblem:
    """A box-constrained test problem from a vectorised function.

    ``func(population (m, n)) -> (m,)`` gives the search fitness; ``f_pose(population)`` the
    reported objective (default: the fitness itself).
    """

    def __init__(
        self,
        func: Callable[[np.ndarray], np.ndarray],
        lower,
        upper,
        f_pose: Callable[[np.ndarray], np.ndarray] | None = None,
    ) -> None:
        self.func = func
        self.f_pose = f_pose
        self.lower = np.asarray(lower, dtype=np.float64).copy()
        self.upper = np.asarray(upper, dtype=np.float64).copy()
        self.n_dims = int(self.lower.shape[0])

    def evaluate(self, population: np.ndarray, fitness_out: np.ndarray, f_pose_out: np.ndarray):
        fitness_out[:] = self.func(population)
        f_pose_out[:] = fitness_out if self.f_pose is None else self.f_pose(population)


@njit(cache=True)
def _valid_box(lower, upper):
    """True when every bound is finite and lower < upper (lower, upper (n,) float64)."""
    for i in range(lower.shape[0]):
        if not (math.isfinite(lower[i]) and math.isfinite(upper[i]) and lower[i] < upper[i]):
            return False
    return True


@njit(cache=True)
def _clip_finite(points, lower, upper):
    """Clip points (k, n) into [lower, upper] in place; False (points untouched from the first
    bad row on) when a value is NaN or inf."""
    for r in range(points.shape[0]):
        for i in range(points.shape[1]):
            x = points[r, i]
            if not math.isfinite(x):
                return False
            points[r, i] = min(max(x, lower[i]), upper[i])
    return True


def problem_bounds(problem) -> tuple[np.ndarray, np.ndarray]:
    """(lower, upper) of a problem as fresh writable float64 (n,) copies (one numba signature
    whatever the problem holds), checked finite with lower < upper."""
    lower = np.array(problem.lower, dtype=np.float64, order="C")
    upper = np.array(problem.upper, dtype=np.float64, order="C")
    if lower.ndim != 1 or lower.shape != upper.shape or lower.shape[0] == 0:
        raise ValueError(f"problem bounds must be two (n,) arrays, got {lower.shape} {upper.shape}")
    if not _valid_box(lower, upper):
        raise ValueError("problem bounds must be finite with lower < upper on every dimension")
    return lower, upper


def check_initial_points(initial_points, population: int, lower, upper) -> np.ndarray | None:
    """Warm-start points (module docstring) as a fresh (k, n) float64 array clipped into the box.

    None stays None; a k = 0 array gives an empty (0, n) array. ValueError naming
    ``initial_points`` for another shape, k > ``population`` or a non-finite value.
    """
    if initial_points is None:
        return None
    n_dims = lower.shape[0]
    try:
        points = np.array(initial_points, dtype=np.float64, order="C")
    except (TypeError, ValueError):
        raise ValueError(f"initial_points must be a numeric (k, {n_dims}) array") from None
    if points.ndim != 2 or points.shape[1] != n_dims or points.shape[0] > population:
        raise ValueError(
            f"initial_points must have shape (k, {n_dims}) with k <= population = {population},"
            f" got {points.shape}"
        )
    if not _clip_finite(points, lower, upper):
        raise ValueError("initial_points contains NaN or inf")
    return points


def as_generator(rng) -> np.random.Generator:
    """The run's Generator; an int or SeedSequence is accepted for convenience (tests, REPL)."""
    if isinstance(rng, np.random.Generator):
        return rng
    if rng is None:
        raise ValueError("solve() needs the run's numpy Generator (seeding.run_generator)")
    return np.random.default_rng(rng)


def _timed_call(solve: Callable) -> Callable:
    """``solve`` with its result's ``time_s`` set to the wall time of the call (s).

    An outer timed call (a subclass's solve calling ``super().solve``) sets it last, so the
    outermost call is what ``time_s`` reports."""

    @functools.wraps(solve)
    def timed_solve(self, *args, **kwargs):
        started = time.perf_counter()
        result = solve(self, *args, **kwargs)
        result.time_s = time.perf_counter() - started
        return result

    timed_solve.__wrapped_solve__ = solve
    return timed_solve


class Solver:
    """A named solver with declared hyperparameters (the protocol a plugin implements too).

    Subclasses set ``name`` and ``HYPERPARAMETERS``, a tuple of
    :class:`~ikbench.solvers.hyperparameters.Hyperparameter` (name, default, one-line meaning,
    bounds, choices); the class's ``defaults`` (name -> default) and ``choices`` (name ->
    allowed strings) are derived from it when the class is created, and every value
    :meth:`resolve` accepts passes its declaration's type and range check. (A class written
    with a plain ``defaults`` dict, and ``choices``, gets undeclared entries from it.) They
    override :meth:`check` for checks that involve several values and implement :meth:`solve`.
    Every ``solve`` a subclass defines is timed as a whole (``time_s`` of its result, the module
    docstring), so no solver can leave its own overhead out.
    """

    name: ClassVar[str] = ""
    HYPERPARAMETERS: ClassVar[tuple[Hyperparameter, ...]] = ()
    defaults: ClassVar[Mapping[str, Any]] = {}
    choices: ClassVar[Mapping[str, tuple]] = {}

    def __init_subclass__(cls, **kwargs) -> None:
        super().__init_subclass__(**kwargs)
        if "solve" in cls.__dict__:
            cls.solve = _timed_call(cls.__dict__["solve"])
        if "HYPERPARAMETERS" in cls.__dict__:
            cls.HYPERPARAMETERS = declared(cls.__dict__["HYPERPARAMETERS"], cls.__qualname__)
            cls.defaults = {h.name: h.default for h in cls.HYPERPARAMETERS}
            cls.choices = {h.name: h.choices for h in cls.HYPERPARAMETERS if h.choices}
        elif "defaults" in cls.__dict__ or "choices" in cls.__dict__:
            inherited = super(cls, cls).HYPERPARAMETERS
            cls.HYPERPARAMETERS = declared(
                from_defaults(cls.defaults, cls.choices, inherited), cls.__qualname__
            )
        if "DESIGN_CHOICES" in cls.__dict__:
            cls.DESIGN_CHOICES = design_choices(
                cls.__dict__["DESIGN_CHOICES"], cls.HYPERPARAMETERS, cls.__qualname__
            )

    def resolve(self, hyperparameters: Mapping | None = None) -> dict:
        """Defaults overridden by ``hyperparameters``; unknown keys or bad values -> ValueError.

        Returns a fresh dict. A call with hashable values is memoised per solver instance (the
        same keys, value types and values always resolve to the same dict), so that repeated
        solves do not repeat the checks."""
        if not hyperparameters:
            key = ()
        elif type(hyperparameters) is dict:
            values = tuple(hyperparameters.values())
            key = (tuple(hyperparameters), values, tuple(map(type, values)))
        else:
            key = None
        cache = self.__dict__.setdefault("_resolved", {})
        try:  # one hash of the key (an unhashable value: no memo)
            return dict(cache[key])
        except KeyError:
            pass
        except TypeError:
            key = None
        hp = self._resolve(hyperparameters)
        if key is not None:
            cache[key] = dict(hp)
        return hp

    def _resolve(self, hyperparameters: Mapping | None) -> dict:
        given = dict(hyperparameters or {})
        declarations = {h.name: h for h in self.HYPERPARAMETERS}
        unknown = sorted(set(given) - set(declarations))
        if unknown:
            raise ValueError(
                f"{self.name}: unknown hyperparameter(s) {unknown}; allowed: {sorted(declarations)}"
            )
        hp = {key: h.default for key, h in declarations.items()}
        for key, value in given.items():
            hp[key] = declarations[key].check(self.name, value)
        self.check(hp)
        return hp

    def check(self, hp: dict) -> None:
        """Range checks of resolved hyperparameters (raise ValueError naming the key)."""

    def require(self, condition: bool, key: str, text: str, hp: dict) -> None:
        """Raise ValueError "<solver> hyperparameter <key> <text>" unless ``condition``."""
        if not condition:
            raise ValueError(f"{self.name} hyperparameter {key!r} {text}, got {hp[key]!r}")

    def solve(
        self,
        problem,
        hyperparameters: Mapping | None,
        budget: Budget,
        rng,
        *,
        initial_points=None,
    ) -> SolverResult:  # pragma: no cover - interface
        """One run; ``initial_points`` (k, n) warm-starts it (see the module docstring)."""
        raise NotImplementedError

    def __repr__(self) -> str:
        return f"<solver {self.name}>"


def stall_window(stagnation: int | None, unit: str, max_iterations: int,
                 per_iteration: int) -> int:  # fmt: skip
    """The stagnation window in iterations of a solver proposing ``per_iteration`` candidates
    per iteration (the module docstring's stop rule): ceil(S / m) for a window of S
    evaluations, S for one in iterations, T_max + 1 (never stops early) for none. The replay
    of stop rules (:mod:`ikbench.discrepancy.replay`) counts with it too."""
    if stagnation is None:
        return int(max_iterations) + 1
    if unit == "evaluations":
        return max(1, math.ceil(int(stagnation) / int(per_iteration)))
    return int(stagnation)


@njit(cache=True)
def _track_best(candidates, fitness, f_pose, best_q, best, curve_fitness, curve_f_pose, t):
    """Fold one evaluated batch into the best-so-far; record the curves at index t.

    best = [fitness, f_pose] of the best-so-far (float64 (2,)), best_q (n,) its point.
    Returns True on a strict improvement (NaN never improves).
    """
    k = -1
    f_min = best[0]
    for i in range(fitness.shape[0]):
        if fitness[i] < f_min:
            f_min = fitness[i]
            k = i
    if k >= 0:
        best[0] = fitness[k]
        best[1] = f_pose[k]
        best_q[:] = candidates[k]
    curve_fitness[t] = best[0]
    curve_f_pose[t] = best[1]
    return k >= 0


class Metaheuristic(Solver):
    """A population method run by the shared loop :meth:`solve`.

    Subclasses implement three hooks (all arrays float64, C-contiguous):
      ``start(hp, budget, lower, upper, population (N, n), fitness (N,), f_pose (N,), stream)``
          -> state, any object with an attribute ``candidates`` (m, n): the buffer ``propose``
          fills. ``population`` and its evaluation may be kept (they are the solver's to own).
      ``propose(state, t) -> candidates`` (m, n), inside the bounds, for iteration t >= 1.
      ``accept(state, t, fitness (m,), f_pose (m,))`` applies selection after the evaluation.
    They may add checks that involve the budget (``check_budget``), diagnostics
    (``info(state) -> dict``) and ``members(state) -> (points (M, n), fitness (M,))``, the final
    population with its search fitness (:meth:`search` returns it; the hybrids polish from it).
    """

    _warmed: ClassVar[bool] = False

    def start(self, hp, budget, lower, upper, population, fitness, f_pose, stream):
        raise NotImplementedError

    def propose(self, state, t: int) -> np.ndarray:
        raise NotImplementedError

    def accept(self, state, t: int, fitness: np.ndarray, f_pose: np.ndarray) -> None:
        raise NotImplementedError

    def info(self, state) -> dict:
        return {}

    def members(self, state) -> tuple[np.ndarray, np.ndarray]:
        """The final population and its search fitness; by default none (shape (0, n), (0,))."""
        return state.candidates[:0], np.empty(0)

    def check_budget(self, hp: dict, budget: Budget) -> None:
        """Checks that need the budget too (e.g. GA's elites < N); raise ValueError."""

    def candidates_per_iteration(self, hp: dict, budget: Budget) -> int:
        """m, the candidates each iteration t >= 1 proposes and evaluates (``hp`` resolved):
        N, unless the solver carries members over unevaluated (GA's elites). A stagnation
        window in evaluations is ceil(S / m) iterations."""
        return budget.population

    def warm_up(self) -> None:
        """Compile (or load from numba's cache) this solver's kernels with a tiny run."""
        if type(self)._warmed:
            return
        type(self)._warmed = True
        problem = FunctionProblem(lambda x: np.sum(x * x, axis=1), [-1.0] * 2, [1.0] * 2)
        self.solve(problem, None, Budget(population=6, max_iterations=3, stagnation=2), 0)

    def solve(
        self,
        problem,
        hyperparameters: Mapping | None = None,
        budget: Budget | None = None,
        rng=None,
        *,
        initial_points=None,
    ) -> SolverResult:
        """Run the search (see the module docstring for iterations, evaluations, stopping and
        the warm start by ``initial_points``)."""
        return self.search(problem, hyperparameters, budget, rng, initial_points=initial_points)[0]

    def search(
        self,
        problem,
        hyperparameters: Mapping | None = None,
        budget: Budget | None = None,
        rng=None,
        *,
        initial_points=None,
    ) -> tuple[SolverResult, np.ndarray, np.ndarray]:
        """:meth:`solve`, also returning copies of the final population (points (M, n)) and its
        search fitness (M,) from :meth:`members`. Its result's ``time_s`` is the wall time of
        this call (``solve`` then reports its own)."""
        called = time.perf_counter()
        hp = self.resolve(hyperparameters)
        budget = Budget() if budget is None else budget
        self.check_budget(hp, budget)
        lower, upper = problem_bounds(problem)
        start_points = check_initial_points(initial_points, budget.population, lower, upper)
        rng = as_generator(rng)
        self.warm_up()
        population = initial_population(rng, budget.population, lower, upper)
        if start_points is not None:
            population[: start_points.shape[0]] = start_points
        stream = new_stream(rng)
        n_pop, n_dims, t_max = budget.population, lower.shape[0], budget.max_iterations
        fitness, f_pose = np.empty(n_pop), np.empty(n_pop)
        best_q, best = np.empty(n_dims), np.array([np.inf, np.inf])
        curve_fitness, curve_f_pose = np.empty(t_max + 1), np.empty(t_max + 1)
        curve_evals = np.empty(t_max + 1, dtype=np.int64)

        # the loop's arrays are all kernel arrays: a problem may take them unchecked
        evaluate = getattr(problem, "evaluate_buffers", problem.evaluate)
        started = time.perf_counter()
        deadline = math.inf if budget.time_limit is None else started + budget.time_limit
        evaluate(population, fitness, f_pose)
        _track_best(population, fitness, f_pose, best_q, best, curve_fitness, curve_f_pose, 0)
        evaluations = n_pop
        curve_evals[0] = n_pop
        state = self.start(hp, budget, lower, upper, population, fitness, f_pose, stream)
        n_cand = state.candidates.shape[0]
        window = stall_window(
            budget.stagnation, budget.stagnation_unit, budget.max_iterations, n_cand
        )
        cand_fitness, cand_f_pose = np.empty(n_cand), np.empty(n_cand)
        stop_reason, stalled, t = "max_iterations", 0, 0
        propose, accept, tolerance = self.propose, self.accept, budget.tolerance
        timed = budget.time_limit is not None
        for t in range(1, t_max + 1):  # ~15 us per iteration: keep Python work out of it
            candidates = propose(state, t)
            evaluate(candidates, cand_fitness, cand_f_pose)
            accept(state, t, cand_fitness, cand_f_pose)
            if _track_best(
                candidates, cand_fitness, cand_f_pose, best_q, best, curve_fitness, curve_f_pose, t
            ):
                stalled = 0
            else:
                stalled += 1
            if stalled >= window:
                stop_reason = "stagnation"
                break
            if tolerance > 0.0 and t >= window:
                before = curve_fitness[t - window]
                if before - curve_fitness[t] <= tolerance * abs(before):
                    stop_reason = "tolerance"
                    break
            if timed and time.perf_counter() >= deadline:
                stop_reason = "time_limit"
                break
        elapsed = time.perf_counter() - started
        evaluations += t * n_cand  # N + t m after iteration t (module docstring)
        curve_evals[1 : t + 1] = n_pop + n_cand * np.arange(1, t + 1)

        measures = problem.measures(best_q.copy()) if hasattr(problem, "measures") else None
        points, points_fitness = self.members(state)
        result = SolverResult(
            q=best_q,
            fitness=float(best[0]),
            f_pose=float(best[1]),
            measures=measures,
            best_fitness=curve_fitness[: t + 1].copy(),
            best_f_pose=curve_f_pose[: t + 1].copy(),
            evaluations_curve=curve_evals[: t + 1].copy(),
            evaluations=int(evaluations),
            iterations=int(t),
            stop_reason=stop_reason,
            search_s=elapsed,
            solver=self.name,
            info=self.info(state),
        )
        points, points_fitness = points.copy(), points_fitness.copy()
        result.time_s = time.perf_counter() - called
        return result, points, points_fitness
