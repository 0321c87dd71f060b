"""The IK objective (ikbench.kinematics.objective, ikbench.kinematics.pose_error) against the
paper's tables and numpy."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.optimize import brentq
from scipy.spatial.transform import Rotation

from ikbench.kinematics import pose_error
from ikbench.kinematics.objective import Penalty, PoseMeasures, PoseProblem, Residual
from ikbench.kinematics.pose import Pose
from ikbench.kinematics.robot import DHRobot
from paper_data import TABLE4, UR3_DH

# ----------------------------------------------------------------------------- paper data
# Copied from the paper (reference.yaml; DH and targets in paper_data.py): best joint
# vectors (Tables 9, 11, 13, deg), best objectives (Tables 8, 10, 12), MSEs (Table 14) and the
# GWO execution errors measured on the physical UR3 (Table 16: mm, deg).
BEST_Q_DEG = {
    "home": {
        "GWO": [-0.4515, -180.0000, 91.0766, 177.4445, 88.7948, -0.3674],
        "GA": [12.5839, -81.3681, -103.8308, -83.8939, 93.0849, 14.0764],
        "JADE": [130.6753, -19.5547, -105.9520, 34.3815, -87.9702, -50.9011],
        "ALO": [-8.3015, -87.8737, -107.4880, -73.8934, 89.8572, -8.4528],
        "PSO": [-1.0581, 180.0000, 71.5573, 15.6146, -90.8973, -180.0000],
    },
    "industrial_painting": {
        "GWO": [-0.9086, -123.4860, -7.9025, 130.8392, -91.7038, -180.0000],
        "GA": [106.6521, -61.6862, -14.3451, 78.0455, 18.2001, 176.8703],
        "JADE": [100.6250, -18.2512, -102.0454, -56.7382, -9.3244, -1.8061],
        "ALO": [14.1237, -69.2467, -102.6699, -8.1045, 75.6382, -0.0234],
        "PSO": [137.7386, -89.3839, 68.2872, 19.9499, 47.5760, 180.0000],
    },
    "near_singular": {
        "GWO": [102.5226, -39.5471, -63.2496, -70.1929, -11.7954, -6.8056],
        "GA": [-16.4167, -135.8283, 35.4605, -82.3065, 104.5791, -2.2658],
        "JADE": [114.2960, -28.6624, -79.7585, -75.9005, -24.4211, 2.4459],
        "ALO": [2.3117, -102.8410, -35.9216, -40.7895, 87.5224, 0.0451],
        "PSO": [99.9671, -43.7360, -58.4910, -80.7461, -9.5926, -0.7148],
    },
}
BEST_OBJECTIVE = {
    "home": {"GWO": 0.063, "GA": 0.110, "JADE": 0.116, "ALO": 0.078, "PSO": 0.115},
    "industrial_painting": {"GWO": 0.081, "GA": 0.080, "JADE": 0.093, "ALO": 0.074, "PSO": 0.112},
    "near_singular": {"GWO": 0.092, "GA": 0.115, "JADE": 0.115, "ALO": 0.026, "PSO": 0.124},
}
TABLE14_MSE = {
    "home": {"GWO": 2.494e-4, "ALO": 3.835e-4, "GA": 7.580e-4, "PSO": 8.216e-4, "JADE": 8.356e-4},
    "industrial_painting": {
        "GWO": 4.134e-4,
        "ALO": 3.449e-4,
        "GA": 3.990e-4,
        "PSO": 7.799e-4,
        "JADE": 5.394e-4,
    },
    "near_singular": {
        "GWO": 5.288e-4,
        "ALO": 4.307e-5,
        "GA": 8.330e-4,
        "PSO": 9.666e-4,
        "JADE": 8.306e-4,
    },
}
TABLE16_GWO = {
    "home": (41.17, 1.91),
    "industrial_painting": (76.75, 0.97),
    "near_singular": (84.92, 1.64),
}

UR3 = DHRobot(**UR3_DH, lower=[-np.pi] * 6, upper=[np.pi] * 6, home=[0.0] * 6, name="UR3")
TARGETS = {name: Pose.from_matrix(name, p, R) for name, (p, R) in TABLE4.items()}
CASES = [(pose, solver) for pose in BEST_Q_DEG for solver in BEST_Q_DEG[pose]]


def random_arm(n: int, seed: int) -> DHRobot:
    rng = np.random.default_rng(seed)
    a, alpha, d = rng.uniform(-0.4, 0.4, n), rng.uniform(-np.pi, np.pi, n), rng.uniform(0, 0.3, n)
    return DHRobot(a, alpha, d, [-np.pi] * n, [np.pi] * n, [0.0] * n, name=f"random{n}")


ARMS = {"UR3": UR3, "arm7": random_arm(7, 17), "arm3": random_arm(3, 13)}


def evaluate(problem: PoseProblem, pop) -> tuple[np.ndarray, np.ndarray]:
    fitness, f_pose = np.full(len(pop), np.nan), np.full(len(pop), np.nan)
    problem.evaluate(pop, fitness, f_pose)
    return fitness, f_pose


# ----------------------------------------------------------------------------- the paper
@pytest.mark.parametrize(("pose", "solver"), CASES)
def test_best_joint_vectors_reproduce_table14_mse_and_best_objective(pose, solver):
    """FK of Tables 9/11/13 gives Table 14 (to 0.2 %: 3 significant digits up to the rounding
    of the printed joint angles) and the tabulated best objective f_pose (to +-0.001)."""
    m = PoseProblem(UR3, TARGETS[pose]).measures(np.radians(BEST_Q_DEG[pose][solver]))
    assert m.mse == pytest.approx(TABLE14_MSE[pose][solver], rel=2e-3)
    assert abs(m.f_pose - BEST_OBJECTIVE[pose][solver]) <= 1e-3
    assert m.mse == pytest.approx(m.f_pose**2 / 16, rel=1e-12)


@pytest.mark.parametrize("pose", sorted(TABLE16_GWO))
def test_table16_execution_errors_against_fk_of_the_gwo_solutions(pose):
    """Rotation: FK agrees with the physical measurement within 0.05 deg for all three poses.
    Translation: FK gives 0.9 mm MORE than measured for home and painting (within 1.5 mm) but
    2.4 mm LESS for near_singular, where the physical robot ends further from the target."""
    measured_mm, measured_deg = TABLE16_GWO[pose]
    m = PoseProblem(UR3, TARGETS[pose]).measures(np.radians(BEST_Q_DEG[pose]["GWO"]))
    assert abs(m.rotation_deg - measured_deg) <= 0.05
    if pose == "near_singular":
        assert 2.0 < measured_mm - m.position_mm < 3.0
    else:
        assert 0.0 < m.position_mm - measured_mm <= 1.5


def test_gwo_home_matches_reference_checks():
    """reference.yaml `checks.table9_gwo_home`: f_pose 0.0632, translation 42.1 mm, 1.91 deg."""
    m = PoseProblem(UR3, TARGETS["home"]).measures(np.radians(BEST_Q_DEG["home"]["GWO"]))
    assert round(m.f_pose, 4) == 0.0632
    assert round(m.position_mm, 1) == 42.1
    assert round(m.rotation_deg, 2) == 1.91


# ----------------------------------------------------------------------------- pose_error.py
def test_orientation_error_is_the_small_rotation_vector():
    rng = np.random.default_rng(1)
    R_d = Rotation.random(random_state=2).as_matrix()
    for _ in range(20):
        small = rng.normal(size=3) * 1e-4
        R = Rotation.from_rotvec(-small).as_matrix() @ R_d  # R_d = exp(small) R
        np.testing.assert_allclose(pose_error.orientation_error(R_d, R), small, atol=1e-10)
    assert np.all(pose_error.orientation_error(R_d, R_d) == 0.0)


def test_rotation_deg_is_accurate_for_tiny_and_large_angles():
    R_d = Rotation.random(random_state=3).as_matrix()
    for angle in (1e-9, 1e-6, 0.3, 2.0, np.pi - 1e-7):
        rotvec = angle * np.array([0.6, -0.8, 0.0])
        R = R_d @ Rotation.from_rotvec(rotvec).as_matrix()
        assert pose_error.rotation_deg(R_d, R) == pytest.approx(np.degrees(angle), rel=1e-6)


def test_errors_broadcast_over_a_batch():
    T = UR3.fk(np.random.default_rng(4).uniform(-np.pi, np.pi, (5, 3, 6)))
    T_d = TARGETS["home"].matrix
    assert pose_error.f_pose(T_d, T).shape == (5, 3)
    np.testing.assert_allclose(
        pose_error.mse(T_d, T), pose_error.f_pose(T_d, T) ** 2 / 16, rtol=1e-12
    )
    expected = np.linalg.norm(T[..., :3, 3] - T_d[:3, 3], axis=-1) * 1000
    np.testing.assert_allclose(pose_error.translation_mm(T_d[:3, 3], T[..., :3, 3]), expected)
    assert pose_error.rotation_error_matrix(T_d[:3, :3], T[..., :3, :3]).shape == (5, 3, 9)


def test_lm_cost_adds_omega_below_eps():
    T_d = TARGETS["home"].matrix
    T = UR3.fk(np.radians(BEST_Q_DEG["home"]["GWO"]))
    base = np.linalg.norm(T_d[:3, 3] - T[:3, 3]) + np.linalg.norm(
        pose_error.orientation_error(T_d[:3, :3], T[:3, :3])
    )
    assert pose_error.lm_cost(T_d, T, sigma_min=0.1) == pytest.approx(base, rel=1e-14)
    assert pose_error.lm_cost(T_d, T, sigma_min=5e-5) == pytest.approx(base + 1000.0, rel=1e-14)
    assert pose_error.lm_cost(T_d, T, 5e-5, omega=7.0, eps=1e-5) == pytest.approx(base, rel=1e-14)


# ----------------------------------------------------------------------------- evaluate
def reference_fitness(problem: PoseProblem, pop: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Residual + penalty and f_pose from pose_error.py and numpy's SVD."""
    T = problem.robot.fk(pop)
    T_d = problem.target.matrix
    smin = problem.robot.sigma_min(pop)
    fitness = problem.residual.value(T_d, T) + problem.penalty.value(smin)
    return fitness, pose_error.f_pose(T_d, T)


