"""Solvers: registry, hyperparameters, the shared loop's accounting and stop rule, determinism,
common random numbers, warm starts, the ALO walks, and search quality on test functions and the
UR3 poses."""

from __future__ import annotations

import numpy as np
import pytest
from numba import njit

from ikbench.kinematics.objective import PoseProblem
from ikbench.kinematics.pose import Pose
from ikbench.solvers import Budget, FunctionProblem, get_solver, solver_names
from ikbench.solvers import levenberg_marquardt as lm
from ikbench.solvers._order import smallest_stable
from ikbench.solvers._random import below, new_stream, next_u64, uniform
from ikbench.solvers._walks import WALK_TABLES, walk_summaries
from ikbench.solvers.alo import _merge, _trap_value, elite_pool_size, shrink_ratio
from ikbench.solvers.jade import pbest_count
from ikbench.solvers.seeding import initial_population, run_generator

METAHEURISTICS = ["PSO", "GWO", "GA", "JADE", "ALO"]
MASTER = 2026
D = 6
BOX = ([-np.pi] * D, [np.pi] * D)


def candidates_per_iteration(name: str, budget: Budget) -> int:
    """m of the base docstring: N, or N - elites for GA (2 by default)."""
    return budget.population - (2 if name == "GA" else 0)


class Recorder:
    """Wrap a problem and keep a copy of every evaluated batch and its fitness."""

    def __init__(self, inner):
        self.inner = inner
        self.lower, self.upper = inner.lower, inner.upper
        self.batches: list[np.ndarray] = []
        self.fitness: list[np.ndarray] = []

    def evaluate(self, population, fitness_out, f_pose_out):
        self.inner.evaluate(population, fitness_out, f_pose_out)
        self.batches.append(population.copy())
        self.fitness.append(fitness_out.copy())


def sphere(x):
    return np.sum(x * x, axis=1)


SHIFT = np.array([0.5, -1.0, 1.5, -0.3, 0.8, -1.2])
WEIGHTS = 10.0 ** (2.0 * np.arange(D) / (D - 1))  # condition number 100


def shifted_ellipsoid(x):
    return np.sum(WEIGHTS * (x - SHIFT) ** 2, axis=1)


def rastrigin(x):
    return 10.0 * x.shape[1] + np.sum(x * x - 10.0 * np.cos(2.0 * np.pi * x), axis=1)


@pytest.fixture(scope="module")
def pose_problems(ur3, paper_poses):
    return {name: PoseProblem(ur3, pose) for name, pose in paper_poses.items()}


# ---------------------------------------------------------------------------- registry
def test_registry_names_are_exact():
    names = solver_names(peers=False, plugins=False)  # plugins: test_plugins.py
    assert names[:6] == ["PSO", "GWO", "GA", "JADE", "ALO", "LM"]
    assert set(names[6:]) == {f"{m}+LM" for m in METAHEURISTICS}
    for name in names:
        assert get_solver(name).name == name
    assert solver_names(hybrids=False, peers=False, plugins=False) == names[:6]


@pytest.mark.parametrize("bad", ["pso", "Jade", "LM+LM", "FOO+LM", "+LM", "JADE+lm", "SA"])
def test_unknown_solver_is_a_clear_error(bad):
    with pytest.raises(ValueError, match="unknown solver") as err:
        get_solver(bad)
    assert "JADE+LM" in str(err.value) and "PSO" in str(err.value)


def test_paper_defaults_and_config_names():
    expected = {
        "PSO": {"w_max": 0.9, "w_min": 0.4, "c1": 1.8, "c2": 2.0},
        "GWO": {"a_initial": 2.0, "a_final": 0.0},
        "GA": {"pc": 0.85, "pm": 0.05},
        "JADE": {"mu_F0": 0.5, "mu_CR0": 0.9, "p": 0.05, "c": 0.1, "archive": True},
        "ALO": {"elite_ratio": 0.1, "fix_sign_quirk": False},
    }
    config_keys = {
        "PSO": {"w_max", "w_min", "c1", "c2", "v_max_fraction", "boundary"},
        "GWO": {"a_initial", "a_final"},
        "GA": {"pc", "pm", "elites", "tournament_size", "blx_alpha", "mutation_scale"},
        "JADE": {"mu_F0", "mu_CR0", "p", "c", "archive"},
        "ALO": {"elite_ratio", "fix_sign_quirk"},
    }
    for name, values in expected.items():
        defaults = get_solver(name).defaults
        assert {k: defaults[k] for k in values} == values
        assert config_keys[name] <= set(defaults)
        assert get_solver(f"{name}+LM").defaults["polish_tolerance"] == 1e-12


