"""Solvers from other packages: discovery by entry points and the protocol checks of loading.

A package offers a solver by declaring an entry point in the group ``ikbench.solvers``, its
name the solver's name and its value ``"module:Class"`` (pyproject.toml:
``[project.entry-points."ikbench.solvers"] DE = "ikbench_de:DifferentialEvolution"``; the
protocol and a walk-through are in docs/solvers.md). Discovery reads the installed packages'
metadata (:func:`importlib.metadata.entry_points`) and imports nothing; a plugin's module is
imported only when its solver is asked for by name (:func:`load`).

Loading checks the protocol and raises :class:`PluginError` naming the plugin, its entry point
and package, and the problem: the module does not import; the object is not a class derived
from :class:`ikbench.solvers.Solver`; it lacks the protocol's methods (``solve``; for a
:class:`~ikbench.solvers.Metaheuristic`, ``start``, ``propose`` and ``accept``); it declares a
hyperparameter badly (:mod:`ikbench.solvers.hyperparameters`) or not at all (a plain
``defaults`` dict); its class names itself differently from its entry point; it cannot be built
without arguments; its declared defaults fail its own ``check``. A name that is not a solver
name, that a built-in solver has, or that two packages claim is refused
(:func:`refusal`; the registry raises it wherever the name is resolved). Messages from the
plugin's own code are cut to :data:`MESSAGE_LIMIT` characters.
"""

from __future__ import annotations

import functools
import importlib
import re
from dataclasses import dataclass
from importlib import metadata

__all__ = ["GROUP", "Plugin", "PluginError", "entries", "plugins_named", "refusal", "load"]

GROUP = "ikbench.solvers"
# a solver name usable in file paths and wildcards; "+LM" is the hybrid suffix
NAME = re.compile(r"^[A-Za-z][A-Za-z0-9_-]*$")
MESSAGE_LIMIT = 300
HYBRID_SUFFIX = "+LM"


class PluginError(ValueError):
    """A solver plugin that cannot be used; the message names the plugin, its entry point and
    package, and the problem."""


@dataclass(frozen=True)
class Plugin:
    """One entry point of the group: solver name, ``"module:Class"``, package and version."""

    name: str
    value: str
    package: str
    version: str

    @property
    def module(self) -> str:
        return self.value.partition(":")[0].strip()

    @property
    def attribute(self) -> str:
        return self.value.partition(":")[2].strip()

    def describe(self) -> str:
        """Package, version and entry point: ikbench-de 0.1.0 (entry point DE = ...)."""
        return f"{self.package} {self.version} (entry point {self.name} = {self.value})"

    def error(self, problem: str) -> PluginError:
        return PluginError(
            f"solver plugin {self.name!r} (entry point {self.name} = {self.value} of package "
            f"{self.package} {self.version}): {problem}"
        )


def brief(exc: BaseException) -> str:
    """``Type: message`` of an exception raised by a plugin's code, cut to MESSAGE_LIMIT."""
    text = f"{type(exc).__name__}: {exc}".splitlines()[0] if str(exc) else type(exc).__name__
    return text if len(text) <= MESSAGE_LIMIT else text[: MESSAGE_LIMIT - 3] + "..."


@functools.cache
def entries() -> tuple[Plugin, ...]:
    """Every installed entry point of the group, in (name, package) order (read once per
    process: what is installed does not change while a workflow runs)."""
    found = []
    for point in metadata.entry_points(group=GROUP):
        dist = point.dist
        package = dist.metadata["Name"] if dist is not None else "?"
        version = dist.version if dist is not None else "?"
        found.append(Plugin(point.name, point.value, package, version))
    return tuple(sorted(set(found), key=lambda p: (p.name, p.package)))


def plugins_named(name: str) -> list[Plugin]:
    """The entry points that offer a solver called ``name`` (usually none or one)."""
    return [p for p in entries() if p.name == name]


def refusal(plugin: Plugin, builtin: bool) -> str | None:
    """Why ``plugin`` is refused, or None: a name that is not a solver name (letters, digits,
    '_' and '-', a letter first; never ending in "+LM"), the name of a built-in solver
    (``builtin``), or a name another package claims too."""
    if not NAME.match(plugin.name) or plugin.name.endswith(HYBRID_SUFFIX):
        return (
            "refused: its name is not a solver name (a letter, then letters, digits, '_' or "
            "'-'; a hybrid X+LM comes with its metaheuristic X)"
        )
    if builtin:
        return (
            f"refused: {plugin.name} is the name of a built-in solver; rename the entry point "
            f"(or uninstall {plugin.package})"
        )
    others = [p.package for p in plugins_named(plugin.name) if p != plugin]
    if others:
        return f"refused: package(s) {', '.join(others)} offer a solver {plugin.name!r} too"
    return None


def _protocol_problem(cls, plugin: Plugin) -> str | None:
    """What the class lacks of the solver protocol (docs/solvers.md), or None."""
    from ikbench.solvers.base import Metaheuristic, Solver
    from ikbench.solvers.hyperparameters import UNDECLARED

    if not (isinstance(cls, type) and issubclass(cls, Solver)):
        return f"{plugin.value} is not a class derived from ikbench.solvers.Solver"
    methods = ("start", "propose", "accept") if issubclass(cls, Metaheuristic) else ("solve",)
    base = Metaheuristic if issubclass(cls, Metaheuristic) else Solver
    missing = [m for m in methods if getattr(cls, m, None) is getattr(base, m)]
    if missing:
        return f"lacks the protocol's method(s) {', '.join(missing)} (docs/solvers.md)"
    if any(h.meaning == UNDECLARED for h in cls.HYPERPARAMETERS):
        return (
            "declares its hyperparameters as a plain `defaults` dict; declare HYPERPARAMETERS "
            "(Hyperparameter(name, default, meaning, ...), docs/solvers.md)"
        )
    if cls.name and cls.name != plugin.name:
        return f"its class names itself {cls.name!r}, its entry point {plugin.name!r}"
    return None


@functools.cache
def load(plugin: Plugin) -> type:
    """The plugin's solver class, imported and checked against the protocol (module
    docstring); :class:`PluginError` otherwise."""
    from ikbench.solvers.hyperparameters import DeclarationError

    if not plugin.module or not plugin.attribute:
        raise plugin.error("its entry point must read 'module:Class'")
    try:
        module = importlib.import_module(plugin.module)
    except DeclarationError as exc:
        raise plugin.error(f"declares a hyperparameter badly: {exc}") from exc
    except Exception as exc:  # any failure of a stranger's import: name it, do not crash
        raise plugin.error(f"cannot be imported: {brief(exc)}") from exc
    cls = module
    for part in plugin.attribute.split("."):
        if not hasattr(cls, part):
            raise plugin.error(f"module {plugin.module} has no attribute {plugin.attribute!r}")
        cls = getattr(cls, part)
    problem = _protocol_problem(cls, plugin)
    if problem:
        raise plugin.error(problem)
    try:
        solver = cls()
    except Exception as exc:
        raise plugin.error(f"cannot be built without arguments: {brief(exc)}") from exc
    solver.name = plugin.name
    try:
        solver.resolve({})
    except ValueError as exc:
        raise plugin.error(f"its declared defaults fail its own check: {brief(exc)}") from exc
    return cls
