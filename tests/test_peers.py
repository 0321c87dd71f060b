"""The league's peer solvers: URDF round trip, TRAC-IK, the least-squares LMs, LM with restarts,
the analytic floor, the time limit and the missing optional package."""

from __future__ import annotations

import importlib
import math
import sys
import time
import xml.etree.ElementTree as ET

import numpy as np
import pytest
from scipy.optimize import least_squares
from scipy.spatial.transform import Rotation

from ikbench.kinematics import chain_kernels, linalg_kernels, pose_error
from ikbench.kinematics.analytic import analytic_solutions
from ikbench.kinematics.objective import PoseProblem, Residual
from ikbench.kinematics.pose import Pose
from ikbench.kinematics.robot import DHRobot
from ikbench.kinematics.urdf_write import BASE_LINK, TIP_LINK, robot_urdf
from ikbench.solvers import Budget, get_solver, solver_names
from ikbench.solvers.batch import solve_batch
from ikbench.solvers.peers import _restarts, tracik
from ikbench.solvers.peers.least_squares import (
    LIMIT_STALL_STEPS,
    LIMIT_WEIGHT,
    STALL_STEPS,
    compiled_lm,
    limit_residual,
    residual_jacobian,
)
from ikbench.solvers.warmup import warm_up_all
from kernel_args import kernel_limits

PEERS = ["TRAC-IK", "LSQ-LM", "LSQ-LM-jit", "LM-restarts", "ikpy", "Analytic"]
EPS = 1e-5


@pytest.fixture(scope="module", autouse=True)
def warmed(ur3, paper_poses):
    warm_up_all(PoseProblem(ur3, paper_poses["home"]))


def random_joints(robot, count, seed=0):
    rng = np.random.default_rng(seed)
    return rng.uniform(robot.lower, robot.upper, (count, robot.n_joints))


def solved(robot, pose, q) -> bool:
    return bool(np.all(pose_error.axis_errors(pose.matrix, robot.fk(q)) <= EPS))


# ---------------------------------------------------------------------------- URDF
def urdf_fk(text: str, q: np.ndarray) -> np.ndarray:
    """FK of a URDF chain composed here from its XML: origin (xyz, rpy) then Rz(q) per joint."""
    T = np.eye(4)
    joints = ET.fromstring(text).findall("joint")
    k = 0
    for joint in joints:
        origin = joint.find("origin")
        A = np.eye(4)
        A[:3, :3] = Rotation.from_euler("xyz", [float(v) for v in origin.get("rpy").split()]
                                        ).as_matrix()  # fmt: skip
        A[:3, 3] = [float(v) for v in origin.get("xyz").split()]
        T = T @ A
        if joint.get("type") == "revolute":
            R = np.eye(4)
            R[:3, :3] = Rotation.from_rotvec([0.0, 0.0, q[k]]).as_matrix()
            T = T @ R
            k += 1
    assert k == len(q)
    return T


def test_urdf_chain_is_the_dh_chain(ur3):
    text = robot_urdf(ur3)
    root = ET.fromstring(text)
    assert [j.find("child").get("link") for j in root.findall("joint")][-1] == TIP_LINK
    assert root.findall("joint")[0].find("parent").get("link") == BASE_LINK
    limits = [float(j.find("limit").get("lower")) for j in root.findall("joint")[:6]]
    np.testing.assert_array_equal(limits, ur3.lower)
    for q in random_joints(ur3, 50):
        np.testing.assert_allclose(urdf_fk(text, q), ur3.fk(q), rtol=0, atol=1e-12)


def test_tracik_chain_fk_equals_ours(ur3):
    module = pytest.importorskip("pytracik")
    chain = module.TRAC_IK(BASE_LINK, TIP_LINK, robot_urdf(ur3), 0.005, EPS, module.Speed)
    assert module.get_num_joints(chain) == 6
    for q in random_joints(ur3, 200, seed=1):
        np.testing.assert_allclose(module.fk(chain, q), ur3.fk(q), rtol=0, atol=1e-12)


