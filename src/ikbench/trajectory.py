"""The sequential trajectory task (paper Section 7, Tables 18-20) for any solver.

Run r of solver S visits the configured waypoints in order. Waypoint k is warm-started from the
solution of waypoint k - 1, the first from ``robot.home_deg`` (as the paper did), through the
solvers' ``initial_points`` (docs/CONTRACTS.md, Solvers): LM starts its iteration there; a
metaheuristic (or hybrid) draws the run's common random initial population
(``seeding.run_generator(master_seed, "trajectory:<waypoint>", r)``) and replaces member 0 by the
previous solution, so the warm start is one member of the population, not a narrowed box.

One row per (solver, run, waypoint) with the run-table measures plus the joint motion from the
previous configuration (``joint_step_rad``: Euclidean norm of the wrapped per-joint difference;
``max_joint_step_deg``: its largest joint).
"""

from __future__ import annotations

from collections.abc import Callable, Mapping

import numpy as np
import pandas as pd

from ikbench import seeding
from ikbench.angles import wrap_angles

__all__ = ["run_trajectory", "TRAJECTORY_COLUMNS", "waypoint_poses"]

TRAJECTORY_COLUMNS = [
    "study", "solver", "run", "waypoint_index", "waypoint", "seed", "q_start", "q", "f_pose",
    "fitness", "position_mm", "rotation_deg", "mse", "sigma_min", "evaluations", "iterations",
    "stop_reason", "time_s", "branch", "ik_distance_rad", "joint_step_rad", "max_joint_step_deg",
]  # fmt: skip


def waypoint_poses(spec: Mapping | None) -> list:
    """The waypoints of a ``trajectory`` config section as Poses, in order (the one parser the
    task, its tables and its figure share).

    Each waypoint is ``{name, position (m), rotation (3x3)}`` or ``{name, position, rotvec
    (rad)}`` (:func:`ikbench.pose.poses_from_config`; a printed matrix within
    ``rotation_tolerance`` of SO(3) is projected onto it). No section or no waypoints: [].
    """
    from ikbench.pose import PoseError, poses_from_config

    spec = spec or {}
    waypoints = list(spec.get("waypoints") or [])
    for i, w in enumerate(waypoints):
        if "name" not in w:
            raise PoseError(f"trajectory.waypoints[{i}]: missing key 'name'")
    entries = {w["name"]: {k: v for k, v in w.items() if k != "name"} for w in waypoints}
    poses = poses_from_config(entries, tolerance=float(spec.get("rotation_tolerance", 1e-3)))
    return [poses[w["name"]] for w in waypoints]


def run_trajectory(
    spec: Mapping, tuned=None, progress: Callable[[str], None] | None = None
) -> pd.DataFrame:
    """All runs of the trajectory task for spec["solver"] (ikbench.config.trajectory_spec)."""
    from ikbench.objective import PoseProblem
    from ikbench.robot import DHRobot
    from ikbench.runner import _budget, resolve_hyperparameters, result_columns, warm_up_solver
    from ikbench.solvers import get_solver

    say = progress or (lambda text: None)
    name = spec["solver"]
    robot = DHRobot.from_config(spec["robot"])
    solver = get_solver(name)
    waypoints = waypoint_poses(spec)
    master_seed = int(spec["master_seed"])
    is_lm = name == "LM"
    hp = dict(spec.get("lm") or {}) if is_lm else resolve_hyperparameters(spec, tuned)
    budget = _budget(spec)
    problems = [PoseProblem.from_config(robot, p, spec["objective"]) for p in waypoints]
    warm_up_solver(solver, problems[0])
    rows = []
    for run in range(int(spec["runs"])):
        q_prev = np.array(robot.home, dtype=np.float64)
        for k, (pose, problem) in enumerate(zip(waypoints, problems, strict=True)):
            key = f"trajectory:{pose.name}"
            rng = seeding.run_generator(master_seed, key, run)
            result = solver.solve(problem, hp, budget, rng, initial_points=q_prev[None, :])
            step = wrap_angles(np.asarray(result.q) - q_prev)
            rows.append(
                {
                    "study": "paper",
                    "solver": name,
                    "run": run,
                    "waypoint_index": k,
                    "waypoint": pose.name,
                    "seed": seeding.run_seed(master_seed, key, run),
                    "q_start": q_prev.tolist(),
                    **result_columns(result, robot, pose),
                    "joint_step_rad": float(np.linalg.norm(step)),
                    "max_joint_step_deg": float(np.degrees(np.max(np.abs(step)))),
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


def main(argv=None) -> int:
    """``python -m ikbench.trajectory run --spec JSON [--tuned FILE] --out FILE`` (one solver)
    or ``python -m ikbench.trajectory gather --out FILE INPUT...`` (concatenate solvers)."""
    import argparse
    import logging
    import time

    from ikbench.atomic import write_parquet_atomic
    from ikbench.joblog import setup_logging
    from ikbench.runner import spec_argument

    parser = argparse.ArgumentParser(prog="python -m ikbench.trajectory", description=main.__doc__)
    sub = parser.add_subparsers(dest="command", required=True)
    p = sub.add_parser("run", help="the task for one solver")
    p.add_argument("--spec", required=True, type=spec_argument, help="config.trajectory_spec")
    p.add_argument("--tuned", default=None, help="tuning result (hyperparameters 'tuned')")
    p.add_argument("--out", required=True)
    p = sub.add_parser("gather", help="concatenate per-solver tables")
    p.add_argument("inputs", nargs="+")
    p.add_argument("--out", required=True)
    args = parser.parse_args(argv)
    setup_logging()
    log = logging.getLogger("ikbench.trajectory")
    started = time.perf_counter()
    if args.command == "run":
        frame = run_trajectory(args.spec, args.tuned, progress=log.info)
    else:
        frame = pd.concat([pd.read_parquet(p) for p in args.inputs], ignore_index=True)
        frame = frame.sort_values(["solver", "run", "waypoint_index"], kind="stable")
    write_parquet_atomic(frame.reset_index(drop=True), args.out)
    log.info("%s: %d rows -> %s in %.1f s", args.command, len(frame), args.out,
             time.perf_counter() - started)  # fmt: skip
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
