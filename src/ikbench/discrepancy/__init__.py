"""Why our numbers differ from the paper's: hypotheses about how its runs differed from its text,
each tested against the paper's own Tables 5, 6, 8/10/12 and 15 on statistics it was not fitted
to, and every decision calibrated on tables of known truth (docs/discrepancy.md).

Modules: :mod:`~.budget` (our best-so-far curves as arrays), :mod:`~.heldout` (cut-point
families and the mean-matched protocol fitted on the means, judged held out),
:mod:`~.likelihood` (the criterion: the means' likelihood under our own variance, tau^2, AICc),
:mod:`~.cell_stats` (one cell against the paper's row with both sides' sampling noise),
:mod:`~.tail` (the two-sided best test, our lower tail), :mod:`~.resampling` (bootstrap counts
and intervals), :mod:`~.rank_checks` (Tables 5, 6, 15 and the Wilcoxon pattern),
:mod:`~.decisions` (kept, better at a left-out pose, AICc's choice), :mod:`~.paired` (run
variants on the same runs), :mod:`~.variants` (their run tables), :mod:`~.combination` (the rule
choosing which single mechanisms to combine), :mod:`~.truths` (known-truth tables from held-
aside runs), :mod:`~.calibration` (every decision on them: true- and false-positive rates),
:mod:`~.verdict_tables` (the stage's tables) and :mod:`~.figure`. Config-declared variants
become studies in :mod:`ikbench.discrepancy.hypotheses`, the held-aside runs in
:mod:`ikbench.discrepancy.heldaside`; the rules ``discrepancy_heldout``, ``discrepancy_score``,
``discrepancy_calibration`` and ``discrepancy_figure`` call the ``run`` functions the rule table
names (:data:`ikbench.pipeline.rules.RULES`).
"""
