"""A plugin's solver behind the protocol's checks of what it returns and raises.

:func:`ikbench.solvers.registry.get_solver` hands out a solver loaded from a plugin
(:mod:`ikbench.solvers.plugins`) as a :class:`CheckedSolver`: every attribute is the plugin
solver's, but ``solve`` (and ``search``, ``warm_up`` and ``resolve``) turn an exception of the
plugin's code into :class:`~ikbench.solvers.plugins.PluginError` naming the plugin, its entry
point and package (the original chained as its cause), and ``solve``'s result is checked
(:func:`check_result`): a :class:`~ikbench.solvers.base.SolverResult` whose ``q`` is n finite
joint values within the problem's bounds, finite ``fitness`` and ``f_pose``, a known
``stop_reason``, counts >= 0 and curves of ``iterations + 1`` finite entries. ``measures``, which
the protocol leaves optional, is filled in from ``problem.measures(q)`` where the problem has
them. A hyperparameter the plugin's ``check`` rejects stays the ValueError it raised (the config
checks name its key). The checks run after the plugin's ``solve`` returns, outside its
``time_s``.
"""

from __future__ import annotations

import math

import numpy as np

from ikbench.solvers.base import STOP_REASONS, SolverResult, problem_bounds
from ikbench.solvers.plugins import Plugin, PluginError, brief

__all__ = ["CheckedSolver", "check_result"]

CURVES = ("best_fitness", "best_f_pose", "evaluations_curve")


def _problem(plugin: Plugin, problem: str) -> PluginError:
    return plugin.error(f"{problem} (the protocol: docs/solvers.md)")


def _check_q(q, lower: np.ndarray, upper: np.ndarray, plugin: Plugin, what: str) -> np.ndarray:
    """q as float64 (n,) within [lower, upper]; PluginError naming the first bad joint."""
    n = lower.shape[0]
    try:
        q = np.array(q, dtype=np.float64)
    except (TypeError, ValueError):
        raise _problem(plugin, f"{what} returned q that is not numeric") from None
    if q.shape != (n,):
        raise _problem(plugin, f"{what} returned q of shape {q.shape}; the problem has {n} joints")
    bad = np.flatnonzero(~np.isfinite(q))
    if bad.size:
        raise _problem(plugin, f"{what} returned q with joint {bad[0] + 1} = {q[bad[0]]}")
    outside = np.flatnonzero((q < lower) | (q > upper))
    if outside.size:
        k = outside[0]
        raise _problem(
            plugin,
            f"{what} returned q outside the limits: joint {k + 1} = {q[k]:.6g} not in "
            f"[{lower[k]:.6g}, {upper[k]:.6g}]",
        )
    return q


def check_result(result, problem, plugin: Plugin, what: str = "solve") -> SolverResult:
    """``result`` checked against the protocol (module docstring), ``q`` as float64 and
    ``measures`` filled in; PluginError naming the plugin and the first problem."""
    if not isinstance(result, SolverResult):
        raise _problem(plugin, f"{what} returned {type(result).__name__}, not a SolverResult")
    lower, upper = problem_bounds(problem)
    result.q = _check_q(result.q, lower, upper, plugin, what)
    for key in ("fitness", "f_pose"):
        value = getattr(result, key)
        if not (isinstance(value, int | float | np.number) and math.isfinite(float(value))):
            raise _problem(plugin, f"{what} returned {key} = {value!r}, not a finite number")
    for key in ("evaluations", "iterations"):
        value = getattr(result, key)
        if not (isinstance(value, int | np.integer) and value >= 0):
            raise _problem(plugin, f"{what} returned {key} = {value!r}, not an integer >= 0")
    if result.stop_reason not in STOP_REASONS:
        raise _problem(
            plugin, f"{what} returned stop_reason {result.stop_reason!r}, not one of "
            f"{list(STOP_REASONS)}",
        )  # fmt: skip
    for key in CURVES:
        curve = np.asarray(getattr(result, key), dtype=np.float64)
        if curve.shape != (result.iterations + 1,) or not np.all(np.isfinite(curve)):
            raise _problem(
                plugin, f"{what} returned {key} of shape {curve.shape} (or not finite); "
                f"expected {result.iterations + 1} finite entries (iterations + 1)",
            )  # fmt: skip
    if result.measures is None and hasattr(problem, "measures"):
        result.measures = problem.measures(result.q.copy())
    return result


class CheckedSolver:
    """The plugin's solver ``solver`` (loaded from ``plugin``) behind the checks above."""

    def __init__(self, solver, plugin: Plugin) -> None:
        self._solver, self._plugin = solver, plugin

    def __getattr__(self, key: str):
        if key.startswith("__") or key in ("_solver", "_plugin"):  # copy, pickle: not set yet
            raise AttributeError(key)
        return getattr(self._solver, key)

    def __repr__(self) -> str:
        return f"<solver {self._solver.name} from {self._plugin.describe()}>"

    @property
    def plugin(self) -> Plugin:
        return self._plugin

    def _call(self, method: str, *args, **kwargs):
        try:
            return getattr(self._solver, method)(*args, **kwargs)
        except Exception as exc:  # the plugin's code: name the plugin, keep the cause
            # a hyperparameter its checks reject stays a ValueError (the caller names the key)
            if isinstance(exc, PluginError) or (method == "resolve" and type(exc) is ValueError):
                raise
            raise self._plugin.error(f"{method} raised {brief(exc)}") from exc

    def resolve(self, hyperparameters=None) -> dict:
        return self._call("resolve", hyperparameters)

    def warm_up(self) -> None:
        if hasattr(self._solver, "warm_up"):
            self._call("warm_up")

    def solve(self, problem, hyperparameters=None, budget=None, rng=None, *, initial_points=None):
        result = self._call(
            "solve", problem, hyperparameters, budget, rng, initial_points=initial_points
        )
        return check_result(result, problem, self._plugin)

    def search(self, problem, hyperparameters=None, budget=None, rng=None, *,
               initial_points=None):  # fmt: skip
        """A metaheuristic plugin's search (what "X+LM" polishes from), checked: its result as
        :meth:`solve`'s, its final population (M, n) finite and within the bounds."""
        result, points, fitness = self._call(
            "search", problem, hyperparameters, budget, rng, initial_points=initial_points
        )
        check_result(result, problem, self._plugin, "search")
        lower, upper = problem_bounds(problem)
        points = np.asarray(points, dtype=np.float64)
        if points.ndim != 2 or points.shape[1:] != lower.shape or len(fitness) != len(points):
            raise _problem(self._plugin, f"members returned points of shape {points.shape}")
        for row in points:
            _check_q(row, lower, upper, self._plugin, "members")
        return result, points, np.asarray(fitness, dtype=np.float64)
