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

from ikbench.setup.config import ConfigError
from ikbench.setup.jobspecs import poses_spec
from ikbench.setup.studies import LM, PAPER, config_hyperparameters, shard_name, study, study_names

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
    return dict(cfg["league"])


def league_solvers(cfg: Mapping) -> list[str]:
    """Solver names in config order."""
    return list(_section(cfg)["solvers"])


def random_counts(cfg: Mapping) -> dict[str, int]:
    """Solver -> number of random queries it solves."""
    section = _section(cfg)
    default = int(section["random_queries"])
    return {
        name: int((entry or {}).get("queries", default))
        for name, entry in section["solvers"].items()
    }


def _pose_queries(cfg: Mapping) -> int:
    section = _section(cfg)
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
    size = int(_section(cfg)["queries_per_shard"])
    n = query_counts(cfg)[solver]
    return [shard_name(k) for k in range(-(-n // size))]


def queries_spec(cfg: Mapping) -> dict:
    """What the query table depends on: robot, poses, workspace set, random count, seed."""
    section = _section(cfg)
    workspace = section["workspace_study"]
    return {
        "robot": copy.deepcopy(dict(cfg["robot"])),
        "master_seed": _master_seed(cfg),
        "poses": {p: copy.deepcopy(cfg["poses"][p]) for p in section["poses"]},
        "workspace": None if workspace is None else poses_spec(cfg, workspace),
        "pose_runs": int(section["pose_runs"]),
        "random_queries": max(random_counts(cfg).values(), default=0),
    }


def _hyperparameters(cfg: Mapping, solver: str) -> dict:
    """The paper's hyperparameters of a metaheuristic or hybrid (the lm section for LM; a peer
    has no solvers section, so none), then the league's own overrides."""
    if solver == LM:
        base = {k: v for k, v in cfg["lm"].items() if k != "timing_repeats"}
    else:
        base = config_hyperparameters(cfg, solver)
    entry = _section(cfg)["solvers"].get(solver) or {}
    return {**base, **(entry.get("hyperparameters") or {})}


def shard_spec(cfg: Mapping, solver: str, shard: str) -> dict:
    """One league job: solver, its hyperparameters, the budget and the query range."""
    section = _section(cfg)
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
        "hyperparameters": _hyperparameters(cfg, solver),
    }


def gather_spec(cfg: Mapping) -> dict:
    return {"query_counts": query_counts(cfg)}


def summary_spec(cfg: Mapping) -> dict:
    """What the league table, figure and tests depend on."""
    section = _section(cfg)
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


def check_league(cfg: Mapping) -> None:
    """Cross checks of the league section (ConfigError naming the key)."""
    from ikbench.solvers import get_solver

    section = _section(cfg)
    for pose in section["poses"]:
        if pose not in cfg["poses"]:
            raise ConfigError(f"config key league.poses: unknown pose {pose!r}")
    workspace = section["workspace_study"]
    if workspace is not None and workspace not in study_names(cfg, include_paper=False):
        raise ConfigError(f"config key league.workspace_study: unknown study {workspace!r}")
    if workspace is not None and study(cfg, workspace).generate is None:
        raise ConfigError(
            f"config key league.workspace_study: study {workspace!r} has no generated pose set"
        )
    for solver in league_solvers(cfg):
        try:
            get_solver(solver).resolve(_hyperparameters(cfg, solver))
        except ValueError as exc:
            raise ConfigError(f"config key league.solvers.{solver}: {exc}") from None
    if "Analytic" in league_solvers(cfg):
        _check_closed_form(cfg)


def _check_closed_form(cfg: Mapping) -> None:
    """The Analytic floor needs a robot with the UR closed form (a DH table of UR structure)."""
    from ikbench.kinematics.analytic import NotAnalyticError, ur_geometry
    from ikbench.kinematics.robots import load_robot

    try:
        ur_geometry(load_robot(cfg["robot"]))
    except NotAnalyticError as exc:
        raise ConfigError(
            f"config key league.solvers.Analytic: no closed form for this robot ({exc}); "
            "remove Analytic from the league"
        ) from None
