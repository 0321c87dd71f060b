"""ikbench: a reproducible benchmark of inverse-kinematics solvers.

``ikbench.solve_batch`` (:func:`ikbench.solvers.batch.solve_batch`): many IK queries in one
compiled call on every core.
"""

import importlib

__version__ = "0.1.0"
__all__ = ["solve_batch"]


def __getattr__(name: str):
    """``solve_batch`` on first use: imported by name (not by an import statement), so that the
    workflow jobs' static import closures (:mod:`ikbench.pipeline.code_inputs`), which all include
    this file, do not list the batch module that none of them runs."""
    if name == "solve_batch":
        return importlib.import_module("ikbench.solvers.batch").solve_batch
    raise AttributeError(f"module 'ikbench' has no attribute {name!r}")
