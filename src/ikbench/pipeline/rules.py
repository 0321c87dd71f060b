"""The rule table: every workflow rule's job, as ``"module:function"``, and its spec builder.

A rule of ``workflow/rules/*.smk`` runs ``workflow/scripts/job.py``, which calls
:func:`ikbench.pipeline.entry.run_rule`: it looks the rule up here and calls
``function(spec, inputs, outputs)`` of the module named. ``spec`` is the rule's
``params.spec``, built by the rule's builder in :mod:`ikbench.pipeline.rule_specs` (named here
too; a rule without one reads only its files). This module is data only, with no imports of the
package, so a job process reads it without loading another job's code, and a job's code inputs
(:mod:`ikbench.pipeline.code_inputs`) are the import closure of its own module.
"""

from __future__ import annotations

from typing import NamedTuple

__all__ = ["Rule", "RULES"]


class Rule(NamedTuple):
    """job: ``"module:function"`` called as ``function(spec, inputs, outputs)``; spec: the name
    of the builder ``(config, wildcards) -> spec`` in ikbench.pipeline.rule_specs, or None."""

    job: str
    spec: str | None = None


RULES: dict[str, Rule] = {
    # the paper study, and every study built like it (results/<study>/)
    "compile": Rule("ikbench.solvers.compile_groups:run"),
    "poses": Rule("ikbench.paper.pose_sets:run", "poses"),
    "tune": Rule("ikbench.paper.tuning:run", "tune"),
    "montecarlo": Rule("ikbench.paper.montecarlo:run", "montecarlo"),
    "gather": Rule("ikbench.paper.gather:run", "gather"),
    "lm": Rule("ikbench.paper.lm_baseline:run", "lm"),
    "trajectory": Rule("ikbench.paper.trajectory:run", "trajectory"),
    "trajectory_gather": Rule("ikbench.paper.trajectory:run_gather"),
    "stats": Rule("ikbench.statistics.study_tables:run", "stats"),
    # the paper report
    "tables": Rule("ikbench.report.tables.build_tables:run", "tables"),
    "figures": Rule("ikbench.report.figures.build_figures:run", "figures"),
    "figures_stats": Rule("ikbench.report.figures.build_figures:run", "figures"),
    "report": Rule("ikbench.report.paper_report:run", "report"),
    "report_pdf": Rule("ikbench.rendering.latex:run"),
    # the studies beyond the paper
    "batch_ik": Rule("ikbench.studies.batch_ik:run", "batch_ik"),
    "studies_report": Rule("ikbench.studies.studies_report:run", "studies_report"),
    "studies_pdf": Rule("ikbench.rendering.latex:run"),
    # the discrepancy stage
    "discrepancy_heldout": Rule("ikbench.discrepancy.verdict_tables:run_heldout", "heldout"),
    "discrepancy_replay": Rule("ikbench.discrepancy.replay:run", "replay"),
    "discrepancy_score": Rule("ikbench.discrepancy.verdict_tables:run_scores", "scores"),
    "discrepancy_calibration": Rule("ikbench.discrepancy.calibration:run", "calibration"),
    "discrepancy_figure": Rule("ikbench.discrepancy.budget_figure:run"),
    # the league
    "league_queries": Rule("ikbench.league.queries:run", "league_queries"),
    "league_shard": Rule("ikbench.league.query_shard:run", "league_shard"),
    "league_throughput": Rule("ikbench.league.throughput:run", "league_throughput"),
    "league_gather": Rule("ikbench.league.collect:run", "league_gather"),
    "league_page": Rule("ikbench.league.page:run", "league_page"),
}
