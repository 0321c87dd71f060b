"""The IK solvers: PSO, GWO, GA, JADE, ALO (one shared loop), LM and "X+LM" hybrids.

    from ikbench.solvers import Budget, get_solver
    result = get_solver("JADE").solve(problem, {"p": 0.05}, Budget(), rng)

See :mod:`ikbench.solvers.base` for iterations, evaluation counts and the stop rule.
"""

from ikbench.solvers.base import Budget, FunctionProblem, Metaheuristic, Solver, SolverResult
from ikbench.solvers.registry import get_solver, register, solver_names, warm_up

__all__ = [
    "Budget",
    "FunctionProblem",
    "Metaheuristic",
    "Solver",
    "SolverResult",
    "get_solver",
    "register",
    "solver_names",
    "warm_up",
]
