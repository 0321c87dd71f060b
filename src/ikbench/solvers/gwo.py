"""Grey wolf optimiser (Mirjalili, Mirjalili and Lewis 2014), following the authors' GWO.m.

Leaders alpha, beta, delta start with score +inf at the centre of the box (GWO.m starts them at
the zero vector, which is the centre of the paper's [-pi, pi] box). After each evaluation the
wolves are scanned in order and, with strict comparisons,
    f < alpha                   -> alpha = wolf
    alpha < f < beta            -> beta = wolf
    alpha < f, beta < f < delta -> delta = wolf
without the demotion cascade (a new alpha does not push the old one down to beta); this is the
original update (``cascade=False``). ``cascade=True`` gives EvoloPy's variant (alpha -> beta ->
delta shift on every replacement).

Iteration t >= 1 moves every wolf i and coordinate j, with fresh r1, r2 ~ U(0, 1) per leader::

    a = a_initial - (a_initial - a_final) * (t - 1) / T_max    (GWO.m: a = 2 - l * 2 / Max_iter)
    A = 2 a r1 - a,  C = 2 r2,  D = |C L_j - X_ij|,  X_L = L_j - A D   for L in alpha, beta, delta
    X_ij = (X_alpha + X_beta + X_delta) / 3

then clips to the bounds (GWO.m's Flag4ub / Flag4lb) and evaluates all N wolves. Not greedy: the
new positions replace the old ones whatever their fitness. The counter l of GWO.m is the index of
the population just evaluated, l = t - 1, so a decreases from a_initial towards a_final over
T_max iterations.

Hyperparameters: a_initial 2.0, a_final 0.0 (paper: "linear 2 -> 0"), cascade False.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numba import njit

from ikbench.solvers._random import uniform
from ikbench.solvers.base import Metaheuristic
from ikbench.solvers.hyperparameters import Hyperparameter

__all__ = ["GWO"]


@njit(cache=True)
def _update_leaders(x, fitness, leaders, scores, cascade):
    """Scan wolves in order; leaders (3, n) = alpha, beta, delta; scores (3,) their fitness."""
    for i in range(x.shape[0]):
        f = fitness[i]
        if f < scores[0]:
            if cascade:
                scores[2] = scores[1]
                leaders[2] = leaders[1]
                scores[1] = scores[0]
                leaders[1] = leaders[0]
            scores[0] = f
            leaders[0] = x[i]
        elif f > scores[0] and f < scores[1]:
            if cascade:
                scores[2] = scores[1]
                leaders[2] = leaders[1]
            scores[1] = f
            leaders[1] = x[i]
        elif f > scores[0] and f > scores[1] and f < scores[2]:
            scores[2] = f
            leaders[2] = x[i]


@njit(cache=True)
def _hunt(x, leaders, a, lower, upper, s):
    """Move every wolf towards the three leaders and clip; x (N, n) in place."""
    n_pop, n_dims = x.shape
    for i in range(n_pop):
        for j in range(n_dims):
            total = 0.0
            for k in range(3):
                r1 = uniform(s)
                r2 = uniform(s)
                big_a = 2.0 * a * r1 - a
                big_c = 2.0 * r2
                leader = leaders[k, j]
                total += leader - big_a * abs(big_c * leader - x[i, j])
            x[i, j] = min(max(total / 3.0, lower[j]), upper[j])


@dataclass
class _State:
    candidates: np.ndarray  # wolves (N, n)
    fitness: np.ndarray  # their last evaluation (N,), for members()
    leaders: np.ndarray  # (3, n)
    scores: np.ndarray  # (3,)
    lower: np.ndarray
    upper: np.ndarray
    stream: np.ndarray
    a_initial: float
    a_final: float
    cascade: bool
    t_max: int


class GWO(Metaheuristic):
    name = "GWO"
    HYPERPARAMETERS = (
        Hyperparameter("a_initial", 2.0, "a at the first update (linear 2 -> 0 in the paper).",
                       minimum=0.0),
        Hyperparameter("a_final", 0.0, "a reached at T_max.", minimum=0.0),
        Hyperparameter("cascade", False, "Demote alpha -> beta -> delta on a new leader "
                       "(EvoloPy) instead of the original's no-cascade update."),
    )  # fmt: skip
    SUMMARY = ("Grey wolf optimiser (Mirjalili, Mirjalili and Lewis 2014), following the "
               "authors' GWO.m.")  # fmt: skip
    DESIGN_CHOICES = (
        ("a_initial, a_final", "The paper's “linear 2 → 0”, over T_max iterations "
         "whatever iteration a run stops at (GWO.m: a = 2 − l × 2 / Max_iter)."),
        ("cascade", "GWO.m's leader update: a new alpha does not push the old one down "
         "to beta; True gives EvoloPy's alpha → beta → delta shift."),
        ("initial leaders", "box centre, score +inf", "GWO.m starts them at the zero vector, the "
         "centre of the paper's [-π, π] box."),
        ("boundary", "clip", "GWO.m's Flag4ub / Flag4lb; positions replace the old ones whatever "
         "their fitness (not greedy)."),
    )  # fmt: skip

    def start(self, hp, budget, lower, upper, population, fitness, f_pose, stream):
        leaders = np.tile(0.5 * (lower + upper), (3, 1))
        state = _State(
            candidates=population.copy(),
            fitness=fitness.copy(),
            leaders=leaders,
            scores=np.full(3, np.inf),
            lower=lower,
            upper=upper,
            stream=stream,
            a_initial=hp["a_initial"],
            a_final=hp["a_final"],
            cascade=hp["cascade"],
            t_max=budget.max_iterations,
        )
        _update_leaders(state.candidates, fitness, leaders, state.scores, state.cascade)
        return state

    def propose(self, state, t):
        a = state.a_initial - (state.a_initial - state.a_final) * (t - 1) / state.t_max
        _hunt(state.candidates, state.leaders, a, state.lower, state.upper, state.stream)
        return state.candidates

    def accept(self, state, t, fitness, f_pose):
        _update_leaders(state.candidates, fitness, state.leaders, state.scores, state.cascade)
        state.fitness = fitness  # the loop's buffer: it keeps the wolves' last evaluation

    def members(self, state):
        return state.candidates, state.fitness
