"""JADE: adaptive differential evolution with an optional archive (Zhang and Sanderson 2009),
following Zhang's JADE.m (DE/current-to-pbest/1/bin).

Generation t >= 1, for every target x_i (N evaluations per generation):
    CR_i = clip(N(mu_CR, 0.1), 0, 1);  F_i ~ Cauchy(mu_F, 0.1), redrawn while F_i <= 0, then
    min(F_i, 1).
    x_pbest uniform among the top max(round(p N), 2) of the population (round half up, as
    MATLAB: 2 for N = 30, p = 0.05); r1 uniform in P \\ {i}; r2 uniform in (P u A) \\ {i, r1}.
    v = x_i + F_i (x_pbest - x_i) + F_i (x_r1 - x~_r2); a coordinate outside the box is set to the
    midpoint of the parent coordinate and the violated bound (JADE.m's boundConstraint).
    u_j = v_j if U_j <= CR_i or j = j_rand (binomial crossover), else x_ij.
Selection after the evaluation: if f(u_i) < f(x_i) (strict), x_i goes to the archive A, CR_i and
F_i enter the success sets S_CR, S_F, and u_i replaces x_i. If |A| > N, random members are
removed until |A| = N (a uniformly random subset survives, like JADE.m's randperm truncation;
JADE.m's removal of duplicate rows is omitted, duplicates having probability ~0 in continuous
space). If S is not empty: mu_CR <- (1 - c) mu_CR + c mean(S_CR),
mu_F <- (1 - c) mu_F + c sum(S_F^2) / sum(S_F) (Lehmer mean).

Hyperparameters: mu_F0 0.5, mu_CR0 0.9, p 0.05, c 0.1, archive True. The paper's Table 3
"F = 0.5, Cr = 0.9" is read as the *initial* means mu_F0 and mu_CR0 of JADE's adaptation (JADE
has no fixed F or CR; Zhang's code starts both means at 0.5). ``archive=False`` is JADE without
archive (r2 from P only).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numba import njit

from ikbench.solvers._order import smallest_stable
from ikbench.solvers._random import below, cauchy, normal, uniform
from ikbench.solvers.base import Metaheuristic
from ikbench.solvers.hyperparameters import Hyperparameter

__all__ = ["JADE", "pbest_count"]


def pbest_count(p: float, n_pop: int) -> int:
    """max(round(p N), 2), rounding half up as MATLAB does, and at most N."""
    return int(min(max(math.floor(p * n_pop + 0.5), 2), n_pop))


@njit(cache=True)
def _mutate(union, fitness, n_archive, mu, rates, trial, order, box, s):
    """Draw CR_i, F_i into rates (2, N) = [CR; F] and fill trial (N, n) from union (3N, n): the
    population in rows [0, N), the archive in rows [N, N + n_archive). order (n_best,) int64
    receives the p-best pool, the n_best first of the stable order of fitness (N,).
    mu = [mu_CR, mu_F]; box (2, n) = [lower; upper]."""
    n_pop, n_dims = trial.shape
    n_best = order.shape[0]
    cr, f = rates[0], rates[1]
    lower, upper = box[0], box[1]
    smallest_stable(fitness, order)
    for i in range(n_pop):
        cr_i = min(max(mu[0] + 0.1 * normal(s), 0.0), 1.0)
        f_i = cauchy(s, mu[1], 0.1)
        while f_i <= 0.0:
            f_i = cauchy(s, mu[1], 0.1)
        f_i = min(f_i, 1.0)
        cr[i] = cr_i
        f[i] = f_i
        pb = order[below(s, n_best)]
        r1 = below(s, n_pop)
        while r1 == i:
            r1 = below(s, n_pop)
        r2 = below(s, n_pop + n_archive)  # a row of P u A
        while r2 == i or r2 == r1:
            r2 = below(s, n_pop + n_archive)
        j_rand = below(s, n_dims)
        for j in range(n_dims):
            x = union[i, j]
            v = x + f_i * (union[pb, j] - x) + f_i * (union[r1, j] - union[r2, j])
            if v < lower[j]:
                v = 0.5 * (lower[j] + x)
            elif v > upper[j]:
                v = 0.5 * (upper[j] + x)
            trial[i, j] = v if (j == j_rand or uniform(s) <= cr_i) else x


@njit(cache=True, inline="always")
def _copy_row(dst, i, src, k):
    """dst[i] = src[k] for (., n) arrays, element by element: cheaper in numba than a row-slice
    assignment, which builds two views and a generic loop for every row (up to 3N a generation)."""
    for j in range(dst.shape[1]):
        dst[i, j] = src[k, j]


@njit(cache=True)
def _select(union, fitness, trial, t_fit, n_arch, mu, rates, c, use_a, s):
    """Greedy one-to-one selection, archive update and mu_CR / mu_F adaptation (all in place).

    union (3N, n): the population in rows [0, N), the archive in rows [N, N + n_arch[0]), kept
    <= N rows. trial (N, n) with fitness t_fit (N,). mu = [mu_CR, mu_F]; rates (2, N) = [CR; F].
    """
    n_pop = fitness.shape[0]
    cr, f = rates[0], rates[1]
    count = 0
    sum_cr = 0.0
    sum_f = 0.0
    sum_f2 = 0.0
    size = n_arch[0]
    for i in range(n_pop):
        if t_fit[i] < fitness[i]:
            if use_a:
                _copy_row(union, n_pop + size, union, i)
                size += 1
            count += 1
            sum_cr += cr[i]
            sum_f += f[i]
            sum_f2 += f[i] * f[i]
            _copy_row(union, i, trial, i)
            fitness[i] = t_fit[i]
    while size > n_pop:
        k = below(s, size)
        _copy_row(union, n_pop + k, union, n_pop + size - 1)
        size -= 1
    n_arch[0] = size
    if count > 0:
        mu[0] = (1.0 - c) * mu[0] + c * sum_cr / count
        mu[1] = (1.0 - c) * mu[1] + c * sum_f2 / sum_f


@njit(cache=True)
def _generation(union, fitness, trial, t_fit, n_arch, mu, rates, c, use_a, spare, order, box, s):
    """_select of the evaluated trial (N, n) with fitness t_fit (N,), then _mutate: the next
    generation's CR, F and trial vectors into rates and spare (N, n). One kernel call per
    generation (JADE.accept says why)."""
    _select(union, fitness, trial, t_fit, n_arch, mu, rates, c, use_a, s)
    _mutate(union, fitness, n_arch[0], mu, rates, spare, order, box, s)


@dataclass
class _State:
    candidates: np.ndarray  # the trial vectors (N, n) proposed (being evaluated)
    spare: np.ndarray  # (N, n): where accept draws the next generation's trial vectors
    drawn: bool  # candidates already hold the next generation's trial vectors (accept drew them)
    union: np.ndarray  # (3N, n): population rows [0, N), archive rows [N, N + n_archive)
    population: np.ndarray  # union[:N], a view
    archive: np.ndarray  # union[N:] (2N, n), a view
    fitness: np.ndarray
    n_archive: np.ndarray  # int64 (1,)
    mu: np.ndarray  # [mu_CR, mu_F]
    rates: np.ndarray  # (2, N): CR_i, F_i of the generation
    cr: np.ndarray  # rates[0], a view
    f: np.ndarray  # rates[1], a view
    box: np.ndarray  # (2, n): lower, upper
    stream: np.ndarray
    order: np.ndarray  # (n_best,) int64: the p-best pool (_mutate's scratch)
    c: float
    use_archive: bool


class JADE(Metaheuristic):
    name = "JADE"
    HYPERPARAMETERS = (
        Hyperparameter("mu_F0", 0.5, "Initial mean of F (the paper's F = 0.5).",
                       exclusive_minimum=0.0, maximum=1.0),
        Hyperparameter("mu_CR0", 0.9, "Initial mean of CR (the paper's Cr = 0.9).", minimum=0.0,
                       maximum=1.0),
        Hyperparameter("p", 0.05, "Share of the population from which pbest is drawn.",
                       exclusive_minimum=0.0, maximum=1.0),
        Hyperparameter("c", 0.1, "Adaptation rate of mu_F and mu_CR.", minimum=0.0, maximum=1.0),
        Hyperparameter("archive", True, "Use the external archive of replaced parents."),
    )  # fmt: skip
    SUMMARY = (
        "JADE: adaptive differential evolution with an optional archive (Zhang and "
        "Sanderson 2009), following Zhang's JADE.m (DE/current-to-pbest/1/bin)."
    )
    DESIGN_CHOICES = (
        ("mu_F0, mu_CR0", "Table 3's “F = 0.5, Cr = 0.9” read as the initial means "
         "of JADE's adaptation (JADE has no fixed F or CR; Zhang's code starts both at 0.5)."),
        ("p, c", "Zhang and Sanderson's values; p-best among the top "
         "max(round(p N), 2)."),
        ("archive", "JADE with archive (r2 drawn from population and archive)."),
        ("boundary", "midpoint", "A coordinate outside the box goes to the midpoint of the parent "
         "coordinate and the violated bound (JADE.m's boundConstraint)."),
    )  # fmt: skip

    def start(self, hp, budget, lower, upper, population, fitness, f_pose, stream):
        n_pop, n_dims = population.shape
        union = np.empty((3 * n_pop, n_dims))
        union[:n_pop] = population
        rates = np.empty((2, n_pop))
        return _State(
            candidates=np.empty_like(population),
            spare=np.empty_like(population),
            drawn=False,
            union=union,
            population=union[:n_pop],
            archive=union[n_pop:],
            fitness=fitness.copy(),
            n_archive=np.zeros(1, dtype=np.int64),
            mu=np.array([hp["mu_CR0"], hp["mu_F0"]]),
            rates=rates,
            cr=rates[0],
            f=rates[1],
            box=np.stack([lower, upper]),
            stream=stream,
            order=np.empty(pbest_count(hp["p"], n_pop), dtype=np.int64),
            c=hp["c"],
            use_archive=hp["archive"],
        )

    def propose(self, state, t):
        """Generation t's trial vectors: drawn here for the first, by accept for the others."""
        if not state.drawn:
            _mutate(
                state.union,
                state.fitness,
                state.n_archive[0],
                state.mu,
                state.rates,
                state.candidates,
                state.order,
                state.box,
                state.stream,
            )
        state.drawn = False
        return state.candidates

    def accept(self, state, t, fitness, f_pose):
        """Selection of generation t, then generation t + 1's trial vectors in the same kernel
        call, with the draws a separate propose would make, in the same order. Why one call:
        numba unboxes every array argument on every call (tens of ns each), and one call with
        11 arrays replaces two with 23 (benchmarks/bench.py --only fullbudget). The new trial
        vectors go to the spare buffer, which becomes the candidates (the loop still reads
        generation t's after accept). JADE keeps no f_pose: members returns the fitness only."""
        trial, spare = state.candidates, state.spare
        _generation(
            state.union,
            state.fitness,
            trial,
            fitness,
            state.n_archive,
            state.mu,
            state.rates,
            state.c,
            state.use_archive,
            spare,
            state.order,
            state.box,
            state.stream,
        )
        state.candidates, state.spare, state.drawn = spare, trial, True

    def members(self, state):
        return state.population, state.fitness

    def info(self, state):
        return {
            "mu_CR": float(state.mu[0]),
            "mu_F": float(state.mu[1]),
            "archive_size": int(state.n_archive[0]),
        }
