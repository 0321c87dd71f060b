"""Solver look-up by name: PSO, GWO, GA, JADE, ALO, LM, hybrids "X+LM" and the league's peers.

The peers (TRAC-IK, LSQ-LM, LSQ-LM-jit, LM-restarts, ikpy, Analytic, RTB-LM, RTB-GN, RTB-NR,
Pinocchio-CLIK) are local or closed-form methods with the same Solver interface; they have no
hybrid. TRAC-IK, ikpy, the RTB peers and Pinocchio-CLIK need their optional packages (pytracik,
ikpy, roboticstoolbox-python, pin) only when they solve.

``get_solver(name)`` is exact (case-sensitive) and returns a fresh solver; a name ending in
"+LM" is parsed generically: "X+LM" is :class:`~ikbench.solvers.hybrid.Hybrid` of the registered
metaheuristic X (so a metaheuristic added with :func:`register`, or from a plugin, gets its
hybrid for free).

Plugins: a name that is no built-in solver is looked up among the installed packages' entry
points of the group ``ikbench.solvers`` (:mod:`ikbench.solvers.plugins`; imported only when
asked for) and handed out behind the protocol's checks (:mod:`ikbench.solvers.checked`).
:func:`plugin_for` names the plugin behind a name (None for a built-in solver). A plugin whose
name is a built-in's, or that two packages claim, is refused: resolving that name raises
:class:`~ikbench.solvers.plugins.PluginError` saying so.

Each built-in solver lives in one module of this package, named in :data:`METAHEURISTICS`,
:data:`LOCAL` and :data:`PEERS` (name -> "module:Class"); its module is imported only when the
solver is asked for, so a program that runs one solver imports (and its workflow job depends on)
that solver's module alone (:func:`solver_modules`); so is the hybrid wrapper's, for "X+LM".
"""

from __future__ import annotations

import importlib
from typing import TYPE_CHECKING

from ikbench.solvers import plugins as _plugins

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
    "is_metaheuristic",
    "plugin_for",
    "builtin_names",
]

POLISH_SUFFIX = "+LM"
LM = "LM"
HYBRID_MODULE = "ikbench.solvers.hybrid"
CHECKED_MODULE = "ikbench.solvers.checked"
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


def builtin_names() -> list[str]:
    """The solvers of this package and those added with register() (no "X+LM", no plugin)."""
    return [*_BUILTIN, *(n for n in _REGISTERED if n not in _BUILTIN)]


def plugin_for(name: str) -> _plugins.Plugin | None:
    """The plugin that offers ``name`` (or, for "X+LM", X); None for a built-in or registered
    solver or a name no plugin offers. PluginError when that plugin is refused (its name is a
    built-in solver's, another package's too, or not a solver name)."""
    if not isinstance(name, str):
        return None
    key = base_solver(name) if is_hybrid(name) else name
    offered = _plugins.plugins_named(key)
    if not offered:
        return None
    reason = _plugins.refusal(offered[0], key in _BUILTIN or key in _REGISTERED)
    if reason:
        raise offered[0].error(reason)
    return offered[0]


def _class(name: str) -> type:
    plugin = plugin_for(name)  # first: a refused plugin stops a built-in of its name too
    if name in _REGISTERED:
        return _REGISTERED[name]
    if name in _BUILTIN:
        module, attribute = _BUILTIN[name].split(":")
        return getattr(importlib.import_module(f"ikbench.solvers.{module}"), attribute)
    return _plugins.load(plugin)


def _known(name: str) -> bool:
    """Whether ``name`` (no "+LM") is a built-in, registered or plugin solver."""
    return name in _BUILTIN or name in _REGISTERED or plugin_for(name) is not None


def is_metaheuristic(name: str) -> bool:
    """Whether ``name`` is a metaheuristic (built-in, registered or from a plugin: its class
    derives from Metaheuristic), so that "name+LM" runs; a plugin is imported to tell."""
    if name in METAHEURISTICS or name in _REGISTERED:
        return True
    if name in _BUILTIN or not isinstance(name, str) or plugin_for(name) is None:
        return False
    from ikbench.solvers.base import Metaheuristic

    return issubclass(_class(name), Metaheuristic)


