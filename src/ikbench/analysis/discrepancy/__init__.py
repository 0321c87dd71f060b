"""Why our numbers differ from the paper's: hypotheses about how its runs differed from its text,
each tested against the paper's own Tables 5, 8/10/12 and 15.

Modules: :mod:`~ikbench.analysis.discrepancy.mismatch` (the match statistic), :mod:`~.budget` (the
effective budget read off our best-so-far curves), :mod:`~.hypotheses` (config-declared variants
resolved into Monte Carlo studies), :mod:`~.verdict` (score table, conclusions under the best
variant and the per-cell verdict), :mod:`~.figure` and :mod:`~.jobs` (the stage's command line).
"""
