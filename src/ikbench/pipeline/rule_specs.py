"""Every rule's job spec: :func:`job_spec` (config, rule, wildcards) -> spec, through the
builder the rule table names (:data:`ikbench.pipeline.rules.RULES`).

The spec is the JSON-able description of one job (its ``params.spec``, canonical JSON: a
changed value reruns exactly the jobs whose spec changed). Study jobs name their study by the
``root`` wildcard (:func:`ikbench.paper.studies.study_of_root`); a study is the paper, a
configured study or a hypothesis of the discrepancy stage (:func:`any_study`). The report-side
jobs get the config sections they read (:data:`REPORT_SECTIONS`); the studies section is left
out of the paper's jobs, so adding a study does not rerun the paper's tables, figures or report.
"""

from __future__ import annotations

import json
import re
from collections.abc import Mapping
from typing import Any

from ikbench.config import config_view
from ikbench.discrepancy.heldaside import HELDASIDE, calibration_spec, heldaside_study
from ikbench.discrepancy.hypotheses import (
    heldout_spec,
    hypothesis_study,
    is_hypothesis,
    stage_spec,
)
from ikbench.discrepancy.replayable import replay_spec
from ikbench.league import settings as league
from ikbench.paper import specs as paper
from ikbench.paper.studies import Study, study, study_names, study_of_root, study_root
from ikbench.pipeline.rules import RULES

__all__ = ["job_spec", "rules_with_spec", "any_study", "to_json", "name_regex", "REPORT_SECTIONS"]

TABLES_SECTIONS = ("robot", "poses", "trajectory", "statistics")
FIGURES_SECTIONS = ("robot", "poses", "trajectory")
REPORT_SECTIONS = ("robot", "poses", "trajectory", "objective", "lm", "solvers", "protocol",
                   "tuning", "statistics", "report")  # fmt: skip


def to_json(spec: Any) -> str:
    """Canonical JSON of a spec (sorted keys): the form passed to and recorded by Snakemake."""
    return json.dumps(spec, sort_keys=True, separators=(",", ":"))


def name_regex(names) -> str:
    """An alternation that matches exactly one of ``names`` (for wildcard_constraints)."""
    names = sorted(set(names), key=lambda n: (-len(n), n))
    return "|".join(re.escape(n) for n in names) if names else "(?!)"


def any_study(cfg: Mapping, name: str) -> Study:
    """The study ``name``: the paper, a configured study, a hypothesis of the discrepancy
    stage (``discrepancy/<h>``) or its calibration's held-aside runs."""
    if name == HELDASIDE:
        return heldaside_study(cfg)
    return hypothesis_study(cfg, name) if is_hypothesis(name) else study(cfg, name)


def _study(cfg: Mapping, w: Mapping) -> Study:
    return any_study(cfg, study_of_root(w["root"]))


def _studies_report(cfg: Mapping) -> dict:
    roots = {name: study_root(name) for name in study_names(cfg, include_paper=False)}
    return {**config_view(cfg, REPORT_SECTIONS + ("studies",)), "roots": roots}


# builder name (the rule table's ``spec``) -> (config, wildcards) -> spec
_BUILDERS = {
    "poses": lambda cfg, w: paper.poses_spec(cfg, _study(cfg, w)),
    "montecarlo": lambda cfg, w: paper.montecarlo_spec(cfg, _study(cfg, w), w["solver"],
                                                       w["block"], w["shard"]),
    "gather": lambda cfg, w: paper.gather_spec(_study(cfg, w)),
    "batch_ik": lambda cfg, w: paper.batch_ik_spec(cfg, _study(cfg, w)),
    "lm": lambda cfg, w: paper.lm_spec(cfg, _study(cfg, w)),
    "tune": lambda cfg, w: paper.tune_spec(cfg, w["solver"]),
    "trajectory": lambda cfg, w: paper.trajectory_spec(cfg, w["solver"]),
    "stats": lambda cfg, w: paper.stats_spec(cfg),
    "tables": lambda cfg, w: config_view(cfg, TABLES_SECTIONS),
    "figures": lambda cfg, w: {**config_view(cfg, FIGURES_SECTIONS),
                               "ecdf_targets": list(cfg["report"]["ecdf_targets"])},
    "report": lambda cfg, w: config_view(cfg, REPORT_SECTIONS),
    "studies_report": lambda cfg, w: _studies_report(cfg),
    "heldout": lambda cfg, w: heldout_spec(cfg),
    "replay": lambda cfg, w: replay_spec(cfg, study_of_root(w["replayed"])),
    "scores": lambda cfg, w: stage_spec(cfg),
    "calibration": lambda cfg, w: calibration_spec(cfg),
    "league_queries": lambda cfg, w: league.queries_spec(cfg, w["robot"]),
    "league_shard": lambda cfg, w: league.shard_spec(cfg, w["robot"], w["league_solver"],
                                                     w["shard"]),
    "league_gather": lambda cfg, w: league.gather_spec(cfg),
    "league_throughput": lambda cfg, w: league.throughput_spec(cfg, w["robot"]),
    "league_page": lambda cfg, w: league.summary_spec(cfg),
}  # fmt: skip


def rules_with_spec() -> list[str]:
    """The rules whose job reads a spec (the others read only their files)."""
    return sorted(rule for rule, entry in RULES.items() if entry.spec is not None)


def job_spec(cfg: Mapping, rule: str, wildcards: Mapping[str, str] | None = None) -> dict:
    """The spec of the job of ``rule`` with ``wildcards`` (a validated config)."""
    if rule not in RULES or RULES[rule].spec is None:
        raise ValueError(f"rule {rule!r} has no job spec (rules with one: {rules_with_spec()})")
    return _BUILDERS[RULES[rule].spec](cfg, dict(wildcards or {}))