# ---------------------------------------------------------------------------- the paper's poses
@pytest.mark.parametrize("pose", ["home", "industrial_painting", "near_singular"])
@pytest.mark.parametrize("solver", PEERS)
def test_peers_solve_the_paper_poses(ur3, paper_poses, pose, solver):
    if solver == "TRAC-IK":
        pytest.importorskip("pytracik")
    target = paper_poses[pose]
    hp = {"timeout": 0.1} if solver == "TRAC-IK" else None  # generous: the machine is shared
    result = get_solver(solver).solve(PoseProblem(ur3, target), hp, None, 3)
    assert result.stop_reason == "tolerance"
    assert solved(ur3, target, result.q)
    assert np.all(result.q >= ur3.lower) and np.all(result.q <= ur3.upper)
    exact = min(np.abs(np.mod(s.q - result.q + np.pi, 2 * np.pi) - np.pi).max()
                for s in analytic_solutions(ur3, target.matrix))  # fmt: skip
    assert exact < 1e-3  # one of the closed-form solutions (near_singular: ill-conditioned)


def test_peers_are_registered_after_the_paper_solvers():
    names = solver_names(plugins=False)  # installed plugins come last (test_plugins.py)
    registered = [*PEERS, "RTB-LM", "RTB-GN", "RTB-NR", "Pinocchio-CLIK"]  # test_library_peers
    assert names[-len(registered) :] == registered
    assert solver_names(peers=False, plugins=False) == names[: -len(registered)]
    for name in registered:
        assert get_solver(name).name == name


# ---------------------------------------------------------------------------- least squares
def test_twelve_residual_jacobian_is_exact(ur3, paper_poses):
    target = paper_poses["industrial_painting"]
    for q in random_joints(ur3, 5, seed=2):
        r, J = residual_jacobian(ur3, target, q)
        T = ur3.fk(q)
        np.testing.assert_allclose(r[:3], T[:3, 3] - target.position, atol=1e-15)
        np.testing.assert_allclose(r[3:], (T[:3, :3] - target.rotation).ravel(), atol=1e-15)
        h = 1e-6
        numeric = np.column_stack([
            (residual_jacobian(ur3, target, q + h * e)[0]
             - residual_jacobian(ur3, target, q - h * e)[0]) / (2 * h)
            for e in np.eye(6)
        ])  # fmt: skip
        np.testing.assert_allclose(J, numeric, rtol=0, atol=1e-9)


def direct_attempt(solver, robot, target, q0):
    """One attempt of a least-squares peer at its defaults, called without the solver class."""
    if solver == "LSQ-LM":
        return least_squares(
            lambda q: residual_jacobian(robot, target, q)[0], q0,
            jac=lambda q: residual_jacobian(robot, target, q)[1], method="lm",
            xtol=1e-12, ftol=1e-12, gtol=1e-12, max_nfev=100,
        ).x  # fmt: skip
    q = np.array(q0, dtype=np.float64)
    args = (*chain_kernels.chain_arrays(robot), linalg_kernels.kernel_array(target.position),
            linalg_kernels.kernel_array(target.rotation, (9,)))  # fmt: skip
    compiled_lm(q, *args, 1e-10, 100, *kernel_limits(robot), LIMIT_WEIGHT, STALL_STEPS,
                LIMIT_STALL_STEPS)  # fmt: skip
    return q


@pytest.mark.parametrize("solver", ["LSQ-LM", "LSQ-LM-jit"])
def test_least_squares_solve_is_its_attempt_bit_for_bit(ur3, paper_poses, solver):
    """One attempt from home through the solver's solve path is the direct call of its method
    (scipy's LM, the compiled LM) moved into the joint limits, to the last bit, on every paper
    pose: a fold of the two solve paths that changed a setting or an argument fails this."""
    for target in paper_poses.values():
        result = get_solver(solver).solve(PoseProblem(ur3, target), {"max_attempts": 1}, None, 0)
        direct = direct_attempt(solver, ur3, target, np.array(ur3.home, dtype=np.float64))
        expected = _restarts.into_limits(direct, np.asarray(ur3.lower), np.asarray(ur3.upper))
        assert result.q.tobytes() == expected.tobytes(), target.name