def population_with_singular_rows(n: int, seed: int) -> np.ndarray:
    pop = np.random.default_rng(seed).uniform(-np.pi, np.pi, (40, n))
    if n == 6:
        pop[:5, 4] = 0.0  # wrist singularity: sigma_min ~ 1e-17 < eps
        pop[5:10, 2] = 0.0  # elbow singularity
    return pop


@pytest.mark.parametrize("arm_name", sorted(ARMS))
@pytest.mark.parametrize("penalty", Penalty.KINDS)
@pytest.mark.parametrize("residual", Residual.KINDS)
def test_evaluate_matches_numpy_reference(arm_name, penalty, residual):
    arm = ARMS[arm_name]
    target = Pose.from_transform("t", arm.fk(np.full(arm.n_joints, 0.3)))
    problem = PoseProblem(arm, target, Penalty(penalty), Residual(residual, length_scale=0.4))
    pop = population_with_singular_rows(arm.n_joints, seed=5)
    fitness, f_pose = evaluate(problem, pop)
    ref_fitness, ref_f_pose = reference_fitness(problem, pop)
    np.testing.assert_allclose(fitness, ref_fitness, rtol=1e-11, atol=1e-13)
    np.testing.assert_allclose(f_pose, ref_f_pose, rtol=1e-12, atol=1e-14)
    if penalty == "barrier" and arm_name == "UR3":
        assert np.all(fitness[:10] > 1000.0) and np.all(fitness[10:] < 1000.0)


