"""LSQ-LM-jit's seed library (ikbench.solvers.peers.seed_library): built from the robot model
alone; a pose's features taken modulo joint 1's turn; the lookup's seeds the library's nearest
configurations turned to the target (checked against distances computed from FK), inside the
limits, nearest first and apart; the solver's attempts 1..m start at them, in order."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.spatial.transform import Rotation
from scipy.stats import qmc

from ikbench.kinematics.chain import Chain, origin_matrix
from ikbench.kinematics.objective import PoseProblem
from ikbench.kinematics.pose import Pose
from ikbench.solvers import get_solver
from ikbench.solvers.peers import seed_library as sl
from ikbench.solvers.peers._restarts import into_limits
from ikbench.solvers.peers.least_squares import (
    LIMIT_STALL_STEPS,
    LIMIT_WEIGHT,
    STALL_STEPS,
    compiled_lm,
)
from ikbench.solvers.warmup import warm_up_solver

AXIS_1 = np.array([0.2, -0.3, 0.9]) / np.linalg.norm([0.2, -0.3, 0.9])


def tilted_arm(first=(-np.pi, np.pi), prismatic=False) -> Chain:
    """A 4-joint chain whose joint 1 sits off the base frame on a tilted axis (the turn must
    be taken about that line, not the base z axis)."""
    origins = [origin_matrix([0.1, -0.05, 0.3], [0.2, -0.1, 0.4]),
               origin_matrix([0.0, 0.0, 0.25], [0.0, 0.5, 0.0]),
               origin_matrix([0.3, 0.0, 0.0], [0.3, 0.0, 0.2]),
               origin_matrix([0.2, 0.05, 0.0], [0.0, 0.0, 0.7])]  # fmt: skip
    return Chain(
        joint_names=("j1", "j2", "j3", "j4"), prismatic=(prismatic, False, False, False),
        axes=np.array([AXIS_1, [0.0, 1.0, 0.0], [0.0, 1.0, 0.0], [1.0, 0.0, 0.0]]),
        origins=np.array(origins), tip=origin_matrix([0.1, 0.0, 0.02], [0.0, 0.0, 0.0]),
        lower=[first[0], -2.0, -2.0, -2.5], upper=[first[1], 2.0, 2.0, 2.5],
        home=[0.5 * (first[0] + first[1]), 0.0, 0.0, 0.0], name="tilted",
    )  # fmt: skip


def features(library, T) -> tuple[np.ndarray, float]:
    out = np.empty(sl.FEATURES)
    phi = sl.pose_features(np.ascontiguousarray(T[:3, 3]), np.ascontiguousarray(T[:3, :3].ravel()),
                           *library.frame, library.symmetric, library.weight, out)  # fmt: skip
    return out, phi


def turned(chain, T, angle) -> np.ndarray:
    """The pose T (4, 4) turned by ``angle`` about joint 1's axis line (scipy, independently
    of the library's frame)."""
    O1 = np.asarray(chain.origins[0])
    axis = O1[:3, :3] @ np.asarray(chain.axes[0])
    R = Rotation.from_rotvec(angle * axis).as_matrix()
    out = np.eye(4)
    out[:3, :3] = R @ T[:3, :3]
    out[:3, 3] = O1[:3, 3] + R @ (T[:3, 3] - O1[:3, 3])
    return out


def pose_distance(library, A, B) -> float:
    """||p_A - p_B||^2 + W^2 ||R_A - R_B||_F^2, the distance the features stand for."""
    return float(np.sum((A[:3, 3] - B[:3, 3]) ** 2)
                 + library.weight**2 * np.sum((A[:3, :3] - B[:3, :3]) ** 2))  # fmt: skip


def test_the_library_is_the_models_alone(ur3):
    """The configurations are the scrambled Sobol points of the fixed seed in the limits (as
    a set: they are stored cell by cell), with their FK; built twice, the same bits; kept
    per chain object."""
    library = sl.build_library(ur3, 256)
    again = sl.build_library(ur3, 256)
    for name in ("configs", "features", "angles"):
        assert getattr(library, name).tobytes() == getattr(again, name).tobytes()
    lower, upper = np.asarray(ur3.lower), np.asarray(ur3.upper)
    sobol = lower + (upper - lower) * qmc.Sobol(6, scramble=True, seed=sl.SOBOL_SEED).random(256)
    np.testing.assert_array_equal(np.unique(library.configs, axis=0), np.unique(sobol, axis=0))
    for q, f in zip(library.configs[::37], library.features[::37], strict=True):
        np.testing.assert_allclose(features(library, ur3.fk(q))[0], f, rtol=0, atol=1e-15)
    assert sl.library_for(ur3) is sl.library_for(ur3)
    assert sl.library_for(ur3).configs.shape == (sl.LIBRARY_SIZE, 6)
    assert sl.library_for(tilted_arm()) is not sl.library_for(ur3)