@pytest.mark.parametrize(
    ("solver", "key"),
    [("LSQ-LM", "max_nfev"), ("LSQ-LM-jit", "max_iterations"), ("LSQ-LM", "solver_tolerance"),
     ("LSQ-LM-jit", "epsilon"), ("LM-restarts", "max_attempts")],
)  # fmt: skip
def test_restart_peers_name_a_bad_hyperparameter(solver, key):
    with pytest.raises(ValueError, match=f"^{solver} hyperparameter '{key}' must be"):
        get_solver(solver).resolve({key: 0})


@pytest.mark.parametrize(
    "key", ["limit_weight", "stall_steps", "limit_stall_steps", "library_seeds"]
)
def test_lsq_lm_jit_names_a_negative_limit_weight_or_stall_window(key):
    with pytest.raises(ValueError, match=f"^LSQ-LM-jit hyperparameter '{key}' must be >= 0"):
        get_solver("LSQ-LM-jit").resolve({key: -1})


def test_compiled_lm_takes_gauss_newton_like_steps(ur3, paper_poses):
    """Near a solution the damped step converges in a handful of iterations (quadratic rate):
    a broken gain ratio or damping update fails this."""
    target = paper_poses["near_singular"]
    q_star = analytic_solutions(ur3, target.matrix)[0].q
    result = get_solver("LSQ-LM-jit").solve(
        PoseProblem(ur3, target), None, None, 0, initial_points=(q_star + 0.05)[None]
    )
    assert result.iterations == 0 and result.evaluations <= 12  # one attempt, few FK calls
    assert solved(ur3, target, result.q)


def _far_target(ur3) -> tuple[Pose, tuple]:
    """A target 5 m out of the UR3's reach and the kernels' arguments for it."""
    far = np.eye(4)
    far[0, 3] = 5.0
    target = Pose.from_transform("far", far)
    args = (*chain_kernels.chain_arrays(ur3), linalg_kernels.kernel_array(target.position),
            linalg_kernels.kernel_array(target.rotation, (9,)))  # fmt: skip
    return target, args


def test_lsq_lm_jit_restarts_after_max_iterations_steps(ur3):
    """An attempt ends after max_iterations steps (default 50), one FK + Jacobian each plus the
    start's: on a target 5 m out of reach every step is taken, so the capped LM (no stall stop)
    counts cap + 1 evaluations, and three attempts of the solver and of solve_batch 3 x (50 + 1
    + the check)."""
    target, args = _far_target(ur3)
    q = np.array(ur3.home, dtype=np.float64)
    limits = (*kernel_limits(ur3), LIMIT_WEIGHT, 0, 0)
    assert [compiled_lm(q.copy(), *args, 1e-10, cap, *limits) for cap in (1, 7, 50)] == [2, 8, 51]
    solver = get_solver("LSQ-LM-jit")
    assert solver.defaults["max_iterations"] == 50
    hp = {"max_attempts": 3, "stall_steps": 0}
    result = solver.solve(PoseProblem(ur3, target), hp, None, 0)
    assert result.stop_reason == "max_iterations" and result.info["attempts"] == 3
    assert result.evaluations == 3 * 52
    batch = solve_batch(target.matrix[None], ur3, max_attempts=3, stall_steps=0)
    assert batch.attempts[0] == 3 and batch.evaluations[0] == 3 * 52


def test_limit_rows_are_the_signed_distance_into_the_limits():
    """r[12 + i] = weight * the signed distance from q_i to the nearest angle kept unclipped
    by a move into [lower, upper] by whole turns: 0 inside (and on a joint spanning a turn),
    q - upper past the upper limit, q - lower - 2 pi where the lower limit is nearer the other
    way round; the returned share of the cost is half their sum of squares."""
    lower, upper = np.array([-1.0, -1.0, -1.0, -1.0, -math.pi]), np.array([0.5] * 4 + [math.pi])
    q = np.array([0.2, 0.7, -1.5, 0.6 + 2 * math.pi, 5.0])
    r = np.full(12 + 5, np.nan)
    half = limit_residual(q, lower, upper, 3.0, r)
    # q2 is 0.2 past 0.5; q3 = -1.5 is 0.5 below -1 (its turn-shifted 4.78 is 4.28 past 0.5);
    # q4 = 0.6 + 2 pi is 0.1 past 0.5 after a whole turn; q5's joint spans a turn
    expected = 3.0 * np.array([0.0, 0.2, -0.5, 0.1, 0.0])
    np.testing.assert_allclose(r[12:], expected, rtol=0, atol=1e-12)
    assert half == pytest.approx(0.5 * float(expected @ expected), abs=1e-12)
    assert limit_residual(q, lower, upper, 0.0, r) == 0.0 and not r[12:].any()
    h = 1e-7  # the rows' derivative is the weight wherever they are not zero
    for i in (1, 2, 3):
        shifted, plus = q.copy(), np.empty(17)
        shifted[i] += h
        limit_residual(shifted, lower, upper, 3.0, plus)
        assert (plus[12 + i] - expected[i]) / h == pytest.approx(3.0, rel=1e-6)


