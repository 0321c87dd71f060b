"""Deterministic per-run random streams.

The generator of run ``i`` on pose ``p`` derives from (master seed, pose name, i) alone through
numpy.random.SeedSequence, so shard sizes, job order, core counts and executors never change a
number. The solver name is deliberately *not* part of the key: run i of every solver draws the
same initial population first (common random numbers), which is what makes the run-paired
Friedman and Wilcoxon tests meaningful.
"""

from __future__ import annotations

import zlib

import numpy as np

__all__ = ["pose_key", "run_seed_sequence", "run_generator", "run_seed", "run_stream",
           "initial_population"]  # fmt: skip


def pose_key(pose: str) -> int:
    """A stable 32-bit key of a pose name (CRC-32; Python's hash() is salted per process)."""
    return zlib.crc32(pose.encode("utf-8"))


def run_seed_sequence(master_seed: int, pose: str, run: int) -> np.random.SeedSequence:
    """The SeedSequence of run ``run`` (>= 0) on ``pose``."""
    if run < 0:
        raise ValueError(f"run index must be >= 0, got {run}")
    return np.random.SeedSequence(entropy=int(master_seed), spawn_key=(pose_key(pose), int(run)))


def _seed_of(sequence: np.random.SeedSequence) -> int:
    return int(sequence.generate_state(1, dtype=np.uint64)[0])


def run_seed(master_seed: int, pose: str, run: int) -> int:
    """A 64-bit integer that identifies the run's stream (stored in the run table)."""
    return _seed_of(run_seed_sequence(master_seed, pose, run))


def run_generator(master_seed: int, pose: str, run: int) -> np.random.Generator:
    """A fresh PCG64 generator for (master seed, pose, run)."""
    return np.random.Generator(np.random.PCG64(run_seed_sequence(master_seed, pose, run)))


def run_stream(master_seed: int, pose: str, run: int) -> tuple[int, np.random.Generator]:
    """(:func:`run_seed`, :func:`run_generator`) of the run from one SeedSequence (deriving it
    costs ~14 us, a third of a Monte Carlo run's bookkeeping besides its search)."""
    sequence = run_seed_sequence(master_seed, pose, run)
    return _seed_of(sequence), np.random.Generator(np.random.PCG64(sequence))


def initial_population(
    rng: np.random.Generator, size: int, lower: np.ndarray, upper: np.ndarray
) -> np.ndarray:
    """Uniform initial population, shape (size, n), drawn first from the run's generator."""
    lower = np.asarray(lower, dtype=np.float64)
    upper = np.asarray(upper, dtype=np.float64)
    return lower + (upper - lower) * rng.random((size, lower.shape[0]))
