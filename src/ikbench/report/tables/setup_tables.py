"""Tables 2-4: the set-up of the study (DH table, hyperparameters, target poses)."""

from __future__ import annotations

import json

import numpy as np
import pandas as pd
from scipy.spatial.transform import Rotation

from ikbench.kinematics.pose import poses_from_config
from ikbench.paper.numbers import caption, load_paper, pose_label
from ikbench.rendering.formatting import format_value
from ikbench.rendering.table_model import Table
from ikbench.report.inputs import Inputs
from ikbench.report.tables.compare import POSE, Key, Metric, compare

__all__ = [
    "dh_table",
    "chain_joint_table",
    "hyperparameter_table",
    "poses_table",
    "matrix_text",
    "rotvec_angle_deg",
]


def matrix_text(R, digits: int = 4) -> str:
    """A 3x3 matrix as 'r11 r12 r13; r21 ...' (rounded; -0 shown as 0)."""
    rows = np.round(np.asarray(R, dtype=float), digits) + 0.0
    return "; ".join(" ".join(format_value(v, "g4") for v in row) for row in rows)


def rotvec_angle_deg(ours, paper) -> float:
    """Geodesic angle (deg) between two rotations given as rotation vectors in degrees (a
    rotation by 180 deg has two opposite vectors; they are the same rotation)."""
    a = Rotation.from_rotvec(np.radians(np.asarray(ours, dtype=float)))
    b = Rotation.from_rotvec(np.radians(np.asarray(paper, dtype=float)))
    return float(np.degrees((a.inv() * b).magnitude()))


def chain_joint_table(inputs: Inputs, number: str) -> Table:
    """Table 2 for a URDF robot: each movable joint of the chain, its type, axis, fixed origin
    before it (position, m; rotation vector, deg) and limits (deg, or m for a prismatic one)."""
    robot = inputs.robot()
    records = []
    for k, name in enumerate(robot.joint_names):
        prismatic = bool(robot.prismatic[k])
        scale = 1.0 if prismatic else 180.0 / np.pi
        origin = robot.origins[k]
        records.append(
            {"joint": k + 1, "name": name, "type": "prismatic" if prismatic else "revolute",
             "axis": robot.axes[k].tolist(), "xyz": origin[:3, 3].tolist(),
             "rotvec": np.degrees(Rotation.from_matrix(origin[:3, :3]).as_rotvec()).tolist(),
             "lower": float(robot.lower[k]) * scale, "upper": float(robot.upper[k]) * scale}
        )  # fmt: skip
    metrics = [
        Metric("name", "URDF joint", "s", paper=False),
        Metric("type", "type", "s", paper=False),
        Metric("axis", "axis", "vec3", paper=False),
        Metric("xyz", "origin p (m)", "vec4", paper=False),
        Metric("rotvec", "origin axis-angle (deg)", "vec3", paper=False),
        Metric("lower", "lower limit", "g4", paper=False),
        Metric("upper", "upper limit", "g4", paper=False),
    ]
    frame, columns = compare(pd.DataFrame(records), None, [Key("joint", "i", "d")], metrics)
    tip = robot.tip
    return Table(
        number,
        f"{robot.name}: the joints of its URDF chain from {robot.base_link} to {robot.tip_link} "
        "(fixed joints folded into the next joint's origin).",
        frame,
        columns,
        notes=[
            f"Source: {inputs.config['robot']['urdf']}. Origin: the fixed transform before the "
            "joint (from the previous joint's frame); limits in deg (m for a prismatic joint). "
            f"Tip transform after the last joint: p = {np.round(tip[:3, 3], 4).tolist()} m.",
            "Not applicable: a DH table; this chain is read from its URDF.",
        ],
    )


def dh_table(inputs: Inputs, number: str) -> Table:
    """Table 2: our DH parameters (config) beside the paper's; a URDF robot's chain joints
    (:func:`chain_joint_table`)."""
    if "dh" not in inputs.config["robot"]:
        return chain_joint_table(inputs, number)
    dh = inputs.config["robot"]["dh"]
    paper = load_paper()["robot"]
    n = len(dh["a"])
    ours = pd.DataFrame(
        {"joint": np.arange(1, n + 1), "a": dh["a"], "alpha": dh["alpha"], "d": dh["d"]}
    )
    theirs = pd.DataFrame(
        {"joint": np.arange(1, len(paper["a_m"]) + 1), "a": paper["a_m"],
         "alpha": paper["alpha_rad"], "d": paper["d_m"]}
    )  # fmt: skip
    metrics = [
        Metric("a", "a_i (m)", "g5"),
        Metric("alpha", "α_i (rad)", "g4"),
        Metric("d", "d_i (m)", "g5"),
    ]
    frame, columns = compare(ours, theirs, [Key("joint", "i", "d")], metrics)
    frame["theta"] = [f"q{int(i)}" for i in frame["joint"]]
    return Table(
        number,
        f"{inputs.config['robot'].get('name', 'Robot')} standard Denavit-Hartenberg parameters "
        "(θ_i = q_i, every joint revolute): config beside the paper.",
        frame,
        columns,
        paper_caption=caption("table", number),
    )


