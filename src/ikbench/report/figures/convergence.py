"""Convergence curves and runtime-to-target ECDFs from the curve table (best-so-far traces).

A run that stopped early keeps its final best-so-far afterwards (it would not change), so
curves of different lengths share one axis. Runtime to target (COCO style): the evaluations a
run needed until its best-so-far f_pose first reached the target, +inf if it never did; the
ECDF is over all runs, so a curve ends below 1 when some runs missed the target.
"""

from __future__ import annotations

import warnings

import numpy as np
import pandas as pd

from ikbench.paper.numbers import pose_label
from ikbench.rendering.figure_style import (
    decade_axis,
    empty_panel,
    plt,
    print_size,
    solver_color,
    solver_linestyle,
)
from ikbench.rendering.formatting import format_value
from ikbench.report.figures.ecdf_targets import Target
from ikbench.statistics.descriptive import ecdf_to_target

__all__ = ["convergence_curves", "ecdf_figure", "evaluations_to_target", "padded_traces"]


def _runs(curves: pd.DataFrame, pose: str, solver: str) -> pd.DataFrame:
    if curves.empty:
        return curves
    return curves[(curves["pose"] == pose) & (curves["solver"] == solver)]


def padded_traces(rows: pd.DataFrame, column: str = "best_f_pose") -> np.ndarray:
    """Traces of the rows as (n_runs, max_len), each padded with its last value."""
    traces = [np.asarray(v, dtype=float) for v in rows[column] if np.size(v)]
    if not traces:
        return np.empty((0, 0))
    length = max(t.size for t in traces)
    return np.array([np.pad(t, (0, length - t.size), mode="edge") for t in traces])


def _on_evaluation_grid(rows: pd.DataFrame, grid: np.ndarray) -> np.ndarray:
    """Best-so-far of each run at each grid point of evaluations (NaN before its first value)."""
    out = np.full((len(rows), grid.size), np.nan)
    for i, (best, evals) in enumerate(zip(rows["best_f_pose"], rows["evaluations"], strict=True)):
        best, evals = np.asarray(best, dtype=float), np.asarray(evals, dtype=float)
        if best.size == 0:
            continue
        index = np.searchsorted(evals, grid, side="right") - 1
        valid = index >= 0
        out[i, valid] = best[index[valid]]
    return out


def _quartiles(traces: np.ndarray) -> np.ndarray:
    """(3, n_points): the 25th, 50th and 75th percentiles of the traces at each point."""
    with np.errstate(all="ignore"), warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)
        return np.nanpercentile(traces, [25, 50, 75], axis=0)


def _band(ax, x, quartiles, solver, band: bool = True) -> None:
    q1, median, q3 = quartiles
    color = solver_color(solver)
    ax.plot(x, median, color=color, ls=solver_linestyle(solver), lw=1.3, label=solver)
    if band:
        ax.fill_between(x, q1, q3, color=color, alpha=0.2, lw=0)


ROWS = (("iteration", "log"), ("iteration", "zoom"), ("evaluations", "log"))
ZOOM_FLOOR = 1e-2  # zoom row's bottom; the default loosest target (10 mm & 1°) is f_pose 0.027


def convergence_curves(curves: pd.DataFrame, solvers: list[str], poses: list[str]):
    """Median and IQR of best-so-far f_pose against iteration (top, log y), the medians alone
    on a log y axis from ZOOM_FLOOR up (middle: the curves bunched at the top of the first
    row's 16 decades, apart) and against evaluations (bottom). One dash pattern per solver."""
    n = max(len(poses), 1)
    fig, axes = plt.subplots(len(ROWS), n, figsize=print_size(n, len(ROWS), 0.62),
                             squeeze=False)  # fmt: skip
    for j, pose in enumerate(poses):
        drawn = False
        for solver in solvers:
            rows = _runs(curves, pose, solver)
            traces = padded_traces(rows) if not rows.empty else np.empty((0, 0))
            if traces.size == 0:
                continue
            drawn = True
            per_iteration = _quartiles(traces)
            iterations = np.arange(traces.shape[1])
            _band(axes[0, j], iterations, per_iteration, solver)
            _band(axes[1, j], iterations, per_iteration, solver, band=False)
            top = max(int(np.max(np.concatenate([np.asarray(e) for e in rows["evaluations"]]))), 1)
            grid = np.unique(np.geomspace(1, top, 200).astype(int))
            _band(axes[2, j], grid, _quartiles(_on_evaluation_grid(rows, grid)), solver)
        for i, (xlabel, y_scale) in enumerate(ROWS):
            ax = axes[i, j]
            if not drawn:
                empty_panel(ax)
                continue
            if y_scale == "log":
                decade_axis(ax)
            else:  # the zoom: f_pose from ZOOM_FLOOR up, log
                decade_axis(ax, [ZOOM_FLOOR, ax.dataLim.y1])
                ax.set_ylim(ZOOM_FLOOR, ax.dataLim.y1 * 1.3)
            ax.set_xlabel(xlabel, fontsize=8)
            ax.tick_params(labelsize=8)
            if xlabel == "evaluations":
                ax.set_xscale("log")
        axes[0, j].set_title(pose_label(pose), fontsize=9)
    fig.supylabel("best-so-far f_pose")  # one label: per row it is taller than the row
    handles, labels = axes[0, 0].get_legend_handles_labels()
    if handles:
        fig.legend(handles, labels, loc="lower center", ncol=len(labels), fontsize=8,
                   handlelength=3.0)  # fmt: skip
    fig.tight_layout(rect=(0.02, 0.04, 1, 1))
    return fig


