"""The league's settings and job specs from the config's ``league`` section.

Queries, in this order for every solver (so shard k of two solvers holds the same queries up to
the shorter list): the configured ``poses`` x ``pose_runs`` runs, the pose set of the study
named by ``workspace_study`` x ``pose_runs`` runs (none if null), then the first ``queries`` of
the random set (per solver; default ``random_queries``). Shard k holds queries
[k * queries_per_shard, (k + 1) * queries_per_shard) of that list.
"""

from __future__ import annotations

import copy
from collections.abc import Mapping

from ikbench import config as ikc

__all__ = [
    "ROOT",
    "league_solvers",
    "random_counts",
    "query_counts",
    "shard_names",
    "queries_spec",
    "shard_spec",
    "gather_spec",
    "summary_spec",
    "check_league",
]

ROOT = "results/league"


def _master_seed(cfg: Mapping) -> int:
    return int(cfg["protocol"]["master_seed"])


def _section(cfg: Mapping) -> dict:
    return dict(cfg.get("league") or {})


def league_solvers(cfg: Mapping) -> list[str]:
    """Solver names in config order."""
    return list(_section(cfg).get("solvers") or {})


def random_counts(cfg: Mapping) -> dict[str, int]:
    """Solver -> number of random queries it solves."""
    section = _section(cfg)
    default = int(section.get("random_queries", 10000))
    return {
        name: int((entry or {}).get("queries", default))
        for name, entry in (section.get("solvers") or {}).items()
    }


def _pose_queries(cfg: Mapping) -> int:
    section = _section(cfg)
    count = len(section.get("poses") or [])
    study = section.get("workspace_study")
    if study is not None:
        count += len(ikc.study(cfg, study).poses)
    return count * int(section.get("pose_runs", 1))


def query_counts(cfg: Mapping) -> dict[str, int]:
    """Solver -> total number of queries (pose queries + its random queries)."""
    fixed = _pose_queries(cfg)
    return {name: fixed + n for name, n in random_counts(cfg).items()}


def shard_names(cfg: Mapping, solver: str) -> list[str]:
    size = int(_section(cfg).get("queries_per_shard", 5000))
    n = query_counts(cfg)[solver]
    return [ikc.shard_name(k) for k in range(-(-n // size))]


def queries_spec(cfg: Mapping) -> dict:
    """What the query table depends on: robot, poses, workspace set, random count, seed."""
    section = _section(cfg)
    study = section.get("workspace_study")
    return {
        "robot": copy.deepcopy(dict(cfg["robot"])),
        "master_seed": _master_seed(cfg),
        "poses": {p: copy.deepcopy(cfg["poses"][p]) for p in section.get("poses") or []},
        "workspace": None if study is None else ikc.poses_spec(cfg, study),
        "pose_runs": int(section.get("pose_runs", 1)),
        "random_queries": max(random_counts(cfg).values(), default=0),
    }


def _hyperparameters(cfg: Mapping, solver: str) -> dict:
    """The paper's hyperparameters of a metaheuristic or hybrid (the lm section for LM), then
    the league's own overrides."""
    if solver == ikc.LM:
        base = {k: v for k, v in (cfg.get("lm") or {}).items() if k != "timing_repeats"}
    elif solver in ikc.BASE_SOLVERS or ikc.is_hybrid(solver):
        base = ikc.config_hyperparameters(cfg, solver)
    else:
        base = {}
    entry = (_section(cfg).get("solvers") or {}).get(solver) or {}
    return {**base, **(entry.get("hyperparameters") or {})}


def shard_spec(cfg: Mapping, solver: str, shard: str) -> dict:
    """One league job: solver, its hyperparameters, the budget and the query range."""
    section = _section(cfg)
    size = int(section.get("queries_per_shard", 5000))
    start = int(shard) * size
    paper = ikc.study(cfg, ikc.PAPER)
    return {
        "solver": solver,
        "queries": [start, min(start + size, query_counts(cfg)[solver])],
        "random_queries": random_counts(cfg)[solver],
        "master_seed": _master_seed(cfg),
        "robot": copy.deepcopy(dict(cfg["robot"])),
        "objective": paper.objective,
        "budget": {**paper.budget(), "time_limit": float(section.get("time_limit_s", 0.005))},
        "start": str(section.get("start", "nominal")),
        "epsilon": float(section.get("epsilon", 1e-5)),
        "hyperparameters": _hyperparameters(cfg, solver),
    }


def gather_spec(cfg: Mapping) -> dict:
    return {"query_counts": query_counts(cfg)}


def summary_spec(cfg: Mapping) -> dict:
    """What the league table, figure and tests depend on."""
    section = _section(cfg)
    statistics = cfg.get("statistics") or {}
    return {
        "title": str(section.get("title", "IK-solver league")),
        "solvers": league_solvers(cfg),
        "random_counts": random_counts(cfg),
        "time_limit_s": float(section.get("time_limit_s", 0.005)),
        "epsilon": float(section.get("epsilon", 1e-5)),
        "start": str(section.get("start", "nominal")),
        "alpha": float(statistics.get("alpha", 0.05)),
        "zero_method": str(statistics.get("zero_method", "wilcox")),
    }


def check_league(cfg: Mapping) -> None:
    """Cross checks of the league section (ConfigError naming the key)."""
    from ikbench.solvers import get_solver

    section = _section(cfg)
    if not section:
        return
    for pose in section.get("poses") or []:
        if pose not in (cfg.get("poses") or {}):
            raise ikc.ConfigError(f"config key league.poses: unknown pose {pose!r}")
    study = section.get("workspace_study")
    if study is not None and study not in ikc.study_names(cfg, include_paper=False):
        raise ikc.ConfigError(f"config key league.workspace_study: unknown study {study!r}")
    if study is not None and ikc.study(cfg, study).generate is None:
        raise ikc.ConfigError(
            f"config key league.workspace_study: study {study!r} has no generated pose set"
        )
    for solver in league_solvers(cfg):
        try:
            get_solver(solver).resolve(_hyperparameters(cfg, solver))
        except ValueError as exc:
            raise ikc.ConfigError(f"config key league.solvers.{solver}: {exc}") from None