def test_physical_residual_uses_the_geodesic_angle():
    problem = PoseProblem(UR3, TARGETS["home"], Penalty("none"), Residual("physical", 0.5))
    pop = np.random.default_rng(6).uniform(-np.pi, np.pi, (30, 6))
    fitness, _ = evaluate(problem, pop)
    T = UR3.fk(pop)
    angle = (
        Rotation.from_matrix(TARGETS["home"].rotation).inv() * Rotation.from_matrix(T[:, :3, :3])
    ).magnitude()
    ep2 = np.sum((T[:, :3, 3] - TARGETS["home"].position) ** 2, axis=-1)
    np.testing.assert_allclose(fitness, ep2 + (0.5 * angle) ** 2, rtol=1e-10)


def test_barrier_fires_exactly_when_sigma_min_below_eps():
    """eps at the population's median sigma_min: exactly the rows below it get +eta; then a
    wrist angle q5* with sigma_min(q5*) = 1e-4 exactly, probed on both sides."""
    pop = np.random.default_rng(7).uniform(-np.pi, np.pi, (60, 6))
    smin = UR3.sigma_min(pop)
    eps = float(np.median(smin))
    problem = PoseProblem(UR3, TARGETS["home"], Penalty("barrier", eta=50.0, eps=eps))
    free = PoseProblem(UR3, TARGETS["home"], Penalty("none"))
    penalised = evaluate(problem, pop)[0] - evaluate(free, pop)[0]
    np.testing.assert_allclose(penalised, np.where(smin < eps, 50.0, 0.0), rtol=0, atol=1e-9)

    q = np.radians([10.0, -80.0, -70.0, -60.0, 0.0, 20.0])

    def smin_minus_eps(q5):
        return float(UR3.sigma_min(np.r_[q[:4], q5, q[5]])) - 1e-4

    q5_star = brentq(smin_minus_eps, 0.0, 0.05, xtol=1e-15)
    below = np.array([np.r_[q[:4], q5_star * (1 - 1e-6), q[5]]])
    above = np.array([np.r_[q[:4], q5_star * (1 + 1e-6), q[5]]])
    barrier = PoseProblem(UR3, TARGETS["home"], Penalty("barrier"))
    assert evaluate(barrier, below)[0][0] - evaluate(free, below)[0][0] == pytest.approx(1000.0)
    assert evaluate(barrier, above)[0][0] == evaluate(free, above)[0][0]


