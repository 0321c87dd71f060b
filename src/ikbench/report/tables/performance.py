"""Tables 8-14 and 16: per-pose performance summaries, best joint vectors, MSE of the best
solutions and the (simulated) execution error of each solver's best."""

from __future__ import annotations

import numpy as np
import pandas as pd

from ikbench.config import success_limits
from ikbench.kinematics.pose import poses_from_config
from ikbench.kinematics.units import norm_unit
from ikbench.paper.numbers import caption, load_paper, paper_summary, pose_label
from ikbench.rendering.formatting import format_value
from ikbench.rendering.table_model import Table
from ikbench.report.inputs import Inputs
from ikbench.report.tables.compare import POSE, Key, Metric, compare
from ikbench.report.tables.joints import (
    branch_of_paper_q,
    expand_joints,
    joint_difference_words,
    joint_metrics,
    no_branch_reason,
    short_branch,
)

__all__ = [
    "summary_table", "best_joints_table", "mse_table", "execution_error_table", "best_runs",
]  # fmt: skip


def best_runs(runs: pd.DataFrame) -> pd.DataFrame:
    """The run of lowest f_pose per (pose, solver) (first on ties); empty-safe."""
    if runs.empty:
        return runs.copy()
    finite = runs[np.isfinite(runs["f_pose"].astype(float))]
    index = finite.groupby(["pose", "solver"], sort=False)["f_pose"].idxmin()
    return finite.loc[index.to_numpy()].reset_index(drop=True)


def summary_table(inputs: Inputs, number: str, pose: str) -> Table:
    """Tables 8, 10, 12: best, mean, std of f_pose and mean, std of time for one pose, plus
    median, mean evaluations and success rate (1 mm / 1 deg) that the paper does not give."""
    summary = inputs.stat("summary")
    ours = summary[summary["pose"] == pose] if not summary.empty else pd.DataFrame()
    paper = paper_summary(pose)
    metrics = [
        Metric("n", "runs", "d", paper=False),
        Metric("best", "Best f_pose", "n3"),
        Metric("mean", "Mean f_pose", "n3"),
        Metric("std", "Std f_pose", "n3"),
        Metric("median", "Median f_pose", "n3", paper=False),
        Metric("time_mean", "Mean time (s)", "n3"),
        Metric("time_std", "Std time (s)", "n3"),
        Metric("evaluations_mean", "Mean evaluations", "n3", paper=False),
        Metric("success_rate", "Success rate", "pct", paper=False),
    ]
    if ours.empty:
        ours = pd.DataFrame(columns=["solver"] + [m.key for m in metrics])
    frame, columns = compare(
        ours, paper, [Key("solver", "Solver")], metrics, {"solver": inputs.solver_rows()}
    )
    mm, deg = success_limits(inputs.config)
    return Table(
        number,
        f"Performance summary, {pose_label(pose)} (f_pose and wall time per run).",
        frame,
        columns,
        notes=[
            f"Success: position error ≤ {format_value(mm, 'g3')} mm "
            f"and rotation error ≤ {format_value(deg, 'g3')} "
            "deg. Times are wall times of the whole solve call on this machine (the run table "
            "also has the search alone, search_s); the paper's: "
            f"{load_paper()['protocol']['hardware']}."
        ],
        paper_caption=caption("table", number) if number.isdigit() else "",
        parts=[
            (
                "Accuracy: the objective f_pose.",
                ["Best f_pose", "Mean f_pose", "Std f_pose", "Median f_pose"],
            ),
            (
                "Effort: wall time, evaluations and success.",
                ["runs", "Mean time (s)", "Std time (s)", "Mean evaluations", "Success rate"],
            ),
        ],  # fmt: skip
    )


