"""All report figures of one study: built from the registry
(ikbench.report.figures.figure_registry.FIGURES) and written as PNG (for the HTML) and PDF (for the
LaTeX)."""

from __future__ import annotations

import os
from pathlib import Path

from ikbench.rendering.figure_style import save_figure
from ikbench.report.figures.figure_registry import FIGURES, figure_context
from ikbench.report.inputs import Inputs, load_inputs

__all__ = ["build_figures", "write_figures"]


def build_figures(inputs: Inputs, targets=None) -> dict[str, object]:
    """{stem: matplotlib Figure} for every figure, in the registry's order. targets:
    report.ecdf_targets entries (None: the config's, else the schema's default)."""
    context = figure_context(inputs, targets)
    return {figure.stem: figure.build(inputs, context) for figure in FIGURES}


def write_figures(
    config: dict,
    outdir: str | os.PathLike,
    runs: str | os.PathLike | None,
    curves: str | os.PathLike | None = None,
    lm: str | os.PathLike | None = None,
    trajectory: str | os.PathLike | None = None,
    stats=(),
    targets=None,
    study: str = "paper",
) -> list[Path]:
    """Load one study's results and write every figure as outdir/<stem>.png and .pdf."""
    inputs = load_inputs(config, runs, curves=curves, lm=lm, trajectory=trajectory, stats=stats,
                         study=study)  # fmt: skip
    paths: list[Path] = []
    for stem, fig in build_figures(inputs, targets).items():
        paths += save_figure(fig, outdir, stem)
    return paths
