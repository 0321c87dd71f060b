"""``ikbench solvers [NAME ...]``: every solver ikbench knows, where it comes from, and its
declared hyperparameters.

Without names: one line per solver, its name, kind (metaheuristic, which also runs as
NAME+LM; local; peer), origin (``built-in``, or the plugin's package and version) and one-line
summary; every installed plugin is imported to tell its kind, and one that
cannot be used is listed with the reason (:class:`~ikbench.solvers.plugins.PluginError`:
import failure, missing protocol, bad declaration, refused name), which makes the exit status
1. With names (exact, "X+LM" included): each solver's origin (a plugin's entry point too) and
its hyperparameters as declared (name, type and range, default, meaning;
:mod:`ikbench.solvers.hyperparameters`), the values a config's ``solvers.<name>.hyperparameters``
may set.
"""

from __future__ import annotations

from collections.abc import Sequence

from ikbench.solvers import plugins, registry

__all__ = ["solver_rows", "hyperparameter_rows", "solvers_text"]

KINDS = {"LM": "local", **dict.fromkeys(registry.PEERS, "peer")}


def _kind(name: str) -> str:
    if registry.is_hybrid(name):
        return "hybrid"
    if registry.is_metaheuristic(name):
        return f"metaheuristic (also {name}{registry.POLISH_SUFFIX})"
    return KINDS.get(name, "local")


def _origin(name: str, full: bool = True) -> str:
    """ "built-in", or the plugin's package and version (``full``: and its entry point)."""
    plugin = registry.plugin_for(name)
    if plugin is None:
        return "built-in"
    return plugin.describe() if full else f"{plugin.package} {plugin.version}"


def solver_rows() -> tuple[list[tuple[str, str, str, str]], list[str]]:
    """([(name, kind, origin, summary)] of every usable solver, built-in ones first, then
    the plugins), [one message per installed plugin that cannot be used])."""
    rows, problems = [], []
    for name in registry.builtin_names():
        try:
            solver = registry.get_solver(name)
        except plugins.PluginError as exc:  # a plugin claims the built-in's name
            problems.append(str(exc))
            continue
        rows.append((name, _kind(name), "built-in", getattr(solver, "SUMMARY", "")))
    for plugin in plugins.entries():
        if plugin.name in registry.builtin_names():
            continue  # reported with the built-in above
        try:
            solver = registry.get_solver(plugin.name)
        except ValueError as exc:  # PluginError, or a refused name
            problems.append(str(exc))
            continue
        summary = getattr(solver, "SUMMARY", "")
        rows.append((plugin.name, _kind(plugin.name), _origin(plugin.name, False), summary))
    return rows, sorted(set(problems))


def hyperparameter_rows(name: str) -> list[tuple[str, str, str, str]]:
    """[(name, type and range, default, meaning)] of the declared hyperparameters of solver
    ``name``; ValueError for an unknown name or a plugin that cannot be used."""
    solver = registry.get_solver(name)
    return [(h.name, h.type_text(), repr(h.default), h.meaning) for h in solver.HYPERPARAMETERS]


def _table(rows: Sequence[Sequence[str]], header: Sequence[str]) -> list[str]:
    """Left-aligned columns, the last one free-running."""
    widths = [max(len(str(r[i])) for r in [header, *rows]) for i in range(len(header) - 1)]
    lines = []
    for row in [header, *rows]:
        cells = [str(c).ljust(w) for c, w in zip(row, widths, strict=False)]
        lines.append("  ".join([*cells, str(row[-1])]).rstrip())
    return lines


def solvers_text(names: Sequence[str] = ()) -> tuple[str, int]:
    """(what ``ikbench solvers [NAME ...]`` prints, exit status: 0, or 1 if a plugin cannot be
    used or a name is unknown)."""
    if not names:
        rows, problems = solver_rows()
        lines = _table(rows, ("solver", "kind", "origin", "summary"))
        lines += [f"not usable: {p}" for p in problems]
        return "\n".join(lines), 1 if problems else 0
    lines, status = [], 0
    for name in names:
        try:
            rows = hyperparameter_rows(name)
        except ValueError as exc:
            lines.append(str(exc))
            status = 1
            continue
        lines.append(f"{name} ({_origin(name)}): {len(rows)} hyperparameter(s)")
        lines += ["  " + line for line in _table(rows, ("name", "type", "default", "meaning"))]
    return "\n".join(lines), status
