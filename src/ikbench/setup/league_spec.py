"""The league's settings and job specs from the config's ``league`` section.

Queries, in this order for every solver (so shard k of two solvers holds the same queries up to
the shorter list): the configured ``poses`` x ``pose_runs`` runs, the pose set of the study
named by ``workspace_study`` x ``pose_runs`` runs (none if null), then the first ``queries`` of
the random set (per solver; default ``random_queries``). Shard k holds queries
[k * queries_per_shard, (k + 1) * queries_per_shard) of that list. The config must be validated
(the schema's defaults of ``league`` are read, never repeated here).
"""

from __future__ import annotations

import copy
from collections.abc import Mapping

from ikbench.setup.jobspecs import poses_spec
from ikbench.setup.studies import PAPER, config_hyperparameters, shard_name, study
from ikbench.solvers.registry import LM

__all__ = [
    "ROOT",
    "league_section",
    "league_solvers",
    "league_hyperparameters",
    "random_counts",
    "query_counts",
    "shard_names",
    "queries_spec",
    "shard_spec",
    "gather_spec",
    "summary_spec",
]

ROOT = "results/league"


def _master_seed(cfg: Mapping) -> int:
    return int(cfg["protocol"]["master_seed"])


def league_section(cfg: Mapping) -> dict:
    """The config's league section (a copy of its top level)."""
    return dict(cfg["league"])


def league_solvers(cfg: Mapping) -> list[str]:
    """Solver names in config order."""
    return list(league_section(cfg)["solvers"])


def random_counts(cfg: Mapping) -> dict[str, int]:
    """Solver -> number of random queries it solves."""
    section = league_section(cfg)
    default = int(section["random_queries"])
    return {
        name: int((entry or {}).get("queries", default))
        for name, entry in section["solvers"].items()
    }


def _pose_queries(cfg: Mapping) -> int:
    section = league_section(cfg)
    count = len(section["poses"])
    workspace = section["workspace_study"]
    if workspace is not None:
        count += len(study(cfg, workspace).poses)
    return count * int(section["pose_runs"])


def query_counts(cfg: Mapping) -> dict[str, int]:
    """Solver -> total number of queries (pose queries + its random queries)."""
    fixed = _pose_queries(cfg)
    return {name: fixed + n for name, n in random_counts(cfg).items()}


def shard_names(cfg: Mapping, solver: str) -> list[str]:
    size = int(league_section(cfg)["queries_per_shard"])
    n = query_counts(cfg)[solver]
    return [shard_name(k) for k in range(-(-n // size))]


def queries_spec(cfg: Mapping) -> dict:
    """What the query table depends on: robot, poses, workspace set, random count, seed."""
    section = league_section(cfg)
    workspace = section["workspace_study"]
    return {
        "robot": copy.deepcopy(dict(cfg["robot"])),
        "master_seed": _master_seed(cfg),
        "poses": {p: copy.deepcopy(cfg["poses"][p]) for p in section["poses"]},
        "workspace": None if workspace is None else poses_spec(cfg, workspace),
        "pose_runs": int(section["pose_runs"]),
        "random_queries": max(random_counts(cfg).values(), default=0),
    }


def league_hyperparameters(cfg: Mapping, solver: str) -> dict:
    """The paper's hyperparameters of a metaheuristic or hybrid (the lm section for LM; a peer
    has no solvers section, so none), then the league's own overrides."""
    if solver == LM:
        base = {k: v for k, v in cfg["lm"].items() if k != "timing_repeats"}
    else:
        base = config_hyperparameters(cfg, solver)
    entry = league_section(cfg)["solvers"].get(solver) or {}
    return {**base, **(entry.get("hyperparameters") or {})}


def shard_spec(cfg: Mapping, solver: str, shard: str) -> dict:
    """One league job: solver, its hyperparameters, the budget and the query range."""
    section = league_section(cfg)
    size = int(section["queries_per_shard"])
    start = int(shard) * size
    paper = study(cfg, PAPER)
    return {
        "solver": solver,
        "queries": [start, min(start + size, query_counts(cfg)[solver])],
        "random_queries": random_counts(cfg)[solver],
        "master_seed": _master_seed(cfg),
        "robot": copy.deepcopy(dict(cfg["robot"])),
        "objective": paper.objective,
        "budget": {**paper.budget(), "time_limit": float(section["time_limit_s"])},
        "start": str(section["start"]),
        "epsilon": float(section["epsilon"]),
        "hyperparameters": league_hyperparameters(cfg, solver),
    }


def gather_spec(cfg: Mapping) -> dict:
    return {"query_counts": query_counts(cfg)}


def summary_spec(cfg: Mapping) -> dict:
    """What the league table, figure and tests depend on."""
    section = league_section(cfg)
    statistics = cfg["statistics"]
    return {
        "title": str(section["title"]),
        "solvers": league_solvers(cfg),
        "random_counts": random_counts(cfg),
        "time_limit_s": float(section["time_limit_s"]),
        "epsilon": float(section["epsilon"]),
        "start": str(section["start"]),
        "alpha": float(statistics["alpha"]),
        "zero_method": str(statistics["zero_method"]),
    }