def test_features_do_not_change_when_joint_1_turns():
    """FK(q_1 + d, q_2..n) has the features of FK(q) and the azimuth phi + d (mod 2 pi), on a
    joint 1 off the base frame and off its z axis."""
    chain = tilted_arm()
    library = sl.build_library(chain, 64)
    assert library.symmetric
    rng = np.random.default_rng(3)
    for _ in range(20):
        q = rng.uniform(chain.lower, chain.upper)
        d = rng.uniform(-3.0, 3.0)
        f, phi = features(library, chain.fk(q))
        g, psi = features(library, chain.fk(q + np.array([d, 0.0, 0.0, 0.0])))
        np.testing.assert_allclose(g, f, rtol=0, atol=1e-12)
        assert abs(np.angle(np.exp(1j * (psi - phi - d)))) < 1e-12


def test_feature_distance_is_the_pose_distance_at_one_azimuth():
    """||f(A) - f(B)||^2 = the pose distance of A and B turned to A's azimuth (B turned by
    phi_A - phi_B about joint 1's axis, by scipy); without the turn (a prismatic joint 1) the
    plain pose distance."""
    rng = np.random.default_rng(4)
    for chain in (tilted_arm(), tilted_arm((0.0, 0.4), prismatic=True)):
        library = sl.build_library(chain, 64)
        for _ in range(10):
            A, B = chain.fk(rng.uniform(chain.lower, chain.upper, (2, 4)))
            (fa, phi_a), (fb, phi_b) = features(library, A), features(library, B)
            if library.symmetric:
                B = turned(chain, B, phi_a - phi_b)
            else:
                assert phi_a == phi_b == 0.0
            np.testing.assert_allclose(np.sum((fa - fb) ** 2), pose_distance(library, A, B),
                                       rtol=1e-12, atol=1e-14)  # fmt: skip
    assert not sl.build_library(tilted_arm((0.0, 0.4), prismatic=True), 64).symmetric


@pytest.mark.parametrize("first", [(-np.pi, np.pi), (-0.6, 0.9)])
def test_seeds_are_the_nearest_library_configurations_turned_to_the_target(first):
    """With every configuration in one cell the lookup is exhaustive: its seeds are, in order,
    the library configurations whose joint 1 can take the turn to the target (into its limits
    by whole turns), turned, by increasing pose distance of their FK to the target, each
    dropped when every joint is within DIVERSITY of its range from an earlier seed."""
    chain = tilted_arm(first)
    library = sl.build_library(chain, 512, occupancy=512)
    lower, upper = np.asarray(chain.lower), np.asarray(chain.upper)
    assert library.grid[2].tolist() == [1, 1, 1]
    rng = np.random.default_rng(5)
    skipped = 0
    for _ in range(8):
        T = chain.fk(rng.uniform(lower, upper))
        seeds = library.seeds(T[:3, 3], T[:3, :3].ravel(), lower, upper)
        _, phi = features(library, T)
        candidates, distances = [], []
        for q, angle in zip(library.configs, library.angles, strict=True):
            q = q.copy()
            q[0] = lower[0] + np.mod(q[0] + phi - angle - lower[0], 2 * np.pi)
            if q[0] > upper[0]:
                skipped += 1
                continue
            candidates.append(q)
            distances.append(pose_distance(library, chain.fk(q), T))
        want = []
        for k in np.argsort(distances, kind="stable")[: 2 * sl.LIBRARY_SEEDS]:
            apart = [np.any(np.abs(candidates[k] - w) >= sl.DIVERSITY * (upper - lower))
                     for w in want]  # fmt: skip
            if all(apart) and len(want) < sl.LIBRARY_SEEDS:
                want.append(candidates[k])
        np.testing.assert_allclose(seeds, np.array(want), rtol=0, atol=1e-12)
    assert (skipped > 0) == (first[1] - first[0] < 2 * np.pi)


def test_a_library_configurations_own_pose_seeds_that_configuration(ur3):
    """A target that is a library configuration's pose turned by d about joint 1 gets that
    configuration with q_1 + d as its first seed (distance 0), through the grid."""
    library = sl.library_for(ur3)
    lower, upper = np.asarray(ur3.lower), np.asarray(ur3.upper)
    rng = np.random.default_rng(6)
    for i in rng.choice(len(library.configs), 10, replace=False):
        q = library.configs[i].copy()
        q[0] = lower[0] + np.mod(q[0] + rng.uniform(-1.0, 1.0) - lower[0], 2 * np.pi)
        if q[0] > upper[0]:
            continue
        T = ur3.fk(q)
        seeds = library.seeds(T[:3, 3], T[:3, :3].ravel(), lower, upper)
        np.testing.assert_allclose(seeds[0], q, rtol=0, atol=1e-9)
        np.testing.assert_allclose(ur3.fk(seeds[0]), T, rtol=0, atol=1e-12)


