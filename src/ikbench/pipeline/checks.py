"""Checks of a configuration that need more than its schema, run when the workflow's DAG is
built (before any job).

Every check raises :class:`ikbench.config.ConfigError` with one short message naming the key
and the value:

- :func:`check_files` (:func:`ikbench.config.load_yaml` on each file): YAML syntax errors and
  duplicate keys, as ``file:line:column``; plain YAML loaders keep the last of two equal keys.
- :func:`check_config`: names that refer to other sections (poses, solvers, tuning), runs that
  are a multiple of the shard size, reserved study names, the discrepancy hypotheses.
- :func:`check_robot`: the DH table (``a``, ``alpha``, ``d`` of equal length; the odd one out
  is named), ``home_deg`` / ``home`` (:func:`ikbench.kinematics.units.configured_home`) and
  joint-limit lengths, finite values, lower < upper; or the URDF chain (file, links, joint
  types, limits; :mod:`ikbench.kinematics.urdf_load`).
  :func:`check_robots`: every entry of the ``robots`` registry the same way.
- :func:`check_poses`: every configured pose and trajectory waypoint is a finite position and
  a proper rotation (orthonormal, det +1), and lies within the arm's reach: the distance from
  the shoulder against the sum of the link lengths (any arm), and the analytic IK within the
  joint limits where the arm has the UR structure.
- :func:`check_hyperparameters`: every configured solver's hyperparameters, and both ends of
  every tuning box, through the solver's own ``resolve`` (its range checks);
  :func:`check_budgets`: the checks that involve the budget (``check_budget``).

:func:`check_workflow_config` runs the schema (:func:`ikbench.config.validate_config`,
defaults filled) and all of the above but :func:`check_files`.
"""

from __future__ import annotations

import contextlib
import hashlib
import json
import os
from collections.abc import Iterable, Mapping
from pathlib import Path

from ikbench.config import ConfigError, load_yaml, validate_config
from ikbench.discrepancy.heldaside import check_heldaside
from ikbench.discrepancy.hypotheses import PREFIX, hypothesis_names, hypothesis_study
from ikbench.kinematics.reach import unreachable_reason
from ikbench.league.settings import (
    FLOOR,
    has_closed_form,
    league_hyperparameters,
    league_robots,
    league_section,
    league_solvers,
)
from ikbench.paper.specs import tune_spec
from ikbench.paper.studies import (
    PAPER,
    RESERVED_NAMES,
    Study,
    config_hyperparameters,
    study,
    study_names,
)
from ikbench.solvers.registry import (
    LM,
    base_solver,
    is_hybrid,
    is_metaheuristic,
    plugin_for,
    solver_names,
)
from ikbench.solvers.solver_schema import validate

__all__ = [
    "check_files",
    "check_config",
    "check_robot",
    "check_robots",
    "check_poses",
    "check_hyperparameters",
    "check_budgets",
    "check_workflow_config",
]


# ---------------------------------------------------------------------------- YAML files
def check_files(paths: Iterable[str | os.PathLike]) -> None:
    """:func:`load_yaml` on every existing file of ``paths`` (a missing one is left to the
    caller, which names it)."""
    for path in paths:
        if os.path.isfile(path):
            load_yaml(path)


# ---------------------------------------------------------------------------- cross checks
def _known_solver(name: str) -> bool:
    """A registered metaheuristic (built-in or from a plugin) or its hybrid X+LM (LM itself
    runs in the lm rule)."""
    return is_metaheuristic(base_solver(name))


def _unknown_solver(name: str) -> str:
    """Why ``name`` cannot run in a study: unknown, or a plugin that is no metaheuristic."""
    plugin = plugin_for(name)
    if plugin is not None:
        return (
            f"{name!r} (solver plugin {plugin.describe()}) is not a metaheuristic: studies run "
            "metaheuristics and their X+LM; a local solver runs in the league"
        )
    return f"unknown solver {name!r}"


def _check_solver_sections(cfg: Mapping) -> None:
    for name, section in cfg["solvers"].items():
        if name == LM or (is_hybrid(name) and base_solver(name) == LM):
            raise ConfigError(f"config key solvers.{name}: LM is configured in the lm section")
        for hp, box in ((section or {}).get("tuning") or {}).items():
            if box[0] > box[1]:
                raise ConfigError(f"config key solvers.{name}.tuning.{hp}: lo > hi in {box}")
    for where, names in (
        ("protocol.solvers", cfg["protocol"]["solvers"]),
        ("tuning.solvers", cfg["tuning"]["solvers"]),
        ("trajectory.solvers", cfg["trajectory"]["solvers"]),
    ):
        for name in names:
            if name != LM and not _known_solver(name):
                raise ConfigError(f"config key {where}: {_unknown_solver(name)}")
    for name in cfg["tuning"]["solvers"]:
        if name == LM or is_hybrid(name):
            raise ConfigError(
                f"config key tuning.solvers: {name!r} has no tuning box (tune {base_solver(name)})"
            )
    waypoints = [w["name"] for w in cfg["trajectory"]["waypoints"]]
    if len(set(waypoints)) != len(waypoints):
        raise ConfigError("config key trajectory.waypoints: waypoint names must be unique")


