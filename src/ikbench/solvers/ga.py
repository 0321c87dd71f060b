"""Real-coded genetic algorithm: tournament selection, BLX-alpha crossover, Gaussian mutation,
generational replacement with elitism.

The paper gives only pc = 0.85 and pm = 0.05 ("mutation applied to a randomly selected subset of
genes"); every other operator is a choice, made here as follows. Generation t >= 1:

1. Elites: the ``elites`` best individuals (stable sort: ties keep the earlier one) pass
   unchanged, with their known fitness; they are not re-evaluated.
2. Offspring: m = N - elites children, made in pairs. Each parent is the best of
   ``tournament_size`` individuals drawn uniformly with replacement (ties: first drawn).
   With probability pc the pair is crossed by BLX-alpha: every gene of each child is drawn
   independently from U[min - alpha I, max + alpha I], I = |p1_j - p2_j| (Eshelman and Schaffer
   1993); otherwise the children are copies of the parents. For odd m the last pair's second
   child is dropped.
3. Mutation, per gene: each gene of each child mutates independently with probability pm (the
   "randomly selected subset of genes"), by adding N(0, (mutation_scale (upper_j - lower_j))^2).
4. Boundary: children are moved into the box by ``boundary`` (default "clip").
5. The m children are evaluated (m evaluations per generation) and the next population is the
   elites followed by the children (generational replacement).

Hyperparameters: pc 0.85, pm 0.05 (Table 3); elites 2 (MATLAB ga's default ceil(0.05 N) for
N = 30); tournament_size 2 (binary tournament); blx_alpha 0.5; mutation_scale 0.1;
boundary "clip" (or "wrap", "redraw"); scheme "blx" (the steps above) or "matlab": step 2-3
replaced by MATLAB ga's default operators with pc as the crossover fraction
(:mod:`ikbench.solvers._ga_matlab`; tournament_size, blx_alpha, mutation_scale, pm and boundary
unused: its mutation keeps every child inside the box).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numba import njit

from ikbench.solvers._bounds import BOUNDARY_MODES, apply_bound, boundary_code
from ikbench.solvers._ga_matlab import breed_matlab_adaptive, new_step
from ikbench.solvers._order import smallest_stable
from ikbench.solvers._random import below, normal, uniform
from ikbench.solvers.base import Metaheuristic
from ikbench.solvers.hyperparameters import Hyperparameter

__all__ = ["GA", "SCHEMES"]

SCHEMES = ("blx", "matlab")


@njit(cache=True)
def _tournament(fitness, size, s):
    best = below(s, fitness.shape[0])
    for _ in range(size - 1):
        k = below(s, fitness.shape[0])
        if fitness[k] < fitness[best]:
            best = k
    return best


@njit(cache=True)
def _breed(pop, fitness, children, pc, pm, size, alpha, sigma, lower, upper, mode, s):
    """Fill children (m, n) from pop (N, n) with fitness (N,); sigma (n,) mutation std."""
    n_child, n_dims = children.shape
    for c in range(0, n_child, 2):
        a = _tournament(fitness, size, s)
        b = _tournament(fitness, size, s)
        cross = uniform(s) < pc
        for k in range(2):
            if c + k >= n_child:
                break
            parent = a if k == 0 else b
            for j in range(n_dims):
                if cross:
                    lo = min(pop[a, j], pop[b, j])
                    span = abs(pop[a, j] - pop[b, j])
                    gene = lo - alpha * span + (1.0 + 2.0 * alpha) * span * uniform(s)
                else:
                    gene = pop[parent, j]
                children[c + k, j] = gene
    for c in range(n_child):
        for j in range(n_dims):
            gene = children[c, j]
            if uniform(s) < pm:
                gene += sigma[j] * normal(s)
            children[c, j] = apply_bound(gene, lower[j], upper[j], mode, s)


@njit(cache=True)
def _replace(pop, fitness, f_pose, children, child_fitness, child_f_pose, order, elite_x,
             elite_f, elite_p):  # fmt: skip
    """Next generation in place: the n_elites best of pop (stable order, :func:`smallest_stable`
    into order (n_elites,) int64), then the children; elite_x (n_elites, n), elite_f, elite_p
    (n_elites,) are scratch."""
    n_elites = order.shape[0]
    smallest_stable(fitness, order)
    for e in range(n_elites):
        elite_x[e] = pop[order[e]]
        elite_f[e] = fitness[order[e]]
        elite_p[e] = f_pose[order[e]]
    pop[:n_elites] = elite_x
    fitness[:n_elites] = elite_f
    f_pose[:n_elites] = elite_p
    pop[n_elites:] = children
    fitness[n_elites:] = child_fitness
    f_pose[n_elites:] = child_f_pose


@dataclass
class _State:
    candidates: np.ndarray  # children (N - elites, n)
    population: np.ndarray  # (N, n)
    fitness: np.ndarray
    f_pose: np.ndarray
    sigma: np.ndarray
    lower: np.ndarray
    upper: np.ndarray
    stream: np.ndarray
    pc: float
    pm: float
    elites: int
    tournament_size: int
    blx_alpha: float
    mode: int
    scheme: str
    n_crossover: int  # matlab scheme: round(pc m) crossover children
    step: np.ndarray  # matlab scheme: mutationadaptfeasible's step state (_ga_matlab.new_step)
    order: np.ndarray  # (elites,) int64 and the elite_* copies: _replace's scratch
    elite_x: np.ndarray
    elite_f: np.ndarray
    elite_p: np.ndarray


class GA(Metaheuristic):
    name = "GA"
    HYPERPARAMETERS = (
        Hyperparameter("pc", 0.85, "Crossover probability per pair.", minimum=0.0, maximum=1.0),
        Hyperparameter("pm", 0.05, "Mutation probability per gene.", minimum=0.0, maximum=1.0),
        Hyperparameter("elites", 2, "Elites kept per generation (at most N - 2).", minimum=0),
        Hyperparameter("tournament_size", 2, "Tournament size of parent selection.", minimum=1),
        Hyperparameter("blx_alpha", 0.5, "BLX-alpha crossover extent.", minimum=0.0),
        Hyperparameter("mutation_scale", 0.1, "Gaussian mutation sigma as a fraction of the "
                       "joint range.", minimum=0.0),
        Hyperparameter("boundary", "clip", "Boundary handling: clip (projection), wrap "
                       "(periodic) or redraw (uniform in the box).", choices=BOUNDARY_MODES),
        Hyperparameter("scheme", "blx", "blx: tournament, BLX-alpha, per-gene mutation; matlab: "
                       "MATLAB ga's default operators with pc as the crossover fraction.",
                       choices=SCHEMES),
    )  # fmt: skip
    SUMMARY = ("Real-coded genetic algorithm: tournament selection, BLX-alpha crossover, "
               "Gaussian mutation, generational replacement with elitism.")  # fmt: skip
    DESIGN_CHOICES = (
        ("pc, pm", "Table 3; pm per gene (the paper's “randomly selected subset "
         "of genes”)."),
        ("elites", "MATLAB ga's default ceil(0.05 N) for N = 30."),
        ("tournament_size", "Binary tournament, parents drawn with replacement."),
        ("blx_alpha", "BLX-alpha crossover (Eshelman and Schaffer 1993)."),
        ("mutation_scale", "Gaussian mutation, standard deviation 0.1 of the joint's "
         "range."),
        ("boundary", "Children moved into the box by projection (“wrap” and "
         "“redraw” available)."),
        ("scheme", "The operators above; “matlab” runs MATLAB ga's default operators "
         "instead (a discrepancy-stage hypothesis)."),
    )  # fmt: skip

    def check_budget(self, hp, budget):
        if hp["elites"] > budget.population - 2:
            raise ValueError(
                f"GA hyperparameter 'elites' must be <= population - 2 ({budget.population - 2}),"
                f" got {hp['elites']}"
            )

    def candidates_per_iteration(self, hp, budget):
        return budget.population - hp["elites"]

    def start(self, hp, budget, lower, upper, population, fitness, f_pose, stream):
        m = self.candidates_per_iteration(hp, budget)
        return _State(
            candidates=np.empty((m, lower.shape[0])),
            population=population,
            fitness=fitness.copy(),
            f_pose=f_pose.copy(),
            sigma=hp["mutation_scale"] * (upper - lower),
            lower=lower,
            upper=upper,
            stream=stream,
            pc=hp["pc"],
            pm=hp["pm"],
            elites=hp["elites"],
            tournament_size=hp["tournament_size"],
            blx_alpha=hp["blx_alpha"],
            mode=boundary_code(hp["boundary"]),
            scheme=hp["scheme"],
            n_crossover=int(np.floor(hp["pc"] * m + 0.5)),  # MATLAB round: half away
            step=new_step(),
            order=np.empty(hp["elites"], dtype=np.int64),
            elite_x=np.empty((hp["elites"], lower.shape[0])),
            elite_f=np.empty(hp["elites"]),
            elite_p=np.empty(hp["elites"]),
        )

    def propose(self, state, t):
        if state.scheme == "matlab":
            breed_matlab_adaptive(state.population, state.fitness, state.candidates,
                                  state.n_crossover, state.step, state.lower, state.upper,
                                  state.stream)  # fmt: skip
            return state.candidates
        _breed(
            state.population,
            state.fitness,
            state.candidates,
            state.pc,
            state.pm,
            state.tournament_size,
            state.blx_alpha,
            state.sigma,
            state.lower,
            state.upper,
            state.mode,
            state.stream,
        )
        return state.candidates

    def accept(self, state, t, fitness, f_pose):
        _replace(
            state.population,
            state.fitness,
            state.f_pose,
            state.candidates,
            fitness,
            f_pose,
            state.order,
            state.elite_x,
            state.elite_f,
            state.elite_p,
        )

    def members(self, state):
        return state.population, state.fitness
