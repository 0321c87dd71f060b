"""The config schema's solver sections, generated from the solvers' own declarations.

The packaged schema (``data/config.schema.yaml``) describes, types and defaults every key but the
hyperparameters of a solver: those are declared once, by the solver class (``HYPERPARAMETERS``,
:mod:`ikbench.solvers.hyperparameters`), and :func:`complete` writes them into the schema's
``solvers`` section: ``solvers.<X>`` for every built-in metaheuristic and every metaheuristic plugin
the config names, and the polish settings of any ``X+LM``
(:attr:`ikbench.solvers.hybrid.Hybrid.POLISH`), each hyperparameter with its type, bounds, choices,
default and meaning; and the LM baseline's settings into the ``lm`` section
(:data:`ikbench.solvers.levenberg_marquardt.LM_HYPERPARAMETERS`). :func:`validate` validates with
the completed schema (the workflow's config check,
:func:`ikbench.pipeline.checks.check_workflow_config`), so the Snakefile checks a plugin's
hyperparameters exactly as a built-in's, before any job, and fills in every declared default (a
job's spec holds every value it runs with). Generated rather than written in the YAML file, because
a plugin's section cannot be written there, and a built-in's would repeat its class. (Kept out of
:mod:`ikbench.config`, which the table and figure jobs import for its views: validating a config is
no part of those jobs, so the solvers are no code input of theirs.)

:func:`named_solvers` lists the solvers a (not yet validated) config names, with the key that
names each; :func:`check_plugins` loads the plugins among them (ConfigError naming the key,
the plugin, its entry point and the problem) before the schema is applied.
"""

from __future__ import annotations

import copy
from collections.abc import Iterable, Mapping

from ikbench.config import ConfigError, load_schema, validate_config
from ikbench.solvers.levenberg_marquardt import LM_HYPERPARAMETERS
from ikbench.solvers.registry import (
    base_solver,
    is_hybrid,
    is_metaheuristic,
    metaheuristic_names,
    plugin_for,
)

__all__ = ["named_solvers", "check_plugins", "solver_section", "complete", "validate"]

HYBRID_PATTERN = "\\+LM$"  # the schema's patternProperties key of every X+LM section


def _names(value) -> list[str]:
    """The strings of a list, or the keys of a mapping (anything else: none)."""
    if isinstance(value, Mapping):
        return [k for k in value if isinstance(k, str)]
    if isinstance(value, list | tuple):
        return [v for v in value if isinstance(v, str)]
    return []


def _section(cfg: Mapping, *keys):
    node = cfg
    for key in keys:
        node = node.get(key) if isinstance(node, Mapping) else None
    return node


def named_solvers(cfg: Mapping) -> list[tuple[str, str]]:
    """(config key, solver name) of every solver a config names, in the config's order: the
    ``solvers`` section, protocol, tuning and trajectory solvers, each study's and each
    hypothesis's solvers and hyperparameter overrides, the league's solvers and exclusive
    solvers. Tolerant of a config the schema has not checked yet (wrong types name nothing)."""
    found = [("solvers", n) for n in _names(_section(cfg, "solvers"))]
    for key in ("protocol", "tuning", "trajectory"):
        found += [(f"{key}.solvers", n) for n in _names(_section(cfg, key, "solvers"))]
    studies = _section(cfg, "studies")
    for name, entry in studies.items() if isinstance(studies, Mapping) else ():
        found += [(f"studies.{name}.solvers", n) for n in _names(_section(entry, "solvers"))]
    hypotheses = _section(cfg, "discrepancy", "hypotheses")
    for name, entry in hypotheses.items() if isinstance(hypotheses, Mapping) else ():
        where = f"discrepancy.hypotheses.{name}"
        found += [(f"{where}.solvers", n) for n in _names(_section(entry, "solvers"))]
        found += [(f"{where}.hyperparameters", n)
                  for n in _names(_section(entry, "hyperparameters"))]  # fmt: skip
    found += [("league.solvers", n) for n in _names(_section(cfg, "league", "solvers"))]
    found += [("league.exclusive_solvers", n)
              for n in _names(_section(cfg, "league", "exclusive_solvers"))]  # fmt: skip
    return found


def check_plugins(cfg: Mapping) -> list[str]:
    """Load every plugin the config names (:func:`named_solvers`); the names of those that
    are metaheuristics. ConfigError "config key <key>: solver plugin ...: <problem>" for the
    first that cannot be used (fails to import, lacks the protocol, declares a hyperparameter
    badly, is refused)."""
    metaheuristics: list[str] = []
    for where, name in named_solvers(cfg):
        key = base_solver(name) if is_hybrid(name) else name
        try:
            if plugin_for(key) is None:
                continue
            if is_metaheuristic(key) and key not in metaheuristics:
                metaheuristics.append(key)
        except ValueError as exc:  # PluginError
            raise ConfigError(f"config key {where}: {exc}") from None
    return metaheuristics


def _hyperparameter_object(declarations: Iterable, description: str) -> dict:
    return {
        "description": description,
        "type": "object",
        "additionalProperties": False,
        "default": {},
        "properties": {h.name: h.schema() for h in declarations},
    }


def solver_section(solver) -> dict:
    """The schema of ``solvers.<name>`` of a metaheuristic: its hyperparameters (from its
    declarations) and its tuning box."""
    summary = getattr(solver, "SUMMARY", "") or f"The solver {solver.name}."
    return {
        "description": summary,
        "type": "object",
        "additionalProperties": False,
        "default": {},
        "properties": {
            "hyperparameters": _hyperparameter_object(
                solver.HYPERPARAMETERS,
                "Its hyperparameters (declared by the solver, which gives the defaults).",
            ),
            "tuning": {"$ref": "#/$defs/tuning_box"},
        },
    }


def complete(schema: dict, cfg: Mapping) -> dict:
    """A copy of ``schema`` with the solver sections (module docstring) of the built-in
    metaheuristics, of the metaheuristic plugins ``cfg`` names and of every X+LM, and the LM
    settings of the ``lm`` section."""
    from ikbench.solvers.hybrid import Hybrid
    from ikbench.solvers.registry import get_solver

    schema = copy.deepcopy(schema)
    section = schema["properties"]["solvers"]
    properties = section.setdefault("properties", {})
    for name in [*metaheuristic_names(), *check_plugins(cfg)]:
        properties[name] = solver_section(get_solver(name))
    lm_section = schema["properties"]["lm"]
    lm_section["properties"].update({h.name: h.schema() for h in LM_HYPERPARAMETERS})
    lm_section["additionalProperties"] = False
    hybrid = section.setdefault("patternProperties", {}).setdefault(HYBRID_PATTERN, {})
    hybrid.setdefault("properties", {})["hyperparameters"] = _hyperparameter_object(
        Hybrid.POLISH, "The LM polish settings (X's hyperparameters come from solvers.X)."
    )
    return schema


def validate(cfg: dict) -> dict:
    """:func:`ikbench.config.validate_config` of ``cfg`` (in place) with the packaged
    schema completed for it (:func:`complete`): every declared hyperparameter checked and
    defaulted."""
    return validate_config(cfg, complete(load_schema(), cfg))
