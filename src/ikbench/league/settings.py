"""The league's settings and job specs from the config's ``league`` section.

Robots: ``league.robots`` names entries of the top-level ``robots:`` registry (null: every
entry whose file is at hand, i.e. not inside a module that is not installed; registry order).
Every robot runs every league solver except the closed-form floor (``Analytic``), which runs
only on a robot written as a DH table of UR structure (:func:`has_closed_form`). A solver whose
optional package is not installed (its class's ``requires``: TRAC-IK, ikpy, the RTB peers,
Pinocchio-CLIK) is left out of the league, with the install command (:func:`left_out_solvers`;
the workflow prints it and the page lists it).

Queries of one robot, in this order for every solver (so shard k of two solvers holds the same
queries up to the shorter list): on the study robot only (the registry entry named like
``robot.name``: the configured poses belong to it), the configured ``poses`` x ``pose_runs``
runs and the pose set of the study named by ``workspace_study`` x ``pose_runs`` runs (none if
null); then, on every robot, the first ``queries`` of the robot's random set (per solver;
default ``random_queries``). Shard k holds queries [k * queries_per_shard, (k + 1) *
queries_per_shard) of that list. The config must be validated (the schema's defaults of
``league`` are read, never repeated here).
"""

from __future__ import annotations

import copy
import importlib.util
from collections.abc import Mapping

from ikbench.paper.specs import lm_settings, poses_spec
from ikbench.paper.studies import PAPER, config_hyperparameters, shard_name, study
from ikbench.solvers.registry import LM

__all__ = [
    "ROOT",
    "FLOOR",
    "league_section",
    "league_robots",
    "robot_section",
    "has_closed_form",
    "league_solvers",
    "left_out_solvers",
    "missing_package",
    "robot_solvers",
    "league_hyperparameters",
    "random_counts",
    "query_counts",
    "shard_names",
    "shard_keys",
    "robot_root",
    "queries_spec",
    "shard_spec",
    "gather_spec",
    "throughput_robots",
    "throughput_spec",
    "summary_spec",
]

ROOT = "results/league"
FLOOR = "Analytic"  # the closed form: runs only where one exists
REFERENCE = "TRAC-IK"  # the throughput's reference


def _master_seed(cfg: Mapping) -> int:
    return int(cfg["protocol"]["master_seed"])


def league_section(cfg: Mapping) -> dict:
    """The config's league section (a copy of its top level)."""
    return dict(cfg["league"])


def _available(entry: Mapping) -> bool:
    """Whether a registry entry's file is at hand (a ``MODULE:path`` or ``DISTRIBUTION:path``
    URDF needs its module or distribution)."""
    from ikbench.kinematics.urdf_load import source_installed

    return "urdf" not in entry or source_installed(str(entry["urdf"]))


def league_robots(cfg: Mapping) -> list[str]:
    """The league's robots: ``league.robots``, or (null) every available registry entry, or,
    for a config without a ``robots`` registry, the config's own robot (``robot.name``)."""
    named = league_section(cfg)["robots"]
    registry = cfg.get("robots") or {}
    if named is not None:
        return list(named)
    if not registry:
        return [str(cfg["robot"]["name"])]
    return [name for name, entry in registry.items() if _available(entry)]


def robot_section(cfg: Mapping, robot: str) -> dict:
    """The registry entry of ``robot`` as a robot section (its name set to the key); the
    config's own ``robot`` section when no registry entry has that name."""
    registry = cfg.get("robots") or {}
    entry = registry[robot] if robot in registry else cfg["robot"]
    return {**copy.deepcopy(dict(entry)), "name": robot}


def has_closed_form(cfg: Mapping, robot: str) -> bool:
    """Whether the robot is a DH table of UR structure (the closed form of kinematics.analytic);
    a URDF robot never is (its chain is not matched against the UR structure)."""
    from ikbench.kinematics.analytic import NotAnalyticError, ur_geometry
    from ikbench.kinematics.robots import load_robot

    section = robot_section(cfg, robot)
    if "dh" not in section:
        return False
    try:
        ur_geometry(load_robot(section))
    except NotAnalyticError:
        return False
    return True


