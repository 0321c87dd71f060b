"""Shared figure conventions: the Agg backend, one colour per solver, PNG + PDF output."""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.ticker import LogLocator, NullFormatter

from ikbench.paper.numbers import paper_solvers
from ikbench.storage.atomic import atomic_output

__all__ = ["solver_color", "solver_linestyle", "save_figure", "plt", "empty_panel", "PNG_DPI",
           "TEXT_WIDTH_IN", "MIN_FONT_PT", "print_size", "decade_axis"]  # fmt: skip

PNG_DPI = 150
TEXT_WIDTH_IN = 6.69  # the report's text column: A4 less 2 cm margins (17 cm)
MIN_FONT_PT = 8.0  # every figure text at least this large when printed at the column width
plt.rcParams.update({
    "font.size": 9.0, "axes.titlesize": 9.0, "axes.labelsize": 9.0, "xtick.labelsize": 8.0,
    "ytick.labelsize": 8.0, "legend.fontsize": 8.0, "figure.titlesize": 9.0,
})  # fmt: skip


def print_size(n_cols: int, n_rows: int, aspect: float = 0.75,
               max_height: float = 8.4) -> tuple[float, float]:  # fmt: skip
    """(width, height) in inches of a grid of n_cols x n_rows panels at the text-column width
    (panel height = aspect x panel width, the whole at most max_height), so that the figure
    prints at scale 1 and its font sizes are the printed ones."""
    panel = TEXT_WIDTH_IN / max(n_cols, 1)
    return TEXT_WIDTH_IN, min(aspect * panel * max(n_rows, 1), max_height)


_PALETTE = plt.get_cmap("tab10").colors
_EXTRA: dict[str, int] = {}


def _solver_index(solver: str) -> int:
    """A solver's stable place: the paper's five first, others after them in order of use."""
    order = paper_solvers()
    if solver in order:
        return order.index(solver)
    return _EXTRA.setdefault(solver, len(order) + len(_EXTRA))


def solver_color(solver: str):
    """A stable colour per solver: the paper's five first, others after them."""
    return _PALETTE[_solver_index(solver) % len(_PALETTE)]


# GWO, GA, JADE, ALO, PSO: JADE, whose curves run apart from the others, keeps a solid line
_DASHES = ["-", (0, (4.0, 1.5)), "-", (0, (5.0, 1.5, 1.0, 1.5)), (0, (1.0, 1.2))]


def solver_linestyle(solver: str):
    """A stable dash pattern per solver (same order as :func:`solver_color`), so that curves
    drawn on top of each other still show which are there."""
    return _DASHES[_solver_index(solver) % len(_DASHES)]


def save_figure(fig, outdir: str | Path, stem: str) -> list[Path]:
    """Write outdir/<stem>.png and .pdf, close the figure, return the paths. The PDF carries no
    creation date, so the same figure gives the same bytes on every run."""
    outdir = Path(outdir)
    outdir.mkdir(parents=True, exist_ok=True)
    paths = [outdir / f"{stem}.png", outdir / f"{stem}.pdf"]
    options = ({"dpi": PNG_DPI}, {"metadata": {"CreationDate": None}})
    for path, option in zip(paths, options, strict=True):
        with atomic_output(path) as tmp:
            fig.savefig(tmp, bbox_inches="tight", **option)
    plt.close(fig)
    return paths


def decade_axis(ax, values=None) -> None:
    """A log y axis from the decade at or below min(values) to the one at or above max(values)
    (values: the y data limits when None), ticks and labels at decades only (so at least two,
    however narrow the data: minor labels such as 3x10^-1 and 4x10^-1 collide); beyond six
    decades, labels every ceil(span / 5) decades, so a short panel keeps them apart."""
    values = np.asarray(ax.dataLim.intervaly if values is None else values, dtype=float)
    values = values[np.isfinite(values) & (values > 0)]
    ax.set_yscale("log")
    if values.size:
        low, high = np.floor(np.log10(values.min())), np.ceil(np.log10(values.max()))
        ax.set_ylim(10.0**low, 10.0 ** max(high, low + 1))
    ax.yaxis.set_major_locator(LogLocator(base=10.0, subs=(1.0,), numticks=12))
    ax.yaxis.set_minor_locator(LogLocator(base=10.0, subs=np.arange(2, 10), numticks=12))
    ax.yaxis.set_minor_formatter(NullFormatter())
    span = np.log10(ax.get_ylim()[1] / ax.get_ylim()[0])
    if values.size and span > 6:  # labels every `step` decades: at most ~6 of them
        step = int(np.ceil(span / 5))
        ax.yaxis.set_major_locator(LogLocator(base=10.0**step, numticks=12))


def empty_panel(ax, text: str = "no data") -> None:
    """Mark a panel that has nothing to show (a missing solver, pose or input)."""
    write = getattr(ax, "text2D", ax.text)  # 3D axes take (x, y, z, s) in text()
    write(0.5, 0.5, text, ha="center", va="center", transform=ax.transAxes, color="0.5")
    ax.set_xticks([])
    ax.set_yticks([])