def test_limit_rows_slide_a_redundant_arm_into_its_limits():
    """A planar 4R arm (links 0.3 m, joint 1 in [-0.5, 0.5]) started at a solution with q1 =
    0.8: without the rows the LM stops at once (1 evaluation, q unchanged, beyond the limit);
    with them it follows the arm's self-motion to a solution on the limit (within the solver
    tolerance): FK of the answer moved into the limits equals the target and, the arm being
    planar, its joint angles still sum to the target's 1.0 rad."""
    n = 4
    robot = DHRobot(a=[0.3] * n, alpha=[0.0] * n, d=[0.0] * n, lower=[-0.5] + [-math.pi] * 3,
                    upper=[0.5] + [math.pi] * 3, home=[0.0] * n, name="planar-4R")  # fmt: skip
    lower, upper = kernel_limits(robot)
    q_beyond = np.array([0.8, 1.0, -1.2, 0.4])
    T = robot.fk(q_beyond)
    args = (*chain_kernels.chain_arrays(robot), linalg_kernels.kernel_array(T[:3, 3]),
            linalg_kernels.kernel_array(T[:3, :3], (9,)))  # fmt: skip
    q = q_beyond.copy()
    assert compiled_lm(q, *args, 1e-10, 50, lower, upper, 0.0, 0, 0) == 1
    assert q.tobytes() == q_beyond.tobytes()
    q = q_beyond.copy()
    compiled_lm(q, *args, 1e-10, 50, lower, upper, LIMIT_WEIGHT, STALL_STEPS, LIMIT_STALL_STEPS)
    slack = 1e-10 / LIMIT_WEIGHT  # converged: every row, the limit rows too, within 1e-10
    assert np.all(q >= lower - slack) and np.all(q <= upper + slack) and q[0] > 0.5 - 1e-3
    answer = _restarts.into_limits(q, lower, upper)
    np.testing.assert_allclose(robot.fk(answer), T, rtol=0, atol=1e-9)
    assert float(answer.sum()) == pytest.approx(1.0, abs=1e-9)


def _cost(ur3, target, q) -> float:
    """F = 0.5 ||r||^2 of the 12 pose rows (the UR3's joints span a turn: no limit rows)."""
    r, _ = residual_jacobian(ur3, target, q)
    return 0.5 * float(r @ r)


@pytest.mark.parametrize("stall_steps", [3, STALL_STEPS])
def test_lsq_lm_jit_stops_a_stalled_attempt(ur3, stall_steps):
    """An attempt stops at the first step whose cost has not halved over the last stall_steps
    accepted steps (cost > 1e-6): the stop is found here from capped attempts without a stall
    stop (step j accepted iff q changed, F from the residual), and the stalled attempt counts
    the evaluations of the attempt capped there; the solver and solve_batch count the same."""
    target, args = _far_target(ur3)
    start = np.array(ur3.home, dtype=np.float64)
    limits = (*kernel_limits(ur3), LIMIT_WEIGHT)

    def capped(cap):
        q = start.copy()
        return q, compiled_lm(q, *args, 1e-10, cap, *limits, 0, 0)

    costs, previous, stop = [_cost(ur3, target, start)], start, None
    for j in range(1, 51):
        q, _ = capped(j)
        if not np.array_equal(q, previous):
            costs.append(_cost(ur3, target, q))
        previous = q
        a = len(costs) - 1
        if a >= stall_steps and costs[-1] > 1e-6 and costs[-1] > 0.5 * costs[a - stall_steps]:
            stop = j
            break
    assert stop is not None and stop < 50  # the far target stalls well before the cap
    q = start.copy()
    expected = capped(stop)
    assert compiled_lm(q, *args, 1e-10, 50, *limits, stall_steps, 0) == expected[1]
    assert q.tobytes() == expected[0].tobytes()
    hp = {"max_attempts": 1, "stall_steps": stall_steps}
    result = get_solver("LSQ-LM-jit").solve(PoseProblem(ur3, target), hp, None, 0)
    assert result.evaluations == expected[1] + 1
    batch = solve_batch(target.matrix[None], ur3, max_attempts=1, start="home",
                        stall_steps=stall_steps)  # fmt: skip
    assert batch.evaluations[0] == expected[1] + 1


