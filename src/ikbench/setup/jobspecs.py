"""Job specs: the JSON-able description of each job, built from a validated config.

The workflow passes a spec to each job (``ikbench.jobs.<rule>.run``) as the rule's
``params.spec`` (:func:`to_json`; :func:`ikbench.setup.rule_spec.job_spec` picks the builder
of a rule), so that a changed setting reruns exactly the jobs that use it. A study name is
``"paper"``, a key of ``studies`` (:mod:`ikbench.setup.studies`), a hypothesis
``discrepancy/<h>`` (:mod:`ikbench.setup.hypotheses`) or the calibration's held-aside runs
``discrepancy/_heldaside`` (:mod:`ikbench.setup.heldaside`).
"""

from __future__ import annotations

import copy
import json
import re
from collections.abc import Mapping
from typing import Any

from ikbench.setup.config import ConfigError, schema_default
from ikbench.setup.heldaside import HELDASIDE, heldaside_study
from ikbench.setup.hypotheses import hypothesis_study, is_hypothesis
from ikbench.setup.studies import (
    Study,
    config_hyperparameters,
    study,
    study_objective,
    tuning_box,
)
from ikbench.solvers.registry import LM

__all__ = [
    "to_json",
    "name_regex",
    "any_study",
    "block_poses",
    "poses_spec",
    "validation_spec",
    "montecarlo_spec",
    "gather_spec",
    "batch_ik_spec",
    "lm_spec",
    "tune_spec",
    "trajectory_spec",
]

BUDGET_KEYS = ("population", "max_iterations", "stagnation")


def to_json(spec: Any) -> str:
    """Canonical JSON of a spec (sorted keys): the form passed to and recorded by Snakemake."""
    return json.dumps(spec, sort_keys=True, separators=(",", ":"))


def name_regex(names) -> str:
    """An alternation that matches exactly one of ``names`` (for wildcard_constraints)."""
    names = sorted(set(names), key=lambda n: (-len(n), n))
    return "|".join(re.escape(n) for n in names) if names else "(?!)"


def any_study(cfg: Mapping, name: str) -> Study:
    """The study ``name``: the paper, a configured study, a hypothesis of the discrepancy
    stage (``discrepancy/<h>``) or its held-aside runs."""
    if name == HELDASIDE:
        return heldaside_study(cfg)
    return hypothesis_study(cfg, name) if is_hypothesis(name) else study(cfg, name)


def _robot(cfg: Mapping) -> dict:
    return copy.deepcopy(dict(cfg["robot"]))


def _master_seed(cfg: Mapping) -> int:
    return int(cfg["protocol"]["master_seed"])


def _lm_settings(cfg: Mapping) -> dict:
    """The lm section without timing_repeats (which only the LM baseline job reads)."""
    return {k: v for k, v in cfg["lm"].items() if k != "timing_repeats"}


def poses_spec(cfg: Mapping, name: str) -> dict:
    """What builds the pose set of a study: configured entries (their ill-conditioning
    threshold: the schema's generator default), or the generator settings."""
    s = any_study(cfg, name)
    spec = {"study": name, "robot": _robot(cfg)}
    if s.generate is None:
        spec["configured"] = {p: copy.deepcopy(cfg["poses"][p]) for p in s.poses}
        spec["sigma_threshold"] = schema_default("$defs", "generated_poses", "sigma_threshold")
    else:
        spec["generate"] = dict(s.generate)
        spec["master_seed"] = _master_seed(cfg)
        spec["key"] = name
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


def block_poses(cfg: Mapping, name: str, block: str) -> tuple[str, ...]:
    blocks = any_study(cfg, name).blocks()
    if block not in blocks:
        raise ConfigError(f"study {name!r} has no pose block {block!r}")
    return blocks[block]


def montecarlo_spec(cfg: Mapping, name: str, solver: str, block: str, shard: str) -> dict:
    s = any_study(cfg, name)
    start, stop = s.shard_runs(shard)
    return {
        "study": name,
        "solver": solver,
        "poses": list(block_poses(cfg, name, block)),
        "runs": [start, stop],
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


def gather_spec(cfg: Mapping, name: str) -> dict:
    s = any_study(cfg, name)
    return {"study": name, "solvers": list(s.solvers), "poses": list(s.poses), "runs": s.runs}


def lm_spec(cfg: Mapping, name: str) -> dict:
    return {"study": name, "robot": _robot(cfg), "lm": _lm_settings(cfg),
            "timing_repeats": int(cfg["lm"]["timing_repeats"]),
            "poses": list(any_study(cfg, name).poses)}  # fmt: skip


def batch_ik_spec(cfg: Mapping, name: str) -> dict:
    """What the batch IK of a study depends on: robot, poses, its settings, the master seed."""
    s = any_study(cfg, name)
    if s.batch_ik is None:
        raise ConfigError(f"study {name!r} has no batch_ik section")
    return {"study": name, "robot": _robot(cfg), "poses": list(s.poses),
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
        "lm": _lm_settings(cfg),
    }
