"""The compiled closed form (kinematics.analytic_kernels) against the Python reference
(kinematics.analytic): every solution, label and nearest-solution column; the batch closed form
(solve_batch(method="analytic"), all_solutions); the league's Analytic solver; the Monte Carlo's
branch columns."""

from __future__ import annotations

import math

import numpy as np
import pytest

from ikbench import solve_batch
from ikbench.kinematics import analytic
from ikbench.kinematics import analytic_kernels as ak
from ikbench.kinematics.angles import wrap_angles
from ikbench.kinematics.objective import PoseProblem
from ikbench.kinematics.pose import Pose
from ikbench.kinematics.robot import DHRobot
from ikbench.paper.montecarlo import result_columns
from ikbench.solvers import Budget, get_solver, seeding
from ikbench.solvers.analytic_batch import UNREACHABLE, all_solutions

PI = np.pi
TOLERANCE = 1e-12  # rad: what the issue asks of the solutions; they are equal bit for bit


def variant(ur3: DHRobot, name: str, lower, upper, home=None) -> DHRobot:
    """The UR3's DH table with other joint limits."""
    home = ur3.home if home is None else home
    return DHRobot(a=ur3.a, alpha=ur3.alpha, d=ur3.d, lower=lower, upper=upper, home=home,
                   name=name)  # fmt: skip


@pytest.fixture(scope="module")
def arms(ur3) -> dict[str, DHRobot]:
    """The UR3 (limits [-pi, pi]), the UR5 (+-2 pi), the UR3 on [0, 2 pi] and on a narrow wrist."""
    ur5 = DHRobot(a=[0, -0.425, -0.39225, 0, 0, 0], alpha=ur3.alpha,
                  d=[0.089159, 0, 0, 0.10915, 0.09465, 0.0823], lower=[-2 * PI] * 6,
                  upper=[2 * PI] * 6, home=ur3.home, name="UR5")  # fmt: skip
    return {
        "UR3": ur3,
        "UR5": ur5,
        "UR3 [0, 2pi]": variant(ur3, "UR3 [0, 2pi]", [0.0] * 6, [2 * PI] * 6, ur3.home % (2 * PI)),
        "UR3 narrow": variant(
            ur3, "UR3 narrow", [-PI] * 3 + [-1.5] * 3, [PI] * 3 + [1.5] * 3, np.zeros(6)
        ),
    }


def compiled(robot: DHRobot, T) -> tuple[np.ndarray, list[str]]:
    """(solutions (k, 6), labels) of the compiled closed form."""
    geometry, lower, upper = ak.ur_arrays(robot)
    Q, codes = np.empty((ak.MAX_SOLUTIONS, 6)), np.empty(ak.MAX_SOLUTIONS, dtype=np.int64)
    count = ak.ur_solutions(geometry, lower, upper, np.array(T, dtype=float), Q, codes)
    return Q[:count].copy(), [ak.BRANCH_LABELS[c] for c in codes[:count]]


def assert_same_solutions(robot: DHRobot, T) -> int:
    """The compiled solutions of T equal the reference's (count, order, q bit for bit, so to
    TOLERANCE, labels); returns how many."""
    reference = analytic.analytic_solutions(robot, T)
    Q, labels = compiled(robot, T)
    assert len(labels) == len(reference)
    if reference:
        np.testing.assert_allclose(Q, [s.q for s in reference], rtol=0, atol=TOLERANCE)
        np.testing.assert_array_equal(Q, [s.q for s in reference])
    assert labels == [s.branch for s in reference]
    return len(labels)


# ---------------------------------------------------------------------------- the closed form
def test_paper_poses_have_the_reference_solutions(ur3, config, paper_poses):
    poses = [p.matrix for p in paper_poses.values()]
    poses += [ur3.fk(np.radians(config["robot"]["home_deg"]))]
    counts = [assert_same_solutions(ur3, T) for T in poses]
    assert counts == [8, 4, 4, 8]  # the reference's counts within the UR3's [-pi, pi] limits


