"""GA generation as MATLAB's ``ga`` makes it with its default operators (GA scheme "matlab").

From the Global Optimization Toolbox documentation of ``ga`` (R2024b) and its options page:
with elite count E (default ceil(0.05 N)), crossover fraction pc (default 0.8; the paper's
0.85 here) and m = N - E non-elite children,

1. E elite children: the E best individuals (kept by the GA's replacement step);
2. nX = round(pc m) crossover children and nM = m - nX mutation children, from
   2 nX + nM parents;
3. fitness scaling ``fitscalingrank``: expectation of the individual of rank r is proportional
   to 1 / sqrt(r), scaled to sum to the number of parents;
4. selection ``selectionstochunif``: one uniform start on a line of the cumulated
   expectations, then equal steps (each individual is drawn floor or ceil of its expectation
   times); the parents are then shuffled (a uniform permutation);
5. crossover ``crossoverscattered``: one child per pair, each gene from the first parent where
   a fair coin says so, else from the second;
6. mutation ``mutationgaussian`` (scale 1, shrink 1): parent + N(0, sigma_t^2) per gene with
   sigma_t = (1 - t / T) (upper - lower); crossover children are not mutated. With bounds,
   MATLAB's default is ``mutationadaptfeasible``, whose adaptive direction search is not
   specified in enough detail to reproduce; the Gaussian operator is its unconstrained
   default and the children are then moved into the box by the GA's ``boundary`` mode.

The per-gene mutation rate pm has no place in this scheme (no default MATLAB operator takes
one). Kernels draw from the run's stream (:mod:`ikbench.solvers._random`).
"""

from __future__ import annotations

import numpy as np
from numba import njit

from ikbench.solvers._bounds import apply_bound
from ikbench.solvers._random import below, normal, uniform

__all__ = ["rank_expectation", "stochastic_uniform", "breed_matlab"]


@njit(cache=True)
def rank_expectation(fitness, n_parents):
    """fitscalingrank: 1 / sqrt(rank) (rank 1 = lowest fitness, ties in index order), scaled to
    sum to n_parents; shape (N,)."""
    order = np.argsort(fitness, kind="mergesort")
    out = np.empty(fitness.shape[0])
    for r in range(order.shape[0]):
        out[order[r]] = 1.0 / np.sqrt(r + 1.0)
    return out * (n_parents / out.sum())


@njit(cache=True)
def stochastic_uniform(expectation, n_parents, s):
    """selectionstochunif: n_parents indices from one uniform start and equal steps along the
    cumulated expectation (which sums to n_parents)."""
    wheel = np.cumsum(expectation) / n_parents
    step = 1.0 / n_parents
    position = uniform(s) * step
    parents = np.empty(n_parents, dtype=np.int64)
    lowest = 0
    for i in range(n_parents):
        while lowest < wheel.shape[0] - 1 and wheel[lowest] < position:
            lowest += 1
        parents[i] = lowest
        position += step
    return parents


@njit(cache=True)
def _shuffle(values, s):
    for i in range(values.shape[0] - 1, 0, -1):
        j = below(s, i + 1)
        values[i], values[j] = values[j], values[i]


@njit(cache=True)
def breed_matlab(pop, fitness, children, n_crossover, sigma, lower, upper, mode, s):
    """Fill children (m, n): rows 0 .. n_crossover - 1 by scattered crossover, the rest by
    Gaussian mutation with per-gene std sigma (n,), then into the box (module docstring)."""
    n_child, n_dims = children.shape
    n_parents = 2 * n_crossover + (n_child - n_crossover)
    parents = stochastic_uniform(rank_expectation(fitness, n_parents), n_parents, s)
    _shuffle(parents, s)
    for c in range(n_crossover):
        a, b = parents[2 * c], parents[2 * c + 1]
        for j in range(n_dims):
            children[c, j] = pop[a, j] if uniform(s) < 0.5 else pop[b, j]
    for c in range(n_crossover, n_child):
        p = parents[2 * n_crossover + (c - n_crossover)]
        for j in range(n_dims):
            children[c, j] = pop[p, j] + sigma[j] * normal(s)
    for c in range(n_child):
        for j in range(n_dims):
            children[c, j] = apply_bound(children[c, j], lower[j], upper[j], mode, s)
