"""Ant lion optimiser (Mirjalili 2015), following the author's ALO.m and
Random_walk_around_antlion.m.

Iteration 0 evaluates the N antlions (the common initial population) and sorts them (stable);
the elite is the best antlion. ALO.m's ``Current_iter`` = 2..Max_iter is iteration t = 1..T_max
here (Current_iter = t + 1: iteration 0 is ALO.m's first population). Iteration t creates N ants;
for ant i:

1. Roulette: antlion j with probability proportional to w_j = 1 / (f_j - min(f_min, 0) + eps),
   eps = ``roulette_eps`` (ALO.m uses 1 / f, which is infinite at f = 0 and negative for f < 0;
   this is 1 / f up to eps for f >= 0, and ALO.m's fallback to the best antlion is kept for a
   degenerate wheel).
2. RA = walk around antlion j and RE = walk around an elite antlion; ant_i = (RA + RE) / 2,
   then clipped to the box. Elite: uniform among the ``k = max(1, round(elite_ratio N))`` best
   antlions (see below).
3. A walk around antlion A at iteration t, per dimension: the shrinking ratio
   I = 1 + 10^w (t + 1) / T_max with w = 2, 3, 4, 5, 6 once (t + 1) exceeds 0.1, 0.5, 0.75,
   0.9, 0.95 T_max (ALO.m's sequential ifs: the last true one wins; I = 1 before 0.1 T_max);
   c = lower / I, d = upper / I; ALO.m's two independent coins: c <- c + A if U1 < 0.5 else
   -c + A, and d <- d + A if U2 >= 0.5 else -d + A; a +-1 random walk X of T_max steps
   (X_0 = 0, length T_max + 1, min and max over the whole walk), min-max scaled to [c, d]; the
   ant takes its value at index t. Walks are drawn and summarised exactly by
   :mod:`ikbench.solvers._walks`.

Then the ants are evaluated (N evaluations), merged with the antlions (antlions first), and the
best N by a stable sort become the antlions; the elite is the first of them (ALO.m's elite
update and "keep the elite" step are exactly this for a stable sort).

Choices (hyperparameters; the methods section's table is :attr:`ALO.DESIGN_CHOICES`):
    elite_ratio 0.1      the size of the elite pool RE walks around, round(elite_ratio N) best
                         antlions; any value with round(elite_ratio N) <= 1 (e.g. 0) gives ALO.m's
                         single elite.
    fix_sign_quirk False With the paper's symmetric bounds the two independent coins make c = d
                         in half the walks (lower / I + A = -upper / I + A), collapsing the trap
                         to the point A - upper / I; False keeps this original behaviour. True
                         uses one coin for both ends, so the trap is always the full interval
                         [A + lower / I, A + upper / I] (mirrored when the coin says so).
    roulette_eps 1e-12   the eps of step 1.
The paper's "random walk length 500" is T_max: walks have T_max steps (ALO.m's Max_iter).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numba import njit

from ikbench.solvers._order import before, smallest_stable
from ikbench.solvers._random import below, uniform
from ikbench.solvers._walks import WALK_TABLES, walk_summaries
from ikbench.solvers.base import Metaheuristic
from ikbench.solvers.hyperparameters import Hyperparameter

__all__ = ["ALO", "shrink_ratio", "elite_pool_size"]


def shrink_ratio(current_iter: int, t_max: int) -> float:
    """ALO.m's ratio I for its loop counter ``current_iter`` (sequential ifs, last true wins)."""
    ratio = 1.0
    for fraction, exponent in ((0.1, 2), (0.5, 3), (0.75, 4), (0.9, 5), (0.95, 6)):
        if current_iter > fraction * t_max:
            ratio = 1.0 + 10.0**exponent * (current_iter / t_max)
    return ratio


def elite_pool_size(elite_ratio: float, n_pop: int) -> int:
    """max(1, round(elite_ratio N)) with round half up, at most N."""
    return int(min(max(math.floor(elite_ratio * n_pop + 0.5), 1), n_pop))