def test_default_seeds_lie_in_the_limits_nearest_first_and_apart(ur3):
    """With the default grid: 1 to m seeds (the 2 m nearest candidates thinned by DIVERSITY),
    every seed inside the limits, their pose distances to the target non-decreasing, no two
    within DIVERSITY on every joint, and the first among the library's few nearest (an
    approximate search: its rank among all 16,384 turned configurations, by distances from
    FK, is 0 for most targets)."""
    library = sl.library_for(ur3)
    lower, upper = np.asarray(ur3.lower), np.asarray(ur3.upper)
    rng = np.random.default_rng(8)
    ranks = []
    turnable = library.configs.copy()
    for _ in range(40):
        T = ur3.fk(rng.uniform(lower, upper))
        seeds = library.seeds(T[:3, 3], T[:3, :3].ravel(), lower, upper)
        assert 1 <= len(seeds) <= sl.LIBRARY_SEEDS  # the pool of 2 m, thinned by DIVERSITY
        assert np.all((seeds >= lower) & (seeds <= upper))
        d = [pose_distance(library, ur3.fk(s), T) for s in seeds]
        assert np.all(np.diff(d) >= 0)
        for a in range(len(seeds)):
            for b in range(a):
                assert np.any(np.abs(seeds[a] - seeds[b]) >= sl.DIVERSITY * (upper - lower))
        _, phi = features(library, T)
        turnable[:, 0] = lower[0] + np.mod(library.configs[:, 0] + phi - library.angles
                                           - lower[0], 2 * np.pi)  # fmt: skip
        F = ur3.fk(turnable)
        every = np.sum((F[:, :3, 3] - T[:3, 3]) ** 2, axis=1) + library.weight**2 * np.sum(
            (F[:, :3, :3] - T[:3, :3]) ** 2, axis=(1, 2)
        )
        ranks.append(int(np.sum(every < d[0] - 1e-12)))
    assert np.median(ranks) == 0 and max(ranks) < 100, ranks  # of 16,384 (56 when written)


def _first_attempt_misses(robot, count, seed):
    """Targets FK(q) (q uniform in the limits) that LSQ-LM-jit's first attempt from the
    nominal start misses."""
    solver = get_solver("LSQ-LM-jit")
    start = (0.5 * (np.asarray(robot.lower) + np.asarray(robot.upper)))[None, :]
    rng = np.random.default_rng(seed)
    found = []
    while len(found) < count:
        pose = Pose.from_transform("t", robot.fk(rng.uniform(robot.lower, robot.upper)))
        problem = PoseProblem(robot, pose)
        if solver.solve(problem, {"max_attempts": 1}, None, 0, initial_points=start).stop_reason \
                != "tolerance":  # fmt: skip
            found.append(problem)
    return found, start


def test_lsq_lm_jit_restarts_at_the_library_seeds_in_order(ur3):
    """After a missed first attempt, attempt k (1 <= k <= library_seeds) is the LM from the
    library's k-th seed: its evaluations (+1 for the check) are the step of the evaluations
    curve, and the run's answer is that attempt's answer moved into the limits when it
    solves. With library_seeds=0 the restarts are uniform draws again (other evaluations)."""
    solver = get_solver("LSQ-LM-jit")
    library = sl.library_for(ur3)
    lower, upper = np.asarray(ur3.lower), np.asarray(ur3.upper)
    problems, start = _first_attempt_misses(ur3, 6, seed=9)
    differs = 0
    for problem in problems:
        p, R = problem.kernel_args[4:6]
        seeds = library.seeds(p, R, lower, upper)
        hp = {"max_attempts": 1 + len(seeds)}
        result = solver.solve(problem, hp, None, 0, initial_points=start)
        steps = np.diff(result.evaluations_curve)
        for k in range(result.info["attempts"] - 1):
            q = seeds[k].copy()
            used = compiled_lm(q, *problem.kernel_args, 1e-10, 50, lower.copy(), upper.copy(),
                               LIMIT_WEIGHT, STALL_STEPS, LIMIT_STALL_STEPS)  # fmt: skip
            assert steps[k] == used + 1
        if result.stop_reason == "tolerance":
            np.testing.assert_array_equal(result.q, into_limits(q, lower, upper))
        uniform = solver.solve(problem, {**hp, "library_seeds": 0}, None, 0, initial_points=start)
        differs += not np.array_equal(uniform.evaluations_curve, result.evaluations_curve)
    assert differs >= 4


def test_a_warm_up_builds_the_library_of_the_problems_robot():
    """warm_up_solver (the league's, the Monte Carlo's) builds LSQ-LM-jit's library for the
    problem's robot before any timed call; other solvers build none."""
    chain = tilted_arm((-1.0, 1.0))  # a chain no library was built for
    problem = PoseProblem(chain, Pose.from_transform("t", chain.fk(np.zeros(4))))
    warm_up_solver(get_solver("LM-restarts"), problem)
    assert chain not in sl._LIBRARIES
    warm_up_solver(get_solver("LSQ-LM-jit"), problem)
    assert chain in sl._LIBRARIES
