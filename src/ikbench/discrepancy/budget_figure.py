"""The budget-band figure: per solver (columns) and pose (rows), our mean and std of f_pose
after every budget (evaluations) with their bootstrap bands, against the paper's mean (solid)
and std (dashed) as horizontal lines, and the budget fitted per solver (on the means only) as a
dotted vertical line. Where the paper's std line leaves our std band at that budget, the fit is
contradicted by a statistic it never saw. Log-log axes, shared, so only the outer panels carry
tick labels; one legend below the panels.
"""

from __future__ import annotations

import logging
from collections.abc import Mapping
from pathlib import Path

import pandas as pd

from ikbench.discrepancy.verdict_tables import paper_frame
from ikbench.paper.numbers import paper_solvers, pose_label
from ikbench.rendering.figure_style import MIN_FONT_PT, plt, print_size, save_figure

__all__ = ["band_figure", "run"]

log = logging.getLogger(__name__)

MEAN_COLOR, STD_COLOR = "tab:blue", "tab:orange"


def _order(present, reference):
    return [x for x in reference if x in present] + sorted(set(present) - set(reference))


def band_figure(bands: pd.DataFrame, fitted: pd.DataFrame, paper: pd.DataFrame):
    """The figure from band_table rows, the ``per_solver`` rows of the held-out cells table
    (solver, pose, evaluations) and the paper's cells (solver, pose, mean, std)."""
    solvers = _order(set(bands["solver"]), paper_solvers())
    poses = _order(set(bands["pose"]), ["home", "industrial_painting", "near_singular"])
    width, height = print_size(len(solvers), len(poses), aspect=0.95)
    fig, axes = plt.subplots(len(poses), len(solvers), figsize=(width, height + 0.6),
                             sharex=True, sharey=True, squeeze=False)  # fmt: skip
    for i, pose in enumerate(poses):
        for j, solver in enumerate(solvers):
            ax = axes[i][j]
            rows = bands[(bands["solver"] == solver) & (bands["pose"] == pose)]
            x = rows["evaluations"].to_numpy()
            for stat, color in (("mean", MEAN_COLOR), ("std", STD_COLOR)):
                ax.fill_between(x, rows[f"{stat}_low"], rows[f"{stat}_high"], color=color,
                                alpha=0.3, lw=0, label=f"ours: {stat} (95 % band)")  # fmt: skip
                ax.plot(x, rows[stat], color=color, lw=1.0)
            ref = paper[(paper["solver"] == solver) & (paper["pose"] == pose)]
            if not ref.empty:
                ax.axhline(ref["mean"].iloc[0], color=MEAN_COLOR, lw=1.0, ls="-",
                           label="paper: mean")  # fmt: skip
                ax.axhline(ref["std"].iloc[0], color=STD_COLOR, lw=1.0, ls="--",
                           label="paper: std")  # fmt: skip
            hit = fitted[(fitted["solver"] == solver) & (fitted["pose"] == pose)]
            if not hit.empty:
                ax.axvline(hit["evaluations"].iloc[0], color="k", lw=1.0, ls=":",
                           label="budget fitted per solver (means)")  # fmt: skip
            ax.set_xscale("log")
            ax.set_yscale("log")
            if i == 0:
                ax.set_title(solver)
            if j == 0:
                pose_name = pose_label(pose).replace(" configuration", "")
                ax.set_ylabel(f"{pose_name}\nf_pose", fontsize=MIN_FONT_PT)
            ax.grid(True, which="major", lw=0.3, alpha=0.5)
    axes[-1][len(solvers) // 2].set_xlabel("evaluations", fontsize=MIN_FONT_PT)
    handles, labels = axes[0][0].get_legend_handles_labels()
    fig.legend(handles, labels, loc="lower center", ncol=3, frameon=False)
    fig.tight_layout(rect=(0, 0.1, 1, 1), pad=0.3, w_pad=0.2, h_pad=0.4)
    return fig


def run(spec: Mapping, inputs: Mapping, outputs: Mapping) -> None:
    """Rule discrepancy_figure: our mean and std of f_pose with bootstrap bands along the
    budget axis against the paper's values, and the budgets fitted per solver. inputs: bands,
    cells (of discrepancy_heldout); outputs: png, pdf (:func:`band_figure`)."""
    bands = pd.read_csv(inputs["bands"])
    cells = pd.read_csv(inputs["cells"])
    paper = paper_frame(sorted(bands["pose"].unique()))
    fig = band_figure(bands, cells[cells["family"] == "per_solver"], paper)
    png = Path(outputs["png"])
    for path in save_figure(fig, png.parent, png.stem):
        log.info("wrote %s", path)