def test_unknown_hyperparameter_names_key_and_allowed():
    problem = FunctionProblem(sphere, *BOX)
    with pytest.raises(ValueError) as err:
        get_solver("PSO").solve(problem, {"inertia": 0.7}, Budget(), 0)
    message = str(err.value)
    assert "'inertia'" in message and "w_max" in message and "boundary" in message
    with pytest.raises(ValueError, match="'polish_tolerance'"):
        get_solver("JADE").resolve({"polish_tolerance": 1e-9})
    assert get_solver("JADE+LM").resolve({"polish_tolerance": 1e-9, "p": 0.1})["p"] == 0.1


@pytest.mark.parametrize(
    "name, hp, match",
    [
        ("PSO", {"boundary": "bounce"}, "boundary"),
        ("PSO", {"c1": "fast"}, "c1"),
        ("PSO", {"w_max": 0.3}, "w_max"),
        ("GA", {"pc": 1.5}, "pc"),
        ("GA", {"elites": 1.5}, "elites"),
        ("JADE", {"archive": 1}, "archive"),
        ("JADE", {"p": 0.0}, "'p'"),
        ("ALO", {"elite_ratio": -0.1}, "elite_ratio"),
        ("LM", {"tolerance": -1.0}, "tolerance"),
        ("JADE+LM", {"polish_candidates": 0}, "polish_candidates"),
        ("JADE+LM", {"polish_restarts": -1}, "polish_restarts"),
        ("JADE+LM", {"polish_separation": -0.1}, "polish_separation"),
        ("PSO+LM", {"polish_tolerance": 0.0}, "tolerance"),
    ],
)
def test_bad_hyperparameter_values(name, hp, match):
    with pytest.raises(ValueError, match=match):
        get_solver(name).resolve(hp)


def test_budget_checks():
    with pytest.raises(ValueError, match="population"):
        Budget(population=2)
    with pytest.raises(ValueError, match="stagnation"):
        Budget(stagnation=0)
    with pytest.raises(ValueError, match="elites"):
        get_solver("GA").solve(FunctionProblem(sphere, *BOX), {"elites": 9}, Budget(10), 0)


# ---------------------------------------------------------------------------- the loop
@pytest.mark.parametrize("name", METAHEURISTICS)
def test_constant_function_stops_exactly(name):
    """Only iteration 0 improves (from +inf): the stop comes at the end of iteration S."""
    problem = Recorder(FunctionProblem(lambda x: np.zeros(len(x)), *BOX))
    budget = Budget(population=30, max_iterations=500, stagnation=300)
    res = get_solver(name).solve(problem, None, budget, run_generator(MASTER, "flat", 0))
    m = candidates_per_iteration(name, budget)
    assert res.stop_reason == "stagnation"
    assert res.iterations == 300
    assert res.evaluations == 30 + 300 * m  # 9,030 (GA: 8,430)
    assert len(problem.batches) == 301
    assert res.best_fitness.shape == res.evaluations_curve.shape == (301,)
    assert res.evaluations_curve[0] == 30 and res.evaluations_curve[-1] == res.evaluations
    np.testing.assert_array_equal(res.q, problem.batches[0][0])  # ties keep the oldest


@pytest.mark.parametrize("name", METAHEURISTICS)
def test_full_budget_without_early_stop(name):
    problem = Recorder(FunctionProblem(lambda x: np.zeros(len(x)), *BOX))
    budget = Budget(population=12, max_iterations=40, stagnation=None)
    res = get_solver(name).solve(problem, None, budget, 1)
    m = candidates_per_iteration(name, budget)
    assert (res.stop_reason, res.iterations, res.evaluations) == ("max_iterations", 40, 12 + 40 * m)
    assert sum(len(b) for b in problem.batches) == res.evaluations


