"""The sequential trajectory task (paper Section 7, Tables 18-20) for any solver.

Run r of solver S visits the configured waypoints in order. Waypoint k is warm-started from the
solution of waypoint k - 1, the first from the robot's home (``robot.home_deg`` or ``home``; as
the paper did), through the solvers' ``initial_points`` (ikbench.solvers.base, warm start): LM
starts its iteration there; a metaheuristic (or hybrid) draws the run's common random initial
population (``seeding.run_generator(master_seed, "trajectory:<waypoint>", r)``) and replaces
member 0 by the previous solution, so the warm start is one member of the population, not a
narrowed box.

One row per (solver, run, waypoint) with the run-table measures plus the joint motion from the
previous configuration over the revolute joints (``joint_step_rad``: Euclidean norm of the
wrapped per-joint difference; ``max_joint_step_deg``: its largest joint; a prismatic joint's
step, in m, is in neither).
"""

from __future__ import annotations

import logging
from collections.abc import Callable, Mapping, Sequence

import numpy as np
import pandas as pd

from ikbench.kinematics.angles import prismatic_mask, wrap_revolute
from ikbench.kinematics.objective import PoseProblem
from ikbench.kinematics.pose import waypoint_poses
from ikbench.kinematics.robots import load_robot
from ikbench.paper.montecarlo import resolve_hyperparameters, result_columns
from ikbench.solvers import Budget, get_solver, seeding
from ikbench.solvers.warmup import warm_up_solver
from ikbench.storage.atomic import write_frame
from ikbench.storage.parquet_read import read_parquet

__all__ = ["run_trajectory", "TRAJECTORY_COLUMNS", "gather_trajectories", "run", "run_gather"]

log = logging.getLogger(__name__)

TRAJECTORY_COLUMNS = [
    "study", "solver", "run", "waypoint_index", "waypoint", "seed", "q_start", "q", "f_pose",
    "fitness", "position_mm", "rotation_deg", "mse", "sigma_min", "evaluations", "iterations",
    "stop_reason", "time_s", "search_s", "branch", "ik_distance_rad", "joint_step_rad",
    "max_joint_step_deg",
]  # fmt: skip


def run_trajectory(
    spec: Mapping, tuned=None, progress: Callable[[str], None] | None = None
) -> pd.DataFrame:
    """All runs of the trajectory task for spec["solver"]
    (ikbench.paper.specs.trajectory_spec)."""
    say = progress or (lambda text: None)
    name = spec["solver"]
    robot = load_robot(spec["robot"])
    solver = get_solver(name)
    waypoints = waypoint_poses(spec)
    master_seed = int(spec["master_seed"])
    is_lm = name == "LM"
    hp = dict(spec.get("lm") or {}) if is_lm else resolve_hyperparameters(spec, tuned)
    budget = Budget.from_mapping(spec["budget"])
    problems = [PoseProblem.from_config(robot, p, spec["objective"]) for p in waypoints]
    warm_up_solver(solver, problems[0])
    rows = []
    slides = prismatic_mask(robot)
    revolute = slice(None) if slides is None else ~slides  # the columns' joints (rad)
    for run in range(int(spec["runs"])):
        q_prev = np.array(robot.home, dtype=np.float64)
        for k, (pose, problem) in enumerate(zip(waypoints, problems, strict=True)):
            key = f"trajectory:{pose.name}"
            seed, rng = seeding.run_stream(master_seed, key, run)
            result = solver.solve(problem, hp, budget, rng, initial_points=q_prev[None, :])
            step = wrap_revolute(np.asarray(result.q) - q_prev, slides)[revolute]
            rows.append(
                {
                    "study": "paper",
                    "solver": name,
                    "run": run,
                    "waypoint_index": k,
                    "waypoint": pose.name,
                    "seed": seed,
                    "q_start": q_prev.tolist(),
                    **result_columns(result, robot, pose),
                    "joint_step_rad": float(np.linalg.norm(step)),
                    "max_joint_step_deg": float(np.degrees(np.max(np.abs(step), initial=0.0))),
                }
            )
            q_prev = np.array(result.q, dtype=np.float64)
        if (run + 1) % 5 == 0 or run == int(spec["runs"]) - 1:
            last = rows[-len(waypoints) :]
            say(f"{name}: trajectory run {run} done; f_pose " +
                ", ".join(f"{r['f_pose']:.3g}" for r in last))  # fmt: skip
    frame = pd.DataFrame(rows, columns=TRAJECTORY_COLUMNS)
    frame["seed"] = frame["seed"].astype(np.uint64)
    return frame


def gather_trajectories(parts: Sequence[str]) -> pd.DataFrame:
    """The per-solver trajectory tables in one, sorted by (solver, run, waypoint_index)."""
    frame = pd.concat([read_parquet(p) for p in parts], ignore_index=True)
    frame = frame.sort_values(["solver", "run", "waypoint_index"], kind="stable")
    return frame.reset_index(drop=True)


def run(spec: Mapping, inputs: Mapping, outputs: Mapping) -> None:
    """Rule trajectory: every run of the trajectory task (Table 18) for one solver. spec:
    ikbench.paper.specs.trajectory_spec; inputs["tuned"]: the tuning result or None;
    outputs["trajectory"]."""
    frame = run_trajectory(spec, inputs.get("tuned"), progress=log.info)
    write_frame(frame.reset_index(drop=True), outputs["trajectory"])
    log.info("%d rows -> %s", len(frame), outputs["trajectory"])


def run_gather(spec: Mapping, inputs: Mapping, outputs: Mapping) -> None:
    """Rule trajectory_gather: the per-solver trajectory tables (inputs["parts"]) ->
    results/trajectory.parquet (outputs["trajectory"])."""
    frame = gather_trajectories(inputs["parts"])
    write_frame(frame, outputs["trajectory"])
    log.info("%d rows -> %s", len(frame), outputs["trajectory"])