def _row_by_row(problem, pop):
    """(fitness, f_pose) of each row by the per-row step (chain FK + Jacobian, row_fitness)."""
    from ikbench.kinematics import chain_kernels, linalg_kernels

    codes, axes, origins, tip, p_target, R_target = problem.kernel_args
    work = np.empty(linalg_kernels.workspace_size(pop.shape[1]))
    T, J, W, scratch, G = linalg_kernels._split_work(work, pop.shape[1])
    penalty_code, eta, eps, residual_code, length_scale = problem.kernel_params
    rows = []
    for q in pop:
        chain_kernels.fk_jacobian(q.copy(), codes, axes, origins, tip, T, J)
        rows.append(linalg_kernels.row_fitness(T, J, W, scratch, G, p_target, R_target,
                                               penalty_code, eta, eps, residual_code,
                                               length_scale, True))  # fmt: skip
    return np.array([r[0] for r in rows]), np.array([r[1] for r in rows])


def test_rows_the_certificate_cannot_settle_get_the_row_by_row_bits():
    """Both population kernels (DH and chain) settle the barrier of rows whose Cholesky
    certificate fails after their loop: rows with sigma_min within 1e-14 above eps
    (certificate fails, Jacobi says no penalty) and below it (penalty) give the bits of the
    row-by-row step (chain FK + Jacobian, then row_fitness)."""
    from ikbench.kinematics import chain_kernels, linalg_kernels

    pop = np.random.default_rng(12).uniform(-np.pi, np.pi, (20, 6))
    smin = UR3.sigma_min(pop)
    eps = float(smin[3]) * (1.0 - 1e-14)  # row 3 just above eps, and a rival just below it
    nudged = [np.r_[pop[3, :4], pop[3, 4] * (1.0 + f), pop[3, 5]] for f in (1e-9, -1e-9)]
    pop[7] = min(nudged, key=lambda q: UR3.sigma_min(q[None, :])[0])
    assert UR3.sigma_min(pop[7:8])[0] < eps < smin[3]
    problem = PoseProblem(UR3, TARGETS["home"], Penalty("barrier", eta=50.0, eps=eps))
    G = np.empty((6, 6))
    J = np.empty((6, 6))
    chain_kernels.fk_jacobian(pop[3].copy(), *problem.kernel_args[:4], np.empty((4, 4)), J)
    assert not linalg_kernels._sigma_min_exceeds(J, G, eps)  # the certificate cannot settle row 3
    dh = evaluate(problem, pop)
    chain = np.empty(20), np.empty(20)
    chain_kernels.evaluate_population(pop, *problem.kernel_args, *problem.kernel_params, *chain,
                                      np.empty(linalg_kernels.workspace_size(6)))  # fmt: skip
    assert dh[0].tobytes() == chain[0].tobytes() and dh[1].tobytes() == chain[1].tobytes()
    reference = _row_by_row(problem, pop)
    assert dh[0].tobytes() == reference[0].tobytes() and dh[1].tobytes() == reference[1].tobytes()
    free = evaluate(PoseProblem(UR3, TARGETS["home"], Penalty("none")), pop)
    penalised = np.flatnonzero(dh[0] != free[0])
    assert 7 in penalised and 3 not in penalised
    np.testing.assert_array_equal(dh[1], free[1])  # f_pose unmarked


