"""Numba warm-up outside any timed region: compile (or load from numba's on-disk cache) the
kernels a job runs, one process at a time.

:func:`warm_up_solver` loads one solver's kernels (a Monte Carlo, tuning or trajectory job);
:func:`warm_up_all` every solver's, LM's and the objective's (the league and the CLI; the
workflow's compile job compiles what its jobs need: :mod:`ikbench.solvers.compile_groups`).
:func:`warm_up_lock` serialises compilation across processes.
"""

from __future__ import annotations

import contextlib
import hashlib
import logging
import os
import tempfile
from pathlib import Path

import numpy as np

from ikbench.kinematics import chain_kernels, dh_kernels, measure_kernels

__all__ = ["warm_up_lock", "warm_up_solver", "warm_up_all", "evaluate_once"]

log = logging.getLogger(__name__)

_LOCK_DEPTH = [0]


@contextlib.contextmanager
def warm_up_lock():
    """Hold an exclusive lock while compiling or loading numba kernels.

    Jobs that start at once after a code change would otherwise compile the same kernels in
    parallel and write the same numba cache files (index and data written separately, so a
    concurrent writer can pair an index entry with another signature's data). With the lock one
    process compiles and the others then load its cache. The lock file sits beside numba's cache
    (NUMBA_CACHE_DIR, else the package's __pycache__), or in the temporary directory (keyed by
    the package path) if that is not writable.
    """
    try:
        import fcntl
    except ImportError:  # pragma: no cover - not POSIX
        yield
        return
    if _LOCK_DEPTH[0]:  # re-entrant within one process
        _LOCK_DEPTH[0] += 1
        try:
            yield
        finally:
            _LOCK_DEPTH[0] -= 1
        return
    package = Path(__file__).resolve().parent
    key = hashlib.sha256(str(package).encode()).hexdigest()[:16]
    candidates = [Path(os.environ.get("NUMBA_CACHE_DIR") or package / "__pycache__"),
                  Path(tempfile.gettempdir())]  # fmt: skip
    handle = None
    for folder in candidates:
        try:
            folder.mkdir(parents=True, exist_ok=True)
            handle = open(folder / f".ikbench-numba-{key}.lock", "a+")
            break
        except OSError:
            continue
    if handle is None:  # pragma: no cover - nowhere to lock
        yield
        return
    with handle:
        fcntl.flock(handle.fileno(), fcntl.LOCK_EX)
        _LOCK_DEPTH[0] = 1
        try:
            yield
        finally:
            _LOCK_DEPTH[0] = 0
            fcntl.flock(handle.fileno(), fcntl.LOCK_UN)


def evaluate_once(problem) -> None:
    """Evaluate ``problem`` on 4 points spread over its box (its own kernels' first call)."""
    lower, upper = np.asarray(problem.lower), np.asarray(problem.upper)
    population = np.ascontiguousarray(np.linspace(lower, upper, 4))
    problem.evaluate(population, np.empty(4), np.empty(4))


def warm_up_solver(solver, problem) -> None:
    """Compile or load what one solver and the problem run, outside any timing: the objective's
    kernels and the solver's own (``solver.warm_up()``: a hybrid's are its metaheuristic's and
    LM's), under :func:`warm_up_lock`, and what the solver builds once per robot
    (``solver.prepare(problem)`` where it has one: LSQ-LM-jit's seed library). Other solvers'
    kernels are not loaded."""
    with warm_up_lock():
        chain_kernels.warm_up()
        dh_kernels.warm_up()
        measure_kernels.warm_up()
        if hasattr(solver, "warm_up"):
            solver.warm_up()
        evaluate_once(problem)
    if hasattr(solver, "prepare"):
        solver.prepare(problem)


def warm_up_all(problem=None) -> None:
    """Compile (or load) every built-in solver's kernels, LM's and the objective's, under
    :func:`warm_up_lock`; with ``problem`` also its own (:func:`evaluate_once`) and what each
    solver builds once per robot (``solver.prepare(problem)``). A plugin's solver is warmed by
    the job that runs it (:func:`warm_up_solver`): the compile job imports no other package's
    code."""
    from ikbench.solvers.registry import get_solver, solver_names

    with warm_up_lock():
        chain_kernels.warm_up()
        dh_kernels.warm_up()
        measure_kernels.warm_up()
        for name in solver_names(hybrids=False, plugins=False):
            solver = get_solver(name)
            if hasattr(solver, "warm_up"):
                solver.warm_up()
            if problem is not None and hasattr(solver, "prepare"):
                solver.prepare(problem)
        if problem is not None:
            evaluate_once(problem)
