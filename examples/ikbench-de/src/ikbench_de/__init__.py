"""Differential evolution DE/rand/1/bin (Storn and Price 1997) as an ikbench solver plugin.

ikbench runs the search loop (evaluation, stop rule, curves, the run's common initial
population; ``ikbench.solvers.Metaheuristic``); this class writes only the update step:

    v_i = x_r1 + F (x_r2 - x_r3)        r1, r2, r3 distinct and != i, drawn per generation
    u_ij = v_ij if U(0, 1) < CR or j == j_rand(i) else x_ij,   then clipped into the box
    x_i <- u_i if f(u_i) <= f(x_i)      (greedy one-to-one selection, ties to the trial)

Random draws come from a NumPy Generator seeded from the run's stream (``stream``, which
ikbench seeds from the run's generator), so the same config gives the same numbers.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ikbench.solvers import Hyperparameter, Metaheuristic

__all__ = ["DifferentialEvolution"]


@dataclass
class _State:
    candidates: np.ndarray  # trial vectors u (N, n), evaluated by the loop
    population: np.ndarray  # x (N, n)
    fitness: np.ndarray  # f(x) (N,)
    lower: np.ndarray
    upper: np.ndarray
    rng: np.random.Generator
    F: float
    CR: float


class DifferentialEvolution(Metaheuristic):
    """DE/rand/1/bin with binomial crossover and greedy selection."""

    HYPERPARAMETERS = (
        Hyperparameter("F", 0.5, "Differential weight of x_r2 - x_r3.", minimum=0.0,
                       maximum=2.0),
        Hyperparameter("CR", 0.9, "Binomial crossover probability per coordinate.",
                       minimum=0.0, maximum=1.0),
    )  # fmt: skip
    SUMMARY = "Differential evolution DE/rand/1/bin (Storn and Price 1997), an example plugin."
    DESIGN_CHOICES = (
        ("F, CR", "Storn and Price's recommended start: F = 0.5, CR = 0.9."),
        ("boundary", "clip", "A trial coordinate outside the box is projected onto it."),
    )

    def start(self, hp, budget, lower, upper, population, fitness, f_pose, stream):
        return _State(
            candidates=np.empty_like(population),
            population=population,
            fitness=fitness.copy(),
            lower=lower,
            upper=upper,
            rng=np.random.default_rng(stream),
            F=hp["F"],
            CR=hp["CR"],
        )

    def propose(self, state, t):
        x, rng = state.population, state.rng
        n_pop, n_dims = x.shape
        # three distinct partners per row, none the row itself: ranks of N - 1 keys per row
        picks = np.argsort(rng.random((n_pop, n_pop - 1)), axis=1)[:, :3]
        picks += picks >= np.arange(n_pop)[:, None]
        r1, r2, r3 = picks.T
        mutant = x[r1] + state.F * (x[r2] - x[r3])
        cross = rng.random((n_pop, n_dims)) < state.CR
        cross[np.arange(n_pop), rng.integers(0, n_dims, size=n_pop)] = True
        np.clip(np.where(cross, mutant, x), state.lower, state.upper, out=state.candidates)
        return state.candidates

    def accept(self, state, t, fitness, f_pose):
        better = fitness <= state.fitness
        state.population[better] = state.candidates[better]
        state.fitness[better] = fitness[better]

    def members(self, state):
        return state.population, state.fitness
