"""The IK solvers: PSO, GWO, GA, JADE, ALO (one shared loop), LM and "X+LM" hybrids.

    from ikbench.solvers import Budget, get_solver
    result = get_solver("JADE").solve(problem, {"p": 0.05}, Budget(), rng)
    warm = get_solver("JADE+LM").solve(problem, None, Budget(), rng, initial_points=q_prev[None])

See :mod:`ikbench.solvers.base` for iterations, evaluation counts, the stop rule and the warm
start (``initial_points``),
:mod:`ikbench.solvers.lm` for LM and :mod:`ikbench.solvers.hybrid` for the polish. A solver from
another package (docs/solvers.md) declares each :class:`Hyperparameter` and is found by its
entry point (:mod:`ikbench.solvers.plugins`).
"""

from ikbench.solvers.base import Budget, FunctionProblem, Metaheuristic, Solver, SolverResult
from ikbench.solvers.hyperparameters import Hyperparameter
from ikbench.solvers.plugins import PluginError
from ikbench.solvers.registry import get_solver, metaheuristic_names, register, solver_names

__all__ = [
    "Budget",
    "FunctionProblem",
    "Hyperparameter",
    "Metaheuristic",
    "PluginError",
    "Solver",
    "SolverResult",
    "get_solver",
    "metaheuristic_names",
    "register",
    "solver_names",
]
