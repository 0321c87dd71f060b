"""GA scheme "matlab": MATLAB ga's default operators (rank scaling, stochastic uniform
selection, scattered crossover, and mutationadaptfeasible, MATLAB's default mutation with
bounds) with the paper's crossover rate: every child feasible, the step adapted by the last
generation's success."""

from __future__ import annotations

import numpy as np
import pytest

from ikbench.solvers import Budget, FunctionProblem, get_solver
from ikbench.solvers._ga_matlab import (
    breed_matlab_adaptive,
    new_step,
    rank_expectation,
    stochastic_uniform,
)
from ikbench.solvers._random import new_stream


def test_rank_expectation_by_hand():
    e = rank_expectation(np.array([3.0, 1.0, 2.0, 5.0]), 6)
    raw = 1 / np.sqrt([3.0, 1.0, 2.0, 4.0])
    np.testing.assert_allclose(e, 6 * raw / raw.sum())


@pytest.mark.parametrize("seed", range(5))
def test_stochastic_uniform_draws_each_floor_or_ceil_of_its_expectation(seed):
    rng = np.random.default_rng(seed)
    fitness = rng.normal(size=30)
    e = rank_expectation(fitness, 32)
    parents = stochastic_uniform(e, 32, new_stream(rng))
    counts = np.bincount(parents, minlength=30)
    assert counts.sum() == 32 and (np.diff(parents) >= 0).all()
    assert ((counts == np.floor(e)) | (counts == np.ceil(e))).all()


def test_breed_matlab_children_by_source():
    rng = np.random.default_rng(1)
    pop = rng.uniform(-1, 1, size=(30, 6))
    fitness = rng.normal(size=30)
    children = np.empty((28, 6))
    lower, upper = np.full(6, -1.0), np.full(6, 1.0)
    breed_matlab_adaptive(pop, fitness, children, 24, new_step(), lower, upper,
                          new_stream(rng))  # fmt: skip
    # scattered crossover: every gene of a crossover child is that gene of some individual
    for j in range(6):
        assert np.isin(children[:24, j], pop[:, j]).all()
    # the 4 mutation children: inside the box, each one step (Delta = 1 in the first
    # generation, a direction of max-norm 1) from some individual, and none a copy
    mutants = children[24:]
    assert ((mutants >= lower) & (mutants <= upper)).all()
    gaps = np.abs(pop[None, :, :] - mutants[:, None, :]).max(axis=2)  # (4, 30) max-norm
    assert (gaps.min(axis=1) <= 1.0 + 1e-12).all() and (gaps.min(axis=1) > 0).all()


def test_matlab_scheme_runs_and_keeps_the_evaluation_count():
    sphere = FunctionProblem(lambda x: np.sum(x * x, axis=1), [-1.0] * 3, [1.0] * 3)
    ga = get_solver("GA")
    result = ga.solve(sphere, {"scheme": "matlab"}, Budget(30, 50, None), 3)
    assert result.evaluations == 30 + 50 * 28  # N - elites children per generation
    assert result.f_pose < 1e-2
    with pytest.raises(ValueError, match="scheme"):
        ga.solve(sphere, {"scheme": "octave"}, Budget(30, 5, None), 3)


# ------------------------------------------------------------------- mutationadaptfeasible
def test_step_adapts_by_the_last_generations_success():
    from ikbench.solvers._ga_matlab import STEP_FLOOR, adapt_step

    step = new_step()
    # bests of successive generations: the first two keep Delta = 1; then x 4 (capped at 1)
    # after an improvement, / 4 after none
    bests = [5.0, 5.0, 4.0, 4.0, 4.0, 3.0, 3.0, 2.0]
    deltas = [adapt_step(step, b) for b in bests]
    assert deltas == [1.0, 1.0, 1.0, 0.25, 0.0625, 0.25, 0.0625, 0.25]
    for _ in range(40):  # never improving: down to the floor, and no further
        delta = adapt_step(step, 2.0)
    assert delta == STEP_FLOOR == np.sqrt(np.finfo(float).eps)
    assert step[1] == 2.0 and step[2] == len(bests) + 40


@pytest.mark.parametrize("delta", [1.0, 0.25, 1e-3])
def test_every_mutant_is_inside_the_bounds_and_within_the_step(delta):
    from ikbench.solvers._ga_matlab import mutate_adaptfeasible

    rng = np.random.default_rng(3)
    s = new_stream(rng)
    lower, upper = np.array([-np.pi] * 5 + [0.0]), np.array([np.pi] * 5 + [0.05])
    child = np.empty(6)
    for trial in range(400):
        parent = rng.uniform(lower, upper)
        if trial % 4 == 0:  # parents on bounds and in corners
            parent = np.where(rng.uniform(size=6) < 0.5, lower, upper)
        length = mutate_adaptfeasible(parent, child, delta, lower, upper, s)
        assert ((child >= lower) & (child <= upper)).all()
        step = np.abs(child - parent).max()
        assert 0.0 < length <= delta and step == pytest.approx(length, abs=1e-12)


def test_an_interior_parent_takes_the_full_step_along_a_random_direction():
    from ikbench.solvers._ga_matlab import mutate_adaptfeasible

    rng = np.random.default_rng(4)
    s = new_stream(rng)
    lower, upper = np.full(6, -1.0), np.full(6, 1.0)
    parent, child = np.zeros(6), np.empty(6)
    moves = []
    for _ in range(300):
        assert mutate_adaptfeasible(parent, child, 0.1, lower, upper, s) == 0.1
        assert np.abs(child).max() == pytest.approx(0.1)  # a max-norm-1 direction, times Delta
        moves.append(child.copy())
    moves = np.array(moves)
    # random directions: every coordinate moves both ways, and not along the axes only
    assert (moves.min(axis=0) < 0).all() and (moves.max(axis=0) > 0).all()
    assert (np.count_nonzero(moves, axis=1) > 1).mean() > 0.5


def test_breed_matlab_adaptive_children_and_step_state():

    rng = np.random.default_rng(5)
    lower, upper = np.full(6, -1.0), np.full(6, 1.0)
    pop = rng.uniform(lower, upper, size=(30, 6))
    fitness = rng.normal(size=30)
    children, step = np.empty((28, 6)), new_step()
    for _ in range(4):
        breed_matlab_adaptive(pop, fitness, children, 24, step, lower, upper, new_stream(rng))
        assert ((children >= lower) & (children <= upper)).all()
        for j in range(6):  # scattered crossover: genes of the population
            assert np.isin(children[:24, j], pop[:, j]).all()
        # each mutation child is within Delta (max-norm) of some individual
        distance = np.abs(children[24:, None, :] - pop[None, :, :]).max(axis=2).min(axis=1)
        assert (distance <= step[0] + 1e-12).all()
    # the best never improved (same population): Delta 1, 1, then / 4 twice
    assert step[0] == 1.0 / 16 and step[2] == 4