def _check_studies(cfg: Mapping) -> None:
    poses = cfg["poses"]
    for name in cfg["studies"]:
        if name.lower() in RESERVED_NAMES:
            raise ConfigError(
                f"config key studies.{name}: the name is reserved ({sorted(RESERVED_NAMES)}); "
                "the paper study is the protocol section"
            )
    seen_generated: dict[str, str] = {}
    for name in study_names(cfg):
        where = "protocol" if name == PAPER else f"studies.{name}"
        s = study(cfg, name)
        if s.generate is None:
            for pose in s.poses:
                if pose not in poses:
                    raise ConfigError(
                        f"config key {where}.poses: unknown pose {pose!r}; "
                        f"configured: {sorted(poses)}"
                    )
        else:
            for pose in s.poses:
                if pose in poses:
                    raise ConfigError(
                        f"config key {where}.poses.generate.prefix: generated name {pose!r} "
                        "is also a configured pose"
                    )
                if pose in seen_generated:
                    raise ConfigError(
                        f"config key {where}.poses.generate.prefix: generated name {pose!r} is "
                        f"also generated by study {seen_generated[pose]!r}; choose another prefix"
                    )
                seen_generated[pose] = name
        for solver in s.solvers:
            if not _known_solver(solver):
                raise ConfigError(
                    f"config key {where}.solvers: {_unknown_solver(solver)} "
                    "(LM runs in the lm rule)"
                )
        if s.runs % s.runs_per_shard:
            raise ConfigError(
                f"config key {where}.runs: {s.runs} is not a multiple of runs_per_shard "
                f"({s.runs_per_shard}); shards must be whole so that raising runs adds shards"
            )
        if s.hyperparameters == "tuned":
            tuned = set(cfg["tuning"]["solvers"])
            for solver in s.solvers:
                if base_solver(solver) not in tuned:
                    raise ConfigError(
                        f"config key {where}.hyperparameters: 'tuned' needs "
                        f"{base_solver(solver)!r} in tuning.solvers"
                    )


def check_config(cfg: Mapping) -> None:
    """Cross checks of a validated config beyond the schema: the solver sections and the
    solver names used, the studies, the hypotheses. Raises :class:`ConfigError` naming the
    key."""
    _check_solver_sections(cfg)
    _check_studies(cfg)
    check_hypotheses(cfg)
    check_heldaside(cfg)


# ---------------------------------------------------------------------------- robot
def _length(value) -> int | None:
    return len(value) if isinstance(value, (list, tuple)) else None


def check_robot(robot: Mapping, where: str = "robot"):
    """The robot (DHRobot or URDF Chain) of the ``robot`` section; ConfigError naming the key,
    or for a URDF the file, element and problem (:mod:`ikbench.kinematics.urdf_load`)."""
    from ikbench.kinematics.robot import RobotConfigError
    from ikbench.kinematics.robots import load_robot

    if "urdf" in robot:
        try:
            return load_robot(robot)
        except RobotConfigError as exc:
            raise ConfigError(f"config key {where}: {exc}") from None

    dh = robot.get("dh") or {}
    lengths = {key: _length(dh.get(key)) for key in ("a", "alpha", "d")}
    if len(set(lengths.values())) > 1:
        counts = [n for n in lengths.values() if n is not None]
        joints = max(set(counts), key=counts.count)  # the length most entries agree on
        odd = [k for k, n in lengths.items() if n != joints]
        raise ConfigError(
            f"config key robot.dh.{odd[0]} has {lengths[odd[0]]} entries; the other DH columns "
            f"have {joints} (one per joint)"
        )
    limits = robot.get("joint_limits") or {}
    lower, upper = limits.get("lower"), limits.get("upper")
    if _length(lower) is not None and _length(lower) == _length(upper):
        for i, (lo, hi) in enumerate(zip(lower, upper, strict=True)):
            if lo >= hi:
                raise ConfigError(
                    f"config key robot.joint_limits: joint {i + 1} has lower {lo} >= upper {hi}"
                )
    try:
        return load_robot(robot)
    except RobotConfigError as exc:
        raise ConfigError(f"config key {exc}") from None


