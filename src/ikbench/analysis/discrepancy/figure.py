"""The effective-budget figure: our mean best-so-far f_pose against evaluations, one panel per
solver (columns) and pose (rows), with the paper's mean (solid) and best (dashed) f_pose as
horizontal lines and the cell's matched budget (:mod:`ikbench.analysis.discrepancy.budget`) as a
dotted vertical line. Log-log axes (the budgets and values span decades)."""

from __future__ import annotations

import numpy as np
import pandas as pd

from ikbench.analysis.discrepancy.budget import curve_cells
from ikbench.analysis.figures.style import MIN_FONT_PT, plt, print_size, solver_color
from ikbench.analysis.paper import paper_solvers, pose_label

__all__ = ["budget_figure"]


def _order(present, reference):
    return [x for x in reference if x in present] + sorted(set(present) - set(reference))


def budget_figure(curves: pd.DataFrame, matched: pd.DataFrame, paper: pd.DataFrame):
    """The figure (matplotlib Figure) from a curve table, budget_table rows and paper cells."""
    cells = curve_cells(curves)
    solvers = _order({s for s, _ in cells}, paper_solvers())
    poses = _order({p for _, p in cells}, ["home", "industrial_painting", "near_singular"])
    # at the text-column width, so that it prints at scale 1 with the style's >= 8 pt fonts
    width, height = print_size(len(solvers), len(poses), aspect=0.95)
    fig, axes = plt.subplots(len(poses), len(solvers), figsize=(width, height + 0.5),
                             sharex=True, sharey=True, squeeze=False)  # fmt: skip
    for i, pose in enumerate(poses):
        for j, solver in enumerate(solvers):
            ax = axes[i][j]
            values, evaluations = cells[(solver, pose)]
            mean = np.maximum(values.mean(axis=0), 1e-16)
            ax.loglog(evaluations, mean, color=solver_color(solver), lw=1.6,
                      label="ours: mean best-so-far")  # fmt: skip
            ref = paper[(paper["solver"] == solver) & (paper["pose"] == pose)]
            if not ref.empty:
                ax.axhline(ref["mean"].iloc[0], color="k", lw=1.0, label="paper: mean")
                ax.axhline(ref["best"].iloc[0], color="k", lw=1.0, ls="--", label="paper: best")
            hit = matched[(matched["solver"] == solver) & (matched["pose"] == pose)]
            if not hit.empty:
                ax.axvline(hit["evaluations"].iloc[0], color="tab:red", lw=1.2, ls=":",
                           label="matched budget")  # fmt: skip
            if i == 0:
                ax.set_title(solver)
            if j == 0:
                ax.set_ylabel(f"{pose_label(pose)}\nmean f_pose", fontsize=MIN_FONT_PT)
            if i == len(poses) - 1:
                ax.set_xlabel("evaluations")
            ax.grid(True, which="major", lw=0.3, alpha=0.5)
    handles, labels = axes[0][0].get_legend_handles_labels()
    fig.legend(handles, labels, loc="lower center", ncol=2, frameon=False)
    fig.tight_layout(rect=(0, 0.09, 1, 1), pad=0.3, w_pad=0.2, h_pad=0.4)
    return fig