@pytest.mark.parametrize("arm", ["UR3", "UR5", "UR3 [0, 2pi]", "UR3 narrow"])
def test_random_reachable_poses_have_the_reference_solutions(arms, arm):
    robot = arms[arm]
    rng = np.random.default_rng(29)
    qs = rng.uniform(robot.lower, robot.upper, size=(400, 6))
    counts = [assert_same_solutions(robot, T) for T in robot.fk(qs)]
    assert min(counts) >= 1  # FK(q) of q within the limits: q itself is a solution
    if arm != "UR3 narrow":
        assert counts.count(8) > 200


def test_degenerate_poses_have_the_reference_solutions(ur3):
    a2, a3, d5 = ur3.a[1], ur3.a[2], ur3.d[4]
    q2, q3 = -PI / 2 - 0.2, 0.3  # the wrist centre over the shoulder's tie: one shoulder branch
    shoulder_q4 = np.arcsin(-(a2 * np.cos(q2) + a3 * np.cos(q2 + q3)) / d5) - q2 - q3
    cases = {
        "wrist q5 = 0": [0.3, -1.0, 1.2, 0.4, 0.0, 0.7],
        "wrist q5 = pi": [0.3, -1.0, 1.2, 0.4, PI, 0.7],
        "elbow stretched": [0.3, -1.0, 0.0, 0.4, 1.0, 0.7],
        "elbow folded": [0.3, -1.0, PI, 0.4, 1.0, 0.7],
        "shoulder singular": [0.3, q2, q3, shoulder_q4, 1.0, 0.7],
    }
    counts = {name: assert_same_solutions(ur3, ur3.fk(np.array(q))) for name, q in cases.items()}
    assert counts["shoulder singular"] == 4
    assert counts["elbow stretched"] < 8 and counts["wrist q5 = 0"] < 8


def test_unreachable_poses_have_no_solution(ur3):
    far = ur3.fk(ur3.home)
    far[:3, 3] *= 4.0  # beyond the reach
    inside = np.eye(4)
    inside[:3, 3] = [0.0, 0.0, 0.3 + ur3.d[5]]  # wrist centre inside the |d4| cylinder
    narrow = variant(ur3, "narrow", [-PI] * 3 + [-0.5] * 3, [PI] * 3 + [0.5] * 3, np.zeros(6))
    for robot, T in ((ur3, far), (ur3, inside), (narrow, narrow.fk([0.3, -1.0, 1.2, 2, 2, 2]))):
        assert analytic.analytic_solutions(robot, T) == []
        assert compiled(robot, T)[0].shape == (0, 6)
        assert ak.branch_columns(robot, T, robot.home)[0] == ""
        assert math.isnan(ak.branch_columns(robot, T, robot.home)[1])


def test_arm_without_the_ur_structure_has_no_closed_form(ur3):
    alpha = list(ur3.alpha)
    alpha[3] = -PI / 2
    bent = DHRobot(a=ur3.a, alpha=alpha, d=ur3.d, lower=ur3.lower, upper=ur3.upper,
                   home=ur3.home, name="bent")  # fmt: skip
    with pytest.raises(analytic.NotAnalyticError, match="alpha4"):
        ak.ur_arrays(bent)
    branch, distance = ak.branch_columns(bent, bent.fk(bent.home), bent.home)
    assert branch == "" and math.isnan(distance)
    problem = PoseProblem(bent, Pose.from_transform("t", bent.fk(bent.home)))
    with pytest.raises(ValueError, match="bent does not have the UR structure"):
        get_solver("Analytic").solve(problem, None, None, 0)
    with pytest.raises(ValueError, match="bent does not have the UR structure"):
        solve_batch(bent.fk(bent.home)[None], bent, method="analytic")


