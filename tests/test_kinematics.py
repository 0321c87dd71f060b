"""Compiled kinematics (ikbench.kinematics: the chain kernels' FK, Jacobian and LM step data, the
DH population kernel, the shared sigma_min and Gram kernels) against the paper and the numpy
reference (robot.py)."""

from __future__ import annotations

import numpy as np
import pytest

from ikbench.kinematics import chain_kernels, dh_kernels, linalg_kernels, pose_error
from ikbench.kinematics.robot import DHRobot
from paper_data import TABLE4, TABLE7_Q_DEG, UR3_DH


def make_arm(a, alpha, d, name) -> DHRobot:
    n = len(a)
    return DHRobot(a, alpha, d, [-np.pi] * n, [np.pi] * n, [0.0] * n, name=name)


def random_arm(n: int, seed: int) -> DHRobot:
    rng = np.random.default_rng(seed)
    return make_arm(
        rng.uniform(-0.4, 0.4, n),
        rng.uniform(-np.pi, np.pi, n),
        rng.uniform(-0.3, 0.3, n),
        name=f"random{n}",
    )


UR3 = make_arm(**UR3_DH, name="UR3")
ARMS = {"UR3": UR3, "arm7": random_arm(7, 7), "arm3": random_arm(3, 3)}


@pytest.fixture(params=sorted(ARMS))
def arm(request) -> DHRobot:
    return ARMS[request.param]


