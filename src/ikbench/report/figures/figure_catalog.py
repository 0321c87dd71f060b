"""The one list of report figures, as data: stem, the paper's number, title (and the displayed
label of a figure the paper lacks), in the report's order.

Everything that names figures derives from :data:`CATALOG`: the workflow's outputs
(:func:`figure_stems`, read while Snakemake builds the DAG without importing any plotting
code), the report's figure list and :data:`ikbench.report.figures.figure_registry.FIGURES` (the
same entries with their builders).
"""

from __future__ import annotations

from dataclasses import dataclass

__all__ = ["FigureSpec", "CATALOG", "figure_stems"]


@dataclass(frozen=True)
class FigureSpec:
    """A report figure: stem of its files, the paper's number ('' if the paper has none), title."""

    stem: str
    number: str
    title: str
    label: str = ""  # the displayed number of a figure the paper lacks ("S1", ...)
    # drawn from the study's statistics tables: rule figures_stats draws these, so a statistics
    # setting (statistics.alpha) redraws them alone
    stats: bool = False

    @property
    def display_number(self) -> str:
        """'3' for a paper figure, the label ('S1') for a supplementary one."""
        return self.number or self.label

    @property
    def id(self) -> str:
        """HTML id and LaTeX label: 'figure-3', or 'figure-cd' for one the paper lacks."""
        return f"figure-{self.number or self.stem.removeprefix('fig-')}"


CATALOG = [
    FigureSpec("fig-03-histograms", "3", "Histograms of f_pose per solver (rows) and pose "
               "(columns). A solver's row has log x axes in all its panels when its f_pose is "
               "positive in every pose and spans more than three decades in at least one; the "
               "other rows are linear."),
    FigureSpec("fig-04-qq", "4", "Normal Q-Q plots of f_pose per solver and pose."),
    FigureSpec("fig-05-arm-lm", "5", "The arm at the Levenberg-Marquardt solution of each pose "
               "(kinematic render; dashed triad: target frame)."),
    FigureSpec("fig-06-boxplots", "6", "f_pose per solver and pose: box = IQR, line = median, "
               "red triangle = mean, whiskers = minimum and maximum."),
    FigureSpec("fig-convergence", "", "Convergence: median (line) and interquartile range (band) "
               "of the best-so-far f_pose against iteration (top row) and against evaluations "
               "(bottom row); the middle row zooms on the medians against iteration for "
               "f_pose ≥ 0.01, where the top row's curves bunch. One dash pattern per solver: "
               "where two curves coincide, the dashes show both.", "S1"),
    FigureSpec("fig-ecdf", "", "Runtime to target (COCO style): fraction of runs whose "
               "best-so-far f_pose reached each target, against evaluations (targets: config "
               "report.ecdf_targets: position and rotation tolerances, as the f_pose they "
               "imply).", "S2"),
    FigureSpec("fig-cd", "", "Critical-difference diagrams (Nemenyi) of the mean Friedman ranks; "
               "bars join solvers whose mean ranks differ by less than CD (drawn with "
               "scikit-posthocs). Markers of close ranks are spread apart below the axis, each "
               "joined by a slanted line to its exact mean rank on the axis.", "S3", stats=True),
    FigureSpec("fig-07-arm-best", "7", "The arm at each solver's best solution (kinematic render; "
               "dashed triad: target frame; the axes and grid lines of Figure 5, unlabelled)."),
    FigureSpec("fig-08-trajectory", "8", "The arm along the trajectory task: the paper solver's "
               "representative run at each waypoint, with the flange path so far."),
]  # fmt: skip


def figure_stems(stats: bool | None = None) -> list[str]:
    """File stems of every figure (each has .png and .pdf), in the report's order; with
    ``stats`` True or False, of those that are (are not) drawn from the statistics tables."""
    return [spec.stem for spec in CATALOG if stats is None or spec.stats == stats]
