"""Every rule's job spec from one function, :func:`job_spec` (config, rule, wildcards) -> spec.

The spec is the JSON-able description of one job (its ``params.spec``, canonical JSON: a
changed value reruns exactly the jobs whose spec changed). Study jobs name their study by the
``root`` wildcard (:func:`ikbench.setup.studies.study_of_root`). The report-side jobs get the
config sections they read (:data:`REPORT_SECTIONS`); the studies section is left out of the
paper's jobs, so adding a study does not rerun the paper's tables, figures or report.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping

from ikbench.setup import jobspecs, league_spec
from ikbench.setup.config import config_view
from ikbench.setup.heldaside import calibration_spec
from ikbench.setup.hypotheses import heldout_spec, stage_spec
from ikbench.setup.studies import study_names, study_of_root, study_root

__all__ = ["job_spec", "rules_with_spec", "REPORT_SECTIONS"]

TABLES_SECTIONS = ("robot", "poses", "trajectory", "statistics")
FIGURES_SECTIONS = ("robot", "poses", "trajectory")
REPORT_SECTIONS = ("robot", "poses", "trajectory", "objective", "lm", "solvers", "protocol",
                   "tuning", "statistics", "report")  # fmt: skip


def stats_spec(cfg: Mapping) -> dict:
    """What the stats job reads: the tests' alpha and zero_method, the success limits."""
    statistics = cfg["statistics"]
    return {
        "alpha": float(statistics["alpha"]),
        "zero_method": str(statistics["zero_method"]),
        "success_mm": float(statistics["success_position_mm"]),
        "success_deg": float(statistics["success_rotation_deg"]),
    }


def _study(w: Mapping) -> str:
    return study_of_root(w["root"])


def _studies_report(cfg: Mapping) -> dict:
    roots = {name: study_root(name) for name in study_names(cfg, include_paper=False)}
    return {**config_view(cfg, REPORT_SECTIONS + ("studies",)), "roots": roots}


_SPECS: dict[str, Callable[[Mapping, Mapping], dict]] = {
    "poses": lambda cfg, w: jobspecs.poses_spec(cfg, _study(w)),
    "montecarlo": lambda cfg, w: jobspecs.montecarlo_spec(cfg, _study(w), w["solver"],
                                                          w["block"], w["shard"]),
    "gather": lambda cfg, w: jobspecs.gather_spec(cfg, _study(w)),
    "batch_ik": lambda cfg, w: jobspecs.batch_ik_spec(cfg, _study(w)),
    "lm": lambda cfg, w: jobspecs.lm_spec(cfg, _study(w)),
    "tune": lambda cfg, w: jobspecs.tune_spec(cfg, w["solver"]),
    "trajectory": lambda cfg, w: jobspecs.trajectory_spec(cfg, w["solver"]),
    "stats": lambda cfg, w: stats_spec(cfg),
    "tables": lambda cfg, w: config_view(cfg, TABLES_SECTIONS),
    "figures": lambda cfg, w: {**config_view(cfg, FIGURES_SECTIONS),
                               "ecdf_targets": list(cfg["report"]["ecdf_targets"])},
    "report": lambda cfg, w: config_view(cfg, REPORT_SECTIONS),
    "studies_report": lambda cfg, w: _studies_report(cfg),
    "discrepancy_heldout": lambda cfg, w: heldout_spec(cfg),
    "discrepancy_score": lambda cfg, w: stage_spec(cfg),
    "discrepancy_calibration": lambda cfg, w: calibration_spec(cfg),
    "league_queries": lambda cfg, w: league_spec.queries_spec(cfg, w["robot"]),
    "league_shard": lambda cfg, w: league_spec.shard_spec(cfg, w["robot"], w["league_solver"],
                                                          w["shard"]),
    "league_gather": lambda cfg, w: league_spec.gather_spec(cfg),
    "league_throughput": lambda cfg, w: league_spec.throughput_spec(cfg, w["robot"]),
    "league_page": lambda cfg, w: league_spec.summary_spec(cfg),
}  # fmt: skip


def rules_with_spec() -> list[str]:
    """The rules whose job reads a spec (the others: compile, trajectory_gather, the figure of
    the discrepancy stage and the PDF rules, read only their files)."""
    return sorted(_SPECS)


def job_spec(cfg: Mapping, rule: str, wildcards: Mapping[str, str] | None = None) -> dict:
    """The spec of the job of ``rule`` with ``wildcards`` (a validated config)."""
    if rule not in _SPECS:
        raise ValueError(f"rule {rule!r} has no job spec (rules with one: {rules_with_spec()})")
    return _SPECS[rule](cfg, dict(wildcards or {}))
