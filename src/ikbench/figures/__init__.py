"""Every report figure as PNG (for the HTML) and PDF (for the LaTeX), in the paper's order.

Paper figures 3-8 plus three it does not have: convergence curves, runtime-to-target ECDFs and
a critical-difference diagram. `write_figures` is the workflow's single entry point.
"""

from __future__ import annotations

import os
from pathlib import Path

from ikbench.figures.arm import best_arms, lm_arms, trajectory_arms
from ikbench.figures.cd_diagram import cd_figure
from ikbench.figures.convergence import convergence_curves, ecdf_figure
from ikbench.figures.distributions import box_plots, histograms, qq_plots
from ikbench.figures.style import FigureSpec, save_figure
from ikbench.figures.targets import ecdf_targets
from ikbench.paper import load_paper, pose_label
from ikbench.pose import poses_from_config
from ikbench.robot import DHRobot
from ikbench.study_results import Inputs, load_inputs
from ikbench.tables.performance import best_runs
from ikbench.tables.trajectory import representative_run
from ikbench.trajectory import waypoint_poses

__all__ = ["FIGURES", "DEFAULT_TARGETS", "build_figures", "write_figures",
           "figure_stems"]  # fmt: skip

FIGURES = [
    FigureSpec("fig-03-histograms", "3", "Histograms of f_pose per solver (rows) and pose "
               "(columns)."),
    FigureSpec("fig-04-qq", "4", "Normal Q-Q plots of f_pose per solver and pose."),
    FigureSpec("fig-05-arm-lm", "5", "The arm at the Levenberg-Marquardt solution of each pose "
               "(kinematic render; dashed triad: target frame)."),
    FigureSpec("fig-06-boxplots", "6", "f_pose per solver and pose: box = IQR, line = median, "
               "red triangle = mean, whiskers = minimum and maximum."),
    FigureSpec("fig-convergence", "", "Convergence: median (line) and interquartile range (band) "
               "of the best-so-far f_pose against iteration and against evaluations.", "S1"),
    FigureSpec("fig-ecdf", "", "Runtime to target (COCO style): fraction of runs whose "
               "best-so-far f_pose reached each target, against evaluations (targets: config "
               "report.ecdf_targets: position and rotation tolerances, as the f_pose they "
               "imply).", "S2"),
    FigureSpec("fig-cd", "", "Critical-difference diagrams (Nemenyi) of the mean Friedman ranks; "
               "bars join solvers whose mean ranks differ by less than CD (drawn by ikbench: no "
               "dependency of the project draws one).", "S3"),
    FigureSpec("fig-07-arm-best", "7", "The arm at each solver's best solution (kinematic render; "
               "dashed triad: target frame)."),
    FigureSpec("fig-08-trajectory", "8", "The arm along the trajectory task: the paper solver's "
               "representative run at each waypoint, with the flange path so far."),
]  # fmt: skip
DEFAULT_TARGETS = None  # None: config report.ecdf_targets, else the schema's default


def figure_stems() -> list[str]:
    """File stems of every figure (each has .png and .pdf)."""
    return [spec.stem for spec in FIGURES]


def _cd_panels(inputs: Inputs, poses: list[str]):
    panels = []
    for metric in ("objective", "time"):
        ranks, friedman = inputs.stat(f"ranks_{metric}"), inputs.stat(f"friedman_{metric}")
        for pose in poses:
            rows = ranks[ranks["pose"] == pose] if not ranks.empty else ranks
            stats = friedman[friedman["pose"] == pose] if not friedman.empty else friedman
            mean_ranks = dict(zip(rows.get("solver", []), rows.get("mean_rank", []), strict=True))
            cd = float(stats["nemenyi_cd"].iloc[0]) if len(stats) else float("nan")
            panels.append((f"{pose_label(pose)}, {metric}", mean_ranks, cd))
    return panels


def build_figures(inputs: Inputs, targets=DEFAULT_TARGETS) -> dict[str, object]:
    """{stem: matplotlib Figure} for every figure. targets: report.ecdf_targets entries
    ([{position_mm, rotation_deg}, ...]; None: the config's, else the schema's default)."""
    if targets is None:
        targets = (inputs.config.get("report") or {}).get("ecdf_targets")
    targets = ecdf_targets(targets)
    robot = DHRobot.from_config(inputs.config["robot"])
    poses, solvers = inputs.poses(), inputs.solvers() or list(load_paper()["report"]["solvers"])
    targets_by_pose = poses_from_config(inputs.config.get("poses") or {})
    waypoints = waypoint_poses(inputs.config.get("trajectory"))
    traj_solver = load_paper()["report"]["trajectory_solver"]
    return {
        "fig-03-histograms": histograms(inputs.runs, solvers, poses),
        "fig-04-qq": qq_plots(inputs.runs, solvers, poses),
        "fig-05-arm-lm": lm_arms(robot, inputs.lm, targets_by_pose, poses),
        "fig-06-boxplots": box_plots(inputs.runs, solvers, poses),
        "fig-convergence": convergence_curves(inputs.curves, solvers, poses),
        "fig-ecdf": ecdf_figure(inputs.curves, solvers, poses, targets),
        "fig-cd": cd_figure(_cd_panels(inputs, poses), len(poses)),
        "fig-07-arm-best": best_arms(
            robot, best_runs(inputs.runs), targets_by_pose, solvers, poses
        ),
        "fig-08-trajectory": trajectory_arms(
            robot, representative_run(inputs, traj_solver), waypoints, traj_solver
        ),
    }


def write_figures(
    config: dict,
    outdir: str | os.PathLike,
    runs: str | os.PathLike | None,
    curves: str | os.PathLike | None = None,
    lm: str | os.PathLike | None = None,
    trajectory: str | os.PathLike | None = None,
    stats=(),
    targets=DEFAULT_TARGETS,
    study: str = "paper",
) -> list[Path]:
    """Load one study's results and write every figure as outdir/<stem>.png and .pdf."""
    inputs = load_inputs(config, runs, curves=curves, lm=lm, trajectory=trajectory, stats=stats,
                         study=study)  # fmt: skip
    paths: list[Path] = []
    for stem, fig in build_figures(inputs, targets).items():
        paths += save_figure(fig, outdir, stem)
    return paths
