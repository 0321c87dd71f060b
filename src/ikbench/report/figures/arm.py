"""Figures 5, 7 and 8: 3D renders of the arm (matplotlib 3D).

The arm is drawn as its skeleton: the polyline through the frame origins (a DH table's frames
o_0..o_n, DHRobot.link_transforms; a URDF chain's base, joint frames and tip,
Chain.joint_frames), a marker at each joint, the flange frame as an RGB triad and the target
frame as a dashed triad. The paper shows RoboDK and photographs of the robot; these are
kinematic renders of our solutions.
"""

from __future__ import annotations

import math

import numpy as np
import pandas as pd

from ikbench.kinematics.chain import Chain
from ikbench.kinematics.robot import DHRobot
from ikbench.paper.numbers import pose_label
from ikbench.rendering.figure_style import empty_panel, plt, print_size, solver_color

__all__ = ["draw_arm", "lm_arms", "best_arms", "trajectory_arms"]

TRIAD = 0.08  # m, length of the frame axes drawn
ZOOM = {True: 1.0, False: 1.35}  # labelled panels leave room for their tick and axis labels
Robot = DHRobot | Chain


def _skeleton(robot: Robot, q) -> np.ndarray:
    """Frames (k, 4, 4) the skeleton passes through, base first and flange last."""
    q = np.asarray(q, dtype=float)
    if isinstance(robot, DHRobot):
        return robot.link_transforms(q)
    return np.concatenate([np.eye(4)[None], robot.joint_frames(q)])


def _extent(robot: Robot) -> tuple[float, float]:
    """(half width, height) of an arm panel in m: for a DH table half of sum |a| + sum |d_2..n|
    and that plus |d_1| (the UR arms' working region); for a chain half its reach bound and
    the whole bound above its first joint (a 7-joint arm may point straight up)."""
    if isinstance(robot, DHRobot):
        half = 0.5 * float(np.sum(np.abs(robot.a)) + np.sum(np.abs(robot.d[1:])))
        return half, half + abs(float(robot.d[0]))
    reach = robot.reach()
    return 0.5 * reach, reach + abs(float(robot.origins[0][2, 3]))


def _triad(ax, T: np.ndarray, dashed: bool = False) -> None:
    style = "--" if dashed else "-"
    for axis, color in zip(range(3), ("tab:red", "tab:green", "tab:blue"), strict=True):
        start, end = T[:3, 3], T[:3, 3] + TRIAD * T[:3, axis]
        ax.plot(*np.stack([start, end]).T, style, color=color, lw=1.4 if dashed else 2.0)


def _frame_axes(ax, robot: Robot, labelled: bool = True) -> None:
    """Limits, box and view of an arm panel; tick and axis labels only if labelled (a panel of a
    dense grid keeps its grid lines, which the caption gives the spacing of)."""
    half, height = _extent(robot)
    ax.set_xlim(-half, half)
    ax.set_ylim(-half, half)
    ax.set_zlim(0.0, height)
    ax.set_box_aspect((1.0, 1.0, height / (2 * half)), zoom=ZOOM[labelled])
    for axis in (ax.xaxis, ax.yaxis, ax.zaxis):
        axis.set_major_locator(plt.MaxNLocator(3))
    if labelled:
        ax.tick_params(labelsize=8, pad=-2)
        ax.set_xlabel("x (m)", fontsize=8, labelpad=2)
        ax.set_ylabel("y (m)", fontsize=8, labelpad=2)
    else:
        for axis in (ax.xaxis, ax.yaxis, ax.zaxis):
            axis.set_ticklabels([])
    ax.view_init(elev=22, azim=-60)


def draw_arm(ax, robot: Robot, q, color="tab:blue", target: np.ndarray | None = None,
             labelled: bool = True) -> None:  # fmt: skip
    """Draw the skeleton of `robot` at joint vector q (rad) on a 3D axis (tick and axis labels
    if labelled)."""
    frames = _skeleton(robot, q)
    origins = frames[:, :3, 3]
    ax.plot(*origins.T, "-", color=color, lw=3.5, solid_capstyle="round")
    ax.plot(*origins[:-1].T, "o", color="0.15", mfc="white", mew=1.5, ms=5.5)
    ax.plot([0.0], [0.0], [0.0], "s", color="0.2", ms=8)
    _triad(ax, frames[-1])
    if target is not None:
        _triad(ax, target, dashed=True)
    _frame_axes(ax, robot, labelled)


