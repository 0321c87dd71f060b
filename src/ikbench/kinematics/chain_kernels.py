"""Compiled (numba) kernels of the general serial chain (:mod:`ikbench.kinematics.chain`).

Population fitness, FK + Jacobian and the LM step data, for any chain of revolute and prismatic
joints: the chain is passed as the four arrays of :func:`chain_arrays`, ``codes`` (n,) (joint
codes of :mod:`~ikbench.kinematics.chain`), ``axes`` (n, 3), ``origins`` (n, 13) (the top three
rows of each O_k, row-major, and the kind of its rotation, :func:`fixed_row`) and ``tip`` (13,)
(the same of E). Same conventions: ``@njit(cache=True)``, no fastmath, one compiled signature per
kernel (inputs through :func:`linalg_kernels.kernel_array`), no allocation in the population
loop; the residuals, penalty and sigma_min are :mod:`ikbench.kinematics.linalg_kernels`'.

The step of joint k is the DH fast path's (:mod:`ikbench.kinematics.dh_kernels`), in the same
floating-point order: apply O_k (p += R t, R <- R R_O), record the joint's origin and world
axis, then the motion (for a +z axis exactly R <- R Rz(q)). On the chain of a DH table (O_{k+1}
= E_k has rotation [[1,0,0],[0,ca,-sa], [0,sa,ca]] and translation (a, 0, d)), every product
with an exact 0 or 1 adds nothing, so the results equal the DH fast path's bit for bit (tested),
and the paper's numbers do not move.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from ikbench.kinematics import linalg_kernels
from ikbench.kinematics.linalg_kernels import (
    kernel_array,
    plane_rotation,
    population_fitness,
    pose_error_vector,
    record_joint,
    revolute_column,
    store_pose,
    warm_up_population,
    workspace_size,
)

__all__ = [
    "chain_arrays",
    "tiny_chain",
    "evaluate_population",
    "fk_batch",
    "check_fk_jacobian",
    "fk_jacobian",
    "fk_jacobian_unchecked",
    "jacobian_batch",
    "pose_error_jacobian",
    "warm_up",
    "workspace_size",
]


def tiny_chain(n: int) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """The chain arrays of a toy n-joint arm (every axis z, identity transforms): arguments
    that compile a kernel taking a chain."""
    identity = fixed_row(np.eye(4))
    return np.zeros(n), np.tile([0.0, 0.0, 1.0], (n, 1)), np.tile(identity, (n, 1)), identity


ROTATION_GENERAL = 0.0
ROTATION_IDENTITY = 1.0
ROTATION_X = 2.0


def fixed_row(T: np.ndarray) -> np.ndarray:
    """(13,): the top three rows of a fixed transform T (4, 4), row-major, then the kind of its
    rotation: ROTATION_IDENTITY, ROTATION_X (rows 0 and column 0 those of I, R[2, 2] = R[1, 1]
    and R[1, 2] = -R[2, 1], as a DH twist) or ROTATION_GENERAL (exact comparisons)."""
    R = T[:3, :3]
    if np.array_equal(R, np.eye(3)):
        kind = ROTATION_IDENTITY
    elif (
        R[0, 0] == 1.0 and R[0, 1] == R[0, 2] == R[1, 0] == R[2, 0] == 0.0
        and R[2, 2] == R[1, 1] and R[1, 2] == -R[2, 1]
    ):  # fmt: skip
        kind = ROTATION_X
    else:
        kind = ROTATION_GENERAL
    return np.append(T[:3, :].ravel(), kind)


def chain_arrays(robot) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Writable C-contiguous float64 ``(codes (n,), axes (n, 3), origins (n, 13), tip (13,))``
    of a robot's chain (a :class:`~ikbench.kinematics.chain.Chain` or a DHRobot): fresh copies
    of the arrays the chain computed once when it was built (about 1 us instead of ~70 us of
    :func:`fixed_row` calls, which LM, the peers and the batch path would pay per solve)."""
    chain = robot.chain
    built = getattr(chain, "_arrays", None)
    if built is not None:
        return tuple(a.copy() for a in built)
    return (
        kernel_array(chain.codes),
        kernel_array(chain.axes),
        kernel_array([fixed_row(O) for O in chain.origins]),
        kernel_array(fixed_row(chain.tip)),
    )


