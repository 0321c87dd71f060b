"""Figures 3, 4 and 6: histograms, normal Q-Q plots and box plots of f_pose (solver x pose)."""

from __future__ import annotations

import numpy as np
import pandas as pd
from scipy import stats

from ikbench.paper.numbers import pose_label
from ikbench.rendering.figure_style import empty_panel, plt, print_size, solver_color

__all__ = ["histograms", "qq_plots", "box_plots", "box_stats", "spans_decades", "log_x_solvers"]


def _values(runs: pd.DataFrame, pose: str, solver: str, metric: str = "f_pose") -> np.ndarray:
    if runs.empty:
        return np.empty(0)
    rows = runs[(runs["pose"] == pose) & (runs["solver"] == solver)]
    values = rows[metric].to_numpy(dtype=float)
    return values[np.isfinite(values)]


def _grid(solvers: list[str], poses: list[str], aspect: float = 0.62):
    n_rows, n_cols = max(len(solvers), 1), max(len(poses), 1)
    fig, axes = plt.subplots(
        n_rows, n_cols, figsize=print_size(n_cols, n_rows, aspect), squeeze=False
    )
    for j, pose in enumerate(poses):
        axes[0, j].set_title(pose_label(pose), fontsize=9)
    return fig, axes


def _panel_grid(runs, solvers, poses, draw, ylabel: str, xlabel: str):
    """A solver x pose grid; ``draw(ax, values, solver)`` fills a panel and returns None, or a
    reason string to show an empty panel instead."""
    fig, axes = _grid(solvers, poses)
    for i, solver in enumerate(solvers):
        for j, pose in enumerate(poses):
            ax, values = axes[i, j], _values(runs, pose, solver)
            reason = draw(ax, values, solver) if values.size else "no data"
            if reason is not None:
                empty_panel(ax, reason)
            else:
                ax.tick_params(labelsize=8)
            if j == 0:
                ax.set_ylabel(f"{solver}\n{ylabel}", fontsize=8)
            if i == len(solvers) - 1:
                ax.set_xlabel(xlabel, fontsize=8)
    fig.tight_layout()
    return fig


def spans_decades(values: np.ndarray, decades: float = 3.0) -> bool:
    """True when positive values span more than `decades` orders of magnitude (then a log
    axis shows the distribution; a linear one puts nearly every value in the first bin)."""
    values = np.asarray(values, dtype=float)
    values = values[np.isfinite(values)]
    return bool(values.size and values.min() > 0 and values.max() / values.min() > 10**decades)


def log_x_solvers(runs: pd.DataFrame, solvers: list[str], poses: list[str]) -> set[str]:
    """The solvers whose histogram row (Figure 3) has log x axes in every panel: f_pose positive
    in every pose and spanning more than three decades (:func:`spans_decades`) in at least one.
    One rule per row, so a solver's panels share their kind of axis and compare."""
    out = set()
    for solver in solvers:
        values = [v for pose in poses if (v := _values(runs, pose, solver)).size]
        if values and all(v.min() > 0 for v in values) and any(map(spans_decades, values)):
            out.add(solver)
    return out


def _histogram(ax, values: np.ndarray, solver: str, log_x: bool) -> None:
    n_bins = int(np.clip(np.sqrt(values.size), 5, 40))
    bins = n_bins
    if log_x:
        low, high = values.min(), values.max()
        low, high = (low, high) if high > low else (low / 2, high * 2)
        bins = np.geomspace(low, high, n_bins + 1)
        ax.set_xscale("log")
    ax.hist(values, bins=bins, color=solver_color(solver), alpha=0.85)


def _qq(ax, values: np.ndarray, solver: str) -> str | None:
    if values.size < 3 or np.ptp(values) == 0:
        return "too few distinct values"
    (theoretical, ordered), (slope, intercept, _) = stats.probplot(values)
    ax.plot(theoretical, ordered, "o", ms=2.5, color=solver_color(solver))
    ax.plot(theoretical, slope * theoretical + intercept, "-", color="0.3", lw=0.8)
    return None


def histograms(runs: pd.DataFrame, solvers: list[str], poses: list[str]):
    """Figure 3: one histogram of f_pose per (solver, pose); log x axes on the rows of
    :func:`log_x_solvers`."""
    log_x = log_x_solvers(runs, solvers, poses)

    def draw(ax, values, solver):
        _histogram(ax, values, solver, solver in log_x)

    return _panel_grid(runs, solvers, poses, draw, "count", "f_pose")


def qq_plots(runs: pd.DataFrame, solvers: list[str], poses: list[str]):
    """Figure 4: normal Q-Q plot of f_pose per (solver, pose), with the least-squares line."""
    return _panel_grid(runs, solvers, poses, _qq, "ordered f_pose", "normal quantile")


def box_stats(values: np.ndarray, label: str) -> dict:
    """matplotlib bxp statistics with the paper's conventions: IQR box, median, mean, and
    whiskers at the minimum and maximum (no outliers)."""
    q1, median, q3 = np.percentile(values, [25, 50, 75])
    return {
        "label": label, "q1": q1, "med": median, "q3": q3, "mean": float(np.mean(values)),
        "whislo": float(np.min(values)), "whishi": float(np.max(values)), "fliers": [],
    }  # fmt: skip


def box_plots(runs: pd.DataFrame, solvers: list[str], poses: list[str]):
    """Figure 6: per pose, one box per solver (IQR, median line, mean triangle, min-max)."""
    n = max(len(poses), 1)
    fig, axes = plt.subplots(1, n, figsize=print_size(n, 1, 1.1), squeeze=False)
    for j, pose in enumerate(poses):
        ax = axes[0, j]
        boxes = [box_stats(v, s) for s in solvers if (v := _values(runs, pose, s)).size]
        if not boxes:
            empty_panel(ax)
        else:
            artists = ax.bxp(
                boxes, showmeans=True, patch_artist=True,
                meanprops={"marker": "^", "markerfacecolor": "red", "markeredgecolor": "red"},
                medianprops={"color": "black"},
            )  # fmt: skip
            for patch, box in zip(artists["boxes"], boxes, strict=True):
                patch.set_facecolor(solver_color(box["label"]))
                patch.set_alpha(0.6)
            ax.tick_params(axis="x", labelsize=8, rotation=30)
        if boxes and spans_decades([b[k] for b in boxes for k in ("whislo", "whishi")]):
            ax.set_yscale("log")
        ax.set_title(pose_label(pose), fontsize=9)
        if j == 0:
            ax.set_ylabel("f_pose")
    fig.tight_layout()
    return fig
