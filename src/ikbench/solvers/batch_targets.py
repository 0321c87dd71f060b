"""The targets and answers of a batch IK call, whatever its method: (M, 4, 4) targets from
transforms or (M, 6) rows and their per-query checks, the start configuration, the packaged
robot, and the result record (:class:`BatchResult`). :mod:`ikbench.solvers.batch` (LSQ-LM-jit's
method) and :mod:`ikbench.solvers.analytic_batch` (the closed form) share them."""

from __future__ import annotations

import math
import time
from dataclasses import dataclass
from functools import lru_cache

import numpy as np
import pandas as pd
from numba import njit

from ikbench.kinematics import linalg_kernels
from ikbench.kinematics.pose import ROTATION_TOLERANCE
from ikbench.kinematics.robot import DHRobot

__all__ = [
    "STATUS",
    "BatchResult",
    "batch_result",
    "as_transforms",
    "check_targets",
    "packaged_robot",
    "positive_int",
    "start_configuration",
]

STATUS = ("solved", "unsolved", "invalid")


@dataclass(frozen=True)
class BatchResult:
    """Per query (M of them, in the order given): ``q`` (M, n) rad (NaN for an invalid target),
    ``success`` (M,) bool, ``status`` (M,) str (:data:`STATUS`), ``position_error_m`` and
    ``orientation_error_rad`` (M,) (largest per-axis errors; NaN when invalid), ``attempts`` and
    ``evaluations`` (M,) int (FK + Jacobian calls), ``time_s`` (M,) (the query's own solve,
    on its worker), ``message`` (M,) str ("" unless invalid); ``index`` (M,) int, the queries'
    seed indices; ``wall_s`` the whole call and ``workers`` the cores used."""

    q: np.ndarray
    success: np.ndarray
    status: np.ndarray
    position_error_m: np.ndarray
    orientation_error_rad: np.ndarray
    attempts: np.ndarray
    evaluations: np.ndarray
    time_s: np.ndarray
    message: np.ndarray
    index: np.ndarray
    wall_s: float
    workers: int

    def __len__(self) -> int:
        return int(self.success.shape[0])

    @property
    def throughput(self) -> float:
        """Queries per second of the whole call."""
        return len(self) / self.wall_s if self.wall_s > 0 else math.inf

    def to_frame(self) -> pd.DataFrame:
        """One row per query (columns of :data:`ikbench.storage.records.BATCH_SCHEMA`)."""
        return pd.DataFrame({
            "query": self.index.astype(np.int64), "status": self.status,
            "success": self.success, "q": list(self.q),
            "position_error_m": self.position_error_m,
            "orientation_error_rad": self.orientation_error_rad,
            "attempts": self.attempts, "evaluations": self.evaluations,
            "time_s": self.time_s, "message": self.message,
        })  # fmt: skip


def batch_result(q, errors, valid, epsilon: float, *, attempts, evaluations, seconds, messages,
                 first_index: int, called: float, workers: int,
                 answered=None) -> BatchResult:  # fmt: skip
    """The :class:`BatchResult` of one call of any batch path: q (M, n), errors (M, 2) (largest
    per-axis position m, orientation rad), ``valid`` (M,) bool (the others are "invalid");
    success = answered (default valid) with both errors <= epsilon; ``called`` the call's
    ``time.perf_counter()`` at its start."""
    answered = valid if answered is None else answered
    success = answered & (errors[:, 0] <= epsilon) & (errors[:, 1] <= epsilon)
    status = np.where(success, "solved", np.where(valid, "unsolved", "invalid"))
    M = len(valid)
    return BatchResult(
        q=q, success=success, status=status.astype(object),
        position_error_m=errors[:, 0], orientation_error_rad=errors[:, 1],
        attempts=attempts, evaluations=evaluations, time_s=seconds, message=messages,
        index=np.arange(first_index, first_index + M, dtype=np.int64),
        wall_s=time.perf_counter() - called, workers=int(workers),
    )  # fmt: skip


