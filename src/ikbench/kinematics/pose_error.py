"""Pose-error measures (numpy reference implementations, vectorised over any leading batch).

Conventions: positions in m, rotations as (3, 3) matrices whose columns are [n s a], transforms
as (4, 4) homogeneous matrices. Every function accepts arrays with any leading batch shape that
broadcasts between the desired (``*_d``) and the actual argument; a desired pose of shape
(4, 4) therefore compares against a batch (..., 4, 4) of transforms. The population hot paths in
:mod:`ikbench.kinematics.chain_kernels` and ``dh_kernels`` are tested against these functions.
"""

from __future__ import annotations

import numpy as np

__all__ = [
    "axis_errors",
    "f_pose",
    "geodesic_angle",
    "lm_cost",
    "mse",
    "orientation_error",
    "position_error",
    "rotation_deg",
    "rotation_error_matrix",
    "translation_mm",
]


def _split(T) -> tuple[np.ndarray, np.ndarray]:
    """Position (..., 3) and rotation (..., 3, 3) of transforms T (..., 4, 4)."""
    T = np.asarray(T, dtype=np.float64)
    if T.shape[-2:] != (4, 4):
        raise ValueError(f"expected homogeneous transforms of shape (..., 4, 4), got {T.shape}")
    return T[..., :3, 3], T[..., :3, :3]


def position_error(p_d, p) -> np.ndarray:
    """e_p = p_d - p(q): (..., 3), (..., 3) in m -> (..., 3) in m."""
    return np.asarray(p_d, dtype=np.float64) - np.asarray(p, dtype=np.float64)


def rotation_error_matrix(R_d, R) -> np.ndarray:
    """e_R = vec(R_d - R(q)), row-major: (..., 3, 3), (..., 3, 3) -> (..., 9), unitless."""
    diff = np.asarray(R_d, dtype=np.float64) - np.asarray(R, dtype=np.float64)
    return diff.reshape(diff.shape[:-2] + (9,))


def orientation_error(R_d, R) -> np.ndarray:
    """Eq. (14): e_o = 0.5 (n x n_d + s x s_d + a x a_d), R = [n s a]: -> (..., 3), rad-like.

    For small errors e_o is the rotation vector (base frame) that takes R(q) to R_d.
    """
    R_d = np.asarray(R_d, dtype=np.float64)
    R = np.asarray(R, dtype=np.float64)
    return 0.5 * np.cross(R, R_d, axisa=-2, axisb=-2, axisc=-1).sum(axis=-2)


def f_pose(T_d, T) -> np.ndarray:
    """Reported objective sqrt(||e_p||^2 + ||e_R||^2): (..., 4, 4) pair -> (...,), mixed m/1."""
    p_d, R_d = _split(T_d)
    p, R = _split(T)
    ep = position_error(p_d, p)
    eR = rotation_error_matrix(R_d, R)
    return np.sqrt(np.sum(ep**2, axis=-1) + np.sum(eR**2, axis=-1))


def mse(T_d, T) -> np.ndarray:
    """Eq. (27): mean of the 16 squared entries of T_d - T(q): -> (...,), equals f_pose^2 / 16."""
    diff = np.asarray(T_d, dtype=np.float64) - np.asarray(T, dtype=np.float64)
    if diff.shape[-2:] != (4, 4):
        raise ValueError(f"expected homogeneous transforms of shape (..., 4, 4), got {diff.shape}")
    return np.mean(diff**2, axis=(-2, -1))


def translation_mm(p_d, p) -> np.ndarray:
    """Euclidean distance ||p_d - p|| in mm: (..., 3) m pair -> (...,) mm."""
    return 1000.0 * np.linalg.norm(position_error(p_d, p), axis=-1)


def geodesic_angle(R_d, R) -> np.ndarray:
    """Angle of R_d^T R in rad, in [0, pi]: (..., 3, 3) pair -> (...,).

    Computed as atan2(||vee(M - M^T)|| / 2, (tr M - 1) / 2) with M = R_d^T R, which equals
    arccos((tr M - 1) / 2) but stays accurate for angles near 0 and pi (no clipping needed).
    """
    R_d = np.asarray(R_d, dtype=np.float64)
    R = np.asarray(R, dtype=np.float64)
    M = np.swapaxes(R_d, -1, -2) @ R
    skew = np.stack(
        [M[..., 2, 1] - M[..., 1, 2], M[..., 0, 2] - M[..., 2, 0], M[..., 1, 0] - M[..., 0, 1]],
        axis=-1,
    )
    sin_part = 0.5 * np.linalg.norm(skew, axis=-1)
    cos_part = 0.5 * (np.trace(M, axis1=-2, axis2=-1) - 1.0)
    return np.arctan2(sin_part, cos_part)


def rotation_deg(R_d, R) -> np.ndarray:
    """Geodesic rotation error arccos((tr(R_d^T R) - 1) / 2) in degrees: -> (...,), [0, 180]."""
    return np.degrees(geodesic_angle(R_d, R))


def lm_cost(T_d, T, sigma_min, omega: float = 1000.0, eps: float = 1e-4) -> np.ndarray:
    """Eq. (19): ||e_p|| + ||e_o|| + (omega if sigma_min < eps else 0): -> (...,).

    ``sigma_min`` (...,) is the smallest singular value of the Jacobian at q.
    """
    p_d, R_d = _split(T_d)
    p, R = _split(T)
    cost = np.linalg.norm(position_error(p_d, p), axis=-1) + np.linalg.norm(
        orientation_error(R_d, R), axis=-1
    )
    return cost + np.where(np.asarray(sigma_min) < eps, omega, 0.0)


def axis_errors(T_d, T) -> np.ndarray:
    """Largest per-axis Cartesian errors (..., 2): [max_i |p_d - p|_i (m), max_i |r|_i (rad)]
    with r the rotation vector of R_d R^T (base frame; the twist TRAC-IK bounds per axis)."""
    from scipy.spatial.transform import Rotation

    p_d, R_d = _split(T_d)
    p, R = _split(T)
    R_err = np.einsum("...ij,...kj->...ik", R_d, R)
    shape = R_err.shape[:-2]
    r = Rotation.from_matrix(R_err.reshape(-1, 3, 3)).as_rotvec().reshape(*shape, 3)
    e_p = np.abs(p_d - p).max(axis=-1)
    return np.stack(np.broadcast_arrays(e_p, np.abs(r).max(axis=-1)), axis=-1)