@pytest.mark.parametrize("name", METAHEURISTICS)
def test_accounting_bounds_and_best_so_far(name):
    """Every evaluation counted; nothing evaluated outside the box; the best-so-far is the
    running minimum of everything evaluated, non-increasing, with its own f_pose."""
    lower, upper = np.array([-1.0, 0.0, -2.0, 0.5]), np.array([1.0, 3.0, -1.0, 0.6])
    inner = FunctionProblem(
        lambda x: rastrigin(x - 0.9), lower, upper, f_pose=lambda x: np.sqrt(sphere(x))
    )
    problem = Recorder(inner)
    res = get_solver(name).solve(problem, None, Budget(20, 120, 60), run_generator(MASTER, "r", 3))
    pops = np.concatenate(problem.batches)
    assert np.all(pops >= lower) and np.all(pops <= upper)
    sizes = np.array([len(b) for b in problem.batches])
    assert res.evaluations == sizes.sum() == res.evaluations_curve[-1]
    np.testing.assert_array_equal(res.evaluations_curve, np.cumsum(sizes))
    running = np.minimum.accumulate([f.min() for f in problem.fitness])
    np.testing.assert_array_equal(res.best_fitness, running)
    assert np.all(np.diff(res.best_fitness) <= 0)
    assert res.fitness == running[-1] == rastrigin(res.q[None] - 0.9)[0]
    assert res.f_pose == np.sqrt(sphere(res.q[None]))[0] == res.best_f_pose[-1]
    assert res.measures is None and res.time_s > 0


@pytest.mark.parametrize("name, boundary", [("PSO", "wrap"), ("PSO", "redraw"), ("GA", "wrap")])
def test_boundary_modes_stay_in_the_box(name, boundary):
    lower, upper = np.full(3, -1.0), np.full(3, 2.0)
    problem = Recorder(FunctionProblem(lambda x: sphere(x - 5.0), lower, upper))
    get_solver(name).solve(problem, {"boundary": boundary}, Budget(10, 50, None), 4)
    pops = np.concatenate(problem.batches)
    assert np.all(pops >= lower) and np.all(pops <= upper)


@pytest.mark.parametrize("name", METAHEURISTICS)
def test_reproducible_and_runs_differ(name):
    problem = FunctionProblem(rastrigin, *BOX)
    budget = Budget(30, 80, 30)
    a, b, c = (
        get_solver(name).solve(problem, None, budget, run_generator(MASTER, "home", run))
        for run in (5, 5, 6)
    )
    for field in ("q", "best_fitness", "best_f_pose", "evaluations_curve"):
        np.testing.assert_array_equal(getattr(a, field), getattr(b, field))
    assert (a.fitness, a.iterations, a.evaluations) == (b.fitness, b.iterations, b.evaluations)
    assert not np.array_equal(a.q, c.q)


def test_common_random_numbers():
    """Run i of every solver evaluates the same initial population first."""
    problem = FunctionProblem(sphere, *BOX)
    expected = initial_population(run_generator(MASTER, "home", 7), 30, *problem_box(problem))
    for name in METAHEURISTICS:
        rec = Recorder(problem)
        get_solver(name).solve(rec, None, Budget(30, 3, None), run_generator(MASTER, "home", 7))
        np.testing.assert_array_equal(rec.batches[0], expected)


def problem_box(problem):
    return np.asarray(problem.lower), np.asarray(problem.upper)


@pytest.mark.parametrize("name", METAHEURISTICS)
def test_schedules_follow_t_max_not_the_stop(name):
    """An early stop only truncates the run (schedules depend on t and T_max alone)."""
    plateau = FunctionProblem(lambda x: np.floor(4.0 * sphere(x)), *BOX)
    stopped, full = Recorder(plateau), Recorder(plateau)
    solver = get_solver(name)
    res = solver.solve(stopped, None, Budget(30, 200, 5), run_generator(MASTER, "p", 0))
    solver.solve(full, None, Budget(30, 200, None), run_generator(MASTER, "p", 0))
    assert res.stop_reason == "stagnation" and res.iterations < 200
    for got, want in zip(stopped.batches, full.batches, strict=False):
        np.testing.assert_array_equal(got, want)
    if name in ("PSO", "GWO", "ALO"):  # these have schedules: another T_max changes the path
        other = Recorder(plateau)
        solver.solve(other, None, Budget(30, 150, None), run_generator(MASTER, "p", 0))
        assert not np.array_equal(other.batches[3], full.batches[3])