def as_transforms(targets) -> np.ndarray:
    """Targets as (M, 4, 4) float64: (M, 4, 4) transforms, or (M, 6) rows [x, y, z, rx, ry, rz]
    (m, and a rotation vector in rad, UR's p[...]); ValueError naming the shape otherwise."""
    from scipy.spatial.transform import Rotation

    array = np.asarray(targets, dtype=np.float64)
    if array.ndim == 3 and array.shape[1:] == (4, 4):
        return np.array(array, order="C")  # a private, writable copy (one kernel signature)
    if array.ndim == 2 and array.shape[1] == 6:
        T = np.zeros((array.shape[0], 4, 4))
        T[:, 3, 3] = 1.0
        T[:, :3, 3] = array[:, :3]
        finite = np.all(np.isfinite(array[:, 3:]), axis=1)
        T[:, :3, :3] = np.nan
        if finite.any():
            T[finite, :3, :3] = Rotation.from_rotvec(array[finite, 3:]).as_matrix()
        return T
    raise ValueError(
        f"targets must have shape (M, 4, 4) (transforms) or (M, 6) (x, y, z, rx, ry, rz), "
        f"got {array.shape}"
    )


@njit(cache=True)
def _target_codes(T, tolerance, codes, orthonormality):
    """Per target of T (M, 4, 4): codes (M,) 0 = valid, 1 = NaN or inf, 2 = bottom row not
    [0, 0, 0, 1], 3 = det R < 0, 4 = not orthonormal; orthonormality (M,) = max |R^T R - I|."""
    for m in range(T.shape[0]):
        finite = True
        for i in range(4):
            for j in range(4):
                finite = finite and math.isfinite(T[m, i, j])
        if not finite:
            codes[m] = 1
            continue
        worst = 0.0
        for i in range(3):
            for j in range(3):
                dot = T[m, 0, i] * T[m, 0, j] + T[m, 1, i] * T[m, 1, j] + T[m, 2, i] * T[m, 2, j]
                worst = max(worst, abs(dot - (1.0 if i == j else 0.0)))
        orthonormality[m] = worst
        R = T[m]
        det = (R[0, 0] * (R[1, 1] * R[2, 2] - R[1, 2] * R[2, 1])
               - R[0, 1] * (R[1, 0] * R[2, 2] - R[1, 2] * R[2, 0])
               + R[0, 2] * (R[1, 0] * R[2, 1] - R[1, 1] * R[2, 0]))  # fmt: skip
        if T[m, 3, 0] != 0.0 or T[m, 3, 1] != 0.0 or T[m, 3, 2] != 0.0 or T[m, 3, 3] != 1.0:
            codes[m] = 2
        elif worst > tolerance:
            codes[m] = 4
        elif det < 0.0:
            codes[m] = 3
        else:
            codes[m] = 0


def check_targets(T: np.ndarray) -> np.ndarray:
    """Per target of T (M, 4, 4) (float64, C order) "" or what makes it invalid (module
    docstring), an object array (M,)."""
    codes, orthonormality = np.zeros(T.shape[0], dtype=np.int64), np.zeros(T.shape[0])
    _target_codes(T, ROTATION_TOLERANCE, codes, orthonormality)
    messages = np.full(T.shape[0], "", dtype=object)
    for m in np.flatnonzero(codes):
        messages[m] = {
            1: "target contains NaN or inf",
            2: "bottom row is not [0, 0, 0, 1]",
            3: "rotation has det < 0 (a reflection)",
            4: f"not a rotation: max |R^T R - I| = {orthonormality[m]:.3g} > "
            f"{ROTATION_TOLERANCE:g}",
        }[int(codes[m])]
    return messages


@lru_cache(maxsize=1)
def packaged_robot() -> DHRobot:
    """The robot of the packaged paper config (the UR3)."""
    from importlib import resources

    from ikbench.config import load_config

    path = resources.files("ikbench").joinpath("data/config.yaml")
    return DHRobot.from_config(load_config(str(path))["robot"])


def start_configuration(robot: DHRobot, start) -> np.ndarray:
    lower, upper = np.asarray(robot.lower, float), np.asarray(robot.upper, float)
    if start is None or (isinstance(start, str) and start == "nominal"):
        return linalg_kernels.kernel_array(0.5 * (lower + upper))
    if isinstance(start, str) and start == "home":
        return linalg_kernels.kernel_array(robot.home)
    q = linalg_kernels.kernel_array(start)
    if q.shape != lower.shape or not np.all(np.isfinite(q)):
        raise ValueError(f"start must be 'nominal', 'home' or {lower.shape[0]} finite joint "
                         f"values (rad), got {start!r}")  # fmt: skip
    return np.clip(q, lower, upper)


def positive_int(name: str, value) -> int:
    if isinstance(value, bool) or int(value) != value or value < 1:
        raise ValueError(f"{name} must be an integer >= 1, got {value!r}")
    return int(value)