def missing_package(solver: str) -> str | None:
    """Why ``solver`` cannot run on this machine: a module of its optional package (the solver
    class's ``requires``) is not installed; the text names the install command. None when it
    can run (or is unknown: the config check names that)."""
    from ikbench.solvers import get_solver

    try:
        solver_class = type(get_solver(solver))
    except ValueError:
        return None
    for module in getattr(solver_class, "requires", ()):
        if importlib.util.find_spec(module) is None:
            return f"needs {module}, which is not installed: {solver_class.install_hint}"
    return None


def left_out_solvers(cfg: Mapping) -> dict[str, str]:
    """Configured league solvers left out because their package is missing -> why."""
    reasons = {s: missing_package(s) for s in league_section(cfg)["solvers"]}
    return {s: why for s, why in reasons.items() if why is not None}


def league_solvers(cfg: Mapping) -> list[str]:
    """Solver names in config order, those of :func:`left_out_solvers` left out."""
    left_out = left_out_solvers(cfg)
    return [s for s in league_section(cfg)["solvers"] if s not in left_out]


def shard_threads(cfg: Mapping, solver: str, cores: int) -> int:
    """Cores one shard job of ``solver`` claims: all ``cores`` for an entry of
    ``league.exclusive_solvers`` (no other league job runs beside it), else one."""
    return cores if solver in league_section(cfg)["exclusive_solvers"] else 1


def robot_solvers(cfg: Mapping, robot: str) -> list[str]:
    """The solvers that run on ``robot``: every league solver, the floor only with a closed
    form."""
    closed = has_closed_form(cfg, robot)
    return [s for s in league_solvers(cfg) if s != FLOOR or closed]


def _is_study_robot(cfg: Mapping, robot: str) -> bool:
    return robot == cfg["robot"].get("name")


def random_counts(cfg: Mapping) -> dict[str, int]:
    """Solver -> number of random queries it solves (on every robot)."""
    section = league_section(cfg)
    default = int(section["random_queries"])
    return {
        name: int((entry or {}).get("queries", default))
        for name, entry in section["solvers"].items()
    }


def _pose_queries(cfg: Mapping, robot: str) -> int:
    if not _is_study_robot(cfg, robot):
        return 0
    section = league_section(cfg)
    count = len(section["poses"])
    workspace = section["workspace_study"]
    if workspace is not None:
        count += len(study(cfg, workspace).poses)
    return count * int(section["pose_runs"])


def query_counts(cfg: Mapping, robot: str) -> dict[str, int]:
    """Solver -> total number of queries on ``robot`` (pose queries + its random queries)."""
    fixed = _pose_queries(cfg, robot)
    counts = random_counts(cfg)
    return {name: fixed + counts[name] for name in robot_solvers(cfg, robot)}


