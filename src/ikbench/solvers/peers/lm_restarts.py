"""The paper's LM with random restarts ("LM-restarts").

Each attempt is one :func:`ikbench.solvers.levenberg_marquardt.solve_lm` (the paper's scheme,
unchanged) from a start point with the LM defaults of
:class:`ikbench.solvers.levenberg_marquardt.LMSettings` and ``max_iterations`` per attempt;
evaluations are LM's. The restarts, the success test (per-axis error <= ``epsilon``) and the time
limit are those of :mod:`ikbench.solvers.peers._restarts`.
"""

from __future__ import annotations

from ikbench.solvers import levenberg_marquardt as lm
from ikbench.solvers.lm import LM_DEFAULTS as _LM_DEFAULTS
from ikbench.solvers.lm import LM_HYPERPARAMETERS
from ikbench.solvers.peers import _restarts
from ikbench.solvers.peers._restarts import RESTART_HYPERPARAMETERS, RestartSolver

__all__ = ["LMRestarts"]


class LMRestarts(RestartSolver):
    name = "LM-restarts"
    HYPERPARAMETERS = (*RESTART_HYPERPARAMETERS, *LM_HYPERPARAMETERS)

    def check(self, hp):
        super().check(hp)
        try:
            lm.LMSettings(**{k: hp[k] for k in _LM_DEFAULTS})
        except ValueError as exc:
            raise ValueError(f"{self.name}: {exc}") from None

    def attempt(self, problem, hp):
        settings = lm.LMSettings(**{k: hp[k] for k in _LM_DEFAULTS})

        def attempt(q0):
            res = lm.solve_lm(problem.robot, problem.target, q0=q0, settings=settings)
            return res.q, res.evaluations

        return attempt

    @staticmethod
    def warm_up() -> None:
        lm.warm_up()
        _restarts.warm_up()
