"""Table 17: our pose against an independent second forward kinematics of the same joints.

The paper checks its solutions in RoboDK (p1) and on the physical UR3 (p2). Our stand-in for
that check is a second forward kinematics that shares no code with :mod:`ikbench.kinematics.robot`:
the product of exponentials (Lynch & Park, Modern Robotics, eq. 4.14) T(q) = e^[S1]q1 ... e^[S6]q6
M, with the screw axes S_i and home pose M written from the UR geometry (d1, a2, a3, d4, d5, d6 of
the DH table) at q = 0, and each exponential applied as a rotation about a line in space
(scipy's Rotation.from_rotvec). Agreement to rounding means the DH chain, its parameters and
the joint conventions are consistent; it is not a physical measurement.
"""

from __future__ import annotations

import numpy as np
import pandas as pd
from scipy.spatial.transform import Rotation

from ikbench.kinematics.pose import poses_from_config
from ikbench.paper.numbers import caption, load_paper
from ikbench.rendering.table_model import Table, not_applicable
from ikbench.report.inputs import Inputs
from ikbench.report.tables.compare import POSE, Metric, compare
from ikbench.report.tables.joints import no_branch_reason
from ikbench.report.tables.performance import best_runs

__all__ = ["poe_fk", "ur_screws", "fk_check_table"]


