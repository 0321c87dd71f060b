"""Why our numbers differ from the paper's: hypotheses about how its runs differed from its text,
each tested against the paper's own Tables 5, 6, 8/10/12 and 15 on statistics it was not fitted
to.

Modules: :mod:`~.budget` (our best-so-far curves as arrays), :mod:`~.heldout` (cut-point
families fitted on the means, judged held out), :mod:`~.cell_stats` (one cell against the
paper's row with both sides' sampling noise), :mod:`~.order_stats` (the best-of-m probability),
:mod:`~.resampling` (bootstrap counts and intervals), :mod:`~.rank_checks` (Tables 5, 6, 15 and
the Wilcoxon pattern), :mod:`~.power` (wrong targets), :mod:`~.paired` (run variants on the same
runs), :mod:`~.variants` (their run tables), :mod:`~.combination` (the rule choosing which
single mechanisms to combine), :mod:`~.verdict_tables` (the stage's tables) and
:mod:`~.budget_figure`; the report section is :mod:`~.section`. Config-declared variants
become studies in :mod:`~.hypotheses`. The jobs are
:func:`ikbench.discrepancy.verdict_tables.run_heldout`, ``run_scores`` and
:func:`ikbench.discrepancy.budget_figure.run`.
"""
