"""Joint-vector helpers shared by Tables 7, 9, 11, 13 and 20: each joint in its unit (deg, or mm
for a prismatic joint: :mod:`ikbench.kinematics.units`), the unit in the column header, and the
analytic branches."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import pandas as pd

from ikbench.kinematics.robot import DHRobot
from ikbench.kinematics.units import DISPLAY_UNITS, display_units, to_display
from ikbench.report.tables.compare import Metric

__all__ = [
    "joint_metrics",
    "expand_joints",
    "joint_unit_words",
    "joint_difference_words",
    "short_branch",
    "branch_of_paper_q",
    "no_branch_reason",
]


def joint_metrics(prismatic: Sequence[bool], paper: bool = True) -> list[Metric]:
    """q1..qn, each in its unit with the unit in its header ("q1 (deg)", "q3 (mm)"; 6
    significant digits); differences (3): a revolute joint's wrapped to (-180, 180], a
    prismatic joint's ours minus the paper's."""
    return [
        Metric(f"q{i}", f"q{i} ({unit})", "n6", paper=paper, diff="sub" if p else "angle",
               diff_fmt="n3")
        for i, (p, unit) in enumerate(zip(prismatic, display_units(prismatic), strict=True), 1)
    ]  # fmt: skip


def expand_joints(
    frame: pd.DataFrame, prismatic: Sequence[bool], column: str = "q"
) -> pd.DataFrame:
    """Copy of frame with columns q1..qn (deg, or mm for a prismatic joint) from the vector
    column ``column`` (rad or m; n = len(prismatic)). A missing or short vector gives NaN."""
    frame = frame.copy()
    n = len(prismatic)
    vectors = np.full((len(frame), n), np.nan)
    for row, v in enumerate(frame[column] if column in frame else [None] * len(frame)):
        v = np.asarray(v if v is not None else [], dtype=float).ravel()[:n]
        vectors[row, : v.size] = v
    shown = to_display(prismatic, vectors)
    for i in range(n):
        frame[f"q{i + 1}"] = shown[:, i]
    return frame


def joint_unit_words(prismatic: Sequence[bool]) -> str:
    """The joints' units for a caption: "deg", "mm", or "deg; mm for a prismatic joint"."""
    units = list(dict.fromkeys(display_units(prismatic)))
    if len(units) == 1:
        return units[0]
    return f"{DISPLAY_UNITS[False]}; {DISPLAY_UNITS[True]} for a prismatic joint"


def joint_difference_words(prismatic: Sequence[bool]) -> str:
    """How a joint's Δ is taken, for a note: "(deg)" after "the shorter way round", plus the
    prismatic joints' plain difference (mm) where the chain has one."""
    if not any(prismatic):
        return "the shorter way round (deg)"
    return "the shorter way round for a revolute joint (deg), plain for a prismatic one (mm)"


def short_branch(label) -> str:
    """'shoulder=left,elbow=up,wrist=noflip' -> 'left/up/noflip' ('' stays '')."""
    if not isinstance(label, str) or not label:
        return ""
    return "/".join(part.split("=", 1)[-1] for part in label.split(","))


def no_branch_reason(robot) -> str | None:
    """Why ``robot`` has no analytic branches (no UR closed form), or None when it has them."""
    from ikbench.kinematics.analytic import NotAnalyticError, ur_geometry

    try:
        ur_geometry(robot)
    except NotAnalyticError:
        return (
            f"Branch: not applicable: {getattr(robot, 'name', 'this robot')} has no closed-form "
            "IK (branches are those of the UR arms' eight closed-form solutions)."
        )
    return None


def branch_of_paper_q(robot: DHRobot, T_target: np.ndarray, q_deg) -> str:
    """The analytic branch nearest to a paper joint vector (deg) for target T ('' if none)."""
    from ikbench.kinematics.analytic import branch_if_any

    try:
        label, _ = branch_if_any(robot, T_target, np.radians(np.asarray(q_deg, dtype=float)))
    except ValueError:  # a malformed q: empty cell
        return ""
    return short_branch(label or "")