def check_robots(cfg: Mapping, checked: Path | None = None) -> None:
    """Every entry of the ``robots`` registry loads (a URDF inside a module or distribution
    that is not installed, e.g. rtbdata without the robots extra, is left to the job that uses
    it, which names the extra to install). ``checked``: a folder of markers of the URDF entries
    that loaded before, each named by :func:`robot_check_key`; such an entry is not loaded
    again (reading, indexing and, for a xacro, expanding the registry's twelve URDF robots cost
    ~0.3 s of every DAG build of config/config.yaml), and one that loads now gets its marker (a
    folder that cannot be written keeps none)."""
    from ikbench.kinematics.urdf_load import source_installed

    for name, entry in (cfg.get("robots") or {}).items():
        if "urdf" in entry and not source_installed(str(entry["urdf"])):
            continue
        marker = checked / robot_check_key(name, entry) if checked and "urdf" in entry else None
        if marker is not None and marker.is_file():
            continue
        check_robot({**entry, "name": name}, f"robots.{name}")
        if marker is not None:
            with contextlib.suppress(OSError):
                marker.parent.mkdir(parents=True, exist_ok=True)
                marker.touch()


def robot_check_key(name: str, entry: Mapping) -> str:
    """The SHA-256 of a registry entry (its name and settings) and of the ``params: code`` of
    the job that loads it (:func:`ikbench.pipeline.code_fingerprints.job_code` of rule
    league_queries: the loader's code and the entry's URDF or xacro files, by content): a
    marker of an entry that loaded stands for as long as none of these changes."""
    from ikbench.pipeline.code_fingerprints import job_code

    settings = json.dumps({"name": name, **entry}, sort_keys=True, default=str)
    code = job_code("league_queries", spec={"robot": dict(entry)})
    return hashlib.sha256(f"{settings}\n{code}".encode()).hexdigest()


# ---------------------------------------------------------------------------- poses
def _pose(where: str, name: str, entry: Mapping, tolerance: float):
    from ikbench.kinematics.pose import PoseError, poses_from_config

    try:
        return poses_from_config({name: entry}, tolerance)[name]
    except PoseError as exc:
        raise ConfigError(f"config key {where}: {exc}") from None


def _used_pose_names(cfg: Mapping) -> list[str]:
    names: list[str] = []
    for name in study_names(cfg):
        s = study(cfg, name)
        if s.generate is None:
            names += [p for p in s.poses if p not in names]
    return names


def check_poses(cfg: Mapping, robot) -> None:
    """Every configured pose (``poses``) and trajectory waypoint is a valid pose that the arm
    can reach (a configured pose that no study uses is checked for validity only)."""
    from ikbench.kinematics.pose import ROTATION_TOLERANCE

    used = set(_used_pose_names(cfg))
    for name, entry in (cfg.get("poses") or {}).items():
        pose = _pose(f"poses.{name}", name, entry, ROTATION_TOLERANCE)
        reason = unreachable_reason(robot, pose) if name in used else None
        if reason:
            raise ConfigError(
                f"config key poses.{name}: position {pose.position.tolist()} {reason}"
            )
    trajectory = cfg["trajectory"]
    tolerance = float(trajectory["rotation_tolerance"])
    for i, entry in enumerate(trajectory["waypoints"]):
        where = f"trajectory.waypoints[{i}] ({entry.get('name')})"
        pose = _pose(where, str(entry.get("name")), entry, tolerance)
        reason = unreachable_reason(robot, pose)
        if reason:
            raise ConfigError(f"config key {where}: position {pose.position.tolist()} {reason}")


