"""The two clocks of a SolverResult: time_s is the whole solve call (a clock around the call
brackets it), search_s the search alone inside it, for every kind of solver."""

from __future__ import annotations

import time

import numpy as np
import pytest

from ikbench.kinematics.objective import PoseProblem
from ikbench.kinematics.pose import Pose
from ikbench.solvers import Budget, FunctionProblem, get_solver
from ikbench.solvers.peers.tracik import tracik_module
from ikbench.solvers.warmup import warm_up_all

SOLVERS = ["PSO", "GWO", "GA", "JADE", "ALO", "LM", "PSO+LM", "JADE+LM", "LSQ-LM", "LSQ-LM-jit",
           "LM-restarts", "Analytic", "TRAC-IK"]  # fmt: skip


@pytest.fixture(scope="module")
def problem(ur3):
    q = np.random.default_rng(4).uniform(ur3.lower, ur3.upper)
    problem = PoseProblem(ur3, Pose.from_transform("fk", ur3.fk(q)))
    warm_up_all(problem)
    return problem


@pytest.mark.parametrize("name", SOLVERS)
def test_reported_call_time_is_bracketed_by_a_clock_around_the_call(name, problem):
    if name == "TRAC-IK":
        pytest.importorskip("pytracik")
        tracik_module()
    solver = get_solver(name)
    budget = Budget(population=10, max_iterations=20, stagnation=None, time_limit=0.002)
    start = (0.5 * (problem.lower + problem.upper))[None, :]
    solver.solve(problem, None, budget, 1, initial_points=start)  # first calls: caches
    for run in range(3):
        before = time.perf_counter()
        result = solver.solve(problem, None, budget, run, initial_points=start)
        after = time.perf_counter()
        assert 0.0 < result.search_s <= result.time_s <= after - before
        assert result.solver == name


def test_a_metaheuristic_on_a_function_problem_reports_both_clocks():
    problem = FunctionProblem(lambda x: np.sum(x * x, axis=1), [-1.0] * 3, [1.0] * 3)
    before = time.perf_counter()
    result = get_solver("GWO").solve(problem, None, Budget(max_iterations=5), 0)
    assert 0.0 < result.search_s <= result.time_s <= time.perf_counter() - before


def test_the_outermost_solve_sets_the_call_time(problem):
    """A subclass whose solve calls super().solve() reports its own, longer, call."""

    class Slow(type(get_solver("LSQ-LM-jit"))):
        def solve(self, *args, **kwargs):
            result = super().solve(*args, **kwargs)
            time.sleep(0.01)
            return result

    result = Slow().solve(problem, None, None, 0)
    assert result.time_s >= result.search_s + 0.01  # the inner call's time would lack the sleep


def test_lsq_lm_jit_search_clock_is_its_time_limit_clock(ur3):
    """LSQ-LM-jit's search starts where its time limit starts and ends after the last
    attempt's check (compiled, before the answer's measures): on an unreachable target the
    search alone lasts at least the limit, and the call brackets it."""
    far = np.eye(4)
    far[0, 3] = 2.0
    problem = PoseProblem(ur3, Pose.from_transform("far", far))
    solver = get_solver("LSQ-LM-jit")
    solver.solve(problem, None, None, 0, initial_points=None)  # first calls: caches
    limit = 0.003
    attempts = []
    for run in range(3):
        before = time.perf_counter()
        result = solver.solve(problem, None, Budget(time_limit=limit), run)
        after = time.perf_counter()
        assert result.stop_reason == "time_limit"
        assert limit <= result.search_s <= result.time_s <= after - before
        attempts.append(result.info["attempts"])
    # One attempt takes ~0.2 ms; a preempted one can outlast the 3 ms limit by itself (a CI
    # run under load saw that once), so restarts are required of some run, not of each.
    assert max(attempts) > 1