def _new_axes(n_rows: int, n_cols: int, aspect: float = 1.0):
    fig = plt.figure(figsize=print_size(n_cols, n_rows, aspect))
    axes = [
        [
            fig.add_subplot(n_rows, n_cols, i * n_cols + j + 1, projection="3d")
            for j in range(n_cols)
        ]
        for i in range(n_rows)
    ]
    return fig, axes


def _fill(fig, labelled: bool = True) -> None:
    """Let the 3D panels fill the figure (tight_layout leaves 3D axes small), with room for the
    tick and axis labels of labelled panels."""
    if labelled:
        fig.subplots_adjust(left=0.02, right=0.94, bottom=0.1, top=0.92, wspace=0.2, hspace=0.25)
    else:
        fig.subplots_adjust(left=0.04, right=0.99, bottom=0.0, top=0.97, wspace=0.0, hspace=0.0)


def lm_arms(robot: Robot, lm: pd.DataFrame, targets: dict, poses: list[str]):
    """Figure 5: the arm at the LM solution of each pose."""
    fig, axes = _new_axes(1, max(len(poses), 1))
    for j, pose in enumerate(poses):
        ax = axes[0][j]
        rows = lm[lm["pose"] == pose] if not lm.empty else lm
        if rows.empty:
            empty_panel(ax)
        else:
            target = targets[pose].matrix if pose in targets else None
            draw_arm(ax, robot, rows.iloc[0]["q"], "tab:gray", target)
        ax.set_title(f"({chr(97 + j)}) {pose_label(pose)}", fontsize=9)
    _fill(fig)
    return fig


def best_arms(
    robot: Robot, best: pd.DataFrame, targets: dict, solvers: list[str], poses: list[str]
):
    """Figure 7: the arm at each solver's best solution (rows solvers, columns poses); the
    panels are too small for tick labels: the grid is that of Figures 5 and 8."""
    fig, axes = _new_axes(max(len(solvers), 1), max(len(poses), 1), aspect=0.8)
    for i, solver in enumerate(solvers):
        for j, pose in enumerate(poses):
            ax = axes[i][j]
            rows = (
                best[(best["pose"] == pose) & (best["solver"] == solver)]
                if not best.empty
                else best
            )
            if rows.empty:
                empty_panel(ax)
            else:
                target = targets[pose].matrix if pose in targets else None
                draw_arm(ax, robot, rows.iloc[0]["q"], solver_color(solver), target,
                         labelled=False)  # fmt: skip
            if i == 0:
                ax.set_title(pose_label(pose), fontsize=9)
            if j == 0:
                ax.text2D(0.0, 0.5, solver, transform=ax.transAxes, rotation=90, ha="right",
                          va="center", fontsize=9)  # fmt: skip
    _fill(fig, labelled=False)
    return fig


def trajectory_arms(robot: Robot, run: pd.DataFrame, waypoints: list, solver: str):
    """Figure 8: the arm at each waypoint of one trajectory run, with the flange path so far."""
    n = max(len(waypoints), 1)
    n_cols = min(n, 2)
    fig, grid = _new_axes(math.ceil(n / n_cols), n_cols, aspect=0.8)
    axes = [[ax for row in grid for ax in row]]
    flange = (
        [robot.fk(np.asarray(q, dtype=float))[:3, 3] for q in run["q"]] if not run.empty else []
    )
    for j in range(n):
        ax = axes[0][j]
        if j >= len(run):
            empty_panel(ax)
        else:
            target = waypoints[j].matrix if j < len(waypoints) else None
            draw_arm(ax, robot, run.iloc[j]["q"], solver_color(solver), target)
            path = np.array(flange[: j + 1])
            ax.plot(*path.T, ":", color="0.4", lw=1.0)
        name = waypoints[j].name.replace("_", " ") if j < len(waypoints) else ""
        ax.set_title(f"({chr(97 + j)}) {name}", fontsize=9)
    _fill(fig)
    return fig
