"""The league's query table: every target pose, in the order of :mod:`ikbench.league.settings`.

One table per robot. Sets: "paper" (configured poses, ``pose_runs`` runs each), "workspace" (a
generated study's pose set, :func:`ikbench.paper.pose_sets.build_pose_set`, ``pose_runs`` runs
each) and "random": query i is ``q_i ~ U(lower, upper)`` drawn from
``seeding.run_generator(master_seed, "league/<robot name>/random", i)`` and the target FK(q_i)
(reachable by construction; pose name r00000, ...). A query's own draw depends on the robot's
name and i only (not on the order or number of robots), so a longer random set extends a
shorter one. Columns: ``set``, ``pose``,
``run``, ``position`` (3,), ``rotation`` (9,) row-major, ``q_true`` (n,) rad (empty for the
configured and workspace poses). Solvers never see ``q_true``.
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np
import pandas as pd

from ikbench.kinematics.chain import Chain
from ikbench.kinematics.pose import Pose, poses_from_config
from ikbench.kinematics.robot import DHRobot
from ikbench.kinematics.robots import load_robot
from ikbench.solvers import seeding
from ikbench.storage.atomic import write_frame

__all__ = [
    "RANDOM", "PAPER_SET", "WORKSPACE_SET", "QUERY_COLUMNS", "random_key", "random_configuration",
    "build_queries", "query_poses", "run"]  # fmt: skip

RANDOM, PAPER_SET, WORKSPACE_SET = "random", "paper", "workspace"

QUERY_COLUMNS = ["set", "pose", "run", "position", "rotation", "q_true"]


def random_key(robot_name: str) -> str:
    """The stream name of a robot's random queries."""
    return f"league/{robot_name}/random"


def random_configuration(robot: DHRobot | Chain, master_seed: int, i: int) -> np.ndarray:
    """q_i (n,) rad, uniform within the joint limits, from its own stream (keyed by the robot's
    name)."""
    rng = seeding.run_generator(master_seed, random_key(str(robot.name)), i)
    lower, upper = np.asarray(robot.lower), np.asarray(robot.upper)
    return lower + (upper - lower) * rng.random(robot.n_joints)


def _rows(set_name: str, poses: Mapping[str, Pose], runs: int) -> list[dict]:
    return [
        {"set": set_name, "pose": name, "run": run, "position": pose.position.tolist(),
         "rotation": pose.rotation.ravel().tolist(), "q_true": []}
        for name, pose in poses.items()
        for run in range(runs)
    ]  # fmt: skip


def build_queries(spec: Mapping) -> pd.DataFrame:
    """The query table of :func:`ikbench.league.settings.queries_spec` (module docstring)."""
    from ikbench.paper.pose_sets import build_pose_set

    robot = load_robot(spec["robot"])
    runs = int(spec["pose_runs"])
    rows = _rows(PAPER_SET, poses_from_config(spec["poses"]), runs)
    if spec.get("workspace") is not None:
        records = build_pose_set(spec["workspace"])
        rows += _rows(WORKSPACE_SET, {r.pose.name: r.pose for r in records}, runs)
    width = max(5, len(str(int(spec["random_queries"]) - 1)))
    for i in range(int(spec["random_queries"])):
        q = random_configuration(robot, int(spec["master_seed"]), i)
        T = robot.fk(q)
        rows.append({"set": RANDOM, "pose": f"r{i:0{width}d}", "run": 0,
                     "position": T[:3, 3].tolist(), "rotation": T[:3, :3].ravel().tolist(),
                     "q_true": q.tolist()})  # fmt: skip
    return pd.DataFrame.from_records(rows, columns=QUERY_COLUMNS)


def query_poses(queries: pd.DataFrame) -> list[Pose]:
    """The target Pose of every row (name = the query's pose name)."""
    return [
        Pose.from_matrix(row.pose, np.asarray(row.position), np.asarray(row.rotation).reshape(3, 3))
        for row in queries.itertuples(index=False)
    ]


def run(spec: Mapping, inputs: Mapping, outputs: Mapping) -> None:
    """Rule league_queries: a robot's paired queries -> results/league/<robot>/queries.parquet.
    spec: ikbench.league.settings.queries_spec; outputs["queries"]."""
    write_frame(build_queries(spec), outputs["queries"])
