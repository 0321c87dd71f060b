"""Which hypotheses need no Monte Carlo of their own: those whose runs are the paper study's runs
stopped earlier, replayed from its best-so-far curves (:mod:`ikbench.discrepancy.replay`).

A stop rule only stops: the solvers' schedules depend on t and T_max alone
(:mod:`ikbench.solvers.base`), and run i on pose p draws from (master seed, pose, i) only, so
a hypothesis that changes nothing but ``stagnation``, ``stagnation_unit`` and ``tolerance``
runs the paper's run i on pose p until its own stop. Its stop can be replayed from the paper
study's curve only if it comes no later than the paper run's own stop. That holds for every run
when, for each of the hypothesis' solvers, its window is no longer than the protocol's (windows
in iterations with the solver's m candidates per iteration,
:func:`ikbench.solvers.base.stall_window`), whatever its tolerance: the protocol
(whose tolerance is 0; the config has no protocol.tolerance) stops at t only when
t - last improvement >= its window >= the hypothesis'.

:func:`stop_rule_replayable` is that test on the settings (the calibration replays the same
stop rules on the held-aside runs); :func:`replayable` adds that the hypothesis' runs are among
the paper study's. Everything else of the study must equal the paper's (population,
max_iterations, objective, hyperparameters and their source, poses, seed), or the hypothesis
runs its own Monte Carlo jobs. With tuned hyperparameters (unknown before tuning) a window in
evaluations is bounded with m = 1. The config must be validated.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping

from ikbench.discrepancy.hypotheses import PREFIX, hypothesis_names, hypothesis_study
from ikbench.paper.studies import PAPER, Study, config_hyperparameters, study
from ikbench.solvers.base import stall_window

__all__ = ["STOP_FIELDS", "stop_rule_replayable", "replayable", "replayed_hypotheses",
           "replay_spec"]  # fmt: skip

STOP_FIELDS = ("stagnation", "stagnation_unit", "tolerance")
# Study fields a hypothesis may change and stay replayable: its identity, text, the solvers it
# runs (the paper's others stand in), how many runs and how they are sharded, and the stop rule.
FREE_FIELDS = frozenset({"name", "root", "group", "title", "description", "solvers", "runs",
                         "runs_per_shard", "poses_per_shard", *STOP_FIELDS})  # fmt: skip


def _per_iteration(cfg: Mapping, s: Study, solver: str) -> int:
    """m of ``solver`` in study ``s`` (1, the bound, when its hyperparameters are tuned)."""
    if s.hyperparameters == "tuned":
        return 1
    from ikbench.solvers import Budget, get_solver

    method = get_solver(solver)
    if not hasattr(method, "candidates_per_iteration"):
        return 1
    hp = method.resolve({**config_hyperparameters(cfg, solver),
                         **s.hyperparameter_overrides.get(solver, {})})  # fmt: skip
    budget = Budget(population=s.population, max_iterations=s.max_iterations)
    return int(method.candidates_per_iteration(hp, budget))


def _window(s: Study, per_iteration: int) -> int:
    return stall_window(s.stagnation, s.stagnation_unit, s.max_iterations, per_iteration)


def _stops_no_later(cfg: Mapping, h: Study, paper: Study, solver: str) -> bool:
    m = _per_iteration(cfg, paper, solver)
    mine, theirs = _window(h, m), _window(paper, m)
    return paper.tolerance == 0.0 and mine <= theirs


def stop_rule_replayable(cfg: Mapping, name: str) -> bool:
    """Hypothesis ``name`` (``discrepancy/<h>``) changes only the stop rule, and for each of its
    solvers its runs stop no later than the paper study's (module docstring)."""
    h, paper = hypothesis_study(cfg, name), study(cfg, PAPER)
    for field in dataclasses.fields(Study):
        if field.name not in FREE_FIELDS and getattr(h, field.name) != getattr(paper, field.name):
            return False
    return all(_stops_no_later(cfg, h, paper, solver) for solver in h.solvers)


def replayable(cfg: Mapping, name: str) -> bool:
    """stop_rule_replayable, and the hypothesis' runs 0 .. runs-1 are among the paper study's."""
    h, paper = hypothesis_study(cfg, name), study(cfg, PAPER)
    return h.runs <= paper.runs and stop_rule_replayable(cfg, name)


def replayed_hypotheses(cfg: Mapping) -> list[str]:
    """The study names (``discrepancy/<h>``) of the hypotheses replayed, in config order."""
    return [name for name in hypothesis_names(cfg) if replayable(cfg, name)]


def replay_spec(cfg: Mapping, name: str) -> dict:
    """What the replay job of hypothesis ``name`` reads: study (its name), solvers, poses, runs,
    max_iterations (T_max, shared with the paper study), stagnation, stagnation_unit and
    tolerance. ValueError for a hypothesis that is not replayable."""
    name = name if name.startswith(PREFIX) else PREFIX + name
    if not replayable(cfg, name):
        raise ValueError(f"hypothesis {name!r} cannot be replayed from the paper study's curves")
    h = hypothesis_study(cfg, name)
    return {"study": h.name, "solvers": list(h.solvers), "poses": list(h.poses), "runs": h.runs,
            "max_iterations": h.max_iterations, "stagnation": h.stagnation,
            "stagnation_unit": h.stagnation_unit, "tolerance": h.tolerance}  # fmt: skip
