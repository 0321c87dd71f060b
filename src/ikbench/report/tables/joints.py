"""Joint-vector helpers shared by Tables 7, 9, 11, 13 and 20: q in degrees, analytic branches."""

from __future__ import annotations

import numpy as np
import pandas as pd

from ikbench.kinematics.robot import DHRobot
from ikbench.report.tables.compare import Metric

__all__ = [
    "joint_metrics",
    "expand_q_deg",
    "short_branch",
    "branch_of_paper_q",
    "no_branch_reason",
]


def joint_metrics(n: int = 6, paper: bool = True) -> list[Metric]:
    """q1..qn in degrees (6 significant digits), differences (3) wrapped to (-180, 180]."""
    return [
        Metric(f"q{i}", f"q{i} (deg)", "n6", paper=paper, diff="angle", diff_fmt="n3")
        for i in range(1, n + 1)
    ]


def expand_q_deg(
    frame: pd.DataFrame, column: str = "q", n: int = 6, radians: bool = True
) -> pd.DataFrame:
    """Copy of frame with q1..qn (deg) columns from the vector column `column` (rad unless
    radians=False). A missing or short vector gives NaN."""
    frame = frame.copy()
    vectors = [
        np.asarray(v, dtype=float).ravel() if v is not None and np.size(v) else np.full(n, np.nan)
        for v in (frame[column] if column in frame else [None] * len(frame))
    ]
    for i in range(n):
        values = [float(v[i]) if v.size > i else np.nan for v in vectors]
        frame[f"q{i + 1}"] = np.degrees(values) if radians else values
    return frame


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
