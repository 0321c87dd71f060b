"""The Monte Carlo: one shard of runs of one solver on a block of poses, and its tables.

:func:`run` is the job of the workflow's montecarlo rule: it reads the study's pose set,
resolves the hyperparameters (the config's, or the tuning result's), runs the shard
(:func:`run_shard`) and writes its run and curve tables (records.RUNS_SCHEMA, CURVES_SCHEMA).
The trajectory task reuses its row builders.

Seeds. Run i on pose p draws from ``seeding.run_generator(master_seed, p, i)`` only, so shard
sizes, job order, -c and the executor never change a number (only the time_s and search_s columns).
Outputs are written atomically (temp file + rename): a killed job leaves no output file.
"""

from __future__ import annotations

import json
import logging
import os
import statistics
import time
from collections.abc import Callable, Mapping
from typing import TYPE_CHECKING

import numpy as np
import yaml

from ikbench.kinematics.analytic_kernels import branch_columns
from ikbench.kinematics.objective import PoseProblem
from ikbench.kinematics.pose import Pose
from ikbench.kinematics.robots import load_robot
from ikbench.kinematics.units import si_units
from ikbench.paper.pose_sets import read_pose_set
from ikbench.paper.redundancy import solution_distances
from ikbench.solvers import Budget, get_solver, seeding
from ikbench.solvers.warmup import warm_up_solver
from ikbench.storage import records

if TYPE_CHECKING:  # the job writes its rows without pandas (records.write_rows)
    import pandas as pd

__all__ = [
    "read_tuned",
    "resolve_hyperparameters",
    "result_row",
    "result_columns",
    "shard_rows",
    "run_shard",
    "run",
]

log = logging.getLogger(__name__)


def read_tuned(path: str | os.PathLike) -> dict:
    """The tuned hyperparameters of a tuning result file (results/tuning/<solver>.yaml)."""
    with open(path, encoding="utf-8") as fh:
        document = yaml.safe_load(fh) or {}
    return dict(document.get("hyperparameters") or {})


def resolve_hyperparameters(spec: Mapping, tuned: str | os.PathLike | None = None) -> dict:
    """The hyperparameters a job passes to the solver.

    ``hyperparameter_source`` "paper": the config's values (spec["hyperparameters"]);
    "tuned": the tuning result of the solver (of X for a hybrid X+LM, whose polish settings
    still come from the config). The solver's own defaults fill any key left out.
    """
    values = dict(spec.get("hyperparameters") or {})
    if spec.get("hyperparameter_source", "paper") == "tuned":
        if tuned is None:
            raise ValueError(f"{spec['solver']}: hyperparameters 'tuned' need the tuning result")
        values.update(read_tuned(tuned))
    return values


def _hp_json(solver, hyperparameters: Mapping) -> str:
    resolved = solver.resolve(hyperparameters)
    return json.dumps(resolved, sort_keys=True, default=float)


def _problem(robot, pose: Pose, objective: Mapping):
    return PoseProblem.from_config(robot, pose, objective)


def result_row(study, solver_name, pose: Pose, run, seed, hp_json, result, robot) -> dict:
    """One run-table row (records.RUNS_SCHEMA) of a SolverResult."""
    return {
        "study": study,
        "solver": solver_name,
        "pose": pose.name,
        "run": int(run),
        "seed": int(seed),
        "hyperparameters": hp_json,
        **result_columns(result, robot, pose),
    }


def result_columns(result, robot, pose: Pose, q_start=None) -> dict:
    """The measured columns of a SolverResult: errors of the best q (records units), budget
    used, stop reason, wall times (the call's and the search's), the analytic branch nearest
    to q and q's distances from ``q_start`` (default robot.home) and from the joint-limit
    centre (:mod:`ikbench.paper.redundancy`)."""
    m = result.measures
    branch, distance = branch_columns(robot, pose.matrix, result.q)
    start = robot.home if q_start is None else q_start
    from_start, from_centre = solution_distances(result.q, start, robot.lower, robot.upper)
    return {
        "f_pose": float(result.f_pose),
        "fitness": float(result.fitness),
        "position_mm": float(m.position_mm),
        "rotation_deg": float(m.rotation_deg),
        "mse": float(m.mse),
        "sigma_min": float(m.sigma_min),
        "q": [float(x) for x in result.q],
        "evaluations": int(result.evaluations),
        "iterations": int(result.iterations),
        "stop_reason": str(result.stop_reason),
        "time_s": float(result.time_s),
        "search_s": float(result.search_s),
        "branch": branch,
        "ik_distance_rad": distance,
        "start_distance": from_start,
        "centre_distance": from_centre,
    }


def curve_row(study, solver_name, pose_name, run, result) -> dict:
    return {
        "study": study,
        "solver": solver_name,
        "pose": pose_name,
        "run": int(run),
        "best_fitness": np.asarray(result.best_fitness, dtype=np.float64),
        "best_f_pose": np.asarray(result.best_f_pose, dtype=np.float64),
        "evaluations": np.asarray(result.evaluations_curve, dtype=np.int64),
    }


