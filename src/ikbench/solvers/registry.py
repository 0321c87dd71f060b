"""Solver look-up by name: PSO, GWO, GA, JADE, ALO, LM, hybrids "X+LM" and the league's peers.

The peers (TRAC-IK, LSQ-LM, LSQ-LM-jit, LM-restarts, ikpy, Analytic, RTB-LM, RTB-GN, RTB-NR,
Pinocchio-CLIK) are local or closed-form methods with the same Solver interface; they have no
hybrid. TRAC-IK, ikpy, the RTB peers and Pinocchio-CLIK need their optional packages (pytracik,
ikpy, roboticstoolbox-python, pin) only when they solve.

``get_solver(name)`` is exact (case-sensitive) and returns a fresh solver; a name ending in
"+LM" is parsed generically: "X+LM" is :class:`~ikbench.solvers.hybrid.Hybrid` of the registered
metaheuristic X (so a metaheuristic added with :func:`register` gets its hybrid for free).

Each built-in solver lives in one module of this package, named in :data:`METAHEURISTICS`,
:data:`LOCAL` and :data:`PEERS` (name -> "module:Class"); its module is imported only when the
solver is asked for, so a program that runs one solver imports (and its workflow job depends on)
that solver's module alone (:func:`solver_modules`); so is the hybrid wrapper's, for "X+LM".
"""

from __future__ import annotations

import importlib
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from ikbench.solvers.base import Solver

__all__ = [
    "get_solver",
    "solver_names",
    "metaheuristic_names",
    "solver_modules",
    "register",
    "POLISH_SUFFIX",
    "LM",
    "is_hybrid",
    "base_solver",
]

POLISH_SUFFIX = "+LM"
LM = "LM"
HYBRID_MODULE = "ikbench.solvers.hybrid"
# name -> "module:Class" of ikbench.solvers, in the order solver_names lists them
METAHEURISTICS = {"PSO": "pso:PSO", "GWO": "gwo:GWO", "GA": "ga:GA", "JADE": "jade:JADE",
                  "ALO": "alo:ALO"}  # fmt: skip
LOCAL = {LM: "lm:LMSolver"}
PEERS = {
    "TRAC-IK": "peers.tracik:TracIK",
    "LSQ-LM": "peers.least_squares:LeastSquaresLM",
    "LSQ-LM-jit": "peers.least_squares:CompiledLeastSquaresLM",
    "LM-restarts": "peers.lm_restarts:LMRestarts",
    "ikpy": "peers.ikpy_peer:IKPy",
    "Analytic": "peers.analytic_floor:AnalyticFloor",
    "RTB-LM": "peers.rtb:RtbLM",
    "RTB-GN": "peers.rtb:RtbGN",
    "RTB-NR": "peers.rtb:RtbNR",
    "Pinocchio-CLIK": "peers.pinocchio_clik:PinocchioCLIK",
}
_BUILTIN = {**METAHEURISTICS, **LOCAL, **PEERS}
_REGISTERED: dict[str, type] = {}  # metaheuristics added with register()


def _class(name: str) -> type:
    if name in _REGISTERED:
        return _REGISTERED[name]
    module, attribute = _BUILTIN[name].split(":")
    return getattr(importlib.import_module(f"ikbench.solvers.{module}"), attribute)


def metaheuristic_names() -> list[str]:
    """The registered metaheuristics: the built-in ones, then those added with register()
    (each also runs as "X+LM")."""
    return [*METAHEURISTICS, *(n for n in _REGISTERED if n not in METAHEURISTICS)]


def register(cls: type) -> type:
    """Register a metaheuristic class under ``cls.name`` (usable as a decorator)."""
    name = getattr(cls, "name", "")
    if not name or POLISH_SUFFIX in name or name in LOCAL or name in PEERS:
        raise ValueError(f"cannot register a metaheuristic named {name!r}")
    _REGISTERED[name] = cls
    return cls


def solver_names(hybrids: bool = True, peers: bool = True) -> list[str]:
    """Registered names: the metaheuristics, LM, (if ``hybrids``) every "X+LM", then (if
    ``peers``) the peers."""
    names = [*metaheuristic_names(), LM]
    if hybrids:
        names += [f"{name}{POLISH_SUFFIX}" for name in metaheuristic_names()]
    return names + (list(PEERS) if peers else [])


def is_hybrid(name: str) -> bool:
    """Whether ``name`` is written as a hybrid "X+LM" (any X; the grammar of solver names)."""
    return isinstance(name, str) and name.endswith(POLISH_SUFFIX) and len(name) > len(POLISH_SUFFIX)


def base_solver(name: str) -> str:
    """The metaheuristic of a hybrid ("JADE+LM" -> "JADE"), else the name itself."""
    return name[: -len(POLISH_SUFFIX)] if is_hybrid(name) else name


def _base_name(name: str) -> str | None:
    """X for "X+LM" of a registered metaheuristic X, else None."""
    if is_hybrid(name) and base_solver(name) in metaheuristic_names():
        return base_solver(name)
    return None


def _unknown(name) -> ValueError:
    return ValueError(
        f"unknown solver {name!r}; known: {', '.join(solver_names(hybrids=False))}, "
        f"or a metaheuristic followed by {POLISH_SUFFIX!r} (e.g. JADE+LM); names are exact"
    )


def get_solver(name: str) -> Solver:
    """A fresh solver for ``name``; ValueError listing the known names otherwise."""
    if isinstance(name, str) and (name in _BUILTIN or name in _REGISTERED):
        return _class(name)()
    base = _base_name(name)
    if base is None:
        raise _unknown(name)
    return importlib.import_module(HYBRID_MODULE).Hybrid(_class(base)())


def solver_modules(name: str) -> list[str]:
    """The modules a built-in solver runs from: ikbench.solvers.<module> of ``name``, plus the
    hybrid wrapper's for "X+LM". ValueError for a name that is not built in."""
    base = _base_name(name)
    key = base if base is not None else name
    if key not in _BUILTIN:
        raise _unknown(name)
    modules = [f"ikbench.solvers.{_BUILTIN[key].split(':')[0]}"]
    return modules + ([HYBRID_MODULE] if base is not None else [])