def metaheuristic_names() -> list[str]:
    """The registered metaheuristics: the built-in ones, then those added with register()
    (each also runs as "X+LM"; a plugin's: :func:`is_metaheuristic`)."""
    return [*METAHEURISTICS, *(n for n in _REGISTERED if n not in METAHEURISTICS)]


def register(cls: type) -> type:
    """Register a metaheuristic class under ``cls.name`` (usable as a decorator)."""
    name = getattr(cls, "name", "")
    if not name or POLISH_SUFFIX in name or name in LOCAL or name in PEERS:
        raise ValueError(f"cannot register a metaheuristic named {name!r}")
    _REGISTERED[name] = cls
    return cls


def solver_names(hybrids: bool = True, peers: bool = True, plugins: bool = True) -> list[str]:
    """Registered names: the metaheuristics, LM, (if ``hybrids``) every built-in "X+LM", (if
    ``peers``) the peers, then (if ``plugins``) every installed plugin that is not refused
    (read from the packages' metadata; none is imported, so a plugin's "+LM" is not listed)."""
    names = [*metaheuristic_names(), LM]
    if hybrids:
        names += [f"{name}{POLISH_SUFFIX}" for name in metaheuristic_names()]
    names += list(PEERS) if peers else []
    if plugins:
        names += [p.name for p in _plugin_entries() if p.name not in names]
    return names


def _plugin_entries() -> list[_plugins.Plugin]:
    """The installed plugins that are not refused, one per name."""
    found = []
    for plugin in _plugins.entries():
        builtin = plugin.name in _BUILTIN or plugin.name in _REGISTERED
        if _plugins.refusal(plugin, builtin) is None:
            found.append(plugin)
    return found


def is_hybrid(name: str) -> bool:
    """Whether ``name`` is written as a hybrid "X+LM" (any X; the grammar of solver names)."""
    return isinstance(name, str) and name.endswith(POLISH_SUFFIX) and len(name) > len(POLISH_SUFFIX)


def base_solver(name: str) -> str:
    """The metaheuristic of a hybrid ("JADE+LM" -> "JADE"), else the name itself."""
    return name[: -len(POLISH_SUFFIX)] if is_hybrid(name) else name


def _base_name(name: str) -> str | None:
    """X for "X+LM" of a registered metaheuristic X (built-in or plugin), else None."""
    if is_hybrid(name) and is_metaheuristic(base_solver(name)):
        return base_solver(name)
    return None


def _unknown(name) -> ValueError:
    return ValueError(
        f"unknown solver {name!r}; known: {', '.join(solver_names(hybrids=False))}, "
        f"or a metaheuristic followed by {POLISH_SUFFIX!r} (e.g. JADE+LM); names are exact"
    )


def _fresh(name: str) -> Solver:
    """A new solver of the (non-hybrid) ``name``; a plugin's behind the protocol's checks."""
    solver = _class(name)()
    plugin = plugin_for(name)
    if plugin is None:
        return solver
    solver.name = plugin.name
    return importlib.import_module(CHECKED_MODULE).CheckedSolver(solver, plugin)


def get_solver(name: str) -> Solver:
    """A fresh solver for ``name``; ValueError listing the known names otherwise
    (PluginError, a ValueError, for a plugin that cannot be used)."""
    if isinstance(name, str) and not is_hybrid(name) and _known(name):
        return _fresh(name)
    base = _base_name(name)
    if base is None:
        raise _unknown(name)
    return importlib.import_module(HYBRID_MODULE).Hybrid(_fresh(base))


def solver_modules(name: str) -> list[str]:
    """The ikbench modules a solver runs from: ikbench.solvers.<module> of a built-in ``name``,
    the checks of a plugin's (its own files: :func:`plugin_for`), plus the hybrid wrapper's for
    "X+LM". ValueError for an unknown name."""
    base = _base_name(name)
    key = base if base is not None else name
    if key in _BUILTIN:
        modules = [f"ikbench.solvers.{_BUILTIN[key].split(':')[0]}"]
    elif isinstance(key, str) and key not in _REGISTERED and plugin_for(key) is not None:
        modules = [CHECKED_MODULE]
    else:
        raise _unknown(name)
    return modules + ([HYBRID_MODULE] if base is not None else [])
