"""All report figures of one study: built from the registry
(ikbench.report.figures.figure_registry.FIGURES) and written as PNG (for the HTML) and PDF (for the
LaTeX)."""

from __future__ import annotations

import logging
import os
from collections.abc import Mapping
from pathlib import Path

from ikbench.rendering.figure_style import save_figure
from ikbench.report.figures.figure_registry import FIGURES, figure_context
from ikbench.report.inputs import Inputs, load_inputs

__all__ = ["build_figures", "write_figures", "run"]

log = logging.getLogger(__name__)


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


def run(spec: Mapping, inputs: Mapping, outputs: Mapping) -> None:
    """Rule figures: every report figure of the paper study as PNG and PDF ->
    results/figures/ (Agg backend, in a process of its own: pyplot is not thread-safe). spec:
    the config sections the figures read plus ``ecdf_targets``; inputs: runs, curves, lm,
    trajectory (or None), stats; outputs: png, pdf (written into their folder)."""
    config = {k: v for k, v in spec.items() if k != "ecdf_targets"}
    outdir = Path(outputs["png"][0]).parent
    for path in write_figures(config, outdir, inputs["runs"], inputs["curves"], inputs["lm"],
                              inputs["trajectory"], list(inputs["stats"]),
                              list(spec["ecdf_targets"])):  # fmt: skip
        log.info("wrote %s", path)
