"""Critical-difference diagram (Demsar 2006) from the mean Friedman ranks and the Nemenyi CD,
drawn by scikit-posthocs' ``critical_difference_diagram``.

That function takes a matrix of pairwise p-values and draws a crossbar over every maximal set of
solvers no pair of which is significant. The statistics stage keeps the mean ranks and the
Nemenyi critical difference CD, not pairwise p-values, so :func:`nemenyi_significance` states
the Nemenyi decision as such a matrix: 0 (significant) where two mean ranks differ by CD or
more, 1 where they differ by less. The crossbars then join exactly the maximal runs of
rank-ordered solvers whose mean-rank range is below CD.

Close mean ranks (3.42 and 3.46 are a point apart on a print-size panel) would put their markers
on one another: :func:`fan_out` moves each solver's line, marker and crossbar joints to
positions at least ``FAN_GAP_PT`` apart, as close to the ranks as that allows (the least-squares
spacing, by scipy's isotonic regression), and joins each to its exact rank on the axis by a
short slanted segment. :func:`cd_figure` lays the grid out again after moving them, wider
until no panel's labels come within ``PANEL_GAP_PT`` of another's (legibility.problems).
"""

from __future__ import annotations

import math

import numpy as np
import pandas as pd
import scikit_posthocs as sp
from matplotlib.transforms import offset_copy
from scipy.optimize import isotonic_regression

from ikbench.rendering.figure_style import empty_panel, plt, print_size, solver_color
from ikbench.rendering.formatting import format_value

__all__ = ["nemenyi_significance", "draw_cd", "fan_out", "fanned_positions", "cd_figure"]

CD_BAR_PT = 18.0  # height of the CD scale bar above the rank axis (its tick labels below it)
ROW_PT = 12.0  # one row of labels (8 pt text) or one crossbar level
PANEL_EXTRA_PT = 52.0  # the title, the CD bar and the rank axis's tick labels above a panel
ALPHA = 0.05  # any level in (0, 1): the matrix holds only 0 (significant) and 1
FAN_GAP_PT = 7.0  # least distance between two solvers' lines and markers (markers: 5 pt wide)
FAN_DROP = 0.55  # the slanted segment from the axis to a moved marker, in rows (ROW_PT each)
MARKER_SIZE = 25.0  # scatter size, pt^2: a 5-pt marker
LABEL_MARGIN_PT = 4.0  # between a label and the outermost line of its side
PANEL_GAP_PT = 6.0  # least space between the texts of two panels


def nemenyi_significance(ranks: dict[str, float], cd: float) -> pd.DataFrame:
    """Solver x solver 'p-values' of the Nemenyi decision: 0.0 where |r_i - r_j| >= cd, else 1.0
    (1.0 on the diagonal)."""
    names = list(ranks)
    r = np.array([ranks[n] for n in names], dtype=float)
    apart = np.abs(r[:, None] - r[None, :]) >= cd
    np.fill_diagonal(apart, False)
    return pd.DataFrame(np.where(apart, 0.0, 1.0), index=names, columns=names)


def draw_cd(ax, ranks: dict[str, float], cd: float, title: str = "") -> dict:
    """Draw one CD diagram on ax (an empty panel if the ranks or cd are undefined); returns
    scikit-posthocs' artists ({'markers', 'elbows', 'labels', 'crossbars'}; {} if empty)."""
    ranks = {k: float(v) for k, v in ranks.items() if np.isfinite(v)}
    if len(ranks) < 2 or not np.isfinite(cd):
        ax.set_title(title, fontsize=9)
        empty_panel(ax, "ranks or CD undefined")
        return {}
    ax.set_title(title, fontsize=9, pad=CD_BAR_PT + 14)
    colors = {name: solver_color(name) for name in ranks}
    artists = sp.critical_difference_diagram(
        ranks, nemenyi_significance(ranks, cd), alpha=ALPHA, ax=ax,
        label_fmt_left="{label} ({rank:.2f})", label_fmt_right="({rank:.2f}) {label}",
        label_props={"fontsize": 8}, color_palette=colors, text_h_margin=0.3,
        marker_props={"s": MARKER_SIZE},
    )  # fmt: skip
    k = len(ranks)
    lowest = min(label.get_position()[1] for label in artists["labels"])
    ax.set_ylim(lowest - 0.6, 0.2)
    ax.set_xlim(0.5, max(k, math.ceil(max(ranks.values()))) + 0.5)
    ax.set_xticks(range(1, int(ax.get_xlim()[1]) + 1))
    ax.tick_params(axis="x", labelsize=8)
    _cd_bar(ax, min(ranks.values()), float(cd))
    return artists


def _cd_bar(ax, start: float, cd: float) -> None:
    """The scale bar of length cd from the best rank, CD_BAR_PT above the rank axis (above its
    tick labels, whatever the panel's height: scikit-posthocs puts it 0.65 data units above the
    axis, on the tick labels of a short panel)."""
    above = offset_copy(ax.transData, ax.figure, y=CD_BAR_PT, units="points")
    ax.plot([start, start + cd], [0, 0], color="black", lw=1.5, transform=above, clip_on=False)
    label = offset_copy(ax.transData, ax.figure, y=CD_BAR_PT + 2, units="points")
    ax.text(start + cd / 2, 0, f"CD = {format_value(cd, 'n3', 'mpl')}", ha="center",
            va="bottom", fontsize=8, transform=label)  # fmt: skip