def ur_screws(dh: dict) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Axes w (6, 3), points r (6, 3) on the axes and home pose M (4, 4) of a UR arm at q = 0,
    in the base frame (UR structure: a = [0, a2, a3, 0, 0, 0], d = [d1, 0, 0, d4, d5, d6])."""
    _, a2, a3 = dh["a"][0], dh["a"][1], dh["a"][2]
    d1, d4, d5, d6 = dh["d"][0], dh["d"][3], dh["d"][4], dh["d"][5]
    y, z = np.array([0.0, 1.0, 0.0]), np.array([0.0, 0.0, 1.0])
    w = np.array([z, -y, -y, -y, -z, -y])
    r = np.array([
        [0.0, 0.0, 0.0], [0.0, 0.0, d1], [a2, 0.0, d1], [a2 + a3, 0.0, d1],
        [a2 + a3, -d4, d1], [a2 + a3, -d4, d1 - d5],
    ])  # fmt: skip
    M = np.eye(4)
    M[:3, :3] = [[1.0, 0.0, 0.0], [0.0, 0.0, -1.0], [0.0, 1.0, 0.0]]
    M[:3, 3] = [a2 + a3, -(d4 + d6), d1 - d5]
    return w, r, M


def poe_fk(dh: dict, q) -> np.ndarray:
    """Flange pose (4, 4) of joint vector q (6,) rad by the product of exponentials."""
    w, r, M = ur_screws(dh)
    R, p = M[:3, :3].copy(), M[:3, 3].copy()
    for i in reversed(range(len(w))):  # apply e^[S6]q6 first, e^[S1]q1 last
        rot = Rotation.from_rotvec(w[i] * float(q[i])).as_matrix()
        R = rot @ R
        p = rot @ (p - r[i]) + r[i]
    T = np.eye(4)
    T[:3, :3], T[:3, 3] = R, p
    return T


def _rotvec_deg(R) -> list[float]:
    return np.degrees(Rotation.from_matrix(R).as_rotvec()).tolist()


def _gap_deg(Ra, Rb) -> float:
    return float(np.degrees(Rotation.from_matrix(np.asarray(Ra).T @ np.asarray(Rb)).magnitude()))


def fk_check_table(inputs: Inputs, number: str) -> Table:
    """Table 17 for the paper's physical-check solver's best solution per pose."""
    solver = load_paper()["report"]["physical_solver"]
    robot = inputs.robot()
    if no_branch_reason(robot) is not None:
        return not_applicable(
            number,
            f"{solver}'s best solution per pose against an independent second forward kinematics.",
            f"the second forward kinematics (product of exponentials) is written from the UR "
            f"geometry of a DH table; {robot.name} has no UR structure.",
        )
    dh = inputs.config["robot"]["dh"]
    best = best_runs(inputs.runs)
    records = []
    for _, row in best[best["solver"] == solver].iterrows() if not best.empty else []:
        q = np.asarray(row["q"], dtype=float)
        chain, second = robot.fk(q), poe_fk(dh, q)
        records.append(
            {"pose": row["pose"], "p_first": chain[:3, 3].tolist(),
             "r_first": _rotvec_deg(chain[:3, :3]), "p_second": second[:3, 3].tolist(),
             "r_second": _rotvec_deg(second[:3, :3]),
             "gap_mm": 1000.0 * float(np.linalg.norm(chain[:3, 3] - second[:3, 3])),
             "gap_deg": _gap_deg(chain[:3, :3], second[:3, :3])}
        )  # fmt: skip
    ours = pd.DataFrame(records, columns=["pose", "p_first", "r_first", "p_second", "r_second",
                                          "gap_mm", "gap_deg"])  # fmt: skip
    targets = poses_from_config(inputs.config.get("poses") or {})
    paper_records = []
    for pose, v in load_paper()["simulated_vs_physical"].items():
        R1 = Rotation.from_rotvec(np.radians(v["r1"])).as_matrix()
        R2 = Rotation.from_rotvec(np.radians(v["r2"])).as_matrix()
        record = {"pose": pose, "p_first": v["p1"], "r_first": v["r1"], "p_second": v["p2"],
                  "r_second": v["r2"],
                  "gap_mm": 1000.0 * float(np.linalg.norm(np.subtract(v["p1"], v["p2"]))),
                  "gap_deg": _gap_deg(R1, R2)}  # fmt: skip
        q_paper = load_paper()["best_q_deg"].get(pose, {}).get(solver)
        if q_paper is not None and pose in targets:
            ours_of_paper = poe_fk(dh, np.radians(q_paper))
            record["paper_q_mm"] = 1000.0 * float(
                np.linalg.norm(ours_of_paper[:3, 3] - np.asarray(v["p1"]))
            )
        paper_records.append(record)
    paper = pd.DataFrame(paper_records)
    ours["paper_q_mm"] = ours["pose"].map(
        dict(zip(paper["pose"], paper.get("paper_q_mm", []), strict=False))
    )
    paper = paper.drop(columns=["paper_q_mm"], errors="ignore")
    metrics = [
        Metric("p_first", "p, DH chain | paper: RoboDK p1 (m)", "vec5", diff=None),
        Metric("r_first", "axis-angle, DH chain | RoboDK (deg)", "vec3", diff=None),
        Metric("p_second", "p, second FK | paper: physical p2 (m)", "vec5", diff=None),
        Metric("r_second", "axis-angle, second FK | physical (deg)", "vec3", diff=None),
        Metric("gap_mm", "gap (mm)", "n3", diff=None),
        Metric("gap_deg", "gap (deg)", "n3", diff=None),
        Metric("paper_q_mm", "second FK of the paper's q vs its p1 (mm)", "n3", paper=False),
    ]
    frame, columns = compare(ours, paper, [POSE], metrics, {"pose": inputs.pose_rows()})
    return Table(
        number,
        f"{solver}'s best solution per pose: our DH-chain pose against an independent second "
        "forward kinematics (product of exponentials), our stand-in for the paper's RoboDK vs "
        "physical-robot check.",
        frame,
        columns,
        notes=[
            "Ours: both columns are forward kinematics of the same joint vector by two "
            "independent formulations (no robot, no RoboDK); the paper's: RoboDK simulation p1 "
            "against the pose measured on the physical UR3 p2, for its own solution. The last "
            "column applies our second FK to the paper's printed joint vector and compares it "
            "with the paper's RoboDK pose."
        ],
        paper_caption=caption("table", number),
        layout="stacked",
        parts=[
            ("The two poses.", [m.header for m in metrics[:4]]),
            ("Their gap.", [m.header for m in metrics[4:]]),
        ],
    )
