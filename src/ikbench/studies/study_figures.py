"""Figures of the studies report: variant distributions, success against conditioning."""

from __future__ import annotations

import numpy as np
import pandas as pd
from matplotlib.patches import Patch

from ikbench.rendering.figure_style import (
    TEXT_WIDTH_IN,
    decade_axis,
    empty_panel,
    plt,
    solver_color,
)
from ikbench.report.figures.distributions import box_stats

__all__ = ["variant_boxes", "success_vs_conditioning", "VARIANT_METRICS", "VARIANT_COLORS"]

VARIANT_METRICS = [
    ("f_pose", "f_pose"), ("position_mm", "position error (mm)"),
    ("rotation_deg", "rotation error (deg)"), ("sigma_min", "σ_min of the solution"),
]  # fmt: skip
PANEL_IN = 1.55  # height of one metric's panel with its axis labels
LEGEND_ROW_IN = 0.19  # one variant's line in the legend above the panels (8 pt text)
VARIANT_COLORS = plt.get_cmap("Set2").colors  # variants (solvers keep the tab10 colours)


def variant_boxes(runs: dict[str, pd.DataFrame], titles: dict[str, str], solvers: list[str]):
    """One panel per metric (rows, shared x axis): per solver a group of boxes, one per variant
    (colour; IQR box, median line, mean marker, min-max whiskers); log y axes with ticks at
    decades; the variants' legend above the panels."""
    names = list(runs) or [""]
    height = PANEL_IN * len(VARIANT_METRICS) + LEGEND_ROW_IN * len(names)
    fig, axes = plt.subplots(len(VARIANT_METRICS), 1, squeeze=False, sharex=True,
                             figsize=(TEXT_WIDTH_IN, height))  # fmt: skip
    n = len(names)
    step = 0.8 / n  # the group of one solver spans 0.8 of the unit between solvers
    for i, (metric, label) in enumerate(VARIANT_METRICS):
        ax = axes[i, 0]
        boxes, colours, all_values = [], [], []
        for v, name in enumerate(names):
            frame = runs.get(name, pd.DataFrame())
            for s, solver in enumerate(solvers):
                if frame.empty:
                    continue
                values = frame.loc[frame.solver == solver, metric].to_numpy(dtype=float)
                values = values[np.isfinite(values) & (values > 0)]
                if values.size:
                    boxes.append(box_stats(values, solver))
                    boxes[-1]["position"] = s - 0.4 + step * (v + 0.5)
                    colours.append(VARIANT_COLORS[v % len(VARIANT_COLORS)])
                    all_values.append(values)
        if not boxes:
            empty_panel(ax)
        else:
            artists = ax.bxp(boxes, positions=[b.pop("position") for b in boxes],
                             widths=0.8 * step, showmeans=True, patch_artist=True,
                             meanprops={"marker": "^", "markerfacecolor": "white",
                                        "markeredgecolor": "black", "markersize": 3.5},
                             medianprops={"color": "black"})  # fmt: skip
            for patch, colour in zip(artists["boxes"], colours, strict=True):
                patch.set_facecolor(colour)
            decade_axis(ax, np.concatenate(all_values))
            for s in range(1, len(solvers)):
                ax.axvline(s - 0.5, color="0.85", lw=0.6)
        ax.set_ylabel(label, fontsize=8)
        ax.tick_params(axis="y", labelsize=8)
    axes[-1, 0].set_xticks(range(len(solvers)), solvers, fontsize=8)
    axes[-1, 0].set_xlim(-0.5, len(solvers) - 0.5)
    handles = [Patch(facecolor=VARIANT_COLORS[v % len(VARIANT_COLORS)], edgecolor="black",
                     label=titles.get(name, name)) for v, name in enumerate(names)]  # fmt: skip
    fig.legend(handles=handles, loc="upper center", ncol=1, fontsize=8, frameon=False)
    fig.tight_layout(rect=(0, 0, 1, 1 - LEGEND_ROW_IN * (n + 0.5) / fig.get_size_inches()[1]))
    fig.align_ylabels(axes[:, 0])
    return fig


def success_vs_conditioning(per_pose: pd.DataFrame, solvers: list[str], threshold: float):
    """Success rate per pose against the pose's best sigma_min (log x), one colour per solver,
    with each solver's mean in quantile bins of sigma_min as a line."""
    fig, ax = plt.subplots(figsize=(TEXT_WIDTH_IN, 3.6))
    if per_pose.empty:
        empty_panel(ax)
        return fig
    finite = per_pose[np.isfinite(per_pose["sigma_best"]) & (per_pose["sigma_best"] > 0)]
    for solver in solvers:
        rows = finite[finite.solver == solver].sort_values("sigma_best")
        if rows.empty:
            continue
        color = solver_color(solver)
        ax.scatter(rows["sigma_best"], rows["success"], s=10, alpha=0.5, color=color)
        n_bins = max(1, min(6, len(rows) // 3))
        chunks = [rows.iloc[idx] for idx in np.array_split(np.arange(len(rows)), n_bins)]
        x = [chunk["sigma_best"].median() for chunk in chunks if len(chunk)]
        y = [chunk["success"].mean() for chunk in chunks if len(chunk)]
        ax.plot(x, y, "-", color=color, lw=1.5, label=solver)
    ax.axvline(threshold, color="0.4", ls=":", lw=1)
    ax.set_xscale("log")
    ax.set_ylim(-0.03, 1.03)
    ax.set_xlabel("σ_min of the best-conditioned exact solution of the pose")
    ax.set_ylabel("success rate")
    ax.legend(fontsize=8, ncol=2)
    fig.tight_layout()
    return fig