def test_branch_columns_are_the_reference_columns_bit_for_bit(ur3, arms):
    """The Monte Carlo's (branch, ik_distance_rad): the same label and the same float as the
    Python closed form, so the run tables and every table built on them do not change."""
    rng = np.random.default_rng(7)
    for robot in arms.values():
        qs = rng.uniform(robot.lower, robot.upper, size=(1500, 6))
        for q, T in zip(qs, robot.fk(qs), strict=True):
            seed = q + rng.normal(scale=0.4, size=6)  # a solver's answer near some solution
            assert ak.branch_columns(robot, T, seed) == analytic.branch_columns(robot, T, seed)


def test_branch_columns_refuse_malformed_input(ur3):
    with pytest.raises(ValueError, match="NaN or inf"):
        ak.branch_columns(ur3, np.full((4, 4), np.nan), ur3.home)
    with pytest.raises(ValueError, match="NaN or inf"):
        ak.branch_columns(ur3, np.eye(4), np.full(6, np.nan))
    with pytest.raises(ValueError, match=r"\(4, 4\) pose and a \(6,\) q"):
        ak.branch_columns(ur3, np.eye(4), np.zeros(5))


def test_monte_carlo_labels_come_from_the_compiled_closed_form(ur3, paper_poses):
    """result_columns' branch columns (as a Monte Carlo run writes them) equal the reference's
    bit for bit, for converged LM answers (whose branch is their own) and for short PSO runs
    (answers far from every solution), on the paper's poses."""
    budget = Budget(population=10, max_iterations=20)
    converged = 0
    for name, pose in paper_poses.items():
        problem = PoseProblem(ur3, pose)
        for solver, run in (("LM", 0), ("LM", 1), ("PSO", 0), ("PSO", 1), ("PSO", 2)):
            rng = seeding.run_generator(1, name, run)
            result = get_solver(solver).solve(problem, None, budget, rng)
            columns = result_columns(result, ur3, pose)
            reference = analytic.branch_columns(ur3, pose.matrix, result.q)
            assert (columns["branch"], columns["ik_distance_rad"]) == reference
            if solver == "LM" and result.f_pose < 1e-9:
                assert columns["branch"] == analytic.branch_of(ur3, result.q)
                converged += 1
    assert converged >= 2


# ---------------------------------------------------------------------------- the helpers
def test_wrapping_equals_pythons_modulo_at_the_edges():
    """The modulo without fmod (|y| < 4 pi) gives Python's bits, at the boundaries too."""
    from numba import njit

    wrap = njit(lambda x: ak._wrap(x))
    top = njit(lambda x: ak._wrap_closed_top(x))
    tau = 2 * PI
    edges = [0.0, -0.0, PI, -PI, tau, -tau, 2 * tau, -2 * tau, 3 * PI, -3 * PI, 1e-300, -1e-300]
    edges += [np.nextafter(x, s) for x in (PI, -PI, tau, -tau, 3 * PI, -3 * PI) for s in (-9, 9)]
    values = edges + list(np.random.default_rng(3).uniform(-20, 20, 2000))
    mod = njit(lambda y: ak._mod_tau(y))
    for x in values:
        assert wrap(x) == wrap_angles(float(x)), x
        assert top(x) == PI - (PI - float(x)) % tau, x
        y = float(x)
        assert math.copysign(1.0, mod(y)) == math.copysign(1.0, y % tau) and mod(y) == y % tau


def test_duplicate_test_decides_as_the_wrapped_distance():
    """The de-duplication's shortcut (a joint far from a whole turn apart) decides as the
    reference's wrapped distance against DEDUP_TOL, for rows near and across the tolerance."""
    from numba import njit

    distinct = njit(lambda a, b: ak._distinct(a, b))
    rng = np.random.default_rng(4)
    decided = []
    for _ in range(3000):
        a = rng.uniform(-PI, PI, 6)
        turns = rng.choice([0.0, 2 * PI, -2 * PI], 6)
        b = a + turns + rng.normal(size=6) * 10.0 ** rng.uniform(-13, -8, 6)
        if rng.uniform() < 0.2:  # one joint far apart
            b[rng.integers(6)] += rng.uniform(1e-8, 1e-3)
        expected = analytic._wrapped_distance(list(a), list(b)) >= analytic.DEDUP_TOL
        assert distinct(a, b) == expected, (a, b)
        decided.append(expected)
    assert 0.1 < np.mean(decided) < 0.9  # both outcomes tested