def test_below_threshold_proof_holds_only_far_below_eps():
    """_sigma_min_below_certain claims sigma_min < eps only with a vector proving sigma_min <=
    eps / 2: never for a row above eps / 2 (numpy's SVD), always for the exactly singular
    rows (wrist q5 = 0, elbow q3 = 0) the barrier meets most."""
    from ikbench.kinematics import chain_kernels, linalg_kernels

    rng = np.random.default_rng(13)
    pop = rng.uniform(-np.pi, np.pi, (3000, 6))
    pop[:1000, 4] = rng.normal(0.0, 3e-4, 1000)  # sigma_min spread around eps = 1e-4
    pop[1000:2000, 2] = rng.normal(0.0, 3e-4, 1000)
    pop[2000:2100, 4] = 0.0
    pop[2100:2200, 2] = 0.0
    chain = chain_kernels.chain_arrays(UR3)
    T, J, G, w = np.empty((4, 4)), np.empty((6, 6)), np.empty((6, 6)), np.empty(6)
    proven = np.zeros(len(pop), dtype=bool)
    for r, q in enumerate(pop):
        chain_kernels.fk_jacobian(q.copy(), *chain, T, J)
        proven[r] = linalg_kernels._sigma_min_below_certain(J, G, w, 1e-4)
    smin = UR3.sigma_min(pop)
    assert np.all(smin[proven] <= 0.5e-4 * (1 + 1e-9))
    assert proven[2000:2200].all()
    assert proven[:2000].sum() >= 0.9 * np.sum(smin[:2000] <= 0.5e-4)  # and it finds them


@pytest.mark.parametrize("arm_name", sorted(ARMS))
def test_f_pose_is_zero_at_the_fk_of_a_random_q(arm_name):
    arm = ARMS[arm_name]
    q = np.random.default_rng(8).uniform(-np.pi, np.pi, arm.n_joints)
    problem = PoseProblem(arm, Pose.from_transform("fk", arm.fk(q)), Penalty("none"))
    fitness, f_pose = evaluate(problem, q[None, :])
    assert f_pose[0] < 1e-14 and fitness[0] < 1e-28
    m = problem.measures(q)
    assert m.f_pose < 1e-14 and m.rotation_deg < 1e-10 and m.position_mm < 1e-10


