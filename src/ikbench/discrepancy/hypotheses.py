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

``combines: [a, b, ...]`` instead makes a hypothesis the combination of the named single
hypotheses: their run keys merged (objectives and per-solver hyperparameters key by key, the
union of their solvers); two of them setting one key to different values, a name that is not
a single hypothesis, or run keys beside ``combines`` are a ConfigError. Which singles to
combine is chosen by the rule of :mod:`ikbench.discrepancy.combination` from their
held-out results; the report says whether the configured combination follows it.

``title``, ``where`` (the place in the paper the hypothesis comes from) and ``sweep`` (the
name of a sweep the hypothesis is one setting of) are text for the report. Runs, shard size
and pose block come from ``discrepancy`` (``runs``, ``runs_per_shard``, ``poses_per_shard``).
An entry with another key, or one whose runs would equal the protocol's, is a
:class:`~ikbench.config.ConfigError` naming it. The config must be validated (the
schema's defaults of ``discrepancy`` and ``statistics`` are read, never repeated here).
"""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping

from ikbench.config import ConfigError, merged
from ikbench.paper.studies import PAPER, Study, study, study_objective, study_root

__all__ = [
    "PREFIX",
    "HYPOTHESIS_KEYS",
    "hypothesis_names",
    "is_hypothesis",
    "hypothesis_study",
    "resolved_entry",
    "mechanism_parts",
    "hypothesis_studies",
    "heldout_spec",
    "stage_spec",
]

PREFIX = "discrepancy/"
TEXT_KEYS = frozenset({"title", "where", "sweep"})
RUN_KEYS = frozenset({"objective", "population", "max_iterations", "stagnation",
                      "stagnation_unit", "tolerance", "solvers", "hyperparameters"})  # fmt: skip
COMBINES = "combines"
HYPOTHESIS_KEYS = TEXT_KEYS | RUN_KEYS | {COMBINES}
# The stop rule is one part of the protocol: its keys act together (a window and its unit).
STOP_KEYS = frozenset({"population", "max_iterations", "stagnation", "stagnation_unit",
                       "tolerance"})  # fmt: skip


def _entries(cfg: Mapping) -> dict:
    return dict(cfg["discrepancy"]["hypotheses"])


def _merge_strict(base: Mapping, extra: Mapping, where: str, path: str = "") -> dict:
    """``merged(base, extra)``, refusing a key both set to different values."""
    for key, value in extra.items():
        if key not in base:
            continue
        if isinstance(value, Mapping) and isinstance(base[key], Mapping):
            _merge_strict(base[key], value, where, f"{path}{key}.")
        elif base[key] != value:
            raise ConfigError(f"config key {where}: the combined hypotheses set {path}{key} to "
                              f"{base[key]!r} and {value!r}")  # fmt: skip
    return merged(base, extra)


def resolved_entry(cfg: Mapping, key: str) -> dict:
    """The entry of hypothesis ``key`` (no prefix) with a combination's run keys merged from the
    hypotheses it names (module docstring); ConfigError naming the key otherwise."""
    entries = _entries(cfg)
    entry = dict(entries[key] or {})
    if COMBINES not in entry:
        return entry
    where = f"discrepancy.hypotheses.{key}"
    names = entry[COMBINES]
    own = sorted(set(entry) & RUN_KEYS)
    if own:
        raise ConfigError(f"config key {where}: run keys {own} beside combines (a combination "
                          "takes its run keys from the hypotheses it names)")  # fmt: skip
    for name in names:
        if name not in entries or COMBINES in (entries[name] or {}):
            raise ConfigError(f"config key {where}.combines: {name!r} is not a single hypothesis "
                              f"of {sorted(h for h in entries if h != key)}")  # fmt: skip
    runs: dict = {}
    solvers: list | None = []
    for name in names:
        part = {k: v for k, v in (entries[name] or {}).items() if k in RUN_KEYS}
        chosen = part.pop("solvers", None)
        solvers = None if solvers is None or chosen is None else solvers + list(chosen)
        runs = _merge_strict(runs, part, where)
    if solvers is not None:
        runs["solvers"] = list(dict.fromkeys(solvers))
    return {**{k: v for k, v in entry.items() if k in TEXT_KEYS}, COMBINES: list(names), **runs}


def _leaves(tree: Mapping, prefix: str) -> list[str]:
    out = []
    for key, value in tree.items():
        name = f"{prefix}.{key}"
        out.extend(_leaves(value, name) if isinstance(value, Mapping) else [name])
    return out


def mechanism_parts(entry: Mapping) -> list[str]:
    """The parts of the protocol a (resolved) entry changes, sorted: "stop rule" (any of
    STOP_KEYS), each objective leaf ("objective.residual.kind") and each per-solver
    hyperparameter ("GA.scheme"). Two hypotheses sharing a part are alternatives, not a
    combination."""
    parts = {"stop rule"} if STOP_KEYS & set(entry) else set()
    parts.update(_leaves(entry.get("objective") or {}, "objective"))
    for solver, values in (entry.get("hyperparameters") or {}).items():
        parts.update(f"{solver}.{k}" for k in (values or {}))
    return sorted(parts)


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
    where = f"discrepancy.hypotheses.{key}"
    unknown = sorted(set(entries[key] or {}) - HYPOTHESIS_KEYS)
    if unknown:
        raise ConfigError(
            f"config key {where}: unknown key(s) {unknown}; allowed: {sorted(HYPOTHESIS_KEYS)}"
        )
    entry = resolved_entry(cfg, key)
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
    replicates and seed (the protocol's master seed), and the statistics' alpha and
    zero_method."""
    section, statistics = cfg["discrepancy"], cfg["statistics"]
    return {
        "best_of": int(section["best_of"]),
        "replicates": int(section["replicates"]),
        "seed": int(cfg["protocol"]["master_seed"]),
        "alpha": float(statistics["alpha"]),
        "zero_method": str(statistics["zero_method"]),
    }


def stage_spec(cfg: Mapping) -> dict:
    """What the score job reads: heldout_spec and each hypothesis' title, where and sweep (keyed
    by the name without the prefix; sweeps only for hypotheses that name one), the parts of the
    protocol each changes (mechanism_parts), the combinations' hypotheses, and the hypotheses'
    names (without the prefix) in the order of the job's hypothesis inputs."""
    entries = _entries(cfg)
    resolved = {h: resolved_entry(cfg, h) for h in entries}
    return {
        **heldout_spec(cfg),
        "titles": {h: str((e or {}).get("title", h)) for h, e in entries.items()},
        "where": {h: str((e or {}).get("where", "")) for h, e in entries.items()},
        "sweeps": {h: str(e["sweep"]) for h, e in entries.items() if (e or {}).get("sweep")},
        "parts": {h: mechanism_parts(e) for h, e in resolved.items()},
        "combines": {h: list(e[COMBINES]) for h, e in resolved.items() if COMBINES in e},
        "hypotheses": [name.removeprefix(PREFIX) for name in hypothesis_names(cfg)],
    }
