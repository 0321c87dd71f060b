"""Tables 18-20: the sequential trajectory task (waypoints, MSE per waypoint, joint vectors).

The paper runs its trajectory once with GWO. Ours has several runs per solver; the
"representative" run is the paper solver's run with the lowest summed f_pose over the
waypoints, and the MSE table adds the median over all runs of every solver.
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from ikbench.kinematics.pose import waypoint_poses
from ikbench.paper.numbers import caption, load_paper
from ikbench.rendering.formatting import numbers_in_text
from ikbench.rendering.table_model import Table
from ikbench.report.inputs import Inputs
from ikbench.report.tables.compare import Key, Metric, compare
from ikbench.report.tables.joints import (
    expand_joints,
    joint_difference_words,
    joint_metrics,
    joint_unit_words,
)
from ikbench.report.tables.setup_tables import matrix_text

__all__ = ["waypoints_table", "trajectory_mse_table", "trajectory_joints_table",
           "representative_run", "waypoint_names"]  # fmt: skip


def waypoint_names(inputs: Inputs) -> list[str]:
    """Configured waypoint names in order."""
    return [w["name"] for w in (inputs.config.get("trajectory") or {}).get("waypoints", [])]


def _with_index(inputs: Inputs) -> pd.DataFrame:
    """The trajectory rows with a 1-based waypoint number 'index' (from the configured order)."""
    traj = inputs.trajectory
    if traj.empty:
        return pd.DataFrame(columns=["solver", "run", "index", "q", "mse", "f_pose"])
    traj = traj.copy()
    if "waypoint_index" in traj:
        traj["index"] = traj["waypoint_index"].astype(int) + 1
    else:
        order = {name: i + 1 for i, name in enumerate(waypoint_names(inputs))}
        traj["index"] = traj["waypoint"].map(order)
    return traj


def representative_run(inputs: Inputs, solver: str | None = None) -> pd.DataFrame:
    """The waypoint rows of `solver`'s run with the lowest summed f_pose (empty if none)."""
    solver = solver or load_paper()["report"]["trajectory_solver"]
    traj = _with_index(inputs)
    rows = traj[traj["solver"] == solver]
    if rows.empty:
        return rows
    totals = rows.groupby("run")["f_pose"].sum()
    return rows[rows["run"] == totals.idxmin()].sort_values("index").reset_index(drop=True)


def _paper_waypoints() -> list[dict]:
    return list(load_paper()["trajectory"]["waypoints"])


def waypoints_table(inputs: Inputs, number: str) -> Table:
    """Table 18: waypoint positions and rotations, config beside the paper."""
    poses = waypoint_poses(inputs.config.get("trajectory"))
    ours = pd.DataFrame(
        [{"index": i + 1, "name": pose.name, "position": pose.position.tolist(),
          "R": matrix_text(pose.rotation)} for i, pose in enumerate(poses)],
        columns=["index", "name", "position", "R"],
    )  # fmt: skip
    paper = pd.DataFrame(
        [{"index": i + 1, "position": w["p"], "R": matrix_text(w["R"])}
         for i, w in enumerate(_paper_waypoints())]
    )  # fmt: skip
    metrics = [
        Metric("name", "Description", "s", paper=False),
        Metric("position", "p_d (m)", "vec4", diff="norm", scale=1000.0, diff_fmt="n3"),
        Metric("R", "R_d (rows; ours projected onto SO(3))", "s", diff="same"),
    ]
    frame, columns = compare(ours, paper, [Key("index", "Pose", "d")], metrics)
    return Table(
        number,
        "Waypoints of the sequential trajectory task.",
        frame,
        columns,
        notes=[
            "Δ of p_d: distance in mm. Δ of R_d: yes when the two matrices agree at the printed "
            "precision (ours are the printed matrices projected onto the nearest rotation). "
            + _sentence(load_paper()["trajectory"].get("note_R3", ""))
        ],
        paper_caption=caption("table", number),
        layout="stacked",
    )


