"""Bounds of ``ikbench solve``'s numbers, from the command line or the config: one line naming
the option (or the config key) and the allowed range, before anything runs.

- a seed (``--seed``, ``protocol.master_seed``) is a whole number from 0 to 2**64 - 1: the
  batch path's restart streams take a 64-bit seed (2**64 used to fail there as "must be
  >= 0"; the Monte Carlo streams would take any size, but one range holds everywhere);
- a population (``--population``, ``protocol.population``) is at most MAX_POPULATION: its
  arrays grow as N x joints (``--population 1000000000`` asked numpy for 44.7 GiB and died
  with a traceback);
- ``--out`` names a file to create in an existing folder, not a directory (checked before the
  solve, so a mistake costs nothing and writes nothing).
"""

from __future__ import annotations

import argparse
import os
from pathlib import Path

__all__ = [
    "MAX_POPULATION",
    "SEED_MAX",
    "out_problem",
    "population_argument",
    "population_problem",
    "seed_argument",
    "seed_problem",
]

SEED_MAX = 2**64 - 1
MAX_POPULATION = 100_000


def seed_problem(value: int) -> str | None:
    """Why ``value`` is not a seed, or None."""
    if not 0 <= value <= SEED_MAX:
        return f"must be a whole number from 0 to 2**64 - 1 ({SEED_MAX}), got {value}"
    return None


def population_problem(value: int) -> str | None:
    """Why ``value`` is not a population size ``ikbench solve`` runs, or None."""
    if not 1 <= value <= MAX_POPULATION:
        return (f"must be from 1 to {MAX_POPULATION:,} (ikbench.cli.bounds.MAX_POPULATION; "
                f"the paper's is 30), got {value}")  # fmt: skip
    return None


def _checked_argument(problem_of):
    """An argparse type: a whole number for which ``problem_of`` finds no problem."""

    def argument(text: str) -> int:
        try:
            value = int(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"not a whole number: {text.strip()!r}") from None
        problem = problem_of(value)
        if problem:
            raise argparse.ArgumentTypeError(problem)
        return value

    return argument


seed_argument = _checked_argument(seed_problem)  # argparse type of --seed
population_argument = _checked_argument(population_problem)  # argparse type of --population


def out_problem(out: str | os.PathLike) -> str | None:
    """Why ``--out`` cannot be written (a directory, or in a folder that does not exist), or
    None."""
    path = Path(out)
    sidecar = Path(f"{os.fspath(out)}.sha256")
    if path.is_dir() or sidecar.is_dir():
        return f"--out {out}: {path if path.is_dir() else sidecar} is a directory, not a file"
    if not path.parent.is_dir():
        return f"--out {out}: the folder {path.parent} does not exist"
    return None