# ---------------------------------------------------------------------------- warm start
Q_KNOWN = np.array([0.4, -1.2, 1.1, -0.7, 1.3, 0.2])  # rad, away from singularities


@pytest.fixture(scope="module")
def known_problem(ur3):
    """A pose whose exact solution Q_KNOWN is known (its FK), and f_pose at Q_KNOWN."""
    problem = PoseProblem(ur3, Pose.from_transform("known", ur3.fk(Q_KNOWN)))
    fitness, f_pose = np.empty(1), np.empty(1)
    problem.evaluate(Q_KNOWN[None].copy(), fitness, f_pose)
    return problem, float(f_pose[0])


def assert_same_run(a, b):
    """Bit-identical results (all fields but the wall time)."""
    for name in ("q", "best_fitness", "best_f_pose", "evaluations_curve"):
        np.testing.assert_array_equal(getattr(a, name), getattr(b, name))
    for name in ("fitness", "f_pose", "evaluations", "iterations", "stop_reason", "info"):
        assert getattr(a, name) == getattr(b, name), name


@pytest.mark.parametrize("name", METAHEURISTICS)
def test_warm_start_from_an_exact_solution(name, known_problem):
    """The given point is row 0 of iteration 0 (the other rows are the cold run's draw), so the
    best-so-far can only be at least as good as it, elitist or not (PSO, GWO)."""
    problem, f_known = known_problem
    warm, cold = Recorder(problem), Recorder(problem)
    budget = Budget(30, 60, None)
    res = get_solver(name).solve(
        warm, None, budget, run_generator(MASTER, "known", 0), initial_points=Q_KNOWN[None]
    )
    get_solver(name).solve(cold, None, budget, run_generator(MASTER, "known", 0))
    np.testing.assert_array_equal(warm.batches[0][0], Q_KNOWN)
    np.testing.assert_array_equal(warm.batches[0][1:], cold.batches[0][1:])
    assert res.f_pose <= f_known < 1e-12 and res.best_f_pose[0] <= f_known


# TRAC-IK's own restarts are not reproducible (its solvers race two threads against a clock).
@pytest.mark.parametrize("name", [n for n in solver_names() if n != "TRAC-IK"])
def test_no_initial_points_is_the_cold_run(name, known_problem):
    """initial_points=None (and, for the metaheuristics, k = 0) changes nothing."""
    problem, _ = known_problem
    solver, budget = get_solver(name), Budget(20, 40, 20)
    cold = solver.solve(problem, None, budget, run_generator(MASTER, "known", 1))
    for points in (None, np.empty((0, D))):
        rng = run_generator(MASTER, "known", 1)
        assert_same_run(solver.solve(problem, None, budget, rng, initial_points=points), cold)


def test_warm_start_fills_k_rows_clipped_and_keeps_the_streams():
    problem = FunctionProblem(sphere, *BOX)
    points = np.array([[4.0, -4.0, 0.1, 0.2, 0.3, 0.4], [0.5] * D, [-0.5] * D])
    for name in METAHEURISTICS:
        warm, cold = Recorder(problem), Recorder(problem)
        budget = Budget(10, 3, None)
        rng = run_generator(MASTER, "k", 2)
        get_solver(name).solve(warm, None, budget, rng, initial_points=points)
        get_solver(name).solve(cold, None, budget, run_generator(MASTER, "k", 2))
        np.testing.assert_array_equal(warm.batches[0][:3], np.clip(points, -np.pi, np.pi))
        np.testing.assert_array_equal(warm.batches[0][3:], cold.batches[0][3:])
        full = Recorder(problem)
        everything = initial_population(np.random.default_rng(3), 10, *BOX)
        get_solver(name).solve(full, None, budget, 0, initial_points=everything)
        np.testing.assert_array_equal(full.batches[0], everything)