@pytest.mark.parametrize("target_q", [[0.8, 1.0, -1.2], [1.2, 0.5, 0.3], [-1.5, 0.4, 0.4]])
def test_a_stall_against_a_limit_is_cut_after_limit_stall_steps(target_q):
    """While a joint is beyond its limits (a limit row active) the stall window is
    limit_stall_steps (2), else stall_steps (5): on a planar 3R arm whose targets need q1
    beyond [-0.5, 0.5], the stop found here from capped attempts without a stall stop (cost
    with the limit rows, the window chosen by the accepted iterate's rows) is where the
    default attempt stops, earlier than with the window 5 everywhere; the solver's first
    attempt and solve_batch's count the same."""
    n = 3
    robot = DHRobot(a=[0.3] * n, alpha=[0.0] * n, d=[0.0] * n, lower=[-0.5, -math.pi, -math.pi],
                    upper=[0.5, math.pi, math.pi], home=[0.0] * n, name="planar-3R")  # fmt: skip
    lower, upper = kernel_limits(robot)
    target = Pose.from_transform("t", robot.fk(np.array(target_q)))
    args = (*chain_kernels.chain_arrays(robot), linalg_kernels.kernel_array(target.position),
            linalg_kernels.kernel_array(target.rotation, (9,)))  # fmt: skip
    start = np.zeros(n)

    def capped(cap, stall=0, limit_stall=0):
        q = start.copy()
        return q, compiled_lm(q, *args, 1e-10, cap, lower, upper, LIMIT_WEIGHT, stall,
                              limit_stall)  # fmt: skip

    def cost_and_limited(q):
        rows = np.zeros(12 + n)
        half = limit_residual(q, lower, upper, LIMIT_WEIGHT, rows)
        r, _ = residual_jacobian(robot, target, q)
        return 0.5 * float(r @ r) + half, bool(np.any(rows[12:] != 0.0))

    costs, previous, stop = [cost_and_limited(start)[0]], start, None
    for j in range(1, 51):
        q, _ = capped(j)
        if not np.array_equal(q, previous):
            costs.append(cost_and_limited(q)[0])
        previous = q
        a = len(costs) - 1
        window = LIMIT_STALL_STEPS if cost_and_limited(q)[1] else STALL_STEPS
        if a >= window and costs[-1] > 1e-6 and costs[-1] > 0.5 * costs[a - window]:
            stop = j
            break
    assert stop is not None and LIMIT_STALL_STEPS == 2
    expected = capped(stop)[1]
    assert capped(50, STALL_STEPS, LIMIT_STALL_STEPS)[1] == expected
    assert capped(50, STALL_STEPS, 0)[1] > expected  # the window 5 everywhere runs longer
    hp = {"max_attempts": 1}
    result = get_solver("LSQ-LM-jit").solve(PoseProblem(robot, target), hp, None, 0,
                                            initial_points=start[None])  # fmt: skip
    assert result.evaluations == expected + 1
    batch = solve_batch(target.matrix[None], robot, max_attempts=1, start=start)
    assert batch.evaluations[0] == expected + 1