def test_hypot_equals_pythons_bit_for_bit():
    from numba import njit

    hypot = njit(lambda x, y: ak.py_hypot(x, y))
    rng = np.random.default_rng(11)
    x = rng.normal(size=5000) * 10.0 ** rng.uniform(-150, 150, 5000)
    y = x * rng.uniform(0, 3, 5000)
    y[::2] = rng.normal(size=2500)
    for a, b in zip(x, y, strict=True):
        assert hypot(a, b) == math.hypot(a, b)
    assert hypot(3.0, 4.0) == 5.0 and hypot(0.0, -0.0) == 0.0
    assert hypot(math.inf, math.nan) == math.inf and math.isnan(hypot(math.nan, 1.0))


# ---------------------------------------------------------------------------- the batch
def nearest_reference(robot: DHRobot, T, start) -> np.ndarray | None:
    """The reference solution of T nearest to start (the first of equals), None if none."""
    solutions = analytic.analytic_solutions(robot, T)
    if not solutions:
        return None
    qs = np.array([s.q for s in solutions])
    return qs[int(np.argmin(np.linalg.norm(wrap_angles(qs - start), axis=1)))]


def test_solve_batch_analytic_answers_the_nearest_exact_solution(ur3):
    rng = np.random.default_rng(5)
    T = ur3.fk(rng.uniform(ur3.lower, ur3.upper, size=(60, 6)))
    T[7, :3, 3] *= 5.0  # unreachable
    T[11, 0, 0] = np.nan  # invalid
    result = solve_batch(T, ur3, method="analytic")
    nominal = 0.5 * (ur3.lower + ur3.upper)
    for k in range(len(T)):
        if k == 11:
            continue
        expected = nearest_reference(ur3, T[k], nominal)
        if expected is None:
            assert k == 7
            assert np.isnan(result.q[k]).all()
            continue
        np.testing.assert_allclose(result.q[k], expected, rtol=0, atol=TOLERANCE)
    assert result.status[7] == "unsolved" and result.message[7] == UNREACHABLE
    assert result.status[11] == "invalid" and "NaN" in result.message[11]
    solved = np.delete(np.arange(len(T)), [7, 11])
    assert result.success[solved].all() and (result.status[solved] == "solved").all()
    assert (result.position_error_m[solved] < 1e-12).all()
    assert result.evaluations[0] == len(analytic.analytic_solutions(ur3, T[0]))
    assert result.attempts[11] == 0 and result.attempts[0] == 1
    one = solve_batch(T, ur3, method="analytic", workers=1, start="home")
    for k in solved[:10]:
        np.testing.assert_allclose(one.q[k], nearest_reference(ur3, T[k], ur3.home), rtol=0,
                                   atol=TOLERANCE)  # fmt: skip


def test_solve_batch_analytic_is_the_same_on_any_number_of_workers(ur3):
    T = ur3.fk(np.random.default_rng(8).uniform(ur3.lower, ur3.upper, size=(100, 6)))
    one, two = (solve_batch(T, ur3, method="analytic", workers=w) for w in (1, 2))
    np.testing.assert_array_equal(one.q, two.q)
    np.testing.assert_array_equal(one.position_error_m, two.position_error_m)


