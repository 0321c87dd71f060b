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
6. mutation ``mutationadaptfeasible``, MATLAB's default for bounded problems (next
   paragraph) on the nM mutation children; crossover children are not mutated.

``mutationadaptfeasible`` is documented only as: it "randomly generates directions that are
adaptive with respect to the last successful or unsuccessful generation. The mutation chooses a
direction and step length that satisfies bounds and linear constraints" (ga options page,
R2024b). Implemented here (:func:`adapt_step`, :func:`mutate_adaptfeasible`):

* one step size Delta per generation: 1 in the first two generations, then x 4 (at most 1)
  after a generation in which the population's best fitness improved (successful) and / 4 (at
  least sqrt(eps)) after one in which it did not;
* directions: the 2n columns of [B, -B], B a random lower-triangular basis (diagonal +-1, below
  it uniform in (-1, 1), rows and columns randomly permuted, each column scaled to max-norm 1),
  a positive spanning set as in mesh-adaptive direct search (LTMADS, Audet and Dennis 2006);
* the child is the parent + Delta d for the first direction d, in random order, whose full
  step stays in the box; if none does, the longest feasible step (<= Delta) along the first
  direction that admits a positive one. Every child is inside the bounds by construction (no
  ``boundary`` mode is applied to it).

What is assumed (the documentation states neither): the factor 4 and the limits [sqrt(eps), 1]
of the step, that Delta is in the variables' own units (rad here, not scaled by the range), the
LTMADS-shaped basis with real instead of integer entries, and the shortened step when no full
step is feasible (MATLAB forms its directions at active bounds from a QR factorisation of the
active constraints; for bounds alone those are coordinate directions, which [B, -B] with its
fallback covers). The step state (Delta, the last best fitness, generations seen) is a float64
(3,) array the caller keeps for the run (:func:`new_step`; the GA's run state holds it).

The per-gene mutation rate pm has no place in this scheme (no default MATLAB operator takes
one). Kernels draw from the run's stream (:mod:`ikbench.solvers._random`).
"""

from __future__ import annotations

import numpy as np
from numba import njit

from ikbench.solvers._random import below, uniform

__all__ = [
    "rank_expectation",
    "stochastic_uniform",
    "new_step",
    "adapt_step",
    "mutate_adaptfeasible",
    "breed_matlab_adaptive",
]

STEP_FLOOR = float(np.sqrt(np.finfo(np.float64).eps))
STEP_FACTOR = 4.0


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
def _parents(fitness, n_crossover, n_child, s):
    n_parents = 2 * n_crossover + (n_child - n_crossover)
    parents = stochastic_uniform(rank_expectation(fitness, n_parents), n_parents, s)
    _shuffle(parents, s)
    return parents


@njit(cache=True)
def _scattered(pop, children, parents, n_crossover, s):
    for c in range(n_crossover):
        a, b = parents[2 * c], parents[2 * c + 1]
        for j in range(children.shape[1]):
            children[c, j] = pop[a, j] if uniform(s) < 0.5 else pop[b, j]


def new_step() -> np.ndarray:
    """A run's step state before its first generation: [Delta = 1, last best = inf, 0 seen]."""
    return np.array([1.0, np.inf, 0.0])


@njit(cache=True)
def adapt_step(step, best):
    """Advance the step state (3,) by one generation whose population's best fitness is
    ``best``; returns the generation's Delta (module docstring: 1 in the first two, then x 4 or
    / 4 by whether the best improved since the last generation)."""
    if step[2] >= 2.0:
        if best < step[1]:
            step[0] = min(1.0, step[0] * STEP_FACTOR)
        else:
            step[0] = max(STEP_FLOOR, step[0] / STEP_FACTOR)
    step[1] = min(step[1], best)
    step[2] += 1.0
    return step[0]


@njit(cache=True)
def _directions(n, s):
    """(n, 2n) columns of [B, -B] (module docstring), each of max-norm 1."""
    basis = np.zeros((n, n))
    for i in range(n):
        basis[i, i] = 1.0 if uniform(s) < 0.5 else -1.0
        for j in range(i):
            basis[i, j] = 2.0 * uniform(s) - 1.0
    rows = np.arange(n)
    cols = np.arange(n)
    _shuffle(rows, s)
    _shuffle(cols, s)
    out = np.empty((n, 2 * n))
    for j in range(n):
        for i in range(n):
            out[i, j] = basis[rows[i], cols[j]]
            out[i, n + j] = -out[i, j]
    return out


@njit(cache=True)
def _feasible_length(x, d, lower, upper):
    """The largest a >= 0 with x + a d inside [lower, upper] (inf for d = 0)."""
    longest = np.inf
    for j in range(x.shape[0]):
        if d[j] > 0.0:
            longest = min(longest, (upper[j] - x[j]) / d[j])
        elif d[j] < 0.0:
            longest = min(longest, (lower[j] - x[j]) / d[j])
    return max(longest, 0.0)


@njit(cache=True)
def mutate_adaptfeasible(parent, child, delta, lower, upper, s):
    """Fill child (n,) from parent (n,) at step ``delta`` (module docstring); the parent must
    be inside [lower, upper]. Returns the length of the step taken (0 when no direction admits
    one)."""
    n = parent.shape[0]
    directions = _directions(n, s)
    order = np.arange(2 * n)
    _shuffle(order, s)
    chosen, length = -1, 0.0
    for k in order:
        a = _feasible_length(parent, directions[:, k], lower, upper)
        if a >= delta:
            chosen, length = k, delta
            break
        if chosen < 0 and a > 0.0:
            chosen, length = k, a
    for j in range(n):
        child[j] = parent[j]
        if chosen >= 0:
            child[j] = min(upper[j], max(lower[j], parent[j] + length * directions[j, chosen]))
    return length


@njit(cache=True)
def breed_matlab_adaptive(pop, fitness, children, n_crossover, step, lower, upper, s):
    """Fill children (m, n): rows 0 .. n_crossover - 1 by scattered crossover of the selected
    parents, the rest by ``mutationadaptfeasible`` of one selected parent each; ``step`` is
    the run's step state (new_step), advanced here by one generation from the population's
    best fitness. The crossover children of parents inside
    the box are inside it; nothing is moved into the box afterwards."""
    n_child = children.shape[0]
    delta = adapt_step(step, fitness.min())
    parents = _parents(fitness, n_crossover, n_child, s)
    _scattered(pop, children, parents, n_crossover, s)
    for c in range(n_crossover, n_child):
        p = parents[2 * n_crossover + (c - n_crossover)]
        mutate_adaptfeasible(pop[p], children[c], delta, lower, upper, s)