@njit(cache=True, inline="always")
def _fixed(F, k, x0, x1, x2, y0, y1, y2, z0, z1, z2, p0, p1, p2):
    """Frame (x, y, z, p) times the fixed transform row ``F[k]`` (13,) (:func:`fixed_row`),
    read element by element (a row view per joint would cost a reference count each)."""
    o = (F[k, 0], F[k, 1], F[k, 2], F[k, 3], F[k, 4], F[k, 5], F[k, 6], F[k, 7], F[k, 8],
         F[k, 9], F[k, 10], F[k, 11], F[k, 12])  # fmt: skip
    # O: p += R t, then R <- R R_O (column j of R R_O = sum_i R_O[i, j] column_i);
    # R_O = I and R_O = Rx (a DH link's twist) skip the products with exact 0 and 1.
    p0 += o[3] * x0 + o[7] * y0 + o[11] * z0
    p1 += o[3] * x1 + o[7] * y1 + o[11] * z1
    p2 += o[3] * x2 + o[7] * y2 + o[11] * z2
    kind = o[12]
    if kind == ROTATION_X:  # y' = c y + s z, z' = c z - s y
        y0, y1, y2, z0, z1, z2 = plane_rotation(o[5], o[9], y0, y1, y2, z0, z1, z2)
    elif kind == ROTATION_GENERAL:
        x0, x1, x2, y0, y1, y2, z0, z1, z2 = (
            o[0] * x0 + o[4] * y0 + o[8] * z0,
            o[0] * x1 + o[4] * y1 + o[8] * z1,
            o[0] * x2 + o[4] * y2 + o[8] * z2,
            o[1] * x0 + o[5] * y0 + o[9] * z0,
            o[1] * x1 + o[5] * y1 + o[9] * z1,
            o[1] * x2 + o[5] * y2 + o[9] * z2,
            o[2] * x0 + o[6] * y0 + o[10] * z0,
            o[2] * x1 + o[6] * y1 + o[10] * z1,
            o[2] * x2 + o[6] * y2 + o[10] * z2,
        )
    return x0, x1, x2, y0, y1, y2, z0, z1, z2, p0, p1, p2


@njit(cache=True, inline="always")
def _frames(q, codes, axes, origins, tip, T, J, want_jacobian):
    """Tip transform T (4, 4) of q (n,); if want_jacobian, also the Jacobian J (6, n).

    Revolute column [w x (o_tip - o_k); w], prismatic [w; 0], w joint k's world axis.
    """
    x0, x1, x2 = 1.0, 0.0, 0.0
    y0, y1, y2 = 0.0, 1.0, 0.0
    z0, z1, z2 = 0.0, 0.0, 1.0
    p0, p1, p2 = 0.0, 0.0, 0.0
    n = q.shape[0]
    for k in range(n):
        x0, x1, x2, y0, y1, y2, z0, z1, z2, p0, p1, p2 = _fixed(
            origins, k, x0, x1, x2, y0, y1, y2, z0, z1, z2, p0, p1, p2
        )
        code = codes[k]
        if code == 0.0:
            w0, w1, w2 = z0, z1, z2
        elif code == 1.0:
            w0, w1, w2 = x0, x1, x2
        elif code == 2.0:
            w0, w1, w2 = y0, y1, y2
        else:
            a0, a1, a2 = axes[k, 0], axes[k, 1], axes[k, 2]
            w0 = a0 * x0 + a1 * y0 + a2 * z0
            w1 = a0 * x1 + a1 * y1 + a2 * z1
            w2 = a0 * x2 + a1 * y2 + a2 * z2
        if want_jacobian:  # origin and axis now; the cross product once the tip is known
            record_joint(J, k, p0, p1, p2, w0, w1, w2)
        if code == 4.0:  # prismatic: p += q w
            p0 += q[k] * w0
            p1 += q[k] * w1
            p2 += q[k] * w2
            continue
        c = math.cos(q[k])
        s = math.sin(q[k])
        if code == 0.0:  # R Rz(q): x' = c x + s y, y' = c y - s x
            x0, x1, x2, y0, y1, y2 = plane_rotation(c, s, x0, x1, x2, y0, y1, y2)
        elif code == 1.0:  # R Rx(q): y' = c y + s z, z' = c z - s y
            y0, y1, y2, z0, z1, z2 = plane_rotation(c, s, y0, y1, y2, z0, z1, z2)
        elif code == 2.0:  # R Ry(q): z' = c z + s x, x' = c x - s z
            z0, z1, z2, x0, x1, x2 = plane_rotation(c, s, z0, z1, z2, x0, x1, x2)
        else:  # R M, M = c I + s [a]x + (1 - c) a a^T (Rodrigues), a the local unit axis
            a0, a1, a2 = axes[k, 0], axes[k, 1], axes[k, 2]
            t = 1.0 - c
            m00, m01, m02 = c + t * a0 * a0, t * a0 * a1 - s * a2, t * a0 * a2 + s * a1
            m10, m11, m12 = t * a1 * a0 + s * a2, c + t * a1 * a1, t * a1 * a2 - s * a0
            m20, m21, m22 = t * a2 * a0 - s * a1, t * a2 * a1 + s * a0, c + t * a2 * a2
            x0, x1, x2, y0, y1, y2, z0, z1, z2 = (
                m00 * x0 + m10 * y0 + m20 * z0,
                m00 * x1 + m10 * y1 + m20 * z1,
                m00 * x2 + m10 * y2 + m20 * z2,
                m01 * x0 + m11 * y0 + m21 * z0,
                m01 * x1 + m11 * y1 + m21 * z1,
                m01 * x2 + m11 * y2 + m21 * z2,
                m02 * x0 + m12 * y0 + m22 * z0,
                m02 * x1 + m12 * y1 + m22 * z1,
                m02 * x2 + m12 * y2 + m22 * z2,
            )
    x0, x1, x2, y0, y1, y2, z0, z1, z2, p0, p1, p2 = _fixed(
        tip.reshape((1, tip.shape[0])), 0, x0, x1, x2, y0, y1, y2, z0, z1, z2, p0, p1, p2
    )
    store_pose(T, x0, x1, x2, y0, y1, y2, z0, z1, z2, p0, p1, p2)
    if want_jacobian:
        for k in range(n):
            if codes[k] == 4.0:
                J[0, k], J[1, k], J[2, k] = J[3, k], J[4, k], J[5, k]
                J[3, k] = J[4, k] = J[5, k] = 0.0
                continue
            revolute_column(J, k, p0, p1, p2)