def _used_hyperparameters(runs: pd.DataFrame) -> dict[str, dict]:
    """solver -> {name: value} from the runs' JSON column; 'varies' if runs disagree."""
    used: dict[str, dict] = {}
    if runs.empty or "hyperparameters" not in runs:
        return used
    for solver, rows in runs.groupby("solver", sort=False):
        values: dict[str, set] = {}
        for text in rows["hyperparameters"].drop_duplicates():
            for name, value in (json.loads(text) or {}).items():
                values.setdefault(name, set()).add(json.dumps(value, sort_keys=True))
        used[solver] = {
            name: json.loads(next(iter(v))) if len(v) == 1 else "varies"
            for name, v in values.items()
        }
    return used


def _scalar(value):
    if isinstance(value, list | dict):
        return json.dumps(value)
    return value


def _arrows(value) -> str:
    """A transcribed value with its ASCII arrow as the report's: "linear 2 -> 0" -> "... 2 → 0"."""
    return str(value).replace("->", "→")


def hyperparameter_table(inputs: Inputs, number: str) -> Table:
    """Table 3: hyperparameters per solver: the paper's, our tuned values, those the runs used."""
    paper = load_paper()["report"]["hyperparameters_as_ours"]
    wording = load_paper()["hyperparameters"]
    used = _used_hyperparameters(inputs.runs)
    notes = [
        "Paper column: the paper's Table 3 in our parameter names ("
        + "; ".join(f"{s}: " + ", ".join(f"{k} {_arrows(v)}" for k, v in p.items() if k != "note")
                    for s, p in wording.items())
        + " as printed)."
    ]  # fmt: skip
    records, paper_records = [], []
    for solver in inputs.solver_rows():
        names = list(dict.fromkeys(
            list(paper.get(solver, {}))
            + list(inputs.tuning.get(solver, {})) + list(used.get(solver, {}))
        ))  # fmt: skip
        for name in names:
            records.append(
                {"solver": solver, "parameter": name,
                 "tuned": _scalar(inputs.tuning.get(solver, {}).get(name)),
                 "used": _scalar(used.get(solver, {}).get(name))}
            )  # fmt: skip
            if name in paper.get(solver, {}):
                paper_records.append(
                    {"solver": solver, "parameter": name, "used": paper[solver][name]}
                )
        if "note" in wording.get(solver, {}):
            notes.append(f"Paper, {solver}: {wording[solver]['note']}.")
    ours = pd.DataFrame(records, columns=["solver", "parameter", "tuned", "used"])
    theirs = pd.DataFrame(paper_records, columns=["solver", "parameter", "used"])
    metrics = [
        Metric("tuned", "tuned (ours)", "g4", paper=False),
        Metric("used", "used in the runs", "g4", diff="auto"),
    ]
    keys = [Key("solver", "Solver"), Key("parameter", "Parameter")]
    frame, columns = compare(ours, theirs, keys, metrics, {"solver": inputs.solver_rows()})
    protocol = load_paper()["protocol"]
    notes.append(
        f"Paper: population N = {protocol['population']}, T_max = {protocol['max_iterations']} "
        "for every solver; the paper's values are those of its wrapper-PSO tuning."
    )
    notes.append("— under 'tuned': no tuning result for this solver (results/tuning/).")
    return Table(
        number,
        "Hyperparameters of the metaheuristics: the paper's, our tuned values and the values the "
        "runs used (from the run table).",
        frame,
        columns,
        notes=notes,
        paper_caption=caption("table", number),
    )


def poses_table(inputs: Inputs, number: str) -> Table:
    """Table 4: target poses: position, rotation matrix and rotation vector (deg)."""
    poses = poses_from_config(inputs.config.get("poses") or {})
    paper = load_paper()["poses"]
    ours = pd.DataFrame(
        [{"pose": name, "label": pose_label(name), "position": pose.position.tolist(),
          "R": matrix_text(pose.rotation), "rotvec": np.degrees(pose.rotvec).tolist()}
         for name, pose in poses.items()],
        columns=["pose", "label", "position", "R", "rotvec"],
    )  # fmt: skip
    theirs = pd.DataFrame(
        [{"pose": name, "position": v["p"], "R": matrix_text(v["R"]),
          "rotvec": v["axis_angle_deg"]} for name, v in paper.items()]
    )  # fmt: skip
    metrics = [
        Metric("position", "p_d (m)", "vec4", diff="norm", scale=1000.0, diff_fmt="n3"),
        Metric("R", "R_d (rows)", "s", diff="same"),
        Metric("rotvec", "axis-angle (deg)", "vec2", diff=rotvec_angle_deg, diff_fmt="n3"),
    ]
    frame, columns = compare(ours, theirs, [POSE], metrics, {"pose": inputs.pose_rows()})
    return Table(
        number,
        "Target end-effector poses: position, rotation matrix and axis-angle vector.",
        frame,
        columns,
        notes=[
            "Δ of p_d: distance in mm; Δ of the axis-angle vector: angle between the two "
            "rotations in degrees (a half-turn has two opposite vectors)."
        ],
        paper_caption=caption("table", number),
        layout="stacked",
    )
