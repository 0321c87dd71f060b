"""Critical-difference diagram (Demsar 2006) drawn from the mean ranks and the Nemenyi CD.

Hand-written because no dependency of the project draws one: matplotlib has none, and the
libraries that do (scikit-posthocs' critical_difference_diagram, autorank's plot_stats, Orange)
are not dependencies and are not added for one figure. The drawing is the standard one: the
rank axis with rank 1 (best) on the left, each solver's mean rank marked and labelled, a bar of
length CD for scale, and thick bars joining every maximal group of solvers whose mean ranks lie
within CD of each other (not significantly different by the Nemenyi test).
"""

from __future__ import annotations

import math

import numpy as np

from ikbench.analysis.figures.style import empty_panel, plt, print_size
from ikbench.analysis.formatting import format_value

__all__ = ["cliques", "draw_cd", "cd_figure"]


def cliques(ranks: dict[str, float], cd: float) -> list[list[str]]:
    """Maximal runs of rank-ordered solvers whose mean-rank range is below cd (>= 2 members)."""
    items = sorted(ranks.items(), key=lambda kv: (kv[1], kv[0]))
    groups: list[list[str]] = []
    for i in range(len(items)):
        j = i
        while j + 1 < len(items) and items[j + 1][1] - items[i][1] < cd:
            j += 1
        if j > i:
            members = [name for name, _ in items[i : j + 1]]
            if not any(set(members) <= set(g) for g in groups):
                groups.append(members)
    return groups


def draw_cd(ax, ranks: dict[str, float], cd: float, title: str = "") -> None:
    """Draw one CD diagram on ax (an empty panel if the ranks or cd are undefined)."""
    ranks = {k: v for k, v in ranks.items() if np.isfinite(v)}
    ax.set_title(title, fontsize=9)
    if len(ranks) < 2 or not np.isfinite(cd):
        empty_panel(ax, "ranks or CD undefined")
        return
    k = len(ranks)
    ordered = sorted(ranks.items(), key=lambda kv: (kv[1], kv[0]))
    groups = cliques(ranks, cd)
    lo, hi = 1.0, float(max(k, math.ceil(max(ranks.values()))))
    ax.plot([lo, hi], [0, 0], color="black", lw=1)
    for tick in range(int(lo), int(hi) + 1):
        ax.plot([tick, tick], [0, 0.08], color="black", lw=1)
        ax.text(tick, 0.14, str(tick), ha="center", va="bottom", fontsize=8)
    ax.plot([lo, lo + cd], [0.55, 0.55], color="black", lw=1.5)
    for end in (lo, lo + cd):
        ax.plot([end, end], [0.5, 0.6], color="black", lw=1)
    cd_text = f"CD = {format_value(cd, 'n3', 'mpl')}"
    ax.text(lo + cd / 2, 0.62, cd_text, ha="center", va="bottom", fontsize=8)
    bar_gap = 0.18
    first_label = -(0.35 + bar_gap * len(groups))
    half = math.ceil(k / 2)
    for m, (name, rank) in enumerate(ordered):
        left = m < half
        row = m if left else k - 1 - m
        y = first_label - 0.3 * row
        x_text = lo - 0.25 if left else hi + 0.25
        ax.plot([rank, rank, x_text], [0, y, y], color="0.25", lw=0.8)
        label = f"{name} ({format_value(rank, 'n3', 'mpl')})"
        ax.text(x_text - 0.05 if left else x_text + 0.05, y, label,
                ha="right" if left else "left", va="center", fontsize=8)  # fmt: skip
    for g, members in enumerate(groups):
        y = -0.2 - bar_gap * g
        xs = [ranks[name] for name in members]
        ax.plot([min(xs) - 0.03, max(xs) + 0.03], [y, y], color="black", lw=3.0)
    ax.set_xlim(lo - 1.6, hi + 1.6)
    ax.set_ylim(first_label - 0.3 * half - 0.1, 0.9)
    ax.axis("off")


def cd_figure(panels: list[tuple[str, dict[str, float], float]], n_cols: int):
    """Grid of CD diagrams; panels are (title, mean ranks, cd) in row-major order."""
    n_cols = max(n_cols, 1)
    n_rows = max(math.ceil(len(panels) / n_cols), 1)
    size = print_size(n_cols, n_rows, 0.62)
    fig, axes = plt.subplots(n_rows, n_cols, figsize=size, squeeze=False)
    for index, ax in enumerate(axes.flat):
        if index < len(panels):
            title, ranks, cd = panels[index]
            draw_cd(ax, ranks, cd, title)
        else:
            ax.axis("off")
    fig.tight_layout()
    return fig