def test_all_solutions_are_the_reference_solutions(arms):
    robot = arms["UR5"]
    T = robot.fk(np.random.default_rng(9).uniform(robot.lower, robot.upper, size=(40, 6)))
    T[3, :3, 3] *= 10.0
    every = all_solutions(T, robot)
    for k in range(len(T)):
        reference = analytic.analytic_solutions(robot, T[k])
        count = every.count[k]
        assert count == len(reference)
        np.testing.assert_allclose(every.q[k, :count], [s.q for s in reference] or
                                   np.empty((0, 6)), rtol=0, atol=TOLERANCE)  # fmt: skip
        assert np.isnan(every.q[k, count:]).all()
        assert list(every.branch[k, :count]) == [s.branch for s in reference]
        assert set(every.branch[k, count:]) <= {""}
    assert every.count[3] == 0


def test_solve_batch_refuses_an_unknown_method(ur3):
    with pytest.raises(ValueError, match="method must be 'lm' or 'analytic'"):
        solve_batch(np.eye(4)[None], ur3, method="closed")


# ---------------------------------------------------------------------------- the league floor
def test_analytic_solver_is_the_python_composition(ur3, config):
    """The compiled run's answer, fitness, f_pose and measures are what the Python closed form,
    PoseProblem.evaluate and PoseProblem.measures give (bit for bit), for each objective."""
    rng = np.random.default_rng(12)
    qs = rng.uniform(ur3.lower, ur3.upper, size=(20, 6))
    solver = get_solver("Analytic")
    objectives = [config["objective"], {"penalty": "smooth"}, {"penalty": "none"},
                  {"residual": {"kind": "physical"}}, {"residual": {"form": "root"}}]  # fmt: skip
    for i, T in enumerate(ur3.fk(qs)):
        objective = objectives[i % len(objectives)]
        problem = PoseProblem.from_config(ur3, Pose.from_transform(f"t{i}", T), objective)
        seed = rng.uniform(ur3.lower, ur3.upper)[None]
        result = solver.solve(problem, None, Budget(), seeding.run_generator(0, "t", i),
                              initial_points=seed)  # fmt: skip
        np.testing.assert_array_equal(result.q, nearest_reference(ur3, T, seed[0]))
        fitness, f_pose = np.empty(1), np.empty(1)
        problem.evaluate(result.q[None], fitness, f_pose)
        assert (result.fitness, result.f_pose) == (fitness[0], f_pose[0])
        assert result.measures == problem.measures(result.q)
        assert result.stop_reason == "tolerance" and result.iterations == 0
        count = len(analytic.analytic_solutions(ur3, T))
        assert result.evaluations == result.info["solutions"] == count
        assert list(result.evaluations_curve) == [count]
        assert list(result.best_fitness) == [fitness[0]] and list(result.best_f_pose) == [f_pose[0]]
        assert result.solver == "Analytic" and 0 < result.search_s <= result.time_s


def test_analytic_solver_seeds_and_unreachable_target(ur3):
    solver = get_solver("Analytic")
    far = Pose.from_matrix("far", [2.0, 0.0, 0.0], np.eye(3))
    problem = PoseProblem(ur3, far)
    outside = np.full((1, 6), 9.0)  # clipped into the limits, as check_initial_points does
    result = solver.solve(problem, None, None, 0, initial_points=outside)
    np.testing.assert_array_equal(result.q, np.clip(outside[0], ur3.lower, ur3.upper))
    assert result.stop_reason == "max_iterations" and result.evaluations == 0
    home = solver.solve(problem, {"q0": "home"}, None, 0)
    np.testing.assert_array_equal(home.q, ur3.home)
    nominal = solver.solve(problem, {"q0": "nominal"}, None, 0, initial_points=[[0.1] * 6])
    np.testing.assert_array_equal(nominal.q, [0.1] * 6)  # a list: checked in Python
    with pytest.raises(ValueError, match="initial_points contains NaN"):
        solver.solve(problem, None, None, 0, initial_points=np.full((1, 6), np.nan))
    with pytest.raises(ValueError, match="initial_points must have shape"):
        solver.solve(problem, None, None, 0, initial_points=np.zeros((1, 5)))
    with pytest.raises(ValueError, match="needs a PoseProblem"):
        solver.solve(object(), None, None, 0)
