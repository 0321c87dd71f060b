"""Solver look-up by name: PSO, GWO, GA, JADE, ALO, LM, hybrids "X+LM" and the league's peers.

The peers (:data:`PEERS`: TRAC-IK, LSQ-LM, LSQ-LM-jit, LM-restarts, Analytic) are local or
closed-form methods with the same Solver interface; they have no hybrid. TRAC-IK needs the
optional package pytracik only when it solves.

``get_solver(name)`` is exact (case-sensitive) and returns a fresh solver; a name ending in
"+LM" is parsed generically: "X+LM" is :class:`~ikbench.solvers.hybrid.Hybrid` of the registered
metaheuristic X (so a metaheuristic added with :func:`register` gets its hybrid for free).
"""

from __future__ import annotations

import numpy as np

from ikbench.solvers.alo import ALO
from ikbench.solvers.analytic_floor import AnalyticFloor
from ikbench.solvers.base import Metaheuristic, Solver
from ikbench.solvers.ga import GA
from ikbench.solvers.gwo import GWO
from ikbench.solvers.hybrid import Hybrid
from ikbench.solvers.jade import JADE
from ikbench.solvers.least_squares import CompiledLeastSquaresLM, LeastSquaresLM
from ikbench.solvers.lm import LMSolver
from ikbench.solvers.lm_restarts import LMRestarts
from ikbench.solvers.pso import PSO
from ikbench.solvers.tracik import TracIK

__all__ = [
    "get_solver",
    "solver_names",
    "metaheuristic_names",
    "register",
    "warm_up",
    "POLISH_SUFFIX",
]

POLISH_SUFFIX = "+LM"
_METAHEURISTICS: dict[str, type[Metaheuristic]] = {}
PEERS: dict[str, type[Solver]] = {
    cls.name: cls
    for cls in (TracIK, LeastSquaresLM, CompiledLeastSquaresLM, LMRestarts, AnalyticFloor)
}


def register(cls: type[Metaheuristic]) -> type[Metaheuristic]:
    """Register a metaheuristic class under ``cls.name`` (usable as a decorator)."""
    if not cls.name or POLISH_SUFFIX in cls.name or cls.name in (LMSolver.name, *PEERS):
        raise ValueError(f"cannot register a metaheuristic named {cls.name!r}")
    _METAHEURISTICS[cls.name] = cls
    return cls


for _cls in (PSO, GWO, GA, JADE, ALO):
    register(_cls)


def metaheuristic_names() -> list[str]:
    """The registered metaheuristics, in registration order (each also runs as "X+LM")."""
    return list(_METAHEURISTICS)


def solver_names(hybrids: bool = True, peers: bool = True) -> list[str]:
    """Registered names: the metaheuristics, LM, (if ``hybrids``) every "X+LM", then (if
    ``peers``) the peers."""
    names = [*metaheuristic_names(), LMSolver.name]
    if hybrids:
        names += [f"{name}{POLISH_SUFFIX}" for name in _METAHEURISTICS]
    return names + (list(PEERS) if peers else [])


def get_solver(name: str) -> Solver:
    """A fresh solver for ``name``; ValueError listing the known names otherwise."""
    if name == LMSolver.name:
        return LMSolver()
    if name in _METAHEURISTICS:
        return _METAHEURISTICS[name]()
    if name in PEERS:
        return PEERS[name]()
    if isinstance(name, str) and name.endswith(POLISH_SUFFIX):
        base = name[: -len(POLISH_SUFFIX)]
        if base in _METAHEURISTICS:
            return Hybrid(_METAHEURISTICS[base]())
    raise ValueError(
        f"unknown solver {name!r}; known: {', '.join(solver_names(hybrids=False))}, "
        f"or a metaheuristic followed by {POLISH_SUFFIX!r} (e.g. JADE+LM); names are exact"
    )


def warm_up(problem=None) -> None:
    """Compile (or load from numba's cache) every solver kernel, LM's and the objective's.

    With ``problem``, also evaluate it once on a small population (its own kernels). Call it
    before timing anything; runs never time compilation of the solvers' own kernels anyway.
    """
    from ikbench import kernels, lm

    for cls in _METAHEURISTICS.values():
        cls().warm_up()
    kernels.warm_up()
    lm.warm_up()
    CompiledLeastSquaresLM.warm_up()
    if problem is not None:
        lower, upper = np.asarray(problem.lower), np.asarray(problem.upper)
        pop = np.ascontiguousarray(np.linspace(lower, upper, 4))
        problem.evaluate(pop, np.empty(4), np.empty(4))
