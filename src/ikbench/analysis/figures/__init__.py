"""Every report figure as PNG (for the HTML) and PDF (for the LaTeX), in the paper's order.

Paper figures 3-8 plus three it does not have: convergence curves, runtime-to-target ECDFs and
a critical-difference diagram. :mod:`ikbench.analysis.figures.registry` lists them (`FIGURES`: stem,
number, title, builder); :mod:`ikbench.analysis.figures.build` builds and writes them all. This file
imports nothing, so a module that uses one figure module does not depend on every builder.
"""