@njit(cache=True)
def _check_chain(n, codes, axes, origins, tip):
    if codes.shape[0] != n or axes.shape[0] != n or axes.shape[1] != 3:
        raise ValueError("codes must have shape (n,) and axes (n, 3)")
    if origins.shape[0] != n or origins.shape[1] != 13 or tip.shape[0] != 13:
        raise ValueError("origins must have shape (n, 13) and tip (13,)")


@njit(cache=True)
def _check_single(q, codes, axes, origins, tip, T, J):
    """Validate one-configuration buffers; returns True (a runtime value: one signature)."""
    n = q.shape[0]
    _check_chain(n, codes, axes, origins, tip)
    if T.shape[0] != 4 or T.shape[1] != 4 or J.shape[0] != 6 or J.shape[1] != n:
        raise ValueError("T must have shape (4, 4) and J shape (6, n)")
    return n >= 0


@njit(cache=True)
def fk_jacobian(q, codes, axes, origins, tip, T, J):
    """Tip pose T (4, 4) and geometric Jacobian J (6, n) (base frame; rows 0-2 m/rad or m/m,
    rows 3-5 rad/rad) of one configuration q (n,), into preallocated buffers. ValueError on
    mismatched shapes."""
    _frames(q, codes, axes, origins, tip, T, J, _check_single(q, codes, axes, origins, tip, T, J))


@njit(cache=True)
def check_fk_jacobian(q, codes, axes, origins, tip, T, J):
    """:func:`fk_jacobian`'s shape checks alone (ValueError on mismatched shapes): once before
    a loop of :func:`fk_jacobian_unchecked` calls on the same buffers."""
    _check_single(q, codes, axes, origins, tip, T, J)


@njit(cache=True, inline="always")
def fk_jacobian_unchecked(q, codes, axes, origins, tip, T, J):
    """:func:`fk_jacobian` (the same bits) inlined into the calling kernel, without its shape
    checks (the caller ran :func:`check_fk_jacobian` on these buffers): an LM's hot loop saves
    the call and the checks, ~0.1 us of a ~1.2 us LSQ-LM-jit evaluation."""
    _frames(q, codes, axes, origins, tip, T, J, True)


@njit(cache=True)
def pose_error_jacobian(q, codes, axes, origins, tip, p_target, R_target, T, J, e):
    """LM step data for one q (n,): T (4, 4), J (6, n) and e (6,) = [e_p; e_o] (eq. 14).

    e_p = p_d - p(q) in m; e_o = 0.5 (n x n_d + s x s_d + a x a_d), rad-like; all in-place.
    p_target (3,) m and R_target (9,) row-major; ValueError on mismatched shapes.
    """
    if p_target.shape[0] != 3 or R_target.shape[0] != 9 or e.shape[0] != 6:
        raise ValueError("pose_error_jacobian needs p_target (3,), R_target (9,) and e (6,)")
    _frames(q, codes, axes, origins, tip, T, J, _check_single(q, codes, axes, origins, tip, T, J))
    pose_error_vector(T, p_target, R_target, e)