def best_joints_table(inputs: Inputs, number: str, pose: str) -> Table:
    """Tables 9, 11, 13: joint vector (deg; mm for a prismatic joint) of each solver's best run,
    with its analytic branch and f_pose (stacked: ours, paper, Δ)."""
    best = best_runs(inputs.runs)
    ours = best[best["pose"] == pose] if not best.empty else pd.DataFrame(columns=["solver", "q"])
    robot = inputs.robot()
    prismatic = robot.chain.prismatic
    ours = expand_joints(ours, prismatic)
    ours["branch"] = [short_branch(b) for b in ours.get("branch", pd.Series([""] * len(ours)))]
    targets = poses_from_config(inputs.config.get("poses") or {})
    summary = load_paper()["summary"].get(pose, {})
    records = []
    paper_q = load_paper()["best_q_deg"].get(pose, {}) if inputs.paper_robot() else {}
    for solver, q_deg in paper_q.items():
        record = {"solver": solver, **{f"q{i + 1}": v for i, v in enumerate(q_deg)}}
        if pose in targets:
            record["branch"] = branch_of_paper_q(robot, targets[pose].matrix, q_deg)
        record["f_pose"] = summary.get(solver, [np.nan])[0]
        records.append(record)
    metrics = joint_metrics(prismatic) + [
        Metric("branch", "branch", "s", diff="same"),
        Metric("f_pose", "f_pose", "n3"),
    ]
    notes = []
    if robot.is_redundant:  # a pose has infinitely many solutions: which one was found
        metrics += [
            Metric("start_distance", f"‖q − home‖ ({norm_unit(prismatic)})", "n3", paper=False),
            Metric("centre_distance", "limit use", "n3", paper=False),
        ]
        notes.append(
            "‖q − home‖: the solution's distance from the robot's home; limit use: the largest "
            "|q_i − c_i| / h_i over the joints, c the centre and h the half range of the joint "
            "limits (0 at the centre, 1 on a limit)."
        )
    frame, columns = compare(
        ours, pd.DataFrame(records) if records else None, [Key("solver", "Solver")], metrics,
        {"solver": inputs.solver_rows()},
    )  # fmt: skip
    return Table(
        number,
        f"Joint vector of each solver's best run, {pose_label(pose)}, with its analytic branch "
        "(shoulder/elbow/wrist of the nearest exact solution).",
        frame,
        columns,
        notes=[
            f"Δ of a joint: ours minus the paper's, {joint_difference_words(prismatic)}; two "
            "vectors on different branches are different solutions, so their Δ shows the branch, "
            "not an error."
        ]
        + [x for x in [no_branch_reason(robot)] if x]
        + notes,
        paper_caption=caption("table", number) if number.isdigit() else "",
        layout="stacked",
    )


def mse_table(inputs: Inputs, number: str) -> Table:
    """Table 14: MSE (eq. 27) of each solver's best solution, poses side by side."""
    best = best_runs(inputs.runs)
    poses = [p for p in inputs.pose_rows()]
    ours = pd.DataFrame({"solver": inputs.solver_rows()})
    paper = pd.DataFrame({"solver": list(dict.fromkeys(
        s for rows in load_paper()["mse"].values() for s in rows
    ))})  # fmt: skip
    for pose in poses:
        rows = best[best["pose"] == pose] if not best.empty else pd.DataFrame(columns=["solver"])
        ours[pose] = ours["solver"].map(
            dict(zip(rows["solver"], rows.get("mse", []), strict=False))
        )
        paper[pose] = paper["solver"].map(load_paper()["mse"].get(pose, {}))
    metrics = [Metric(pose, pose_label(pose), "n3") for pose in poses]
    frame, columns = compare(
        ours, paper, [Key("solver", "Solver")], metrics, {"solver": inputs.solver_rows()}
    )
    return Table(
        number,
        "Mean squared error of each solver's best solution (the paper's MSE: the mean of the "
        "squared entries of the matrix T_d − T(q)).",
        frame,
        columns,
        paper_caption=caption("table", number),
    )


def execution_error_table(inputs: Inputs, number: str) -> Table:
    """Table 16: position and rotation error of each solver's best solution, by forward
    kinematics (simulated); the paper's row is GWO's error measured on the physical UR3."""
    best = best_runs(inputs.runs)
    columns = ["pose", "solver", "position_mm", "rotation_deg"]
    ours = best[columns] if not best.empty else pd.DataFrame(columns=columns)
    solver = load_paper()["report"]["physical_solver"]
    paper = pd.DataFrame(
        [{"pose": pose, "solver": solver, "position_mm": v["translation_mm"],
          "rotation_deg": v["rotation_deg"]}
         for pose, v in load_paper()["execution_error_gwo"].items()]
    )  # fmt: skip
    metrics = [
        Metric("position_mm", "Translation error (mm)", "n3"),
        Metric("rotation_deg", "Rotation error (deg)", "n3"),
    ]
    keys = [POSE, Key("solver", "Solver")]
    orders = {"pose": inputs.pose_rows(), "solver": inputs.solver_rows()}
    frame, cols = compare(ours, paper, keys, metrics, orders)
    return Table(
        number,
        "Execution error of each solver's best solution: SIMULATED (forward kinematics of the "
        "solution, no robot), beside the paper's error measured on the physical UR3.",
        frame,
        cols,
        notes=[
            f"The paper reports {solver} only, measured on the physical robot; ours is the "
            "kinematic error of the solution itself, which the paper's physical error "
            "contains (its solution's own error dominates it)."
        ],
        paper_caption=caption("table", number),
    )
