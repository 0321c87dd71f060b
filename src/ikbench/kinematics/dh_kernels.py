"""Compiled (numba) population fitness of a DH robot: the DH fast path of
:class:`ikbench.kinematics.objective.PoseProblem` for a :class:`~ikbench.kinematics.robot.DHRobot`.

The DH table is passed as four (n,) arrays ``a, cos_alpha, sin_alpha, d`` (standard DH,
A_i = Rz(q_i) Tz(d_i) Tx(a_i) Rx(alpha_i); :func:`dh_arrays`) in place of the chain arrays of
:mod:`ikbench.kinematics.chain_kernels`, whose population kernel gives the same bits on a DH
chain (tests/test_urdf_chain.py); this one skips the chain kernel's products with a DH link's
exact zeros and ones. It pays: measured with ``benchmarks/bench.py --only chain fullbudget``
(docs/costs.md, "The DH fast path"), the chain kernel takes 1.10x this one's time on the UR3's
population fitness and a full-budget PSO / GWO / GA / JADE run 1.09-1.11x its CPU (ALO 1.03x).
Everything else (residuals, penalty, sigma_min, the work buffer) is
:mod:`ikbench.kinematics.linalg_kernels`'; same conventions (``@njit(cache=True)``, no
fastmath, one compiled signature per kernel). The numpy reference is
:class:`ikbench.kinematics.robot.DHRobot`.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from ikbench.kinematics.linalg_kernels import (
    kernel_array,
    plane_rotation,
    population_fitness,
    record_joint,
    revolute_column,
    store_pose,
    warm_up_population,
)

__all__ = ["dh_arrays", "evaluate_population", "warm_up"]


def dh_arrays(robot) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Writable C-contiguous float64 ``(a, cos_alpha, sin_alpha, d)``, each (n,), of a DHRobot."""
    alpha = np.asarray(robot.alpha, dtype=np.float64)
    return tuple(kernel_array(x) for x in (robot.a, np.cos(alpha), np.sin(alpha), robot.d))


# --------------------------------------------------------------------------- forward kinematics
@njit(cache=True, inline="always")
def _chain(q, a, ca, sa, d, T, J, want_jacobian):
    """Flange transform T (4, 4) of q (n,); if want_jacobian, also the Jacobian J (6, n).

    Column k of J is [z_{k-1} x (o_n - o_{k-1}); z_{k-1}] (geometric Jacobian, base frame).
    Frame k is R_k = R_{k-1} Rz(q_k) Rx(alpha_k), o_k = o_{k-1} + a_k x_k + d_k z_{k-1}.
    Inlined into every caller (numba IR), so that each call site is compiled for its own
    ``want_jacobian`` and the population loop keeps T and J in registers where it can.
    """
    x0, x1, x2 = 1.0, 0.0, 0.0
    y0, y1, y2 = 0.0, 1.0, 0.0
    z0, z1, z2 = 0.0, 0.0, 1.0
    p0, p1, p2 = 0.0, 0.0, 0.0
    for k in range(q.shape[0]):
        if want_jacobian:  # o_{k-1} now, replaced by the cross product below
            record_joint(J, k, p0, p1, p2, z0, z1, z2)
        c = math.cos(q[k])
        s = math.sin(q[k])
        # R_{k-1} Rz(q): x' = c x + s y, y' = c y - s x.
        u0, u1, u2, v0, v1, v2 = plane_rotation(c, s, x0, x1, x2, y0, y1, y2)
        # origin: p += a x' + d z  (z unchanged by Rz)
        p0 += a[k] * u0 + d[k] * z0
        p1 += a[k] * u1 + d[k] * z1
        p2 += a[k] * u2 + d[k] * z2
        # ... Rx(alpha): y'' = ca y' + sa z, z'' = ca z - sa y'.
        cak, sak = ca[k], sa[k]
        x0, x1, x2 = u0, u1, u2
        y0, y1, y2, z0, z1, z2 = plane_rotation(cak, sak, v0, v1, v2, z0, z1, z2)
    store_pose(T, x0, x1, x2, y0, y1, y2, z0, z1, z2, p0, p1, p2)
    if want_jacobian:
        for k in range(q.shape[0]):
            revolute_column(J, k, p0, p1, p2)


@njit(cache=True)
def _check_dh(pop, a, ca, sa, d):
    n = a.shape[0]
    if pop.shape[1] != n:
        raise ValueError("population must have shape (N, n_joints)")
    if ca.shape[0] != n or sa.shape[0] != n or d.shape[0] != n:
        raise ValueError("the DH arrays must all have shape (n,)")


@njit(cache=True)
def evaluate_population(pop, a, ca, sa, d, p_target, R_target, penalty_code, eta, eps,
                        residual_code, length_scale, fitness_out, f_pose_out, work):  # fmt: skip
    """Search fitness and reported objective of every row of a population; no allocation.

    Args:
        pop: (N, n) joint vectors, rad.
        a, ca, sa, d: (n,) DH arrays.
        p_target: (3,) target position, m. R_target: (9,) target rotation, row-major.
        penalty_code: PENALTY_NONE, PENALTY_BARRIER (+eta if sigma_min < eps, eq. 15) or
            PENALTY_SMOOTH (+eta / (sigma_min + eps), eq. 16-17). The Jacobian and its
            sigma_min (6 x n geometric Jacobian) are only computed when the penalty needs them.
        eta, eps: penalty weight and singularity threshold.
        residual_code: RESIDUAL_MATRIX (||e_p||^2 + ||e_R||^2, m^2 + 1) or RESIDUAL_PHYSICAL
            (||e_p||^2 + (length_scale * geodesic angle)^2, m^2).
        length_scale: m per rad for the physical residual.
        fitness_out: (N,) output, residual + penalty (squared form, the paper's F_search).
        f_pose_out: (N,) output, sqrt(||e_p||^2 + ||e_R||^2) (the paper's reported objective).
        work: (>= workspace_size(n),) float64 scratch.

    The loop is :func:`~ikbench.kinematics.linalg_kernels.population_fitness` with this FK.
    """
    _check_dh(pop, a, ca, sa, d)
    population_fitness(_chain, pop, a, ca, sa, d, p_target, R_target, penalty_code, eta, eps,
                       residual_code, length_scale, fitness_out, f_pose_out, work)  # fmt: skip


# --------------------------------------------------------------------------- warm-up
def warm_up() -> None:
    """Compile (or load from the cache) the population kernel on tiny inputs (every penalty and
    residual code), outside timed regions."""
    n = 6
    rng = np.random.default_rng(0)
    a = rng.uniform(-0.3, 0.3, n)
    alpha = rng.uniform(-np.pi, np.pi, n)
    ca, sa, d = np.cos(alpha), np.sin(alpha), rng.uniform(-0.2, 0.2, n)
    warm_up_population(evaluate_population, rng.uniform(-np.pi, np.pi, (2, n)), (a, ca, sa, d))
