"""Figures of the studies report: variant distributions, success against conditioning."""

from __future__ import annotations

import numpy as np
import pandas as pd

from ikbench.analysis.figures.distributions import box_stats
from ikbench.analysis.figures.style import TEXT_WIDTH_IN, empty_panel, plt, print_size, solver_color

__all__ = ["variant_boxes", "success_vs_conditioning", "VARIANT_METRICS"]

VARIANT_METRICS = [
    ("f_pose", "f_pose"), ("position_mm", "position error (mm)"),
    ("rotation_deg", "rotation error (deg)"), ("sigma_min", "σ_min of the solution"),
]  # fmt: skip


def variant_boxes(runs: dict[str, pd.DataFrame], titles: dict[str, str], solvers: list[str]):
    """Rows: metrics; columns: variants; one box per solver (IQR, median, mean, min-max)."""
    names = list(runs) or [""]
    size = print_size(len(names), len(VARIANT_METRICS), 0.75)
    fig, axes = plt.subplots(len(VARIANT_METRICS), len(names), squeeze=False, figsize=size)
    for j, name in enumerate(names):
        frame = runs.get(name, pd.DataFrame())
        for i, (metric, label) in enumerate(VARIANT_METRICS):
            ax = axes[i, j]
            boxes = []
            for solver in solvers:
                if frame.empty:
                    break
                values = frame.loc[frame.solver == solver, metric].to_numpy(dtype=float)
                values = values[np.isfinite(values) & (values > 0)]
                if values.size:
                    boxes.append(box_stats(values, solver))
            if not boxes:
                empty_panel(ax)
            else:
                artists = ax.bxp(boxes, showmeans=True, patch_artist=True,
                                 meanprops={"marker": "^", "markerfacecolor": "red",
                                            "markeredgecolor": "red"},
                                 medianprops={"color": "black"})  # fmt: skip
                for patch, box in zip(artists["boxes"], boxes, strict=True):
                    patch.set_facecolor(solver_color(box["label"]))
                    patch.set_alpha(0.6)
                ax.set_yscale("log")
                ax.tick_params(axis="x", labelsize=8, rotation=45)
                ax.tick_params(axis="y", which="both", labelsize=8)
            if i == 0:
                ax.set_title(titles.get(name, name), fontsize=8)
            if j == 0:
                ax.set_ylabel(label, fontsize=8)
    fig.tight_layout()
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