def test_lm_restarts_rescue_the_paper_lm(ur3):
    """The paper's LM from home does not move on this reachable pose; its restarts solve it."""
    q_far = np.radians([23.0, -71.0, 64.0, -100.0, -80.0, 40.0])
    target = Pose.from_transform("far", ur3.fk(q_far))
    problem = PoseProblem(ur3, target)
    single = get_solver("LM").solve(problem, None, None, 0)
    assert single.info["converged"] is False
    rescued = get_solver("LM-restarts").solve(problem, None, Budget(time_limit=1.0), 0)
    assert rescued.stop_reason == "tolerance" and rescued.iterations >= 1
    assert solved(ur3, target, rescued.q)
    assert rescued.evaluations == rescued.evaluations_curve[-1]


def test_restart_search_counts_attempts_and_draws_from_the_generator(ur3, paper_poses):
    """An attempt that never succeeds: max_attempts attempts, the first from the seed, the
    others the run generator's uniform draws, one extra evaluation each."""
    problem = PoseProblem(ur3, paper_poses["home"])
    starts = []

    def attempt(q0):
        starts.append(q0.copy())
        return q0, 3

    rng = np.random.default_rng(5)
    hp = {"q0": "nominal", "epsilon": EPS, "max_attempts": 4}
    step = _restarts.checked(problem, attempt)
    result = _restarts.restart_search("x", problem, hp, None, rng, None, step)
    assert result.stop_reason == "max_iterations" and result.iterations == 3
    assert result.evaluations == 4 * 4
    np.testing.assert_array_equal(starts[0], np.zeros(6))
    expected = np.random.default_rng(5)
    for start in starts[1:]:
        np.testing.assert_array_equal(start, ur3.lower + (ur3.upper - ur3.lower)
                                      * expected.random((1, 6))[0])  # fmt: skip


def test_compiled_axis_errors_match_the_reference(ur3):
    q_all = random_joints(ur3, 40, seed=4)
    rng = np.random.default_rng(4)
    for q in q_all:
        for scale in (1e-7, 1e-3, 1.0):
            T_d = ur3.fk(q + rng.normal(0.0, scale, 6))
            checker = _restarts._Checker(PoseProblem(ur3, Pose.from_transform("t", T_d)))
            np.testing.assert_allclose(checker(q), pose_error.axis_errors(T_d, ur3.fk(q)).max(),
                                       rtol=1e-7, atol=1e-15)  # fmt: skip


def test_axis_errors_reference():
    T_d, T = np.eye(4), np.eye(4)
    T[:3, :3] = Rotation.from_rotvec([0.0, 2e-5, -3e-5]).as_matrix()
    T[:3, 3] = [1e-6, -4e-6, 0.0]
    np.testing.assert_allclose(pose_error.axis_errors(T_d, T), [4e-6, 3e-5], rtol=1e-9)


def test_into_limits_moves_by_whole_turns():
    lower, upper = np.array([-np.pi, 0.0]), np.array([np.pi, 1.0])
    out = _restarts.into_limits(np.array([3 * np.pi / 2, 2 * np.pi + 0.5]), lower, upper)
    np.testing.assert_allclose(out, [-np.pi / 2, 0.5])
    np.testing.assert_allclose(_restarts.into_limits(np.array([0.0, 3.0]), lower, upper),
                               [0.0, 1.0])  # fmt: skip


# ---------------------------------------------------------------------------- analytic floor
def test_analytic_floor_answers_the_solution_nearest_the_seed(ur3, paper_poses):
    target = paper_poses["industrial_painting"]
    seed = np.radians([10.0, -80.0, 70.0, -60.0, -80.0, 10.0])
    result = get_solver("Analytic").solve(PoseProblem(ur3, target), None, None, 0,
                                          initial_points=seed[None])  # fmt: skip
    solutions = analytic_solutions(ur3, target.matrix)
    distance = [np.linalg.norm(np.mod(s.q - seed + np.pi, 2 * np.pi) - np.pi) for s in solutions]
    np.testing.assert_array_equal(result.q, solutions[int(np.argmin(distance))].q)
    assert result.evaluations == len(solutions) == result.info["solutions"]
    far = Pose.from_matrix("far", [2.0, 0.0, 0.0], np.eye(3))
    missed = get_solver("Analytic").solve(PoseProblem(ur3, far), None, None, 0)
    assert missed.stop_reason == "max_iterations" and missed.evaluations == 0