@njit(cache=True)
def evaluate_population(
    pop,
    codes,
    axes,
    origins,
    tip,
    p_target,
    R_target,
    penalty_code,
    eta,
    eps,
    residual_code,
    length_scale,
    fitness_out,
    f_pose_out,
    work,
):
    """Search fitness and reported objective of every row of ``pop`` (N, n); no allocation.

    The arguments after the chain arrays are those of
    :func:`ikbench.kinematics.dh_kernels.evaluate_population` (same codes, same outputs); the
    loop is :func:`~ikbench.kinematics.linalg_kernels.population_fitness` with this FK.
    """
    _check_chain(pop.shape[1], codes, axes, origins, tip)
    population_fitness(_frames, pop, codes, axes, origins, tip, p_target, R_target,
                       penalty_code, eta, eps, residual_code, length_scale, fitness_out,
                       f_pose_out, work)  # fmt: skip


@njit(cache=True)
def fk_batch(qs, codes, axes, origins, tip, out):
    """Tip pose of every row of qs (N, n) into out (N, 4, 4) (the batched :func:`fk_jacobian`,
    no Jacobian)."""
    n = qs.shape[1]
    _check_chain(n, codes, axes, origins, tip)
    if out.shape[0] != qs.shape[0] or out.shape[1] != 4 or out.shape[2] != 4:
        raise ValueError("out must have shape (N, 4, 4)")
    J = np.empty((6, n))
    for r in range(qs.shape[0]):
        _frames(qs[r], codes, axes, origins, tip, out[r], J, False)


@njit(cache=True)
def jacobian_batch(qs, codes, axes, origins, tip, out):
    """Geometric Jacobian of every row of qs (N, n) into out (N, 6, n) (base frame)."""
    n = qs.shape[1]
    _check_chain(n, codes, axes, origins, tip)
    if out.shape[0] != qs.shape[0] or out.shape[1] != 6 or out.shape[2] != n:
        raise ValueError("out must have shape (N, 6, n)")
    T = np.empty((4, 4))
    for r in range(qs.shape[0]):
        _frames(qs[r], codes, axes, origins, tip, T, out[r], True)


def _tiny_inputs():
    """(q (5,), codes, axes, origins, tip, rng): a 5-joint chain with every joint code and
    origin rotation kind, for the warm-ups."""
    n = 5
    rng = np.random.default_rng(0)
    codes = np.array([0.0, 1.0, 2.0, 3.0, 4.0])
    axes = np.array([[0, 0, 1], [1, 0, 0], [0, 1, 0], [0.6, 0.0, 0.8], [0, 0, 1]], dtype=float)
    origins = rng.uniform(-0.2, 0.2, (n, 13))
    origins[:, 12] = [ROTATION_GENERAL, ROTATION_IDENTITY, ROTATION_X, 0.0, 0.0]
    tip = rng.uniform(-0.2, 0.2, 13)
    tip[12] = ROTATION_GENERAL
    return rng.uniform(-1.0, 1.0, n), codes, axes, origins, tip, rng


def warm_up_checks() -> None:
    """Compile (or load) the chain's argument checks, which every chain kernel calls, through
    the cheapest of them (:func:`fk_batch`, on :func:`tiny_chain`)."""
    fk_batch(np.zeros((1, 1)), *tiny_chain(1), np.empty((1, 4, 4)))


def warm_up_fk() -> None:
    """Compile (or load) the FK and Jacobian kernels (every chain kernel but the population
    fitness) on tiny inputs."""
    q, codes, axes, origins, tip, _ = _tiny_inputs()
    n = q.shape[0]
    T, J, e = np.empty((4, 4)), np.empty((6, n)), np.empty(6)
    p_target, R_target = np.zeros(3), np.eye(3).ravel()
    fk_jacobian(q, codes, axes, origins, tip, T, J)
    fk_batch(q.reshape(1, n), codes, axes, origins, tip, np.empty((1, 4, 4)))
    jacobian_batch(q.reshape(1, n), codes, axes, origins, tip, np.empty((1, 6, n)))
    pose_error_jacobian(q, codes, axes, origins, tip, p_target, R_target, T, J, e)


def warm_up_population_kernel() -> None:
    """Compile (or load) :func:`evaluate_population` (every penalty and residual code)."""
    _, codes, axes, origins, tip, rng = _tiny_inputs()
    warm_up_population(evaluate_population, rng.uniform(-1.0, 1.0, (2, codes.shape[0])),
                       (codes, axes, origins, tip))  # fmt: skip


def warm_up() -> None:
    """Compile (or load from the cache) every chain kernel on tiny inputs (every joint code),
    after :func:`ikbench.kinematics.linalg_kernels.warm_up` (which it calls first)."""
    linalg_kernels.warm_up()
    warm_up_fk()
    warm_up_population_kernel()