def check_robot_specific(cfg: Mapping, robot) -> None:
    """What only the paper's UR3 (or an arm with the UR closed form) can do: a robot that is not
    the paper's UR3 needs its own poses and waypoints (the paper's were chosen for the UR3: its
    near-singular pose is singular for the UR3 only); an arm without the closed form cannot draw
    ill-conditioned poses (every solution near a singularity is known only from the closed form
    of all solutions)."""
    from ikbench.kinematics.analytic import NotAnalyticError, ur_geometry
    from ikbench.kinematics.pose import ROTATION_TOLERANCE
    from ikbench.paper.numbers import is_paper_robot, paper_pose_of

    name = getattr(robot, "name", "robot")
    if not is_paper_robot(robot):
        used = set(_used_pose_names(cfg))
        tolerance = float(cfg["trajectory"]["rotation_tolerance"])
        entries = [(f"poses.{n}", n, e, ROTATION_TOLERANCE)
                   for n, e in (cfg.get("poses") or {}).items() if n in used]  # fmt: skip
        entries += [(f"trajectory.waypoints[{i}]", str(e.get("name")), e, tolerance)
                    for i, e in enumerate(cfg["trajectory"]["waypoints"])]  # fmt: skip
        for where, pose_name, entry, tol in entries:
            pose = _pose(where, pose_name, entry, tol)
            paper = paper_pose_of(pose.position, pose.rotation)
            if paper is not None:
                raise ConfigError(
                    f"config key {where}: is the paper's UR3 pose {paper!r}, but robot {name} is "
                    "not the paper's UR3; give this robot its own poses (config/iiwa14.yaml)"
                )
    try:
        ur_geometry(robot)
        return
    except NotAnalyticError:
        pass
    generated = [(f"studies.{n}.poses.generate", study(cfg, n).generate)
                 for n in study_names(cfg, include_paper=False)]  # fmt: skip
    generated.append(("tuning.validation", cfg["tuning"]["validation"]))
    for where, generate in generated:
        if generate is not None and float(generate.get("ill_conditioned_fraction", 0.0)) > 0:
            raise ConfigError(
                f"config key {where}.ill_conditioned_fraction: robot {name} has no closed-form "
                "IK, so no pose can be certified ill-conditioned (every solution near a "
                "singularity); set it to 0"
            )


# ---------------------------------------------------------------------------- hyperparameters
def _configured_solvers(cfg: Mapping) -> list[str]:
    names = list(cfg.get("solvers") or {})
    for name in study_names(cfg):
        names += list(study(cfg, name).solvers)
    names += list((cfg.get("tuning") or {}).get("solvers", []))
    names += list((cfg.get("trajectory") or {}).get("solvers", []))
    return [n for n in dict.fromkeys(names) if n != LM]


def _resolve(where: str, solver, values: Mapping) -> None:
    try:
        solver.resolve(values)
    except ValueError as exc:
        raise ConfigError(f"config key {where}: {exc}") from None


def check_hyperparameters(cfg: Mapping) -> None:
    """Each configured solver's hyperparameters, and each end of each of its tuning boxes,
    through the solver's ``resolve`` (its own range checks)."""
    from ikbench.solvers import get_solver

    for name in _configured_solvers(cfg):
        try:
            solver = get_solver(name)
        except ValueError as exc:
            raise ConfigError(f"config key solvers.{name}: {exc}") from None
        values = config_hyperparameters(cfg, name)
        section = name if not is_hybrid(name) or name in (cfg.get("solvers") or {}) else None
        where = f"solvers.{section or base_solver(name)}.hyperparameters"
        _resolve(where, solver, values)
        if is_hybrid(name):
            continue
        box = ((cfg.get("solvers") or {}).get(name) or {}).get("tuning") or {}
        for key, (lo, hi) in box.items():
            for end in (lo, hi):
                _resolve(f"solvers.{name}.tuning.{key}", solver, {**values, key: end})


def _budgets(cfg: Mapping) -> list[tuple[str, tuple[str, ...], dict]]:
    """(config key of the budget, solvers, budget) of every study, the tuning and the
    trajectory task."""
    out = []
    for name in study_names(cfg):
        s = study(cfg, name)
        out.append(("protocol" if name == PAPER else f"studies.{name}", s.solvers, s.budget()))
    for name in (cfg.get("tuning") or {}).get("solvers", []):
        out.append(("tuning", (name,), tune_spec(cfg, name)["budget"]))
    trajectory = [n for n in (cfg.get("trajectory") or {}).get("solvers", []) if n != LM]
    out.append(("protocol", tuple(trajectory), study(cfg, PAPER).budget()))
    return out


def check_budgets(cfg: Mapping) -> None:
    """Hyperparameters that depend on the budget (GA's elites <= population - 2), for every
    budget a solver runs under."""
    from ikbench.solvers import get_solver
    from ikbench.solvers.base import Budget

    for where, solvers, budget in _budgets(cfg):
        for name in solvers:
            base = get_solver(base_solver(name))
            check = getattr(base, "check_budget", None)
            if check is None:
                continue
            values = config_hyperparameters(cfg, base_solver(name))
            try:
                check(base.resolve(values), Budget.from_mapping(budget))
            except ValueError as exc:
                raise ConfigError(
                    f"config key solvers.{base_solver(name)}.hyperparameters: {exc} "
                    f"(the population of {where} is {budget['population']})"
                ) from None