def _sentence(text: str) -> str:
    """A note from paper.yaml as a sentence: capitalised, ending in a full stop, its numbers
    in the report's format (see :func:`~ikbench.rendering.formatting.numbers_in_text`)."""
    text = numbers_in_text(" ".join(text.split()))
    if not text:
        return ""
    return text[0].upper() + text[1:] + ("" if text.endswith(".") else ".")


def trajectory_mse_table(inputs: Inputs, number: str) -> Table:
    """Table 19: MSE per waypoint: the representative run, the paper solver's median over runs,
    and the median of every other solver."""
    solver = load_paper()["report"]["trajectory_solver"]
    rep = representative_run(inputs, solver)
    traj = _with_index(inputs)
    ours = pd.DataFrame({"index": np.arange(1, len(waypoint_names(inputs)) + 1)})
    ours["name"] = waypoint_names(inputs)
    ours["mse"] = ours["index"].map(dict(zip(rep["index"], rep["mse"], strict=True)))
    medians = traj.groupby(["solver", "index"])["mse"].median() if not traj.empty else pd.Series()
    present = list(dict.fromkeys(traj["solver"])) if not traj.empty else []
    ordered = [s for s in inputs.solver_rows() if s in present] + sorted(
        set(present) - set(inputs.solver_rows())
    )
    solvers = [solver] + [s for s in ordered if s != solver]
    for name in solvers:
        ours[f"median_{name}"] = [medians.get((name, i), np.nan) for i in ours["index"]]
    paper = pd.DataFrame({"index": np.arange(1, len(load_paper()["trajectory"]["mse"]) + 1),
                          "mse": load_paper()["trajectory"]["mse"]})  # fmt: skip
    metrics = [
        Metric("name", "Description", "s", paper=False),
        Metric("mse", f"MSE, {solver} representative run", "n3"),
    ] + [Metric(f"median_{name}", f"median MSE, {name}", "n3", paper=False) for name in solvers]
    frame, columns = compare(ours, paper, [Key("index", "Pose", "d")], metrics)
    runs = traj[traj["solver"] == solver]["run"].nunique() if not traj.empty else 0
    return Table(
        number,
        f"MSE per waypoint of the trajectory task: {solver}'s representative run (lowest summed "
        f"f_pose of its {runs} runs) beside the paper's single run, and each solver's median.",
        frame,
        columns,
        notes=[
            "Paper column: "
            + _sentence(load_paper()["trajectory"].get("note_mse_pose1", ""))
            + f" Ours: the representative run's MSE at each waypoint; its first row comes from "
            f"the trajectory runs, not from the home-pose runs of Table 14, so it need not equal "
            f"Table 14's {solver} home value."
        ],
        paper_caption=caption("table", number),
        parts=[
            (
                f"{solver}'s representative run, beside the paper's.",
                [m.header for m in metrics[:2]],
            ),
            ("Median over the runs of each solver.", [m.header for m in metrics[2:]]),
        ],
    )


def trajectory_joints_table(inputs: Inputs, number: str) -> Table:
    """Table 20: joint vectors (deg; mm for a prismatic joint) of the representative run per
    waypoint (stacked)."""
    solver = load_paper()["report"]["trajectory_solver"]
    prismatic = inputs.robot().chain.prismatic
    n = len(prismatic)
    ours = expand_joints(representative_run(inputs, solver), prismatic)
    if ours.empty:
        ours = pd.DataFrame(columns=["index"] + [f"q{i}" for i in range(1, n + 1)])
    paper_q = load_paper()["trajectory"]["q_deg"] if inputs.paper_robot() else []
    paper = pd.DataFrame(
        [{"index": i + 1, **{f"q{j + 1}": v for j, v in enumerate(q)}}
         for i, q in enumerate(paper_q)], columns=["index"] + [f"q{j}" for j in range(1, n + 1)],
    )  # fmt: skip
    frame, columns = compare(ours, paper, [Key("index", "Pose", "d")], joint_metrics(prismatic))
    return Table(
        number,
        f"Joint vectors of {solver}'s representative trajectory run per waypoint "
        f"({joint_unit_words(prismatic)}).",
        frame,
        columns,
        notes=[f"Δ: ours minus the paper's, {joint_difference_words(prismatic)}."],
        paper_caption=caption("table", number),
        layout="stacked",
    )