def test_lm_and_hybrids_use_initial_points(known_problem):
    problem, f_known = known_problem
    start = Q_KNOWN + 0.05
    warm = get_solver("LM").solve(problem, None, None, None, initial_points=start[None])
    explicit = get_solver("LM").solve(problem, {"q0": list(start)}, None, None)
    assert_same_run(warm, explicit)
    hybrid = get_solver("JADE+LM").solve(
        problem, None, Budget(30, 40, None), 0, initial_points=Q_KNOWN[None]
    )
    assert hybrid.info["search_f_pose"] <= f_known and hybrid.f_pose <= f_known


@pytest.mark.parametrize("name", ["PSO", "ALO", "LM", "GA+LM", "LSQ-LM-jit"])
@pytest.mark.parametrize(
    "points",
    [np.zeros((11, D)), np.zeros((1, D + 1)), np.zeros(D), [[np.nan] * D], "home",
     np.array([[0.0] * D, [np.inf] + [0.0] * (D - 1)])],
    ids=["k>N", "n+1", "1-D", "nan", "text", "inf-in-row-1"],
)  # fmt: skip
def test_bad_initial_points_name_the_argument(name, points, known_problem):
    problem, _ = known_problem
    with pytest.raises(ValueError, match="initial_points"):
        get_solver(name).solve(problem, None, Budget(10, 5, None), 0, initial_points=points)


# ---------------------------------------------------------------------------- test functions
# Median final fitness of 5 runs (N 30, T_max 500, stagnation 300), optimum 0. GWO's and ALO's
# bounds on the shifted ellipsoid are loose on purpose: GWO contracts towards the centre of the
# box (where it hits the sphere's optimum to 1e-80) and ALO's traps shrink by I up to 1e6 late,
# so both stall ~1e-4 away from an off-centre optimum.
QUALITY = {
    "PSO": (1e-15, 1e-15),
    "GWO": (1e-15, 1e-2),
    "GA": (1e-8, 1e-6),
    "JADE": (1e-15, 1e-15),
    "ALO": (1e-9, 1e-2),
}


@pytest.mark.parametrize("name", METAHEURISTICS)
def test_near_the_optimum_on_sphere_and_shifted_ellipsoid(name):
    solver = get_solver(name)
    for func, bound in zip((sphere, shifted_ellipsoid), QUALITY[name], strict=True):
        problem = FunctionProblem(func, *BOX)
        finals = [
            solver.solve(problem, None, Budget(), run_generator(MASTER, func.__name__, r)).fitness
            for r in range(5)
        ]
        assert np.median(finals) <= bound, (func.__name__, finals)


# ---------------------------------------------------------------------------- UR3 poses
# Scale: the best of 15,030 uniform random configurations has median f_pose 0.32-0.37 on these
# poses (a random configuration ~2.6); the paper's means are 0.23-0.65. Each of PSO, GWO, GA and
# ALO must beat random search with the same budget clearly (median <= 0.30; measured 0.04-0.22);
# JADE converges to an exact solution in most runs (median ~1e-16 for these seeds), so its
# median must be below 1e-2 (a bound that tolerates ~45% of runs in local minima).
POSE_BOUND = {"PSO": 0.30, "GWO": 0.30, "GA": 0.30, "ALO": 0.30, "JADE": 1e-2}


@pytest.mark.parametrize("name", METAHEURISTICS)
def test_median_f_pose_on_the_paper_poses(name, pose_problems):
    solver = get_solver(name)
    for pose, problem in pose_problems.items():
        results = [
            solver.solve(problem, None, Budget(), run_generator(MASTER, pose, r)) for r in range(30)
        ]
        f_pose = np.array([r.f_pose for r in results])
        assert np.median(f_pose) <= POSE_BOUND[name], (pose, np.median(f_pose))
        for r in results[:3]:
            assert r.measures is not None and abs(r.measures.f_pose - r.f_pose) < 1e-9