def evaluations_to_target(rows: pd.DataFrame, target: float) -> np.ndarray:
    """Evaluations each run needed to reach best_f_pose <= target (+inf if never), (n_runs,)."""
    out = np.full(len(rows), np.inf)
    for i, (best, evals) in enumerate(zip(rows["best_f_pose"], rows["evaluations"], strict=True)):
        hit = np.flatnonzero(np.asarray(best, dtype=float) <= target)
        if hit.size:
            out[i] = float(np.asarray(evals)[hit[0]])
    return out


def _step(ax, values: np.ndarray, color, label, x_max: float) -> None:
    x, fraction = ecdf_to_target(values)
    if x.size == 0:
        ax.plot([], [], color=color, label=label)
        return
    ax.step(np.concatenate([x, [x_max]]), np.concatenate([fraction, fraction[-1:]]),
            where="post", color=color, lw=1.3, label=label)  # fmt: skip


def ecdf_figure(curves: pd.DataFrame, solvers: list[str], poses: list[str], targets: list[Target]):
    """Rows: one ECDF per target (:class:`~ikbench.report.figures.ecdf_targets.Target`, the same for
    every solver and pose), then all targets pooled (COCO's aggregate); columns: poses."""
    n_rows, n_cols = len(targets) + 1, max(len(poses), 1)
    fig, axes = plt.subplots(
        n_rows, n_cols, figsize=print_size(n_cols, n_rows, 0.55), squeeze=False, sharey=True
    )
    x_min, x_max = 1.0, 1.0
    if not curves.empty:
        sizes = [np.asarray(e) for e in curves["evaluations"] if np.size(e)]
        x_max = max(float(np.max(e)) for e in sizes)
        x_min = max(min(float(np.min(e)) for e in sizes), 1.0)
    for j, pose in enumerate(poses):
        for solver in solvers:
            rows = _runs(curves, pose, solver)
            if rows.empty:
                continue
            hits = [evaluations_to_target(rows, t.f_pose) for t in targets]
            for i, values in enumerate(hits):
                _step(axes[i, j], values, solver_color(solver), solver, x_max)
            _step(axes[-1, j], np.concatenate(hits), solver_color(solver), solver, x_max)
        for i in range(n_rows):
            ax = axes[i, j]
            ax.set_xscale("log")
            ax.set_xlim(x_min, max(x_max, 10.0 * x_min) * 1.1)
            ax.set_ylim(-0.02, 1.02)
        axes[0, j].set_title(pose_label(pose))
        axes[-1, j].set_xlabel("evaluations")
    for i in range(n_rows):
        label = (
            f"within {targets[i].label}\nf_pose ≤ {format_value(targets[i].f_pose, 'n3', 'mpl')}"
            if i < len(targets)
            else "all targets pooled"
        )
        axes[i, 0].text(0.03, 0.93, label, transform=axes[i, 0].transAxes, va="top", fontsize=8)
    fig.supylabel("fraction of runs")  # one label: per row it is taller than the row
    handles, labels = axes[-1, 0].get_legend_handles_labels()
    if handles:
        fig.legend(handles, labels, loc="lower center", ncol=len(labels), fontsize=8)
    fig.tight_layout(rect=(0.02, 0.04, 1, 1))
    return fig