# ---------------------------------------------------------------------------- time limit
UNREACHABLE = Pose.from_matrix("unreachable", [2.0, 0.0, 0.0], np.eye(3))
SLACK = 0.05  # s: one iteration or attempt plus the scheduler on a shared machine


@pytest.mark.parametrize("solver", ["PSO", "JADE+LM", "LSQ-LM", "LSQ-LM-jit", "LM-restarts"])
def test_time_limit_is_respected(ur3, solver):
    limit = 0.01
    budget = Budget(population=30, max_iterations=10**6, stagnation=None, time_limit=limit)
    started = time.perf_counter()
    result = get_solver(solver).solve(PoseProblem(ur3, UNREACHABLE), None, budget, 0)
    wall = time.perf_counter() - started
    assert result.stop_reason == "time_limit"
    assert limit <= result.time_s < limit + SLACK and wall < limit + 2 * SLACK
    if solver == "JADE+LM":
        assert result.info["search_stop_reason"] == "time_limit"


def test_lsq_lm_jit_takes_a_time_limit_beyond_the_clocks_range(ur3, paper_poses):
    """A time limit of 1e12 s (more ns than an int64 holds) is a run without a deadline."""
    problem = PoseProblem(ur3, paper_poses["home"])
    solver = get_solver("LSQ-LM-jit")
    result = solver.solve(problem, None, Budget(time_limit=1e12), 0)
    np.testing.assert_array_equal(result.q, solver.solve(problem, None, None, 0).q)
    assert result.stop_reason == "tolerance"


def test_tracik_timeout_is_the_time_limit(ur3):
    pytest.importorskip("pytracik")
    limit = 0.01
    result = get_solver("TRAC-IK").solve(PoseProblem(ur3, UNREACHABLE), None,
                                         Budget(time_limit=limit), 0)  # fmt: skip
    assert result.stop_reason == "time_limit" and result.info["timeout_s"] == limit
    assert result.time_s < limit + SLACK


def test_time_limit_must_be_positive():
    for bad in (0, -1.0, math.inf, "5"):
        with pytest.raises(ValueError, match="Budget.time_limit"):
            Budget(time_limit=bad)


def test_without_a_time_limit_the_shared_loop_is_unchanged(ur3, paper_poses):
    problem = PoseProblem(ur3, paper_poses["home"])
    plain = get_solver("GWO").solve(problem, None, Budget(20, 30, 10), 7)
    limited = get_solver("GWO").solve(problem, None, Budget(20, 30, 10, time_limit=100.0), 7)
    np.testing.assert_array_equal(plain.q, limited.q)
    np.testing.assert_array_equal(plain.best_fitness, limited.best_fitness)


# ---------------------------------------------------------------------------- optional package
def test_missing_pytracik_is_a_clear_error_and_breaks_nothing(ur3, paper_poses, monkeypatch):
    monkeypatch.setitem(sys.modules, "pytracik", None)  # import pytracik -> ImportError
    with pytest.raises(ImportError):
        importlib.import_module("pytracik")
    solver = get_solver("TRAC-IK")  # still registered and resolvable
    assert solver.resolve({"solve_type": "Distance"})["solve_type"] == "Distance"
    with pytest.raises(tracik.OptionalDependencyError) as err:
        solver.solve(PoseProblem(ur3, paper_poses["home"]), None, None, 0)
    assert "pip install 'ikbench[peers]'" in str(err.value) and "pytracik" in str(err.value)
    other = get_solver("LSQ-LM-jit").solve(PoseProblem(ur3, paper_poses["home"]), None, None, 0)
    assert other.stop_reason == "tolerance"


def test_missing_pytracik_on_the_command_line(monkeypatch, capsys, repo_root):
    from ikbench.cli import main

    monkeypatch.setitem(sys.modules, "pytracik", None)
    with pytest.raises(SystemExit) as exc:
        main(["solve", "--pose", "home", "--solver", "TRAC-IK",
              "--config", str(repo_root / "config" / "config.yaml")])  # fmt: skip
    assert exc.value.code == 2
    err = capsys.readouterr().err
    assert "needs the optional package pytracik" in err and "Traceback" not in err