def fanned_positions(ranks: np.ndarray, gap: float) -> np.ndarray:
    """Positions x (same order as ranks) with |x_i - x_j| >= gap for every pair, closest to the
    ranks in least squares: with the ranks sorted, y_i = x_i - i * gap must be non-decreasing,
    so y is the isotonic regression of r_i - i * gap (a tie keeps its input order)."""
    ranks = np.asarray(ranks, dtype=float)
    order = np.argsort(ranks, kind="stable")
    steps = np.arange(ranks.size) * gap
    fitted = isotonic_regression(ranks[order] - steps).x + steps
    out = np.empty_like(fitted)
    out[order] = fitted
    return out


def _points_per_unit(ax) -> float:
    """Points per rank unit on ax's x axis as currently laid out."""
    width_pt = ax.get_position().width * ax.figure.get_figwidth() * 72.0
    low, high = ax.get_xlim()
    return width_pt / (high - low)


def fan_out(ax, artists: dict, gap_pt: float = FAN_GAP_PT) -> None:
    """Move each solver's elbow, marker and crossbar joints of one drawn panel (draw_cd's
    artists) to :func:`fanned_positions` gap_pt apart, the marker FAN_DROP rows below the axis
    on a slanted segment from its exact rank, and its label beside the outermost line."""
    elbows, markers, labels = artists["elbows"], artists["markers"], artists["labels"]
    ranks = np.array([elbow.get_xdata()[-1] for elbow in elbows], dtype=float)
    unit = _points_per_unit(ax)
    fanned = fanned_positions(ranks, gap_pt / unit)
    margin = LABEL_MARGIN_PT / unit
    left = [i for i, label in enumerate(labels) if label.get_ha() == "right"]
    right = [i for i, label in enumerate(labels) if label.get_ha() != "right"]
    for side, sign in ((left, -1.0), (right, 1.0)):
        if not side:
            continue
        edge = min(fanned[side]) if sign < 0 else max(fanned[side])
        for i in side:
            x_label = edge + sign * margin
            y_label = elbows[i].get_ydata()[0]
            elbows[i].set_data([x_label, fanned[i], fanned[i], ranks[i]],
                               [y_label, y_label, -FAN_DROP, 0.0])  # fmt: skip
            markers[i].set_offsets([[fanned[i], -FAN_DROP]])
            labels[i].set_x(x_label)
    bars = [line for lines in artists["crossbars"] for line in lines]
    # a crossbar's joints are ranks: kept for the next layout; a tied rank has several lines
    joints = artists.setdefault("crossbar_ranks", [list(line.get_xdata()) for line in bars])
    for line, at in zip(bars, joints, strict=True):
        x = sorted(fanned[np.isin(ranks, at)])
        line.set_data(x, [line.get_ydata()[0]] * len(x))


def _panels_crowd(fig) -> bool:
    """True when a text of one panel comes within PANEL_GAP_PT of another panel's."""
    from ikbench.rendering.legibility import problems

    found = problems(fig, tolerance_pt=-PANEL_GAP_PT)
    return any(p.other is not None and p.first.owner != p.other.owner for p in found)


def _lay_out(fig, drawn: list, w_pad: float) -> None:
    """tight_layout and fan_out, twice: the labels sit at rank positions, so they move with the
    panels' widths, and the fanned positions with the labels."""
    for _ in range(2):
        fig.tight_layout(w_pad=w_pad)
        for ax, artists in drawn:
            fan_out(ax, artists)


def cd_figure(panels: list[tuple[str, dict[str, float], float]], n_cols: int):
    """Grid of CD diagrams; panels are (title, mean ranks, cd) in row-major order. Each row of
    the figure is as tall as its rows of labels and crossbars need at ROW_PT apiece; the lines
    of close ranks fanned out (:func:`fan_out`) and the panels spaced so that no two panels'
    labels come within PANEL_GAP_PT."""
    n_cols = max(n_cols, 1)
    n_rows = max(math.ceil(len(panels) / n_cols), 1)
    width, _ = print_size(n_cols, n_rows)
    fig, axes = plt.subplots(n_rows, n_cols, figsize=(width, 1.0), squeeze=False)
    units = [1.0] * n_rows
    drawn = []
    for index, ax in enumerate(axes.flat):
        if index < len(panels):
            title, ranks, cd = panels[index]
            artists = draw_cd(ax, ranks, cd, title)
            if artists:
                drawn.append((ax, artists))
                low, high = ax.get_ylim()
                units[index // n_cols] = max(units[index // n_cols], high - low)
        else:
            ax.axis("off")
    fig.set_size_inches(width, sum(u * ROW_PT + PANEL_EXTRA_PT for u in units) / 72.0)
    for w_pad in (1.08, 2.0, 3.0, 4.0):  # tight_layout's default first, then wider
        _lay_out(fig, drawn, w_pad)
        if not _panels_crowd(fig):
            break
    return fig