def test_evaluate_accepts_non_contiguous_populations():
    problem = PoseProblem(UR3, TARGETS["near_singular"])
    pop = np.random.default_rng(9).uniform(-np.pi, np.pi, (12, 6))
    expected = evaluate(problem, pop)
    frozen = pop.copy()
    frozen.setflags(write=False)
    variants = (np.asfortranarray(pop), np.repeat(pop, 2, axis=0)[::2], pop.tolist(), frozen)
    for variant in variants:
        for got, want in zip(evaluate(problem, variant), expected, strict=True):
            np.testing.assert_array_equal(got, want)


@pytest.mark.parametrize("residual", [Residual(), Residual(form="root"), Residual("physical")])
def test_evaluate_buffers_is_evaluate_and_the_chain_kernel_bit_for_bit(residual):
    """A DH robot's problem evaluates with the DH kernel: the same bits as the general chain
    kernel on its chain arrays (what a URDF robot's problem runs), unchecked or checked."""
    from ikbench.kinematics import chain_kernels, dh_kernels, linalg_kernels

    problem = PoseProblem(UR3, TARGETS["near_singular"], Penalty("barrier"), residual)
    assert problem._population_kernel[0] is dh_kernels.evaluate_population
    pop = population_with_singular_rows(6, seed=11)
    checked = evaluate(problem, pop)
    unchecked = np.empty(40), np.empty(40)
    problem.evaluate_buffers(pop, *unchecked)
    chain = np.empty(40), np.empty(40)
    chain_kernels.evaluate_population(pop, *problem.kernel_args, *problem.kernel_params, *chain,
                                      np.empty(linalg_kernels.workspace_size(6)))  # fmt: skip
    if residual.form == "root":
        chain[0][:] += chain[1] - chain[1] * chain[1]
    for got in (unchecked, chain):
        assert got[0].tobytes() == checked[0].tobytes() and got[1].tobytes() == checked[1].tobytes()
    assert np.all(checked[0][:10] > 1000.0)  # the singular rows are penalised


def test_measures_reports_every_field():
    problem = PoseProblem(UR3, TARGETS["home"], Penalty("smooth", eta=2.0, eps=1e-3))
    q = np.radians(BEST_Q_DEG["home"]["GA"])
    m = problem.measures(q)
    fitness, f_pose = evaluate(problem, q[None, :])
    assert isinstance(m, PoseMeasures)
    assert set(m.as_dict()) == {
        "f_pose",
        "fitness",
        "position_mm",
        "rotation_deg",
        "mse",
        "sigma_min",
    }
    assert m.fitness == pytest.approx(fitness[0], rel=1e-12)
    assert m.f_pose == pytest.approx(f_pose[0], rel=1e-12)
    assert m.sigma_min == pytest.approx(np.linalg.svd(UR3.jacobian(q))[1][-1], rel=1e-12)
    assert m.fitness == pytest.approx(m.f_pose**2 + 2.0 / (m.sigma_min + 1e-3), rel=1e-12)


def test_problem_attributes():
    arm = ARMS["arm7"]
    problem = PoseProblem(arm, TARGETS["home"])
    assert problem.n_dims == 7
    np.testing.assert_array_equal(problem.lower, arm.lower)
    np.testing.assert_array_equal(problem.upper, arm.upper)
    assert problem.penalty == Penalty() and problem.residual == Residual()
    assert (problem.penalty.kind, problem.penalty.eta, problem.penalty.eps) == (
        "barrier",
        1000.0,
        1e-4,
    )


# ----------------------------------------------------------------------------- bad input
def test_evaluate_rejects_bad_populations():
    problem = PoseProblem(UR3, TARGETS["home"])
    pop = np.zeros((3, 6))
    pop[1, 2] = np.nan
    with pytest.raises(ValueError, match="NaN"):
        evaluate(problem, pop)
    with pytest.raises(ValueError, match="shape"):
        evaluate(problem, np.zeros((3, 5)))
    with pytest.raises(ValueError, match="shape"):
        evaluate(problem, np.zeros(6))
    with pytest.raises(ValueError, match="shape"):
        problem.evaluate(np.zeros((3, 6)), np.empty(2), np.empty(3))
    with pytest.raises(TypeError, match="float64"):
        problem.evaluate(np.zeros((3, 6)), np.empty(3, dtype=np.float32), np.empty(3))
    with pytest.raises(TypeError, match="C-contiguous"):
        problem.evaluate(np.zeros((3, 6)), np.empty(3), np.empty(6)[::2])
    with pytest.raises(ValueError, match="NaN"):
        problem.measures([0, 0, np.nan, 0, 0, 0])
    with pytest.raises(ValueError, match="shape"):
        problem.measures(np.zeros(5))