# ---------------------------------------------------------------------------- hypotheses
def _run_settings(cfg: Mapping, s: Study, solver: str) -> tuple:
    """Everything a run of ``solver`` in study ``s`` depends on (seeds aside); hyperparameters
    resolved (a value equal to its declared default changes nothing)."""
    from ikbench.solvers import get_solver

    hp = {**config_hyperparameters(cfg, solver), **s.hyperparameter_overrides.get(solver, {})}
    try:
        hp = get_solver(solver).resolve(hp)
    except ValueError:  # a bad value: check_hyperparameters names it
        pass
    return (s.objective, s.budget(), hp)


def check_hypotheses(cfg: Mapping) -> None:
    """Every hypothesis resolves, names solvers it runs, and changes at least one run."""
    paper = study(cfg, PAPER)
    for name in hypothesis_names(cfg):
        s = hypothesis_study(cfg, name)
        where = f"config key discrepancy.hypotheses.{name[len(PREFIX) :]}"
        for solver in s.solvers:
            if solver not in paper.solvers:
                raise ConfigError(
                    f"{where}.solvers: {solver!r} is not a protocol solver {list(paper.solvers)}"
                )
        for solver in s.hyperparameter_overrides:
            if solver not in s.solvers:
                raise ConfigError(
                    f"{where}.hyperparameters: {solver!r} is not among its solvers "
                    f"{list(s.solvers)}"
                )
        if s.runs % s.runs_per_shard:
            raise ConfigError(
                f"config key discrepancy.runs: {s.runs} is not a multiple of runs_per_shard "
                f"({s.runs_per_shard})"
            )
        if all(_run_settings(cfg, s, x) == _run_settings(cfg, paper, x) for x in s.solvers):
            raise ConfigError(
                f"{where}: changes nothing (objective, budget and hyperparameters of every "
                "solver it runs equal the protocol's)"
            )


# ---------------------------------------------------------------------------- league
def check_league(cfg: Mapping) -> None:
    """Cross checks of the league section (ConfigError naming the key)."""
    from ikbench.solvers import get_solver

    section = league_section(cfg)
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
    for solver in section["solvers"]:  # those left out for a missing package too
        try:
            get_solver(solver).resolve(league_hyperparameters(cfg, solver))
        except ValueError as exc:
            raise ConfigError(f"config key league.solvers.{solver}: {exc}") from None
    known = solver_names()
    for solver in section["exclusive_solvers"]:
        if solver not in known:
            raise ConfigError(f"config key league.exclusive_solvers: unknown solver {solver!r}")
    registry = cfg.get("robots") or {}
    for robot in section["robots"] or []:
        if robot not in registry:
            raise ConfigError(
                f"config key league.robots: unknown robot {robot!r} (the robots registry has "
                f"{', '.join(registry) or 'no entries'})"
            )
    robots = league_robots(cfg)
    if not robots:
        raise ConfigError("config key league.robots: no robot of the robots registry is at hand")
    if FLOOR in league_solvers(cfg) and not any(has_closed_form(cfg, r) for r in robots):
        raise ConfigError(
            f"config key league.solvers.{FLOOR}: no league robot has a closed form (a DH table "
            f"of UR structure); remove {FLOOR} from the league"
        )


# ---------------------------------------------------------------------------- all
def check_workflow_config(cfg: dict, schema: dict | None = None, cross_checks: bool = True,
                          checked: Path | None = None) -> dict:  # fmt: skip
    """Schema (``schema``, default the packaged one with the solvers' declared sections:
    :func:`ikbench.solvers.solver_schema.validate`; defaults filled in place), then (if
    ``cross_checks``) cross checks, robots, poses, hyperparameters, budgets and the league.
    Returns ``cfg``; the first problem raises ConfigError. ``cross_checks=False`` serves a
    process that Snakemake starts to run one job (a SLURM job): its main process checked the
    same config, and the checks cost ~1.5 s (loading every robot of the registry).
    ``checked``: the markers of registry robots that loaded before (:func:`check_robots`)."""
    if schema is None:
        validate(cfg)  # the packaged schema with the solvers' declared sections
    else:
        validate_config(cfg, schema)
    if not cross_checks:
        return cfg
    check_config(cfg)
    robot = check_robot(cfg["robot"])
    check_robots(cfg, checked)
    check_poses(cfg, robot)
    check_robot_specific(cfg, robot)
    check_hyperparameters(cfg)
    check_budgets(cfg)
    check_league(cfg)
    return cfg
