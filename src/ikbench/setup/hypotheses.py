"""Hypotheses as config-declared variants of the paper's protocol (config key
``discrepancy.hypotheses``), resolved into Monte Carlo studies the existing rules run.

A hypothesis ``h`` is the study ``discrepancy/h``, written under ``results/discrepancy/h/`` with
the layout of every study (poses.yaml, shards, runs.parquet, curves.parquet). It starts from the
protocol and the top-level objective, like a study, and may change:

* ``objective``: merged into the top-level objective (penalty, eta, eps, residual.kind,
  residual.length_scale, residual.form);
* ``population``, ``max_iterations``, ``stagnation``; ``stagnation_unit`` ("iterations" or
  "evaluations") and ``tolerance`` (relative stop tolerance), see :mod:`ikbench.solvers.base`;
* ``solvers``: the solvers it runs (default: the protocol's); the paper study's runs stand in
  for the others, which the variant does not change;
* ``hyperparameters``: per-solver overrides ``{PSO: {boundary: wrap}}`` of the configured values.

``title``, ``where`` (the place in the paper the hypothesis comes from) and ``sweep`` (the
name of a sweep the hypothesis is one setting of) are text for the report. Runs, shard size
and pose block come from ``discrepancy`` (``runs``, ``runs_per_shard``, ``poses_per_shard``).
An entry with another key, or one whose runs would equal the protocol's, is a
:class:`~ikbench.setup.config.ConfigError` naming it. The config must be validated (the
schema's defaults of ``discrepancy`` and ``statistics`` are read, never repeated here).
"""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping

from ikbench.setup.config import ConfigError
from ikbench.setup.studies import (
    PAPER,
    Study,
    study,
    study_objective,
    study_root,
)

__all__ = [
    "PREFIX",
    "HYPOTHESIS_KEYS",
    "hypothesis_names",
    "is_hypothesis",
    "hypothesis_study",
    "hypothesis_studies",
    "heldout_spec",
    "stage_spec",
]

PREFIX = "discrepancy/"
TEXT_KEYS = frozenset({"title", "where", "sweep"})
RUN_KEYS = frozenset({"objective", "population", "max_iterations", "stagnation",
                      "stagnation_unit", "tolerance", "solvers", "hyperparameters"})  # fmt: skip
HYPOTHESIS_KEYS = TEXT_KEYS | RUN_KEYS


def _entries(cfg: Mapping) -> dict:
    return dict(cfg["discrepancy"]["hypotheses"])


def hypothesis_names(cfg: Mapping) -> list[str]:
    """Study names ``discrepancy/<h>`` of every configured hypothesis, in config order."""
    return [PREFIX + h for h in _entries(cfg)]


def is_hypothesis(name: str) -> bool:
    return name.startswith(PREFIX)


def hypothesis_study(cfg: Mapping, name: str) -> Study:
    """The resolved study of hypothesis ``discrepancy/<h>`` (module docstring)."""
    key = name[len(PREFIX) :] if is_hypothesis(name) else name
    entries = _entries(cfg)
    if key not in entries:
        raise ConfigError(f"unknown hypothesis {key!r}; configured: {sorted(entries)}")
    entry = entries[key] or {}
    where = f"discrepancy.hypotheses.{key}"
    unknown = sorted(set(entry) - HYPOTHESIS_KEYS)
    if unknown:
        raise ConfigError(
            f"config key {where}: unknown key(s) {unknown}; allowed: {sorted(HYPOTHESIS_KEYS)}"
        )
    section = cfg["discrepancy"]
    paper = study(cfg, PAPER)
    return dataclasses.replace(
        paper,
        name=PREFIX + key,
        root=study_root(PREFIX + key),
        group="discrepancy",
        title=str(entry.get("title", key)),
        description=str(entry.get("where", "")),
        solvers=tuple(entry.get("solvers", paper.solvers)),
        runs=int(section["runs"]),
        runs_per_shard=int(section["runs_per_shard"]),
        poses_per_shard=int(section["poses_per_shard"]),
        population=int(entry.get("population", paper.population)),
        max_iterations=int(entry.get("max_iterations", paper.max_iterations)),
        stagnation=entry.get("stagnation", paper.stagnation),
        stagnation_unit=str(entry.get("stagnation_unit", paper.stagnation_unit)),
        tolerance=float(entry.get("tolerance", paper.tolerance)),
        hyperparameter_overrides={
            s: dict(v or {}) for s, v in (entry.get("hyperparameters") or {}).items()
        },
        objective=study_objective(cfg, entry.get("objective")),
    )


def hypothesis_studies(cfg: Mapping) -> dict[str, Study]:
    return {name: hypothesis_study(cfg, name) for name in hypothesis_names(cfg)}


def heldout_spec(cfg: Mapping) -> dict:
    """What the held-out job reads: best_of (the paper's runs per cell), the bootstrap's
    replicates and seed (the protocol's master seed), the budget grid's points, and the
    statistics' alpha and zero_method."""
    section, statistics = cfg["discrepancy"], cfg["statistics"]
    return {
        "best_of": int(section["best_of"]),
        "replicates": int(section["replicates"]),
        "grid_points": int(section["grid_points"]),
        "seed": int(cfg["protocol"]["master_seed"]),
        "alpha": float(statistics["alpha"]),
        "zero_method": str(statistics["zero_method"]),
    }


def stage_spec(cfg: Mapping) -> dict:
    """What the score job reads: heldout_spec and each hypothesis' title, where and sweep (keyed
    by the name without the prefix; sweeps only for hypotheses that name one), and the
    hypotheses' names (without the prefix) in the order of the job's hypothesis inputs."""
    entries = _entries(cfg)
    return {
        **heldout_spec(cfg),
        "titles": {h: str((e or {}).get("title", h)) for h, e in entries.items()},
        "where": {h: str((e or {}).get("where", "")) for h, e in entries.items()},
        "sweeps": {h: str(e["sweep"]) for h, e in entries.items() if (e or {}).get("sweep")},
        "hypotheses": [name.removeprefix(PREFIX) for name in hypothesis_names(cfg)],
    }
