"""Synthetic best-so-far curves for the discrepancy stage's statistical tests: every solver's
run r decays as scale_r exp(-rate_r t) + floor_r (lognormal scale and floor, uniform rate) in
steps (it improves at a random share of iterations), so its mean, std and lower tail all move
with the budget, at known parameters. ``cells`` draws one
set of runs per (solver, pose) from a seed; a second seed gives the held-aside runs whose
tables play the paper."""

from __future__ import annotations

import numpy as np

__all__ = ["SOLVERS", "POSES", "POPULATION", "PER_ITERATION", "T", "EVALUATIONS", "curves",
           "cells", "fitness_of"]  # fmt: skip

# solver -> (lognormal sigma of the scale, rate range, floor level)
SOLVERS = {"A": (0.6, (0.04, 0.12), 0.02), "B": (0.15, (0.08, 0.10), 0.03),
           "C": (0.35, (0.02, 0.05), 0.01)}  # fmt: skip
POSES = ("p", "q", "r")
POPULATION, PER_ITERATION, T = 30, 30, 60
IMPROVES = 0.6
EVALUATIONS = POPULATION + PER_ITERATION * np.arange(T + 1)


def curves(rng: np.random.Generator, runs: int, solver: str) -> np.ndarray:
    """(runs, T + 1) non-increasing curves of ``solver`` (module docstring); a run improves
    at an iteration with probability IMPROVES and holds its best otherwise, so stop rules
    have stalls to act on."""
    spread, rates, level = SOLVERS[solver]
    scale = rng.lognormal(mean=0.0, sigma=spread, size=runs)
    rate = rng.uniform(*rates, size=runs)
    floor = level * rng.lognormal(sigma=0.3, size=runs)
    t = np.arange(T + 1)
    decay = scale[:, None] * np.exp(-rate[:, None] * t[None, :]) + floor[:, None]
    improves = rng.uniform(size=decay.shape) < IMPROVES
    improves[:, 0] = True
    held = np.maximum.accumulate(np.where(improves, t, 0), axis=1)
    return np.take_along_axis(decay, held, axis=1)


def cells(seed: int, runs: int, solvers=tuple(SOLVERS), poses=POSES) -> dict:
    """(solver, pose) -> (curves (runs, T + 1), EVALUATIONS); the poses of a solver share its
    distribution, each cell its own stream."""
    streams = np.random.SeedSequence(seed).spawn(len(solvers) * len(poses))
    keys = [(s, p) for s in solvers for p in poses]
    return {k: (curves(np.random.default_rng(st), runs, k[0]), EVALUATIONS)
            for k, st in zip(keys, streams, strict=True)}  # fmt: skip


def fitness_of(cells_: dict) -> dict:
    """The best-so-far fitness curves of ``cells_`` (the square of f_pose, as eq. 18)."""
    return {k: v[0] ** 2 for k, v in cells_.items()}
