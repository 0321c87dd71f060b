"""The Levenberg-Marquardt baseline of a study (paper Table 7): LM from robot.home on each pose."""

from __future__ import annotations

import logging
import statistics
from collections.abc import Mapping

import pandas as pd

from ikbench.kinematics import pose_error
from ikbench.kinematics.analytic import branch_columns
from ikbench.kinematics.pose import Pose
from ikbench.kinematics.robots import load_robot
from ikbench.paper.pose_sets import read_pose_set
from ikbench.paper.redundancy import solution_distances
from ikbench.solvers import levenberg_marquardt as lm
from ikbench.storage.atomic import write_frame

__all__ = ["LM_COLUMNS", "lm_baseline", "run"]

log = logging.getLogger("ikbench.paper.lm_baseline")

LM_COLUMNS = [
    "study", "pose", "q", "iterations", "residual", "converged", "stop_reason", "time_s",
    "time_first_s", "evaluations", "f_pose", "position_mm", "rotation_deg", "mse", "sigma_min",
    "branch", "ik_distance_rad", "q0", "start_distance", "centre_distance",
]  # fmt: skip


def lm_baseline(spec: Mapping, poses: Mapping[str, Pose]) -> pd.DataFrame:
    """The LM baseline from robot.home on every pose (Table 7): one row per pose; time_s is the
    median of ``timing_repeats`` identical solves (the first solve's time is time_first_s)."""
    robot = load_robot(spec["robot"])
    settings = lm.LMSettings.from_config(spec.get("lm") or {})
    lm.warm_up()
    repeats = int(spec["timing_repeats"])
    rows = []
    for name in spec["poses"]:
        pose = poses[name]
        result = lm.solve_lm(robot, pose, robot.home, settings)
        times = [result.time_s] + [
            lm.solve_lm(robot, pose, robot.home, settings).time_s for _ in range(repeats - 1)
        ]
        T, T_d = robot.fk(result.q), pose.matrix
        branch, distance = branch_columns(robot, pose.matrix, result.q)
        from_start, from_centre = solution_distances(result.q, robot.home, robot.lower,
                                                     robot.upper)  # fmt: skip
        rows.append(
            {
                "study": spec["study"],
                "pose": name,
                "q": [float(x) for x in result.q],
                "iterations": int(result.iterations),
                "residual": float(result.residual),
                "converged": bool(result.converged),
                "stop_reason": str(result.stop_reason),
                "time_s": float(statistics.median(times)),
                "time_first_s": float(times[0]),
                "evaluations": int(result.evaluations),
                "f_pose": float(result.f_pose),
                "position_mm": float(pose_error.translation_mm(T_d[:3, 3], T[:3, 3])),
                "rotation_deg": float(pose_error.rotation_deg(T_d[:3, :3], T[:3, :3])),
                "mse": float(pose_error.mse(T_d, T)),
                "sigma_min": float(robot.sigma_min(result.q)),
                "branch": branch,
                "ik_distance_rad": distance,
                "q0": [float(x) for x in robot.home],
                "start_distance": from_start,
                "centre_distance": from_centre,
            }
        )
        log.info("LM %s: %s in %d iterations, residual %.3g", name, result.stop_reason,
                 result.iterations, result.residual)  # fmt: skip
    return pd.DataFrame(rows, columns=LM_COLUMNS)


def run(spec: Mapping, inputs: Mapping, outputs: Mapping) -> None:
    """Rule lm: the LM baseline (Table 7) on every pose of a study -> {root}/lm.parquet. spec:
    ikbench.paper.specs.lm_spec; inputs["poses"]: the pose set; outputs["lm"]."""
    poses = read_pose_set(inputs["poses"], spec["poses"])
    write_frame(lm_baseline(spec, poses), outputs["lm"])
