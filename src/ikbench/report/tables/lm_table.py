"""Table 7: the Levenberg-Marquardt baseline per pose (joints, iterations, residual, time)."""

from __future__ import annotations

import pandas as pd

from ikbench.kinematics.pose import poses_from_config
from ikbench.paper.numbers import caption, load_paper
from ikbench.rendering.table_model import Table
from ikbench.report.inputs import Inputs
from ikbench.report.tables.compare import POSE, Metric, compare
from ikbench.report.tables.joints import (
    branch_of_paper_q,
    expand_joints,
    joint_difference_words,
    joint_metrics,
    joint_unit_words,
    no_branch_reason,
    short_branch,
)

__all__ = ["lm_table"]


def lm_table(inputs: Inputs, number: str) -> Table:
    """Table 7 (stacked: ours, paper, Δ per pose)."""
    lm = inputs.lm
    if lm.empty:
        lm = pd.DataFrame(columns=["pose", "q", "iterations", "residual", "time_s", "branch"])
    robot = inputs.robot()
    n, prismatic = robot.n_joints, robot.chain.prismatic
    ours = expand_joints(lm, prismatic)
    ours["branch"] = [short_branch(b) for b in ours.get("branch", pd.Series([""] * len(ours)))]
    targets = poses_from_config(inputs.config.get("poses") or {})
    records = []
    paper_results = load_paper()["lm"]["results"] if inputs.paper_robot() else {}
    for pose, result in paper_results.items():
        record = {"pose": pose, "iterations": result["iterations"],
                  "residual": result["residual"], "time_s": result["time_s"]}  # fmt: skip
        record.update({f"q{i + 1}": v for i, v in enumerate(result["q_deg"])})
        if pose in targets:
            record["branch"] = branch_of_paper_q(robot, targets[pose].matrix, result["q_deg"])
        records.append(record)
    paper = pd.DataFrame(records) if records else None  # None: no paper values (another robot)
    metrics = joint_metrics(prismatic) + [
        Metric("iterations", "iterations", "d"),
        Metric("residual", "residual", "n3", diff=None),
        Metric("time_s", "time (s)", "n3"),
        Metric("branch", "branch", "s", diff="same"),
    ]
    frame, columns = compare(ours, paper, [POSE], metrics, {"pose": inputs.pose_rows()})
    return Table(
        number,
        f"Levenberg-Marquardt solution per pose: joint vector ({joint_unit_words(prismatic)}), "
        "iterations, final residual and time, with the analytic branch nearest to the solution.",
        frame,
        columns,
        notes=[
            f"Δ of a joint: ours minus the paper's, {joint_difference_words(prismatic)}. The "
            "paper's branch is that of the exact solution nearest to its printed joint vector. "
            f"Times come from different machines (the paper: "
            f"{load_paper()['protocol']['hardware']})."
        ]
        + [x for x in [no_branch_reason(robot)] if x],
        paper_caption=caption("table", number),
        layout="stacked",
        parts=[
            ("The joint vector.", [m.header for m in metrics[:n]]),
            ("Its cost and branch.", [m.header for m in metrics[n:]]),
        ],
    )