def _shards_of(cfg: Mapping, queries: int) -> list[str]:
    size = int(league_section(cfg)["queries_per_shard"])
    return [shard_name(k) for k in range(-(-queries // size))]


def shard_names(cfg: Mapping, robot: str, solver: str) -> list[str]:
    """The shards of ``solver``'s queries on ``robot``."""
    return _shards_of(cfg, query_counts(cfg, robot)[solver])


def shard_keys(cfg: Mapping) -> list[tuple[str, str, str]]:
    """(robot, solver, shard) of every league shard job: robots and their solvers in config
    order (each robot's solvers looked up once: the workflow lists them at every start)."""
    return [(robot, solver, shard)
            for robot in league_robots(cfg)
            for solver, queries in query_counts(cfg, robot).items()
            for shard in _shards_of(cfg, queries)]  # fmt: skip


def robot_root(robot: str) -> str:
    """The folder of one robot's queries and shards."""
    return f"{ROOT}/{robot}"


def queries_spec(cfg: Mapping, robot: str) -> dict:
    """What the robot's query table depends on: robot, poses, workspace set, random count,
    seed."""
    section = league_section(cfg)
    workspace = section["workspace_study"] if _is_study_robot(cfg, robot) else None
    poses = section["poses"] if _is_study_robot(cfg, robot) else []
    return {
        "robot": robot_section(cfg, robot),
        "master_seed": _master_seed(cfg),
        "poses": {p: copy.deepcopy(cfg["poses"][p]) for p in poses},
        "workspace": None if workspace is None else poses_spec(cfg, study(cfg, workspace)),
        "pose_runs": int(section["pose_runs"]),
        "random_queries": max(random_counts(cfg).values(), default=0),
    }


def league_hyperparameters(cfg: Mapping, solver: str) -> dict:
    """The paper's hyperparameters of a metaheuristic or hybrid (the lm section for LM; a peer
    has no solvers section, so none), then the league's own overrides."""
    if solver == LM:
        base = lm_settings(cfg)
    else:
        base = config_hyperparameters(cfg, solver)
    entry = league_section(cfg)["solvers"].get(solver) or {}
    return {**base, **(entry.get("hyperparameters") or {})}


def shard_spec(cfg: Mapping, robot: str, solver: str, shard: str) -> dict:
    """One league job: robot, solver, its hyperparameters, the budget and the query range."""
    section = league_section(cfg)
    size = int(section["queries_per_shard"])
    start = int(shard) * size
    paper = study(cfg, PAPER)
    return {
        "solver": solver,
        "queries": [start, min(start + size, query_counts(cfg, robot)[solver])],
        "random_queries": random_counts(cfg)[solver],
        "master_seed": _master_seed(cfg),
        "robot": robot_section(cfg, robot),
        "objective": paper.objective,
        "budget": {**paper.budget(), "time_limit": float(section["time_limit_s"])},
        "start": str(section["start"]),
        "epsilon": float(section["epsilon"]),
        "hyperparameters": league_hyperparameters(cfg, solver),
    }


def gather_spec(cfg: Mapping) -> dict:
    """Robot -> solver -> its number of queries (what the gathered table must hold)."""
    return {"query_counts": {robot: query_counts(cfg, robot) for robot in league_robots(cfg)}}


def throughput_robots(cfg: Mapping) -> list[str]:
    """The robots whose throughput is measured: every league robot, none when
    ``league.throughput`` is null or TRAC-IK is not in the league (or left out)."""
    section = league_section(cfg)
    if section["throughput"] is None or REFERENCE not in league_solvers(cfg):
        return []
    return league_robots(cfg)


def throughput_spec(cfg: Mapping, robot: str) -> dict:
    """One throughput job (:mod:`ikbench.league.throughput`): TRAC-IK's league shard spec,
    the number of queries, the workers and solve_batch's attempts."""
    settings = league_section(cfg)["throughput"]
    return {
        "tracik": shard_spec(cfg, robot, REFERENCE, shard_name(0)),
        "queries": int(settings["queries"]),
        "workers": int(settings["workers"]),
        "batch": {"max_attempts": int(settings["max_attempts"])},
    }


def summary_spec(cfg: Mapping) -> dict:
    """What the league tables, figure and tests depend on."""
    section = league_section(cfg)
    statistics = cfg["statistics"]
    return {
        "title": str(section["title"]),
        "robots": league_robots(cfg),
        "solvers": league_solvers(cfg),
        "left_out": left_out_solvers(cfg),
        "random_counts": random_counts(cfg),
        "time_limit_s": float(section["time_limit_s"]),
        "epsilon": float(section["epsilon"]),
        "start": str(section["start"]),
        "alpha": float(statistics["alpha"]),
        "zero_method": str(statistics["zero_method"]),
    }
