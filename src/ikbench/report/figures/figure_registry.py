"""The report figures with their builders: :data:`FIGURES` is the catalog
(:mod:`ikbench.report.figures.figure_catalog`: stem, number, title, in the report's order) with each
figure's builder from :data:`BUILDERS` (keyed by stem). A builder takes the study's results and the
:class:`FigureContext` shared by all figures and returns a matplotlib Figure.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable
from dataclasses import dataclass

from ikbench.kinematics.chain import Chain
from ikbench.kinematics.pose import Pose, poses_from_config, waypoint_poses
from ikbench.kinematics.robot import DHRobot
from ikbench.kinematics.robots import load_robot
from ikbench.paper.numbers import load_paper, pose_label
from ikbench.report.figures.arm import best_arms, lm_arms, trajectory_arms
from ikbench.report.figures.cd_diagram import cd_figure
from ikbench.report.figures.convergence import convergence_curves, ecdf_figure
from ikbench.report.figures.distributions import box_plots, histograms, qq_plots
from ikbench.report.figures.ecdf_targets import Target, ecdf_targets
from ikbench.report.figures.figure_catalog import CATALOG, FigureSpec
from ikbench.report.inputs import Inputs
from ikbench.report.tables.performance import best_runs
from ikbench.report.tables.trajectory_tables import representative_run

__all__ = ["FigureContext", "Figure", "FIGURES", "BUILDERS", "figure_context"]


@dataclass(frozen=True)
class FigureContext:
    """What several figures share: the robot, the study's poses and solvers (report order), the
    configured target poses, the trajectory's waypoints and solver, and the ECDF targets."""

    robot: DHRobot | Chain
    poses: list[str]
    solvers: list[str]
    targets_by_pose: dict[str, Pose]
    waypoints: list[Pose]
    trajectory_solver: str
    ecdf_targets: list[Target]


@dataclass(frozen=True)
class Figure(FigureSpec):
    """A report figure (stem, number, title, label) and its builder(inputs, context)."""

    builder: Callable[[Inputs, FigureContext], object] | None = None

    def build(self, inputs: Inputs, context: FigureContext):
        return self.builder(inputs, context)


def figure_context(inputs: Inputs, targets=None) -> FigureContext:
    """The shared context of one study's figures. targets: report.ecdf_targets entries
    ([{position_mm, rotation_deg}, ...]; None: the config's, else the schema's default)."""
    if targets is None:
        targets = (inputs.config.get("report") or {}).get("ecdf_targets")
    paper = load_paper()["report"]
    return FigureContext(
        robot=load_robot(inputs.config["robot"]),
        poses=inputs.poses(),
        solvers=inputs.solvers() or list(paper["solvers"]),
        targets_by_pose=poses_from_config(inputs.config.get("poses") or {}),
        waypoints=waypoint_poses(inputs.config.get("trajectory")),
        trajectory_solver=paper["trajectory_solver"],
        ecdf_targets=ecdf_targets(targets),
    )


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


def _histograms(inputs: Inputs, c: FigureContext):
    return histograms(inputs.runs, c.solvers, c.poses)


def _qq_plots(inputs: Inputs, c: FigureContext):
    return qq_plots(inputs.runs, c.solvers, c.poses)


def _lm_arms(inputs: Inputs, c: FigureContext):
    return lm_arms(c.robot, inputs.lm, c.targets_by_pose, c.poses)


def _box_plots(inputs: Inputs, c: FigureContext):
    return box_plots(inputs.runs, c.solvers, c.poses)


def _convergence(inputs: Inputs, c: FigureContext):
    return convergence_curves(inputs.curves, c.solvers, c.poses)


def _ecdf(inputs: Inputs, c: FigureContext):
    return ecdf_figure(inputs.curves, c.solvers, c.poses, c.ecdf_targets)


def _cd(inputs: Inputs, c: FigureContext):
    return cd_figure(_cd_panels(inputs, c.poses), len(c.poses))


def _best_arms(inputs: Inputs, c: FigureContext):
    return best_arms(c.robot, best_runs(inputs.runs), c.targets_by_pose, c.solvers, c.poses)


def _trajectory_arms(inputs: Inputs, c: FigureContext):
    run = representative_run(inputs, c.trajectory_solver)
    return trajectory_arms(c.robot, run, c.waypoints, c.trajectory_solver)


BUILDERS = {
    "fig-03-histograms": _histograms,
    "fig-04-qq": _qq_plots,
    "fig-05-arm-lm": _lm_arms,
    "fig-06-boxplots": _box_plots,
    "fig-convergence": _convergence,
    "fig-ecdf": _ecdf,
    "fig-cd": _cd,
    "fig-07-arm-best": _best_arms,
    "fig-08-trajectory": _trajectory_arms,
}

FIGURES = [Figure(**dataclasses.asdict(spec), builder=BUILDERS[spec.stem]) for spec in CATALOG]
