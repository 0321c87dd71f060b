"""Batch IK on a study's pose set: every pose solved once by :func:`ikbench.solve_batch`.

One compiled call solves all poses of the study on the job's cores (LSQ-LM with restarts,
attempt 0 from the nominal start midway between the joint limits, success = both per-axis
errors <= epsilon). Pose k of the set is query k of the call, and the restart streams are seeded
from the master seed and the study name, so the table depends on the config only, never on
the number of cores (solve_batch's guarantee). Rows: :data:`COLUMNS`, in pose-set order.
"""

from __future__ import annotations

import logging
from collections.abc import Mapping

import numpy as np
import pandas as pd

from ikbench.kinematics.pose import Pose
from ikbench.kinematics.robots import load_robot
from ikbench.paper.pose_sets import read_pose_set
from ikbench.solvers import seeding
from ikbench.solvers.batch import solve_batch, warm_up
from ikbench.storage.atomic import write_frame

__all__ = ["COLUMNS", "batch_seed", "batch_ik_runs", "run"]

log = logging.getLogger(__name__)

COLUMNS = ("study", "pose", "index", "success", "status", "position_mm", "rotation_deg", "q",
           "attempts", "evaluations", "time_s", "wall_s", "workers", "message")  # fmt: skip


def batch_seed(master_seed: int, study: str) -> int:
    """The restart-stream seed of a study's batch (uint64, from the master seed and the name)."""
    return seeding.run_seed(int(master_seed), f"batch_ik:{study}", 0)


def batch_ik_runs(spec: Mapping, poses: Mapping[str, Pose], workers: int | None = None):
    """One row per pose of ``spec["poses"]`` (see module docstring); errors in mm and degrees,
    ``time_s`` the query's own solve on its worker, ``wall_s`` the whole call (s), the
    kernels compiled (or loaded from numba's cache) before it."""
    warm_up()
    names = list(spec["poses"])
    targets = np.stack([poses[name].matrix for name in names])
    settings = spec["batch_ik"]
    result = solve_batch(
        targets,
        load_robot(spec["robot"]),
        epsilon=float(settings["epsilon"]),
        max_attempts=int(settings["max_attempts"]),
        seed=batch_seed(spec["master_seed"], spec["study"]),
        workers=workers,
    )
    return pd.DataFrame(
        {
            "study": spec["study"],
            "pose": names,
            "index": result.index.astype(np.int64),
            "success": result.success,
            "status": result.status.astype(str),
            "position_mm": result.position_error_m * 1e3,
            "rotation_deg": np.degrees(result.orientation_error_rad),
            "q": [row.tolist() for row in result.q],
            "attempts": result.attempts.astype(np.int64),
            "evaluations": result.evaluations.astype(np.int64),
            "time_s": result.time_s,
            "wall_s": float(result.wall_s),
            "workers": int(result.workers),
            "message": result.message.astype(str),
        },
        columns=list(COLUMNS),
    )


def run(spec: Mapping, inputs: Mapping, outputs: Mapping) -> None:
    """Rule batch_ik: a study's poses solved by batch IK -> {root}/batch_ik.parquet. spec:
    ikbench.paper.specs.batch_ik_spec; inputs["poses"]: the pose set; outputs["batch"]."""
    frame = batch_ik_runs(spec, read_pose_set(inputs["poses"], spec["poses"]))
    write_frame(frame, outputs["batch"])
    first = frame.iloc[0]
    log.info("%d of %d poses solved in %.4f s on %d cores -> %s", int(frame["success"].sum()),
             len(frame), first["wall_s"], first["workers"], outputs["batch"])  # fmt: skip