@pytest.mark.parametrize(
    ("make", "message"),
    [
        (lambda: Penalty("quadratic"), "objective.penalty must be one of none, barrier, smooth"),
        (lambda: Penalty(eta=0.0), "objective.eta"),
        (lambda: Penalty(eta=-1.0), "objective.eta"),
        (lambda: Penalty(eps=0.0), "objective.eps"),
        (lambda: Penalty(eps=float("nan")), "objective.eps"),
        (lambda: Penalty(eta="big"), "objective.eta"),
        (lambda: Residual("frobenius"), "objective.residual.kind must be one of matrix, physical"),
        (lambda: Residual("physical", length_scale=0.0), "objective.residual.length_scale"),
        (lambda: Residual.from_config({"residual": 3}), "objective.residual"),
    ],
)
def test_invalid_objective_settings_are_named(make, message):
    with pytest.raises(ValueError, match=message):
        make()


def test_from_config():
    cfg = {
        "penalty": "smooth",
        "eta": 10,
        "eps": 1e-3,
        "residual": {"kind": "physical", "length_scale": 0.5},
    }
    problem = PoseProblem.from_config(UR3, TARGETS["home"], cfg)
    assert problem.penalty == Penalty("smooth", 10.0, 1e-3)
    assert problem.residual == Residual("physical", 0.5)
    assert Penalty.from_config({}) == Penalty()
    assert Residual.from_config({"residual": "physical"}) == Residual("physical", 0.25)
    assert Residual.from_config({}) == Residual()
    with pytest.raises(ValueError, match="objective.penalty"):
        Penalty.from_config({"penalty": "Barrier"})


def test_the_repository_config_gives_the_paper_objective(config):
    """config/config.yaml `objective` = eq. 15 barrier, eta 1000, eps 1e-4, matrix residual."""
    problem = PoseProblem.from_config(UR3, TARGETS["home"], config["objective"])
    assert problem.penalty == Penalty("barrier", 1000.0, 1e-4)
    assert problem.residual.kind == "matrix"


@pytest.mark.parametrize("arm_name", sorted(ARMS))
@pytest.mark.parametrize(
    "penalty, residual",
    [
        (Penalty("barrier", eps=0.05), Residual()),
        (Penalty("smooth", eta=2.0, eps=1e-3), Residual("physical", 0.3)),
        (Penalty("none"), Residual(form="root")),
    ],
)
def test_compiled_measures_equal_the_numpy_references(arm_name, penalty, residual):
    arm = ARMS[arm_name]
    problem = PoseProblem(arm, TARGETS["industrial_painting"], penalty, residual)
    T_d = problem.target.matrix
    for q in np.random.default_rng(21).uniform(-np.pi, np.pi, (25, arm.n_joints)):
        m, T, smin = problem.measures(q), arm.fk(q), float(arm.sigma_min(q))
        want = {
            "f_pose": pose_error.f_pose(T_d, T),
            "fitness": residual.value(T_d, T) + penalty.value(smin),
            "position_mm": pose_error.translation_mm(T_d[:3, 3], T[:3, 3]),
            "rotation_deg": pose_error.rotation_deg(T_d[:3, :3], T[:3, :3]),
            "mse": pose_error.mse(T_d, T),
            "sigma_min": smin,
        }
        for key, value in want.items():
            assert getattr(m, key) == pytest.approx(float(value), rel=1e-11, abs=1e-13), key