# ---------------------------------------------------------------------------- Monte Carlo
def shard_rows(
    spec: Mapping,
    poses: Mapping[str, Pose],
    hyperparameters: Mapping | None = None,
    progress: Callable[[str], None] | None = None,
    every: int = 50,
) -> tuple[list[dict], list[dict]]:
    """Runs spec["runs"] = [start, stop) of spec["solver"] on every pose of spec["poses"].

    Returns (runs, curves): one row per (pose, run) each, in pose order then run order, with
    the fields of RUNS_SCHEMA and CURVES_SCHEMA. ``hyperparameters`` defaults to the spec's.
    """
    robot = load_robot(spec["robot"])
    solver = get_solver(spec["solver"])
    budget = Budget.from_mapping(spec["budget"])
    hp = (
        dict(spec.get("hyperparameters") or {})
        if hyperparameters is None
        else dict(hyperparameters)
    )
    hp_json = _hp_json(solver, hp)
    start, stop = (int(x) for x in spec["runs"])
    master_seed = int(spec["master_seed"])
    every = max(1, int(every))
    say = progress or (lambda text: None)
    rows, curves = [], []
    total = (stop - start) * len(spec["poses"])
    done, started = 0, time.perf_counter()
    for pose_name in spec["poses"]:
        pose = poses[pose_name]
        problem = _problem(robot, pose, spec["objective"])
        warm_up_solver(solver, problem)  # compile or load kernels outside any timed region
        # Seeds before the runs and rows after them: Python work between two searches runs
        # with cold caches (~5x its cost in a loop of its own; docs/costs.md, "A Monte Carlo
        # job"), so the loop holds the searches alone.
        streams = [seeding.run_stream(master_seed, pose_name, run) for run in range(start, stop)]
        results = []
        for run, (_, rng) in zip(range(start, stop), streams, strict=True):
            results.append(solver.solve(problem, hp, budget, rng))
            done += 1
            if done % every == 0 or run == stop - 1:
                say(
                    f"{spec['solver']} {pose_name}: run {run} done ({done}/{total} of the shard, "
                    f"{time.perf_counter() - started:.1f} s); median f_pose so far "
                    f"{statistics.median(r.f_pose for r in results):.4g}"
                )
        for run, (seed, _), result in zip(range(start, stop), streams, results, strict=True):
            rows.append(result_row(spec["study"], spec["solver"], pose, run, seed, hp_json,
                                   result, robot))  # fmt: skip
            curves.append(curve_row(spec["study"], spec["solver"], pose_name, run, result))
    return rows, curves


def run_shard(
    spec: Mapping,
    poses: Mapping[str, Pose],
    hyperparameters: Mapping | None = None,
    progress: Callable[[str], None] | None = None,
    every: int = 50,
) -> tuple[pd.DataFrame, pd.DataFrame]:
    """:func:`shard_rows` as (runs, curves) frames with the columns of RUNS_SCHEMA and
    CURVES_SCHEMA."""
    import pandas as pd

    rows, curves = shard_rows(spec, poses, hyperparameters, progress, every)
    runs = pd.DataFrame(rows, columns=records.RUNS_SCHEMA.names)
    # 64-bit seeds: build the column as uint64 (pandas would infer int64, or float64 for a mix)
    runs["seed"] = np.array([row["seed"] for row in rows], dtype=np.uint64)
    return runs, pd.DataFrame(curves, columns=records.CURVES_SCHEMA.names)


def run(spec: Mapping, inputs: Mapping, outputs: Mapping, progress_every: int = 50) -> None:
    """Rule montecarlo: one shard (:func:`run_shard`) -> its run and curve tables. spec:
    ikbench.paper.specs.montecarlo_spec; inputs: poses (the study's pose set), tuned (the
    tuning result, or None); outputs: runs, curves. A progress line every ``progress_every``
    runs."""
    poses = read_pose_set(inputs["poses"], spec["poses"])
    hp = resolve_hyperparameters(spec, inputs.get("tuned"))
    log.info("shard %s %s runs %s..%s poses %s", spec["study"], spec["solver"], spec["runs"][0],
             spec["runs"][1] - 1, ", ".join(spec["poses"]))  # fmt: skip
    log.info("hyperparameters %s", json.dumps(hp, sort_keys=True))
    runs, curves = shard_rows(spec, poses, hp, progress=log.info, every=progress_every)
    # curves first: the run table is the shard's "done" marker for a reader
    records.write_rows(curves, outputs["curves"], records.CURVES_SCHEMA)
    units = si_units(load_robot(spec["robot"]).chain.prismatic)
    records.write_rows(runs, outputs["runs"], records.with_joint_units(records.RUNS_SCHEMA, units))
    log.info("wrote %d rows to %s", len(runs), outputs["runs"])
