"""Particle swarm optimisation with linearly decreasing inertia (Shi and Eberhart 1998).

Iteration t >= 1 (see :mod:`ikbench.solvers.base`) moves every particle once::

    w_t = w_max - (w_max - w_min) * (t - 1) / T_max
    v  <- w_t v + c1 r1 (pbest - x) + c2 r2 (gbest - x),   r1, r2 ~ U(0, 1) fresh per particle
                                                             and dimension
    v  <- clamp(v, -v_max, v_max),  v_max = v_max_fraction * (upper - lower)  (per dimension)
    x  <- boundary(x + v)

then all N particles are evaluated and pbest (strict <) and gbest (the best pbest, strict <) are
updated synchronously. The inertia schedule is the original's w_k = w_max - (w_max - w_min) k / T
with k = t - 1, the index of the population just evaluated, so w runs from w_max (first update) to
w_max - (w_max - w_min) (T - 1) / T (last), over T_max whatever iteration the run stops at.

The choices beyond the paper's Table 3, with their reasons, are :attr:`PSO.DESIGN_CHOICES`
(the methods section's table); boundary modes: :mod:`ikbench.solvers._bounds`.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numba import njit

from ikbench.solvers._bounds import BOUNDARY_MODES, apply_bound, boundary_code
from ikbench.solvers._random import uniform
from ikbench.solvers.base import Metaheuristic
from ikbench.solvers.hyperparameters import Hyperparameter

__all__ = ["PSO"]


@njit(cache=True)
def _move(x, v, pbest, gbest, w, c1, c2, v_max, lower, upper, mode, s):
    """Velocity and position update in place: x, v, pbest (N, n); gbest, v_max, bounds (n,)."""
    n_pop, n_dims = x.shape
    for i in range(n_pop):
        for j in range(n_dims):
            r1 = uniform(s)
            r2 = uniform(s)
            vij = w * v[i, j] + c1 * r1 * (pbest[i, j] - x[i, j]) + c2 * r2 * (gbest[j] - x[i, j])
            vij = min(max(vij, -v_max[j]), v_max[j])
            v[i, j] = vij
            x[i, j] = apply_bound(x[i, j] + vij, lower[j], upper[j], mode, s)


@njit(cache=True)
def _update_bests(x, fitness, f_pose, pbest, pbest_fitness, gbest, gbest_value):
    """pbest where strictly better; gbest = best pbest if strictly better than gbest_value[0]."""
    n_pop = x.shape[0]
    k = -1
    g = gbest_value[0]
    for i in range(n_pop):
        if fitness[i] < pbest_fitness[i]:
            pbest_fitness[i] = fitness[i]
            pbest[i] = x[i]
            if fitness[i] < g:
                g = fitness[i]
                k = i
    if k >= 0:
        gbest_value[0] = g
        gbest_value[1] = f_pose[k]
        gbest[:] = pbest[k]


@njit(cache=True)
def _uniform_velocities(v, v_max, s):
    for i in range(v.shape[0]):
        for j in range(v.shape[1]):
            v[i, j] = v_max[j] * (2.0 * uniform(s) - 1.0)


@dataclass
class _State:
    candidates: np.ndarray  # x, (N, n)
    velocity: np.ndarray
    pbest: np.ndarray
    pbest_fitness: np.ndarray
    gbest: np.ndarray
    gbest_value: np.ndarray  # [fitness, f_pose]
    v_max: np.ndarray
    lower: np.ndarray
    upper: np.ndarray
    stream: np.ndarray
    w_max: float
    w_min: float
    c1: float
    c2: float
    mode: int
    t_max: int


class PSO(Metaheuristic):
    name = "PSO"
    HYPERPARAMETERS = (
        Hyperparameter("w_max", 0.9, "Inertia at the first update (at least w_min)."),
        Hyperparameter("w_min", 0.4, "Inertia reached at T_max.", minimum=0.0),
        Hyperparameter("c1", 1.8, "Cognitive coefficient.", minimum=0.0),
        Hyperparameter("c2", 2.0, "Social coefficient.", minimum=0.0),
        Hyperparameter("v_max_fraction", 0.5, "Velocity clamp as a fraction of the joint range.",
                       exclusive_minimum=0.0),
        Hyperparameter("boundary", "clip", "Boundary handling: clip (projection), wrap "
                       "(periodic) or redraw (uniform in the box).", choices=BOUNDARY_MODES),
        Hyperparameter("v_init", "zero", "Initial velocities: zero, or uniform in [-v_max, "
                       "v_max].", choices=("zero", "uniform")),
    )  # fmt: skip
    SUMMARY = (
        "Particle swarm optimisation with linearly decreasing inertia (Shi and Eberhart 1998)."
    )
    DESIGN_CHOICES = (
        ("w_max, w_min, c1, c2", "Table 3 of the paper."),
        ("v_max_fraction", "v_max = half the range, i.e. V_max = X_max for [-X_max, X_max] "
         "(Shi and Eberhart's experiments; mealpy's 0.5 (ub - lb))."),
        ("boundary", "Projection onto the box, velocity kept (the MATLAB-style original; "
         "the paper's best PSO joint vectors sit exactly at ±180°, which clipping produces); "
         "“wrap” (periodic) and “redraw” (mealpy) are available."),
        ("v_init", "Initial velocities 0 (Engelbrecht's recommendation: no first-step "
         "explosion); “uniform” draws U(-v_max, v_max)."),
    )  # fmt: skip

    def check(self, hp):
        self.require(hp["w_max"] >= hp["w_min"], "w_max", "must be >= w_min", hp)

    def start(self, hp, budget, lower, upper, population, fitness, f_pose, stream):
        v_max = hp["v_max_fraction"] * (upper - lower)
        velocity = np.zeros_like(population)
        if hp["v_init"] == "uniform":
            _uniform_velocities(velocity, v_max, stream)
        k = int(np.argmin(fitness))
        return _State(
            candidates=population.copy(),
            velocity=velocity,
            pbest=population.copy(),
            pbest_fitness=fitness.copy(),
            gbest=population[k].copy(),
            gbest_value=np.array([fitness[k], f_pose[k]]),
            v_max=v_max,
            lower=lower,
            upper=upper,
            stream=stream,
            w_max=hp["w_max"],
            w_min=hp["w_min"],
            c1=hp["c1"],
            c2=hp["c2"],
            mode=boundary_code(hp["boundary"]),
            t_max=budget.max_iterations,
        )

    def propose(self, state, t):
        w = state.w_max - (state.w_max - state.w_min) * (t - 1) / state.t_max
        _move(
            state.candidates,
            state.velocity,
            state.pbest,
            state.gbest,
            w,
            state.c1,
            state.c2,
            state.v_max,
            state.lower,
            state.upper,
            state.mode,
            state.stream,
        )
        return state.candidates

    def accept(self, state, t, fitness, f_pose):
        _update_bests(
            state.candidates,
            fitness,
            f_pose,
            state.pbest,
            state.pbest_fitness,
            state.gbest,
            state.gbest_value,
        )

    def members(self, state):
        return state.pbest, state.pbest_fitness