@pytest.mark.parametrize("bad", [{"solve_type": "Fast"}, {"epsilon": 0.0}, {"timeout": -1.0}])
def test_tracik_hyperparameters_are_checked(bad):
    with pytest.raises(ValueError, match=next(iter(bad))):
        get_solver("TRAC-IK").resolve(bad)


def _python_composition(solver, problem, hp, budget, rng, initial_points):
    """LSQ-LM-jit's run through the Python path: _restarts.restart_search of
    _restarts.checked of its attempt (LM, into_limits, PoseProblem.evaluate, _Checker), with
    its restart seeds (the seed library's)."""
    step = _restarts.checked(problem, solver.attempt(problem, hp))
    seeds = solver.restart_seeds(problem, hp)
    return _restarts.restart_search(solver.name, problem, hp, budget, rng, initial_points, step,
                                    seeds=seeds)  # fmt: skip


@pytest.mark.parametrize("residual", [Residual(), Residual(form="root"), Residual("physical")])
@pytest.mark.parametrize(
    ("settings", "warm"),
    [({"epsilon": EPS}, "inside"), ({"epsilon": EPS}, "outside"),
     ({"q0": "random", "max_iterations": 2, "max_attempts": 5}, None),
     ({"q0": "home", "max_iterations": 1, "max_attempts": 40}, None)],
)  # fmt: skip
def test_compiled_lsq_lm_run_equals_the_python_composition(ur3, residual, settings, warm):
    """LSQ-LM-jit's compiled run (one compiled call per attempt, restarts drawn from the run's
    generator) returns, bit for bit, what the Python composition of its attempt does: answer,
    fitness, f_pose, measures, the three curves, counts, stop reason; with solved first
    attempts from initial points inside the limits and beyond them (clipped by the compiled
    call, by check_initial_points in the composition), with restarts (capped LMs fail) and
    with more attempts than the compiled run's first curve buffers hold (40 > 16)."""
    solver = get_solver("LSQ-LM-jit")
    solver.warm_up()
    hp = solver.resolve(settings)
    starts = random_joints(ur3, 6, seed=13)
    for i, q_true in enumerate(random_joints(ur3, 6, seed=12)):
        problem = PoseProblem(ur3, Pose.from_transform("t", ur3.fk(q_true)), residual=residual)
        beyond = starts[i : i + 1] + 2.0 * (ur3.upper - ur3.lower)  # past every upper limit
        points = {"inside": starts[i : i + 1], "outside": beyond, None: None}[warm]
        got = solver.solve(problem, hp, None, np.random.default_rng(i), initial_points=points)
        want = _python_composition(solver, problem, hp, None, np.random.default_rng(i), points)
        assert got.q.tobytes() == want.q.tobytes()
        for name in ("fitness", "f_pose", "measures", "evaluations", "iterations",
                     "stop_reason", "info", "solver"):  # fmt: skip
            assert getattr(got, name) == getattr(want, name), name
        for name in ("best_fitness", "best_f_pose", "evaluations_curve"):
            assert getattr(got, name).tobytes() == getattr(want, name).tobytes(), name
            assert getattr(got, name).dtype == getattr(want, name).dtype, name
    assert want.info["attempts"] == settings.get("max_attempts", 1)  # restarts did happen


def test_tracik_quaternion_equals_scipys():
    """The target quaternion TRAC-IK gets: scipy's (x, y, z, w) with w >= 0, to rounding, on
    random rotations and on half turns (w = 0, the other branches of Shepperd's method)."""
    rotations = Rotation.random(200, random_state=3)
    half_turns = Rotation.from_rotvec(np.pi * Rotation.random(20, random_state=4).as_rotvec()
                                      / np.linalg.norm(Rotation.random(20, random_state=4)
                                                       .as_rotvec(), axis=1)[:, None])  # fmt: skip
    for R in np.concatenate([rotations.as_matrix(), half_turns.as_matrix(), [np.eye(3)]]):
        want = Rotation.from_matrix(R).as_quat()
        want = -want if want[3] < 0 else want
        got = np.array(tracik.quaternion_xyzw(linalg_kernels.kernel_array(R)))
        if abs(want[3]) < 1e-12:  # a half turn: q and -q are the same rotation
            got = got if np.dot(got, want) >= 0 else -got
        np.testing.assert_allclose(got, want, atol=1e-12)
