"""Compiled (numba) report of one joint vector: the measures of
:class:`ikbench.kinematics.objective.PoseMeasures` in one call.

:func:`pose_measures` computes FK and the Jacobian with
:func:`ikbench.kinematics.chain_kernels.fk_jacobian`, the residuals with the population kernel's
own ``_pose_residuals`` and sigma_min with its Jacobi SVD (``_sigma_min_copy``), so a solver's
report costs a few microseconds instead of ~150 us on the numpy reference path (FK by 4 x 4
products, ``np.linalg.svd``). It agrees with the numpy references of
:mod:`ikbench.kinematics.pose_error` and :meth:`DHRobot.sigma_min` to rounding (a few ulp; the
summation order differs). Same conventions as :mod:`ikbench.kinematics.chain_kernels`: the chain
arrays ``codes (n,), axes (n, 3), origins (n, 13), tip (13,)``, target position (3,) m and row-major
rotation (9,).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from ikbench.kinematics import chain_kernels, linalg_kernels

__all__ = ["MEASURES", "pose_measures", "frame_measures", "warm_up"]

MEASURES = ("f_pose", "fitness", "position_mm", "rotation_deg", "mse", "sigma_min")


@njit(cache=True)
def pose_measures(
    q, codes, axes, origins, tip, p_target, R_target, penalty_code, eta, eps, residual_code,
    length_scale, root_form, out,
):  # fmt: skip
    """Write the :data:`MEASURES` of q (n,) rad into out (6,); False (out untouched) if q holds
    a NaN or inf.

    f_pose = sqrt(||e_p||^2 + ||e_R||^2); fitness = residual + penalty of the exact sigma_min
    (barrier: + eta if sigma_min < eps; smooth: + eta / (sigma_min + eps)); the residual is
    ||e_p||^2 + ||e_R||^2 (matrix; its square root when ``root_form``) or ||e_p||^2 +
    (length_scale * angle)^2 (physical); position_mm = 1000 ||e_p||; rotation_deg = the geodesic
    angle in deg; mse = f_pose^2 / 16 (eq. 27: the bottom rows agree); sigma_min of J(q).
    """
    n = q.shape[0]
    for k in range(n):
        if not math.isfinite(q[k]):
            return False
    T, J = np.empty((4, 4)), np.empty((6, n))
    chain_kernels.fk_jacobian(q, codes, axes, origins, tip, T, J)
    frame_measures(T, J, p_target, R_target, penalty_code, eta, eps, residual_code, length_scale,
                   root_form, out)  # fmt: skip
    return True


@njit(cache=True)
def frame_measures(
    T, J, p_target, R_target, penalty_code, eta, eps, residual_code, length_scale, root_form, out
):  # fmt: skip
    """:func:`pose_measures` from q's flange pose T (4, 4) and Jacobian J (6, n)
    (``chain_kernels.fk_jacobian`` of q), for a caller that has them already: the same bits."""
    ep2, eR2, angle = linalg_kernels._pose_residuals(T, p_target, R_target)
    smin = linalg_kernels._sigma_min_copy(J)
    squared = ep2 + eR2
    if residual_code == linalg_kernels.RESIDUAL_PHYSICAL:
        fitness = ep2 + (length_scale * angle) ** 2
    elif root_form:
        fitness = math.sqrt(squared)
    else:
        fitness = squared
    if penalty_code == linalg_kernels.PENALTY_BARRIER:
        fitness += eta if smin < eps else 0.0
    elif penalty_code == linalg_kernels.PENALTY_SMOOTH:
        fitness += eta / (smin + eps)
    out[0] = math.sqrt(squared)
    out[1] = fitness
    out[2] = 1000.0 * math.sqrt(ep2)
    out[3] = math.degrees(angle)
    out[4] = squared / 16.0
    out[5] = smin


def warm_up() -> None:
    """Compile (or load from the cache) :func:`pose_measures` outside any timing."""
    n = 2
    pose_measures(np.zeros(n), *chain_kernels.tiny_chain(n), np.zeros(3), np.eye(3).ravel(), 1,
                  1000.0, 1e-4, 0, 0.25, False, np.empty(6))  # fmt: skip