def test_jade_lm_reaches_exact_solutions(pose_problems):
    """JADE+LM reaches f_pose <= 1e-9 in every run on the paper poses, with every evaluation
    counted. In about a third of the runs on the painting and near-singular poses JADE ends in
    a stretched, near-barrier local minimum from which LM stalls; the restarts rescue them."""
    solver = get_solver("JADE+LM")
    restarted = 0
    for pose, problem in pose_problems.items():
        for run in range(20):
            res = solver.solve(problem, None, Budget(), run_generator(MASTER, pose, run))
            info = res.info
            assert res.f_pose <= 1e-9, (pose, run, res.f_pose, info)
            assert res.stop_reason == "tolerance" and info["polish_converged"]
            polishes, t_search = info["polishes"], info["search_iterations"]
            assert res.evaluations == info["search_evaluations"] + info["lm_evaluations"] + polishes
            assert res.iterations == t_search + polishes == len(res.best_fitness) - 1
            assert res.evaluations_curve[t_search] == info["search_evaluations"]
            assert res.evaluations_curve[-1] == res.evaluations
            assert np.all(np.diff(res.best_fitness) <= 0) and res.fitness == res.best_fitness[-1]
            restarted += info["polish_restarts_run"] > 0
    assert restarted >= 5  # these seeds do exercise the restarts


def test_polish_restarts_come_from_the_run_generator(pose_problems, ur3):
    """A run whose first polish fails: the single polish (polish_candidates 1, polish_restarts 0)
    stays in the local minimum; by default the answer is LM's from the last restart point, the
    next uniform draw of the run's generator after JADE's own."""
    problem, budget = pose_problems["industrial_painting"], Budget()
    single = get_solver("JADE+LM").solve(
        problem,
        {"polish_candidates": 1, "polish_restarts": 0},
        budget,
        run_generator(MASTER, "industrial_painting", 0),
    )
    assert single.info["polishes"] == 1 and not single.info["polish_converged"]
    assert single.f_pose > 1e-3 and single.stop_reason == "stagnation"
    res = get_solver("JADE+LM").solve(
        problem, None, budget, run_generator(MASTER, "industrial_painting", 0)
    )
    assert res.f_pose <= 1e-9 and res.info["polish_restarts_run"] >= 1
    assert res.info["search_f_pose"] == single.info["search_f_pose"]
    rng = run_generator(MASTER, "industrial_painting", 0)
    get_solver("JADE").solve(problem, None, budget, rng)
    draws = [initial_population(rng, 1, ur3.lower, ur3.upper)[0] for _ in range(50)]
    last = draws[res.info["polish_restarts_run"] - 1]
    settings = lm.LMSettings(tolerance=1e-12, max_iterations=100)
    np.testing.assert_array_equal(res.q, lm.solve_lm(ur3, problem.target, last, settings).q)


@pytest.mark.parametrize("name", METAHEURISTICS)
def test_members_are_the_final_population(name):
    """search() also returns the final population and its fitness (the hybrids' polish starts);
    all but GWO keep the best-so-far among them."""
    problem = FunctionProblem(rastrigin, *BOX)
    res, points, fitness = get_solver(name).search(
        problem, None, Budget(20, 30, None), run_generator(MASTER, "m", 0)
    )
    assert points.shape == (20, D) and fitness.shape == (20,)
    np.testing.assert_array_equal(fitness, rastrigin(points))
    if name == "GWO":
        assert fitness.min() >= res.fitness
    else:
        assert fitness.min() == res.fitness


def test_lm_solver(pose_problems, ur3):
    lm_solver = get_solver("LM")
    for pose, problem in pose_problems.items():
        res = lm_solver.solve(problem, None, Budget(), run_generator(MASTER, pose, 0))
        assert res.stop_reason == "tolerance" and res.info["converged"]
        assert res.f_pose < 1e-8 and res.iterations <= 10
        assert len(res.best_fitness) == res.iterations + 1
    problem = pose_problems["home"]
    rng_a, rng_b = run_generator(MASTER, "home", 3), run_generator(MASTER, "home", 3)
    random_seed = lm_solver.solve(problem, {"q0": "random"}, None, rng_a)
    q0 = initial_population(rng_b, 1, ur3.lower, ur3.upper)[0]
    explicit = lm_solver.solve(problem, {"q0": list(q0)}, None, None)
    np.testing.assert_array_equal(random_seed.q, explicit.q)
    with pytest.raises(TypeError, match="PoseProblem"):
        lm_solver.solve(FunctionProblem(sphere, *BOX), None, None, 0)
    with pytest.raises(ValueError, match="q0"):
        lm_solver.solve(problem, {"q0": [0.0, 1.0]}, None, 0)
    with pytest.raises(ValueError, match="q0"):
        lm_solver.resolve({"q0": "home"})
    as_array = lm_solver.solve(problem, {"q0": np.array(q0)}, None, None)
    np.testing.assert_array_equal(as_array.q, explicit.q)


