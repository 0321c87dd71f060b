"""Statistics of the benchmark runs: diagnostics, rank tests, descriptive summaries.

Input: a runs DataFrame, one row per (study, pose, solver, run), with f_pose (objective, lower is
better), time_s, position_mm, rotation_deg, evaluations. compute_all builds every table the
report uses; write_all stores them as CSV and Parquet.

Modules: descriptive (summary, ecdf_to_target), diagnostics (normality, levene, verdicts), ranks
(Friedman, mean ranks, Holm-corrected Wilcoxon, Nemenyi), study_tables (compute_all, write_all,
the rule's job), table_names (STATS_TABLES). Import from the module: this package imports none of
them, so the workflow, which reads STATS_TABLES at every start, does not pay for statsmodels and
scipy.stats (~1 s), and a job's code digest names only the modules it uses.
"""
