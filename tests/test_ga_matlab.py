"""GA scheme "matlab": MATLAB ga's default operators (rank scaling, stochastic uniform
selection, scattered crossover, shrinking Gaussian mutation) with the paper's crossover rate."""

from __future__ import annotations

import numpy as np
import pytest

from ikbench.solvers import Budget, FunctionProblem, get_solver
from ikbench.solvers._ga_matlab import breed_matlab, rank_expectation, stochastic_uniform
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
    breed_matlab(pop, fitness, children, 24, np.zeros(6), lower, upper, 0, new_stream(rng))
    # scattered crossover: every gene of a crossover child is that gene of some individual
    for j in range(6):
        assert np.isin(children[:24, j], pop[:, j]).all()
    # zero mutation std: the 4 mutation children are copies of selected parents
    for child in children[24:]:
        assert (np.abs(pop - child).sum(axis=1) == 0).any()


def test_matlab_scheme_runs_and_keeps_the_evaluation_count():
    sphere = FunctionProblem(lambda x: np.sum(x * x, axis=1), [-1.0] * 3, [1.0] * 3)
    ga = get_solver("GA")
    result = ga.solve(sphere, {"scheme": "matlab"}, Budget(30, 50, None), 3)
    assert result.evaluations == 30 + 50 * 28  # N - elites children per generation
    assert result.f_pose < 1e-2
    with pytest.raises(ValueError, match="scheme"):
        ga.solve(sphere, {"scheme": "octave"}, Budget(30, 5, None), 3)