# ---------------------------------------------------------------------------- pieces
@njit
def _words(state, n):
    out = np.empty(n, dtype=np.uint64)
    for i in range(n):
        out[i] = next_u64(state)
    return out


def _step_walks(words: np.ndarray, n_walks: int, n_steps: int) -> list[np.ndarray]:
    """The walks X_0..X_T stepped one by one from the bits of each walk's own words."""
    per_walk = (n_steps + 63) // 64
    walks = []
    for i in range(n_walks):
        own = words[i * per_walk : (i + 1) * per_walk]
        bits = np.unpackbits(own.view(np.uint8), bitorder="little")[:n_steps]
        walks.append(np.concatenate([[0], np.cumsum(2 * bits.astype(np.int64) - 1)]))
    return walks


def test_walk_summaries_are_exact():
    """Byte tables and popcounts give the min, max and X_t of the step-by-step walks on the
    same bits, for consecutive walks drawn in one call."""
    rng = np.random.default_rng(1)
    for _ in range(300):
        n_steps = int(rng.integers(1, 600))
        t = int(rng.integers(0, n_steps + 1))
        n_walks = int(rng.integers(1, 4))
        state = new_stream(rng)
        drawn = state.copy()  # advanced by exactly the words the walks consume
        words = _words(drawn, n_walks * ((n_steps + 63) // 64))
        got = np.empty((n_walks, 3), dtype=np.int64)
        walk_summaries(state, n_steps, t, WALK_TABLES, got)
        want = [(w.min(), w.max(), w[t]) for w in _step_walks(words, n_walks, n_steps)]
        assert [tuple(row) for row in got] == want
        assert np.array_equal(state, drawn)
    for n_steps in (*range(1, 40), 63, 64, 65, 127, 128, 129, 500):  # every chunk boundary
        state = new_stream(rng)
        words = _words(state.copy(), 2 * ((n_steps + 63) // 64))
        walks = _step_walks(words, 2, n_steps)
        for t in range(n_steps + 1):
            got = np.empty((2, 3), dtype=np.int64)
            walk_summaries(state.copy(), n_steps, t, WALK_TABLES, got)
            assert [tuple(row) for row in got] == [(w.min(), w.max(), w[t]) for w in walks]


def test_alo_shrink_ratio_sequential_ifs():
    assert shrink_ratio(50, 500) == 1.0
    assert shrink_ratio(51, 500) == 1.0 + 100 * 51 / 500
    assert shrink_ratio(251, 500) == 1.0 + 1e3 * 251 / 500
    assert shrink_ratio(376, 500) == 1.0 + 1e4 * 376 / 500
    assert shrink_ratio(451, 500) == 1.0 + 1e5 * 451 / 500
    assert shrink_ratio(500, 500) == 1.0 + 1e6
    assert elite_pool_size(0.1, 30) == 3 and elite_pool_size(0.0, 30) == 1


def test_alo_sign_quirk_collapses_the_trap():
    """With symmetric bounds, coins (keep c, flip d) give c = d: the walk is the point A - u/I."""
    state = new_stream(np.random.default_rng(0))
    walks = np.empty((20, 3), dtype=np.int64)
    walk_summaries(state, 100, 40, WALK_TABLES, walks)
    collapsed = {_trap_value(0.3, -np.pi, np.pi, 2.0, False, True, *walk) for walk in walks}
    assert collapsed == {0.3 - np.pi / 2.0}
    spread = {_trap_value(0.3, -np.pi, np.pi, 2.0, False, False, *walk) for walk in walks}
    assert len(spread) > 5 and all(0.3 - np.pi / 2 <= v <= 0.3 + np.pi / 2 for v in spread)


def test_smallest_stable_is_the_head_of_numpys_stable_argsort():
    """Ties by index, NaN last, +-inf: the k first of np.argsort(kind="stable"), every k."""
    rng = np.random.default_rng(3)
    for _ in range(2000):
        m = int(rng.integers(1, 35))
        k = int(rng.integers(0, m + 1))
        values = rng.integers(0, 6, m).astype(float)
        values[rng.random(m) < 0.15] = np.nan
        values[rng.random(m) < 0.1] = np.inf
        values[rng.random(m) < 0.1] = -np.inf
        order = np.empty(k, dtype=np.int64)
        smallest_stable(values, order)
        np.testing.assert_array_equal(order, np.argsort(values, kind="stable")[:k])


def test_alo_merge_is_the_stable_sort_of_antlions_then_ants():
    """_merge keeps what np.argsort(kind="mergesort") of [antlions, ants] picks first: ties and
    NaN (last) included, the antlions sorted as ALO keeps them."""
    rng = np.random.default_rng(4)
    for trial in range(200):
        n_pop, n_ants = 7, int(rng.integers(1, 9))
        values = rng.integers(0, 5, n_pop + n_ants).astype(float)  # many ties
        values[rng.random(values.size) < 0.15] = np.nan
        if trial % 3 == 0:
            values[rng.random(values.size) < 0.2] = np.inf
        fitness = np.sort(values[:n_pop], kind="stable")
        ant_fitness = values[n_pop:].copy()
        antlions = rng.random((n_pop, 2))
        ants = rng.random((n_ants, 2))
        f_pose, ant_f_pose = rng.random(n_pop), rng.random(n_ants)
        order = np.argsort(np.concatenate([fitness, ant_fitness]), kind="mergesort")[:n_pop]
        want = [np.concatenate(pair)[order] for pair in
                ((antlions, ants), (fitness, ant_fitness), (f_pose, ant_f_pose))]  # fmt: skip
        _merge(antlions, fitness, f_pose, ants, ant_fitness, ant_f_pose,
               np.empty(n_ants, dtype=np.int64), np.empty((n_pop, 2)), np.empty(n_pop),
               np.empty(n_pop))  # fmt: skip
        for got, expected in zip((antlions, fitness, f_pose), want, strict=True):
            assert got.tobytes() == expected.tobytes()


def test_fixing_the_sign_quirk_changes_alo():
    problem = Recorder(FunctionProblem(sphere, *BOX))
    fixed = Recorder(FunctionProblem(sphere, *BOX))
    get_solver("ALO").solve(problem, None, Budget(10, 5, None), 0)
    get_solver("ALO").solve(fixed, {"fix_sign_quirk": True}, Budget(10, 5, None), 0)
    np.testing.assert_array_equal(problem.batches[0], fixed.batches[0])
    assert not np.array_equal(problem.batches[1], fixed.batches[1])


def test_jade_pbest_count_rounds_half_up():
    assert pbest_count(0.05, 30) == 2  # 1.5 -> 2
    assert pbest_count(0.05, 50) == 3  # 2.5 -> 3 (MATLAB; Python's round gives 2)
    assert pbest_count(0.01, 30) == 2 and pbest_count(1.0, 30) == 30


@njit
def _draws(state, n, k):
    counts = np.zeros(k, dtype=np.int64)
    low, high = 1.0, 0.0
    for _ in range(n):
        counts[below(state, k)] += 1
        u = uniform(state)
        low, high = min(low, u), max(high, u)
    return counts, low, high


def test_stream_draws():
    counts, low, high = _draws(new_stream(np.random.default_rng(5)), 70_000, 7)
    assert counts.sum() == 70_000 and np.all(np.abs(counts - 10_000) < 500)  # ~5 sigma
    assert 0.0 <= low < 1e-3 and 1 - 1e-3 < high < 1.0


def test_resolve_memo_returns_fresh_dicts_and_keeps_the_type_checks():
    """Solver.resolve memoises hashable calls: a repeated call gives an equal, fresh dict;
    values equal but of another type (True == 1) are checked anew, not served from the memo;
    an unhashable value is checked on every call."""
    solver = type(get_solver("LSQ-LM-jit"))()  # a fresh instance: an empty memo
    first = solver.resolve({"max_attempts": 1})
    first["max_attempts"] = 99
    again = solver.resolve({"max_attempts": 1})
    assert again["max_attempts"] == 1 and again is not first
    with pytest.raises(ValueError, match="'max_attempts' must be an integer"):
        solver.resolve({"max_attempts": True})
    for _ in range(2):
        with pytest.raises(ValueError, match="'q0' must be one of"):
            solver.resolve({"q0": ["home"]})