@njit(cache=True)
def _roulette(cumulative, s):
    """ALO.m's RouletteWheelSelection: first j with cumulative[j] > U * total; 0 if none."""
    p = uniform(s) * cumulative[-1]
    for j in range(cumulative.shape[0]):
        if cumulative[j] > p:
            return j
    return 0


@njit(cache=True, inline="always")
def _trap_value(centre, lo_j, hi_j, ratio, flip_c, flip_d, w_lo, w_hi, w_t):
    """One coordinate of a walk around ``centre``: the trap [c, d] and the walk (min w_lo, max
    w_hi, value w_t at index t; int64) min-max scaled into it."""
    c = lo_j / ratio
    d = hi_j / ratio
    c = -c + centre if flip_c else c + centre
    d = -d + centre if flip_d else d + centre
    return ((w_t - w_lo) * (d - c)) / (w_hi - w_lo) + c


@njit(cache=True)
def _ants(
    antlions,
    fitness,
    ants,
    cumulative,
    summary,
    t,
    n_steps,
    ratio,
    n_elite,
    fix,
    eps,
    lower,
    upper,
    tables,
    s,
):
    """Fill ants (N, n) from the sorted antlions (N, n) and their fitness (N,); summary (n, 3)
    int64 scratch (one walk per coordinate, :func:`walk_summaries`)."""
    n_pop, n_dims = antlions.shape
    shift = min(fitness[0], 0.0)
    total = 0.0
    for j in range(n_pop):
        w = 1.0 / (fitness[j] - shift + eps)
        if not w > 0.0:  # inf fitness or NaN
            w = 0.0
        total += w
        cumulative[j] = total
    for i in range(n_pop):
        j = _roulette(cumulative, s)
        e = below(s, n_elite) if n_elite > 1 else 0
        for walk in range(2):
            centre = j if walk == 0 else e
            u1 = uniform(s)
            flip_c = not u1 < 0.5
            flip_d = flip_c if fix else not uniform(s) >= 0.5
            walk_summaries(s, n_steps, t, tables, summary)
            for k in range(n_dims):
                w_lo, w_hi, w_t = summary[k, 0], summary[k, 1], summary[k, 2]
                value = _trap_value(antlions[centre, k], lower[k], upper[k], ratio, flip_c,
                                    flip_d, w_lo, w_hi, w_t)  # fmt: skip
                ants[i, k] = value if walk == 0 else 0.5 * (ants[i, k] + value)
        for k in range(n_dims):
            ants[i, k] = min(max(ants[i, k], lower[k]), upper[k])


@njit(cache=True)
def _merge(antlions, fitness, f_pose, ants, ant_fitness, ant_f_pose, order, kept_x, kept_f,
           kept_p):  # fmt: skip
    """Antlions <- the best N of antlions followed by ants (a stable sort), in place.

    The antlions are sorted (start() sorts them, every merge keeps them so), so the stable
    sort of the concatenation is the merge of the antlions with the ants' stable order, ties
    to the antlion, in numpy's float order (NaN last): what ``np.argsort(concatenation,
    kind="mergesort")[:N]`` picks, without its allocations. order (m,) int64 and kept_x (N, n),
    kept_f, kept_p (N,) are scratch."""
    n_pop = antlions.shape[0]
    n_ants = ants.shape[0]
    smallest_stable(ant_fitness, order)  # the ants' stable order
    kept_x[:] = antlions
    kept_f[:] = fitness
    kept_p[:] = f_pose
    a = 0
    b = 0
    for r in range(n_pop):
        if b < n_ants and (a >= n_pop or before(ant_fitness[order[b]], kept_f[a])):
            antlions[r] = ants[order[b]]
            fitness[r] = ant_fitness[order[b]]
            f_pose[r] = ant_f_pose[order[b]]
            b += 1
        else:
            antlions[r] = kept_x[a]
            fitness[r] = kept_f[a]
            f_pose[r] = kept_p[a]
            a += 1


