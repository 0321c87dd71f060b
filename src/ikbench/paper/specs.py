"""Job specs: the JSON-able description of each job, built from a validated config.

The workflow passes a spec to each job as the rule's ``params.spec``
(:func:`ikbench.pipeline.rule_specs.job_spec` picks the builder of a rule), so that a changed
setting reruns exactly the jobs that use it. A study is the paper, a key of ``studies``
(:mod:`ikbench.paper.studies`) or a hypothesis of the discrepancy stage; the builders take the
resolved :class:`~ikbench.paper.studies.Study`.
"""

from __future__ import annotations

import copy
import dataclasses
from collections.abc import Mapping

from ikbench.config import ConfigError, schema_default
from ikbench.paper.studies import Study, config_hyperparameters, study_objective, tuning_box
from ikbench.solvers.levenberg_marquardt import LMSettings
from ikbench.solvers.registry import LM

__all__ = [
    "stats_spec",
    "block_poses",
    "poses_spec",
    "validation_spec",
    "solver_spec",
    "montecarlo_spec",
    "gather_spec",
    "batch_ik_spec",
    "lm_spec",
    "lm_settings",
    "tune_spec",
    "trajectory_spec",
]

BUDGET_KEYS = ("population", "max_iterations", "stagnation")


def _robot(cfg: Mapping) -> dict:
    return copy.deepcopy(dict(cfg["robot"]))


def _master_seed(cfg: Mapping) -> int:
    return int(cfg["protocol"]["master_seed"])


def lm_settings(cfg: Mapping) -> dict:
    """Every LM setting of the lm section, declared defaults filled (LMSettings; the section's
    timing_repeats, which only the LM baseline job reads, left out)."""
    return dataclasses.asdict(LMSettings.from_config(cfg.get("lm")))


def poses_spec(cfg: Mapping, s: Study) -> dict:
    """What builds the pose set of a study: configured entries (their ill-conditioning
    threshold: the schema's generator default), or the generator settings."""
    spec = {"study": s.name, "robot": _robot(cfg)}
    if s.generate is None:
        spec["configured"] = {p: copy.deepcopy(cfg["poses"][p]) for p in s.poses}
        spec["sigma_threshold"] = schema_default("$defs", "generated_poses", "sigma_threshold")
    else:
        spec["generate"] = dict(s.generate)
        spec["master_seed"] = _master_seed(cfg)
        spec["key"] = s.name
    return spec


def validation_spec(cfg: Mapping) -> dict:
    """The tuning's validation pose set (generated; names val000, ...)."""
    return {
        "study": "tuning",
        "robot": _robot(cfg),
        "generate": {**cfg["tuning"]["validation"], "prefix": "val"},
        "master_seed": _master_seed(cfg),
        "key": "tuning",
    }


def block_poses(s: Study, block: str) -> tuple[str, ...]:
    blocks = s.blocks()
    if block not in blocks:
        raise ConfigError(f"study {s.name!r} has no pose block {block!r}")
    return blocks[block]


def solver_spec(cfg: Mapping, s: Study, solver: str) -> dict:
    """What every run of ``solver`` in study ``s`` depends on: the robot, the study's objective
    and budget, the master seed and the hyperparameters (the config's, with the study's
    overrides; ``hyperparameter_source`` "tuned" replaces them by the tuning result's). The
    Monte Carlo's shards and ``ikbench solve`` build their runs from it."""
    return {
        "solver": solver,
        "master_seed": _master_seed(cfg) if s.master_seed is None else s.master_seed,
        "robot": _robot(cfg),
        "objective": s.objective,
        "budget": s.budget(),
        "hyperparameter_source": s.hyperparameters,
        "hyperparameters": {
            **config_hyperparameters(cfg, solver),
            **s.hyperparameter_overrides.get(solver, {}),
        },
    }


def montecarlo_spec(cfg: Mapping, s: Study, solver: str, block: str, shard: str) -> dict:
    """One Monte Carlo job: runs [start, stop) of shard ``shard`` of ``solver`` on the poses of
    ``block`` (:func:`solver_spec` plus the study, poses and runs)."""
    start, stop = s.shard_runs(shard)
    return {
        "study": s.name,
        "poses": list(block_poses(s, block)),
        "runs": [start, stop],
        **solver_spec(cfg, s, solver),
    }


def gather_spec(s: Study) -> dict:
    return {"study": s.name, "solvers": list(s.solvers), "poses": list(s.poses), "runs": s.runs}


def lm_spec(cfg: Mapping, s: Study) -> dict:
    return {"study": s.name, "robot": _robot(cfg), "lm": lm_settings(cfg),
            "timing_repeats": int(cfg["lm"]["timing_repeats"]),
            "poses": list(s.poses)}  # fmt: skip


def batch_ik_spec(cfg: Mapping, s: Study) -> dict:
    """What the batch IK of a study depends on: robot, poses, its settings, the master seed."""
    if s.batch_ik is None:
        raise ConfigError(f"study {s.name!r} has no batch_ik section")
    return {"study": s.name, "robot": _robot(cfg), "poses": list(s.poses),
            "batch_ik": dict(s.batch_ik), "master_seed": _master_seed(cfg)}  # fmt: skip


def tune_spec(cfg: Mapping, solver: str) -> dict:
    tuning = cfg["tuning"]
    return {
        "solver": solver,
        "box": tuning_box(cfg, solver),
        "hyperparameters": config_hyperparameters(cfg, solver),
        "particles": int(tuning["particles"]),
        "iterations": int(tuning["iterations"]),
        "runs_per_pose": int(tuning["runs_per_pose"]),
        "budget": {k: tuning[k] for k in BUDGET_KEYS},
        "objective": study_objective(cfg),
        "master_seed": _master_seed(cfg),
        "robot": _robot(cfg),
        "validation": validation_spec(cfg),
    }


def trajectory_spec(cfg: Mapping, solver: str) -> dict:
    trajectory, protocol = cfg["trajectory"], cfg["protocol"]
    return {
        "solver": solver,
        "waypoints": copy.deepcopy(trajectory["waypoints"]),
        "rotation_tolerance": float(trajectory["rotation_tolerance"]),
        "runs": int(trajectory["runs"]),
        "master_seed": _master_seed(cfg),
        "robot": _robot(cfg),
        "objective": study_objective(cfg),
        "budget": {k: protocol[k] for k in BUDGET_KEYS},
        "hyperparameter_source": protocol["hyperparameters"],
        "hyperparameters": config_hyperparameters(cfg, solver) if solver != LM else {},
        "lm": lm_settings(cfg),
    }


def stats_spec(cfg: Mapping) -> dict:
    """What the stats job reads: the tests' alpha and zero_method, the success limits."""
    statistics = cfg["statistics"]
    return {
        "alpha": float(statistics["alpha"]),
        "zero_method": str(statistics["zero_method"]),
        "success_mm": float(statistics["success_position_mm"]),
        "success_deg": float(statistics["success_rotation_deg"]),
    }
