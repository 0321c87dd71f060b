"""Every report figure as PNG (for the HTML) and PDF (for the LaTeX), in the paper's order.

Paper figures 3-8 plus three it does not have: convergence curves, runtime-to-target ECDFs and
a critical-difference diagram. :mod:`ikbench.report.figures.figure_registry` lists them
(`FIGURES`: stem, number, title, builder); :mod:`ikbench.report.figures.build_figures` builds
and writes them all. This file imports nothing, so a module that uses one figure module does
not depend on every builder.

Every figure the workflow makes (these, the studies report's, the league page's, the
discrepancy section's) is built at its print size (:func:`~ikbench.rendering.figure_style.
print_size`: the 17 cm text column) with fonts of at least ``style.MIN_FONT_PT`` and must pass
:func:`ikbench.rendering.legibility.problems` with no problem: no two drawn texts
overlapping by more than 0.5 pt, none past the figure's edge (tests/test_figure_legibility.py
over tests/figure_catalog.py; a new figure joins the catalog).
"""
