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

__all__ = ["JADE", "pbest_count"]


def pbest_count(p: float, n_pop: int) -> int:
    """max(round(p N), 2), rounding half up as MATLAB does, and at most N."""
    return int(min(max(math.floor(p * n_pop + 0.5), 2), n_pop))


@njit(cache=True)
def _mutate(pop, fitness, archive, n_archive, mu, cr, f, trial, order, lower, upper, s):
    """Draw CR_i, F_i into cr, f (N,) and fill trial (N, n); archive rows [0, n_archive) used.
    order (n_best,) int64 receives the p-best pool, the n_best first of the stable order."""
    n_pop, n_dims = pop.shape
    n_best = order.shape[0]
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
        r2 = below(s, n_pop + n_archive)
        while r2 == i or r2 == r1:
            r2 = below(s, n_pop + n_archive)
        j_rand = below(s, n_dims)
        for j in range(n_dims):
            x = pop[i, j]
            x2 = pop[r2, j] if r2 < n_pop else archive[r2 - n_pop, j]
            v = x + f_i * (pop[pb, j] - x) + f_i * (pop[r1, j] - x2)
            if v < lower[j]:
                v = 0.5 * (lower[j] + x)
            elif v > upper[j]:
                v = 0.5 * (upper[j] + x)
            trial[i, j] = v if (j == j_rand or uniform(s) <= cr_i) else x


@njit(cache=True)
def _select(pop, fitness, f_pose, trial, t_fit, t_pose, archive, n_arch, mu, cr, f, c, use_a, s):
    """Greedy one-to-one selection, archive update and mu_CR / mu_F adaptation (all in place).

    archive (2N, n) with n_arch[0] live rows, kept <= N. mu = [mu_CR, mu_F].
    """
    n_pop = pop.shape[0]
    count = 0
    sum_cr = 0.0
    sum_f = 0.0
    sum_f2 = 0.0
    size = n_arch[0]
    for i in range(n_pop):
        if t_fit[i] < fitness[i]:
            if use_a:
                archive[size] = pop[i]
                size += 1
            count += 1
            sum_cr += cr[i]
            sum_f += f[i]
            sum_f2 += f[i] * f[i]
            pop[i] = trial[i]
            fitness[i] = t_fit[i]
            f_pose[i] = t_pose[i]
    while size > n_pop:
        k = below(s, size)
        archive[k] = archive[size - 1]
        size -= 1
    n_arch[0] = size
    if count > 0:
        mu[0] = (1.0 - c) * mu[0] + c * sum_cr / count
        mu[1] = (1.0 - c) * mu[1] + c * sum_f2 / sum_f


@dataclass
class _State:
    candidates: np.ndarray  # trial vectors (N, n)
    population: np.ndarray
    fitness: np.ndarray
    f_pose: np.ndarray
    archive: np.ndarray  # (2N, n)
    n_archive: np.ndarray  # int64 (1,)
    mu: np.ndarray  # [mu_CR, mu_F]
    cr: np.ndarray
    f: np.ndarray
    lower: np.ndarray
    upper: np.ndarray
    stream: np.ndarray
    order: np.ndarray  # (n_best,) int64: the p-best pool (_mutate's scratch)
    c: float
    use_archive: bool


class JADE(Metaheuristic):
    name = "JADE"
    defaults = {"mu_F0": 0.5, "mu_CR0": 0.9, "p": 0.05, "c": 0.1, "archive": True}
    SUMMARY = (
        "JADE: adaptive differential evolution with an optional archive (Zhang and "
        "Sanderson 2009), following Zhang's JADE.m (DE/current-to-pbest/1/bin)."
    )
    DESIGN_CHOICES = (
        ("mu_F0, mu_CR0", "0.5, 0.9", "Table 3's “F = 0.5, Cr = 0.9” read as the initial means "
         "of JADE's adaptation (JADE has no fixed F or CR; Zhang's code starts both at 0.5)."),
        ("p, c", "0.05, 0.1", "Zhang and Sanderson's values; p-best among the top "
         "max(round(p N), 2)."),
        ("archive", "True", "JADE with archive (r2 drawn from population and archive)."),
        ("boundary", "midpoint", "A coordinate outside the box goes to the midpoint of the parent "
         "coordinate and the violated bound (JADE.m's boundConstraint)."),
    )  # fmt: skip

    def check(self, hp):
        self.require(0.0 < hp["mu_F0"] <= 1.0, "mu_F0", "must be in (0, 1]", hp)
        self.require(0.0 <= hp["mu_CR0"] <= 1.0, "mu_CR0", "must be in [0, 1]", hp)
        self.require(0.0 < hp["p"] <= 1.0, "p", "must be in (0, 1]", hp)
        self.require(0.0 <= hp["c"] <= 1.0, "c", "must be in [0, 1]", hp)

    def start(self, hp, budget, lower, upper, population, fitness, f_pose, stream):
        n_pop, n_dims = population.shape
        return _State(
            candidates=np.empty_like(population),
            population=population,
            fitness=fitness.copy(),
            f_pose=f_pose.copy(),
            archive=np.empty((2 * n_pop, n_dims)),
            n_archive=np.zeros(1, dtype=np.int64),
            mu=np.array([hp["mu_CR0"], hp["mu_F0"]]),
            cr=np.empty(n_pop),
            f=np.empty(n_pop),
            lower=lower,
            upper=upper,
            stream=stream,
            order=np.empty(pbest_count(hp["p"], n_pop), dtype=np.int64),
            c=hp["c"],
            use_archive=hp["archive"],
        )

    def propose(self, state, t):
        _mutate(
            state.population,
            state.fitness,
            state.archive,
            state.n_archive[0],
            state.mu,
            state.cr,
            state.f,
            state.candidates,
            state.order,
            state.lower,
            state.upper,
            state.stream,
        )
        return state.candidates

    def accept(self, state, t, fitness, f_pose):
        _select(
            state.population,
            state.fitness,
            state.f_pose,
            state.candidates,
            fitness,
            f_pose,
            state.archive,
            state.n_archive,
            state.mu,
            state.cr,
            state.f,
            state.c,
            state.use_archive,
            state.stream,
        )

    def members(self, state):
        return state.population, state.fitness

    def info(self, state):
        return {
            "mu_CR": float(state.mu[0]),
            "mu_F": float(state.mu[1]),
            "archive_size": int(state.n_archive[0]),
        }
