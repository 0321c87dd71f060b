"""Critical-difference diagram (Demsar 2006) from the mean Friedman ranks and the Nemenyi CD,
drawn by scikit-posthocs' ``critical_difference_diagram``.

That function takes a matrix of pairwise p-values and draws a crossbar over every maximal set of
solvers no pair of which is significant. The statistics stage keeps the mean ranks and the
Nemenyi critical difference CD, not pairwise p-values, so :func:`nemenyi_significance` states
the Nemenyi decision as such a matrix: 0 (significant) where two mean ranks differ by CD or
more, 1 where they differ by less. The crossbars then join exactly the maximal runs of
rank-ordered solvers whose mean-rank range is below CD.
"""

from __future__ import annotations

import math

import numpy as np
import pandas as pd
import scikit_posthocs as sp
from matplotlib.transforms import offset_copy

from ikbench.analysis.figures.style import empty_panel, plt, print_size, solver_color
from ikbench.analysis.formatting import format_value

__all__ = ["nemenyi_significance", "draw_cd", "cd_figure"]

CD_BAR_PT = 18.0  # height of the CD scale bar above the rank axis (its tick labels below it)
ROW_PT = 12.0  # one row of labels (8 pt text) or one crossbar level
PANEL_EXTRA_PT = 52.0  # the title, the CD bar and the rank axis's tick labels above a panel
ALPHA = 0.05  # any level in (0, 1): the matrix holds only 0 (significant) and 1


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


def cd_figure(panels: list[tuple[str, dict[str, float], float]], n_cols: int):
    """Grid of CD diagrams; panels are (title, mean ranks, cd) in row-major order. Each row of
    the figure is as tall as its rows of labels and crossbars need at ROW_PT apiece."""
    n_cols = max(n_cols, 1)
    n_rows = max(math.ceil(len(panels) / n_cols), 1)
    width, _ = print_size(n_cols, n_rows)
    fig, axes = plt.subplots(n_rows, n_cols, figsize=(width, 1.0), squeeze=False)
    units = [1.0] * n_rows
    for index, ax in enumerate(axes.flat):
        if index < len(panels):
            title, ranks, cd = panels[index]
            if draw_cd(ax, ranks, cd, title):
                low, high = ax.get_ylim()
                units[index // n_cols] = max(units[index // n_cols], high - low)
        else:
            ax.axis("off")
    fig.set_size_inches(width, sum(u * ROW_PT + PANEL_EXTRA_PT for u in units) / 72.0)
    fig.tight_layout()
    return fig
