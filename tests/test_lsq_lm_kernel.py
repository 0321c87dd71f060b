"""LSQ-LM-jit's compiled attempt (``least_squares.compiled_lm``) against a plain Python loop of
the same LM (Madsen, Nielsen & Tingleff, Alg. 3.16, with the joint-limit rows and the stall
stop) that copies its candidate into its current point on every accepted step, evaluating
through the shape-checked ``_residual_jacobian``: the kernel swaps its buffers instead and
evaluates through the inlined, unchecked FK + Jacobian, so equal bits and equal evaluation
counts pin both (a swapped buffer left stale, or the answer left in the wrong one, fails)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from numba import njit

from ikbench.kinematics import chain_kernels, linalg_kernels
from ikbench.kinematics.robot import DHRobot
from ikbench.solvers.levenberg_marquardt import solve_damped
from ikbench.solvers.peers.least_squares import (
    LIMIT_STALL_STEPS,
    LIMIT_WEIGHT,
    STALL_STEPS,
    _limit_jacobian,
    _residual_jacobian,
    compiled_lm,
    limit_residual,
)
from kernel_args import kernel_limits

TOLERANCE, CAP = 1e-10, 50


@njit(cache=True)
def _half_square(r):
    """0.5 ||r||^2 by numba's np.dot, the kernel's (numpy's own dot may sum in another order)."""
    return 0.5 * np.dot(r, r)


@njit(cache=True)
def _damping_factor(rho):
    """The damping's factor after an accepted step, compiled (numba's x ** 3 is not C's pow)."""
    return max(1.0 / 3.0, 1.0 - (2.0 * rho - 1.0) ** 3)


def _reference_lm(q, args, lower, upper, weight, stall, limit_stall):
    """compiled_lm's attempt from q (n,) as a Python loop with copies: (answer q, evaluations)."""
    n = q.shape[0]
    q = q.copy()
    T, J = np.empty((4, 4)), np.empty((6, n))
    r, Jr = np.zeros(12 + n), np.zeros((12 + n, n))
    r_new, Jr_new = np.zeros(12 + n), np.zeros((12 + n, n))
    L, h = np.empty((n, n)), np.empty(n)
    _residual_jacobian(q, *args, T, J, r[:12], Jr[:12])
    evaluations = 1
    cost = _half_square(r[:12]) + limit_residual(q, lower, upper, weight, r)
    _limit_jacobian(r, weight, Jr)
    mu = 1e-3 * max(max(float(sum(Jr[k, i] * Jr[k, i] for k in range(12))) for i in range(n)),
                    1e-12)  # fmt: skip
    nu, costs = 2.0, [cost]
    for _ in range(CAP):
        if np.abs(r).max() <= TOLERANCE:
            break
        limited = np.abs(r[12:]).max() > 0.0
        window = limit_stall if limited and limit_stall > 0 else stall
        accepted = len(costs) - 1
        if window > 0 and accepted >= window and cost > 1e-6 and cost > 0.5 * costs[-1 - window]:
            break
        rows = 12 + n if limited else 12
        if not solve_damped(Jr[:rows], r[:rows], mu, L, h):
            mu, nu = mu * nu, nu * 2.0
            continue
        q_new = q - h
        if np.array_equal(q_new, q):
            break
        _residual_jacobian(q_new, *args, T, J, r_new[:12], Jr_new[:12])
        evaluations += 1
        cost_new = _half_square(r_new[:12])
        cost_new += limit_residual(q_new, lower, upper, weight, r_new)
        # the model's decrease 0.5 s^T (mu s - g), s = -h, g = Jr^T r (its sums in the same order)
        g = [sum(Jr[k, i] * r[k] for k in range(12)) + Jr[12 + i, i] * r[12 + i] for i in range(n)]
        predicted = sum(0.5 * h[i] * (mu * h[i] + g[i]) for i in range(n))
        rho = (cost - cost_new) / predicted if predicted > 0.0 else -1.0
        if rho > 0.0 and math.isfinite(cost_new):
            q, r[:] = q_new, r_new
            Jr[:12] = Jr_new[:12]
            _limit_jacobian(r, weight, Jr)
            cost = cost_new
            mu *= _damping_factor(rho)
            nu = 2.0
            costs.append(cost)
        else:
            mu, nu = mu * nu, nu * 2.0
    return q, evaluations


def _seven_joint_arm() -> DHRobot:
    """A 7-joint DH arm with joint ranges well short of a turn, so the limit rows take part."""
    return DHRobot(a=[0.0, 0.3, 0.25, 0.0, 0.0, 0.0, 0.0],
                   alpha=[math.pi / 2, 0.0, 0.0, math.pi / 2, -math.pi / 2, math.pi / 2, 0.0],
                   d=[0.3, 0.0, 0.0, 0.1, 0.1, 0.08, 0.05], lower=[-1.5] * 7, upper=[1.5] * 7,
                   home=[0.0] * 7, name="seven")  # fmt: skip


@pytest.mark.parametrize("arm", ["ur3", "seven"])
def test_compiled_lm_is_the_copying_loop_bit_for_bit(ur3, arm):
    """60 targets FK(q*) of random q* in the limits, from starts drawn in and beyond the limits:
    compiled_lm's answer has the reference's bits and evaluation count, with the limit rows
    active in some attempts (the swapped buffers' limit rows are then read)."""
    robot = ur3 if arm == "ur3" else _seven_joint_arm()
    rng = np.random.default_rng(29)
    lower, upper = kernel_limits(robot)
    chain = chain_kernels.chain_arrays(robot)
    limited, steps = 0, 0
    for _ in range(60):
        T = robot.fk(rng.uniform(lower, upper))
        args = (*chain, linalg_kernels.kernel_array(T[:3, 3]),
                linalg_kernels.kernel_array(T[:3, :3], (9,)))  # fmt: skip
        q0 = rng.uniform(lower - 1.0, upper + 1.0)
        expected, count = _reference_lm(q0, args, lower, upper, LIMIT_WEIGHT, STALL_STEPS,
                                        LIMIT_STALL_STEPS)  # fmt: skip
        q = q0.copy()
        used = compiled_lm(q, *args, TOLERANCE, CAP, lower, upper, LIMIT_WEIGHT, STALL_STEPS,
                           LIMIT_STALL_STEPS)  # fmt: skip
        assert used == count and q.tobytes() == expected.tobytes()
        limited += bool(np.any(q0 < lower) or np.any(q0 > upper))
        steps += count
    assert limited >= 10 and steps >= 60 * 5  # limit rows and many accepted steps exercised


def test_compiled_lm_checks_its_buffers_once(ur3):
    """The shape checks the inlined FK + Jacobian skips run at the attempt's start: a q of
    the wrong length is a ValueError, never a read past the chain's arrays."""
    args = (*chain_kernels.chain_arrays(ur3), np.zeros(3), np.eye(3).ravel())
    lower, upper = np.full(5, -1.0), np.full(5, 1.0)
    with pytest.raises(ValueError, match="shape"):
        compiled_lm(np.zeros(5), *args, TOLERANCE, CAP, lower, upper, LIMIT_WEIGHT, 0, 0)