@dataclass
class _State:
    candidates: np.ndarray  # ants (N, n)
    antlions: np.ndarray  # sorted by fitness
    fitness: np.ndarray
    f_pose: np.ndarray
    cumulative: np.ndarray
    summary: np.ndarray  # (n, 3) int64: the walks of one ant (_ants' scratch)
    order: np.ndarray  # (N,) int64, and the kept_* copies: _merge's scratch
    kept_x: np.ndarray
    kept_f: np.ndarray
    kept_p: np.ndarray
    lower: np.ndarray
    upper: np.ndarray
    stream: np.ndarray
    n_elite: int
    fix: bool
    eps: float
    t_max: int


class ALO(Metaheuristic):
    name = "ALO"
    HYPERPARAMETERS = (
        Hyperparameter("elite_ratio", 0.1, "Size of the elite pool RE walks around, as a share of "
                       "N (round(0.1 N) = 3).", minimum=0.0, maximum=1.0),
        Hyperparameter("fix_sign_quirk", False, "Use one coin for both trap ends (false keeps "
                       "ALO.m's collapsing traps)."),
        Hyperparameter("roulette_eps", 1e-12, "eps of the roulette weights 1 / (f - min(f_min, "
                       "0) + eps).", exclusive_minimum=0.0),
    )  # fmt: skip
    SUMMARY = "Ant lion optimiser (Mirjalili 2015), following the author's ALO.m."
    DESIGN_CHOICES = (
        ("elite_ratio", "Table 3's “elite_ratio 0.1”, read as the size of the elite "
         "pool RE walks around: round(0.1 N) = 3 best antlions for N = 30 (ALO.m has a single "
         "elite and its merge already keeps the best N, so protected elites would change "
         "nothing)."),
        ("fix_sign_quirk", "ALO.m's two independent coins make c = d in half the walks "
         "with symmetric bounds, collapsing the trap to a point; False keeps this original "
         "behaviour, True uses one coin for both ends."),
        ("roulette_eps", "The wheel weights 1 / (f - min(f_min, 0) + eps): ALO.m's "
         "1 / f, finite at f = 0."),
        ("random walk length", "T_max", "The paper's “random walk length 500” is T_max: walks "
         "have T_max steps (ALO.m's Max_iter)."),
    )  # fmt: skip

    def start(self, hp, budget, lower, upper, population, fitness, f_pose, stream):
        order = np.argsort(fitness, kind="stable")
        n_pop = population.shape[0]
        return _State(
            candidates=np.empty_like(population),
            antlions=population[order],
            fitness=fitness[order],
            f_pose=f_pose[order],
            cumulative=np.empty(n_pop),
            summary=np.empty((population.shape[1], 3), dtype=np.int64),
            order=np.empty(n_pop, dtype=np.int64),
            kept_x=np.empty_like(population),
            kept_f=np.empty(n_pop),
            kept_p=np.empty(n_pop),
            lower=lower,
            upper=upper,
            stream=stream,
            n_elite=elite_pool_size(hp["elite_ratio"], n_pop),
            fix=hp["fix_sign_quirk"],
            eps=hp["roulette_eps"],
            t_max=budget.max_iterations,
        )

    def propose(self, state, t):
        _ants(
            state.antlions,
            state.fitness,
            state.candidates,
            state.cumulative,
            state.summary,
            t,
            state.t_max,
            shrink_ratio(t + 1, state.t_max),
            state.n_elite,
            state.fix,
            state.eps,
            state.lower,
            state.upper,
            WALK_TABLES,
            state.stream,
        )
        return state.candidates

    def accept(self, state, t, fitness, f_pose):
        _merge(state.antlions, state.fitness, state.f_pose, state.candidates, fitness, f_pose,
               state.order, state.kept_x, state.kept_f, state.kept_p)  # fmt: skip

    def members(self, state):
        return state.antlions, state.fitness
