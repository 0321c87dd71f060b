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


def build_figures(inputs: Inputs, targets=None, stems=None) -> dict[str, object]:
    """{stem: matplotlib Figure} for every figure (of ``stems`` only, when given), in the
    registry's order. targets: report.ecdf_targets entries (None: the config's, else the
    schema's default)."""
    context = figure_context(inputs, targets)
    return {figure.stem: figure.build(inputs, context) for figure in FIGURES
            if stems is None or figure.stem in stems}  # fmt: skip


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
    stems=None,
) -> list[Path]:
    """Load one study's results and write every figure (of ``stems``, when given) as
    outdir/<stem>.png and .pdf."""
    inputs = load_inputs(config, runs, curves=curves, lm=lm, trajectory=trajectory, stats=stats,
                         study=study)  # fmt: skip
    paths: list[Path] = []
    for stem, fig in build_figures(inputs, targets, stems).items():
        paths += save_figure(fig, outdir, stem)
    return paths


def run(spec: Mapping, inputs: Mapping, outputs: Mapping) -> None:
    """Rules figures and figures_stats: the report figures of the paper study named by the
    outputs, as PNG and PDF -> results/figures/ (Agg backend, in a process of its own: pyplot
    is not thread-safe). figures draws those that read no statistics table, figures_stats
    those that do (figure_catalog.FigureSpec.stats). spec: the config sections the figures
    read plus ``ecdf_targets``; inputs: runs and, where the rule has them, curves, lm,
    trajectory (or None), stats; outputs: png, pdf (written into their folder)."""
    config = {k: v for k, v in spec.items() if k != "ecdf_targets"}
    outdir = Path(outputs["png"][0]).parent
    stems = [Path(path).stem for path in outputs["png"]]
    for path in write_figures(config, outdir, inputs["runs"], inputs.get("curves"),
                              inputs.get("lm"), inputs.get("trajectory"),
                              list(inputs.get("stats") or ()), list(spec["ecdf_targets"]),
                              stems=stems):  # fmt: skip
        log.info("wrote %s", path)