def kernel_fk_jacobian(robot: DHRobot, q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    T, J = np.empty((4, 4)), np.empty((6, robot.n_joints))
    chain_kernels.fk_jacobian(q, *chain_kernels.chain_arrays(robot), T, J)
    return T, J


def random_q(n: int, count: int, seed: int) -> np.ndarray:
    return np.random.default_rng(seed).uniform(-np.pi, np.pi, (count, n))


# ----------------------------------------------------------------------------- the paper
@pytest.mark.parametrize("pose", sorted(TABLE4))
def test_table7_lm_joints_reach_table4_poses(pose):
    p_d, R_d = (np.array(x, dtype=float) for x in TABLE4[pose])
    T, _ = kernel_fk_jacobian(UR3, np.radians(TABLE7_Q_DEG[pose]))
    assert np.linalg.norm(T[:3, 3] - p_d) < 1e-3
    assert pose_error.rotation_deg(R_d, T[:3, :3]) < 0.1


# ----------------------------------------------------------------------------- vs numpy
def test_fk_and_jacobian_match_numpy_reference(arm):
    for q in random_q(arm.n_joints, 200, seed=1):
        T, J = kernel_fk_jacobian(arm, q)
        np.testing.assert_allclose(T, arm.fk(q), rtol=0, atol=1e-12)
        np.testing.assert_allclose(J, arm.jacobian(q), rtol=0, atol=1e-12)


def test_jacobian_matches_central_differences(arm):
    """Linear rows = dp/dq_k; angular rows = vee(dR/dq_k R^T), both by central differences."""
    h = 1e-6
    for q in random_q(arm.n_joints, 20, seed=2):
        _, J = kernel_fk_jacobian(arm, q)
        R = arm.fk(q)[:3, :3]
        for k in range(arm.n_joints):
            step = np.zeros(arm.n_joints)
            step[k] = h
            T_plus, T_minus = arm.fk(q + step), arm.fk(q - step)
            dp = (T_plus[:3, 3] - T_minus[:3, 3]) / (2 * h)
            W = (T_plus[:3, :3] - T_minus[:3, :3]) / (2 * h) @ R.T
            omega = np.array([W[2, 1], W[0, 2], W[1, 0]])
            np.testing.assert_allclose(J[:3, k], dp, atol=1e-8)
            np.testing.assert_allclose(J[3:, k], omega, atol=1e-8)


def near_singular_q(n: int, seed: int) -> np.ndarray:
    """Random q with the UR3 wrist (q5) or elbow (q3) exactly or nearly at a singularity."""
    q = random_q(n, 120, seed)
    offsets = np.array([0.0, 1e-12, 1e-8, 1e-5, 1e-3, -1e-3])
    if n == 6:
        q[:60, 4] = np.tile(offsets, 10)
        q[60:, 2] = np.tile(offsets, 10)
    return q


def test_sigma_min_matches_numpy_svd(arm):
    """|error| <= 1e-10 relative, plus 1e-14 sigma_max for (near-)exactly singular J, where
    even LAPACK's value is only defined to about eps * sigma_max."""
    Q = np.concatenate([random_q(arm.n_joints, 300, seed=3), near_singular_q(arm.n_joints, 4)])
    J = arm.jacobian(Q)
    reference = np.linalg.svd(J, compute_uv=False)
    ours = np.array([linalg_kernels.sigma_min(j) for j in J])
    tolerance = 1e-10 * reference[:, -1] + 1e-14 * reference[:, 0]
    assert np.all(np.abs(ours - reference[:, -1]) <= tolerance)


def test_ur3_singular_configurations_are_singular():
    """q5 = 0 (wrist) and q3 = 0 (elbow) make J rank-deficient; q = home is well conditioned."""
    home = np.radians([0.0, -90.0, -90.0, -90.0, 90.0, 0.0])
    for joint in (2, 4):
        q = home.copy()
        q[joint] = 0.0
        assert linalg_kernels.sigma_min(UR3.jacobian(q)) < 1e-14
    assert linalg_kernels.sigma_min(UR3.jacobian(home)) > 0.05


def test_jacobi_leaves_orthogonal_rows_with_every_singular_value():
    """After sigma_min_rows_inplace the triangular factor R in the scratch has orthogonal rows
    whose norms are all singular values of J (not just the smallest)."""
    for J in UR3.jacobian(random_q(6, 20, seed=5)):
        reference = np.linalg.svd(J, compute_uv=False)
        scratch = np.full(linalg_kernels.jacobi_scratch_size(6), np.nan)
        smin = linalg_kernels.sigma_min_rows_inplace(J.T.copy(), scratch)
        R = scratch[:36].reshape(6, 6)
        gram = R @ R.T
        norms = np.sqrt(np.diag(gram))
        off = gram / np.outer(norms, norms) - np.eye(6)
        assert np.abs(off).max() < 1e-13
        np.testing.assert_allclose(np.sort(norms), np.sort(reference), rtol=1e-12)
        assert smin == pytest.approx(norms.min(), rel=1e-15)


def test_sigma_min_is_scale_invariant_far_from_one():
    J = UR3.jacobian(random_q(6, 1, seed=11)[0])
    reference = np.linalg.svd(J, compute_uv=False)[-1]
    for scale in (1e-200, 1e-70, 1e70, 1e200):
        assert linalg_kernels.sigma_min(J * scale) == pytest.approx(reference * scale, rel=1e-12)
    assert linalg_kernels.sigma_min(np.zeros((6, 6))) == 0.0


@pytest.mark.parametrize("shape", [(6, 6), (6, 3), (6, 9)])
def test_sigma_min_leaves_its_input_alone(shape):
    for J in (np.random.default_rng(12).normal(size=shape), np.eye(6)[:, : shape[1]]):
        for view in (J, np.asfortranarray(J), J.T.copy().T):
            before = view.copy()
            linalg_kernels.sigma_min(view)
            np.testing.assert_array_equal(view, before)


@pytest.mark.parametrize("n", [3, 6, 7])
def test_gram_kernel_is_the_smaller_gram_matrix(n):
    """The barrier's certificate factorises J^T J for n <= 6 joints and J J^T for more."""
    J = np.random.default_rng(n).normal(size=(6, n))
    G = np.zeros((6, 6))
    m, L, trace = linalg_kernels._gram_lower(J, G)
    gram = J.T @ J if n <= 6 else J @ J.T
    assert (m, L) == (min(n, 6), max(n, 6))
    np.testing.assert_allclose(G[:m, :m], np.tril(gram), rtol=0, atol=1e-13)
    assert np.all(G[m:] == 0) and np.all(np.triu(G[:m, :m], 1) == 0)
    assert trace == pytest.approx(np.sum(J * J), rel=1e-14)


def test_pose_error_jacobian_matches_errors_module(arm):
    rng = np.random.default_rng(6)
    target = arm.fk(random_q(arm.n_joints, 1, seed=7)[0])
    p_d, R_d = target[:3, 3].copy(), np.ascontiguousarray(target[:3, :3])
    for q in rng.uniform(-np.pi, np.pi, (50, arm.n_joints)):
        T, J, e = np.empty((4, 4)), np.empty((6, arm.n_joints)), np.empty(6)
        chain = chain_kernels.chain_arrays(arm)
        chain_kernels.pose_error_jacobian(q, *chain, p_d, R_d.reshape(9), T, J, e)
        T_ref = arm.fk(q)
        np.testing.assert_allclose(T, T_ref, atol=1e-12)
        np.testing.assert_allclose(J, arm.jacobian(q), atol=1e-12)
        np.testing.assert_allclose(e[:3], pose_error.position_error(p_d, T_ref[:3, 3]), atol=1e-12)
        np.testing.assert_allclose(
            e[3:], pose_error.orientation_error(R_d, T_ref[:3, :3]), atol=1e-12
        )


# ----------------------------------------------------------------------------- bad input
def population_args(robot: DHRobot, pop, fitness=None, f_pose=None, work=None):
    N = pop.shape[0]
    return (
        pop,
        *dh_kernels.dh_arrays(robot),
        np.zeros(3),
        np.eye(3).ravel(),
        linalg_kernels.PENALTY_BARRIER,
        1000.0,
        1e-4,
        linalg_kernels.RESIDUAL_MATRIX,
        0.25,
        np.empty(N) if fitness is None else fitness,
        np.empty(N) if f_pose is None else f_pose,
        np.empty(linalg_kernels.workspace_size(robot.n_joints)) if work is None else work,
    )


def test_evaluate_population_rejects_bad_input():
    pop = random_q(6, 4, seed=8)
    bad = pop.copy()
    bad[2, 3] = np.nan
    with pytest.raises(ValueError, match="NaN or inf"):
        dh_kernels.evaluate_population(*population_args(UR3, bad))
    with pytest.raises(ValueError, match="shape"):
        dh_kernels.evaluate_population(*population_args(UR3, random_q(5, 4, seed=8)))
    with pytest.raises(ValueError, match="shape"):
        dh_kernels.evaluate_population(*population_args(UR3, pop, fitness=np.empty(3)))
    with pytest.raises(ValueError, match="work buffer"):
        dh_kernels.evaluate_population(*population_args(UR3, pop, work=np.empty(10)))
    with pytest.raises(ValueError, match="2-D"):
        linalg_kernels.sigma_min(np.ones(6))


def test_single_configuration_kernels_check_buffer_shapes():
    chain = chain_kernels.chain_arrays(UR3)
    q = np.zeros(6)
    with pytest.raises(ValueError, match="J shape"):
        chain_kernels.fk_jacobian(q, *chain, np.empty((4, 4)), np.empty((6, 5)))
    with pytest.raises(ValueError, match="shape"):
        chain_kernels.fk_jacobian(np.zeros(5), *chain, np.empty((4, 4)), np.empty((6, 6)))
    with pytest.raises(ValueError, match="e \\(6,\\)"):
        chain_kernels.pose_error_jacobian(
            q,
            *chain,
            np.zeros(3),
            np.eye(3).ravel(),
            np.empty((4, 4)),
            np.empty((6, 6)),
            np.empty(3),
        )


def test_workspace_covers_wide_arms():
    """A 9-joint arm uses the J J^T side (6 Jacobi vectors of length 9)."""
    arm9 = random_arm(9, 9)
    pop = random_q(9, 5, seed=10)
    fitness, f_pose = np.empty(5), np.empty(5)
    args = list(population_args(arm9, pop, fitness, f_pose))
    args[7] = linalg_kernels.PENALTY_SMOOTH
    dh_kernels.evaluate_population(*args)
    smin = arm9.sigma_min(pop)
    residual = (f_pose**2).copy()
    np.testing.assert_allclose(fitness - residual, 1000.0 / (smin + 1e-4), rtol=1e-10)


def test_fk_and_jacobian_of_a_read_only_q_run_the_writable_kernels(ur3):
    """A robot's home is read-only; FK and the Jacobian of it (and of a read-only batch) give the
    same numbers as of a writable copy and add no read-only version of either kernel (numba
    compiles one per argument type: a second compile in every process that passed one)."""
    import numba

    robot = ur3
    q = np.asarray(robot.home)
    batch = np.stack([q, q + 0.1])
    batch.setflags(write=False)
    assert not q.flags.writeable
    for kernel_call in (robot.fk, robot.jacobian):
        assert np.array_equal(kernel_call(q), kernel_call(q.copy()))
        assert np.array_equal(kernel_call(batch), kernel_call(batch.copy()))
    for kernel in (chain_kernels.fk_batch, chain_kernels.jacobian_batch):
        q_types = [sig[0] for sig in kernel.signatures]
        assert q_types and all(isinstance(t, numba.types.Array) and t.mutable for t in q_types), (
            q_types
        )
