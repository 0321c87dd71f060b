"""Closed-form UR IK: exactness, completeness, branch labels, degenerate cases, structure check."""

from __future__ import annotations

import itertools

import numpy as np
import pytest
from scipy.optimize import least_squares

from ikbench.kinematics.analytic import (
    CLIP_TOL,
    WRIST_TOL,
    NotAnalyticError,
    _acos_branches,
    analytic_solutions,
    branch_if_any,
    branch_of,
    is_reachable,
    nearest_branch,
    nearest_solution,
    ur_geometry,
)
from ikbench.kinematics.robot import DHRobot

PI = np.pi
UR_ALPHA = [PI / 2, 0.0, 0.0, PI / 2, -PI / 2, 0.0]
ALL_LABELS = {
    f"shoulder={s},elbow={e},wrist={w}"
    for s, e, w in itertools.product(("left", "right"), ("up", "down"), ("noflip", "flip"))
}
TABLE7_LM_HOME_DEG = [0.3788, -89.0745, -91.0512, -89.8745, 89.9998, 0.3788]


def ur5() -> DHRobot:
    return DHRobot(
        a=[0, -0.425, -0.39225, 0, 0, 0],
        alpha=UR_ALPHA,
        d=[0.089159, 0, 0, 0.10915, 0.09465, 0.0823],
        lower=[-PI] * 6,
        upper=[PI] * 6,
        home=[0, -PI / 2, -PI / 2, -PI / 2, PI / 2, 0],
        name="UR5",
    )


def wrapped_distance(qa, qb) -> np.ndarray:
    """Norm over the last axis of the difference wrapped into [-pi, pi)."""
    return np.linalg.norm((np.asarray(qa) - np.asarray(qb) + PI) % (2 * PI) - PI, axis=-1)


def pose_matrix(pose: dict) -> np.ndarray:
    T = np.eye(4)
    T[:3, :3] = pose["rotation"]
    T[:3, 3] = pose["position"]
    return T


def pose_error(q, robot: DHRobot, T: np.ndarray) -> np.ndarray:
    """(12,) entries of FK(q) - T (top three rows) for least_squares."""
    return (robot.fk(q) - T)[:3].ravel()


def check_round_trip(robot: DHRobot, n: int, seed: int) -> dict:
    """FK(IK(FK(q))) == FK(q) for every solution and q itself among the solutions."""
    rng = np.random.default_rng(seed)
    qs = rng.uniform(robot.lower, robot.upper, size=(n, 6))
    counts: dict[int, int] = {}
    skipped = 0
    for q in qs:
        if abs(np.sin(q[4])) <= WRIST_TOL:  # q6 unrecoverable at the wrist singularity
            skipped += 1
            continue
        T = robot.fk(q)
        sols = analytic_solutions(robot, T)
        counts[len(sols)] = counts.get(len(sols), 0) + 1
        Q = np.array([s.q for s in sols])
        assert np.all(Q >= robot.lower) and np.all(Q <= robot.upper)
        fk_err = np.abs(robot.fk(Q) - T).max(axis=(-2, -1))
        assert fk_err.max() < 1e-9, fk_err
        np.testing.assert_allclose([s.residual for s in sols], fk_err, atol=1e-15)
        dist = wrapped_distance(Q, q)
        k = int(np.argmin(dist))
        assert dist[k] < 1e-7, (q, dist)
        assert sols[k].branch == branch_of(robot, q)
        labels = [s.branch for s in sols]
        assert len(set(labels)) == len(labels) and set(labels) <= ALL_LABELS
        pair = wrapped_distance(Q[:, None, :], Q[None, :, :]) + np.eye(len(Q))
        assert pair.min() >= 1e-9
    assert skipped == 0
    return counts


def test_round_trip_ur3_1000_poses(ur3):
    counts = check_round_trip(ur3, 1000, seed=20260707)
    assert sum(counts.values()) == 1000
    assert set(counts) <= {2, 4, 6, 8}  # generic poses: both or none of a +- pair exist
    assert counts.get(8, 0) > 500


def test_round_trip_ur5():
    counts = check_round_trip(ur5(), 300, seed=5)
    assert counts.get(8, 0) > 100


def test_generic_pose_has_eight_solutions_with_all_labels(ur3, config):
    for T in (pose_matrix(config["poses"]["home"]), ur3.fk(ur3.home)):
        sols = analytic_solutions(ur3, T)
        assert len(sols) == 8
        assert {s.branch for s in sols} == ALL_LABELS
        assert max(s.residual for s in sols) < 1e-12


def test_numerical_multistart_finds_nothing_new(ur3):
    """Completeness: every solution a local solver finds from random starts is in the set."""
    rng = np.random.default_rng(11)
    for q in rng.uniform(-PI, PI, size=(8, 6)):
        T = ur3.fk(q)
        Q = np.array([s.q for s in analytic_solutions(ur3, T)])
        found = 0
        for q0 in rng.uniform(-PI, PI, size=(30, 6)):
            x = least_squares(pose_error, q0, args=(ur3, T), xtol=1e-15, ftol=1e-15, gtol=1e-15).x
            if np.abs(ur3.fk(x) - T).max() < 1e-10:
                found += 1
                assert wrapped_distance(Q, x).min() < 1e-6
        assert found > 0


def test_table7_lm_home_solution_lies_on_its_reported_branch(ur3, config):
    q = np.radians(TABLE7_LM_HOME_DEG)
    label = branch_of(ur3, q)
    assert label == "shoulder=left,elbow=up,wrist=noflip"
    branch, dist, sol = nearest_solution(ur3, ur3.fk(q), q)
    assert branch == label == sol.branch and dist < 1e-7 and sol.residual < 1e-12
    # against the printed Table 4 pose (4 decimals): same branch, close
    branch, dist, sol = nearest_solution(ur3, pose_matrix(config["poses"]["home"]), q)
    assert branch == label and dist < 1e-2
    assert nearest_branch(ur3, pose_matrix(config["poses"]["home"]), q) == (branch, dist)


def test_home_labels(ur3):
    assert branch_of(ur3, ur3.home) == "shoulder=left,elbow=up,wrist=noflip"
    assert branch_of(ur3, [0, -PI / 2, PI / 2, -PI / 2, -PI / 2, 0]).endswith("wrist=flip")


def test_unreachable_pose(ur3):
    T = ur3.fk(ur3.home)
    T[:3, 3] += 2.0 * T[:3, 3] / np.linalg.norm(T[:3, 3])
    assert analytic_solutions(ur3, T) == []
    assert not is_reachable(ur3, T)
    assert nearest_solution(ur3, T, ur3.home) == (None, np.inf, None)
    assert branch_if_any(ur3, T, ur3.home) == (None, None)
    assert is_reachable(ur3, ur3.fk(ur3.home))
    # inside the |d4| cylinder about the base axis: no shoulder solution
    T = np.eye(4)
    T[:3, 3] = [0.0, 0.0, 0.3 + ur3.d[5]]
    assert analytic_solutions(ur3, T) == []


@pytest.mark.parametrize("q5", [0.0, PI, -PI])
def test_wrist_singular_pose(ur3, q5):
    q = np.array([0.3, -1.0, 1.2, 0.4, q5, 0.7])
    T = ur3.fk(q)
    sols = analytic_solutions(ur3, T)
    assert sols and max(s.residual for s in sols) < 1e-9
    singular = [s for s in sols if abs(np.sin(s.q[4])) < 1e-9]
    assert singular and all(s.q[5] == 0.0 for s in singular)  # q6 free: picked 0
    assert branch_of(ur3, q) in {s.branch for s in singular}
    # the singular shoulder branch gives one wrist solution per elbow (no +-q5 duplicates)
    assert len(singular) == 2


def test_stretched_and_folded_elbow_deduplicated(ur3):
    for q3 in (0.0, PI):
        q = np.array([0.3, -1.0, q3, 0.4, 1.0, 0.7])
        T = ur3.fk(q)
        sols = analytic_solutions(ur3, T)
        assert max(s.residual for s in sols) < 1e-9
        Q = np.array([s.q for s in sols])
        assert wrapped_distance(Q, q).min() < 1e-7
        # q's own (shoulder, wrist) pair yields exactly one, merged, elbow solution
        same = [
            s
            for s in sols
            if s.branch.split(",")[0] == branch_of(ur3, q).split(",")[0]
            and s.branch.split(",")[2] == branch_of(ur3, q).split(",")[2]
        ]
        assert len(same) == 1


def test_shoulder_singular_branches_coincide(ur3):
    a2, a3, d5 = ur3.a[1], ur3.a[2], ur3.d[4]
    q2, q3 = -PI / 2 - 0.2, 0.3
    q4 = np.arcsin(-(a2 * np.cos(q2) + a3 * np.cos(q2 + q3)) / d5) - q2 - q3
    q = np.array([0.3, q2, q3, q4, 1.0, 0.7])
    sols = analytic_solutions(ur3, ur3.fk(q))
    assert len(sols) == 4  # one shoulder x two wrists x two elbows
    assert {s.branch.split(",")[0] for s in sols} == {"shoulder=left"}
    assert max(s.residual for s in sols) < 1e-9
    assert wrapped_distance([s.q for s in sols], q).min() < 1e-7


def test_acos_clipping_tolerance():
    assert _acos_branches(1.0 + 0.5 * CLIP_TOL) == (0.0,)
    assert _acos_branches(-1.0 - 0.5 * CLIP_TOL) == (PI,)
    assert _acos_branches(1.0 + 2.0 * CLIP_TOL) == ()
    t = _acos_branches(0.5)
    assert t == pytest.approx((PI / 3, -PI / 3))


def test_wrong_structure_raises_naming_the_mismatch(ur3):
    seven = DHRobot(
        a=[0] * 7,
        alpha=[0] * 7,
        d=[0.1] * 7,
        lower=[-PI] * 7,
        upper=[PI] * 7,
        home=[0] * 7,
        name="7R",
    )
    with pytest.raises(NotAnalyticError, match="6 joints.*has 7"):
        analytic_solutions(seven, np.eye(4))
    alpha = list(UR_ALPHA)
    alpha[3] = -PI / 2
    bent = DHRobot(
        a=ur3.a, alpha=alpha, d=ur3.d, lower=ur3.lower, upper=ur3.upper, home=ur3.home, name="bent"
    )
    with pytest.raises(NotAnalyticError, match="alpha4"):
        ur_geometry(bent)
    d = list(ur3.d)
    d[2] = 0.05
    a = list(ur3.a)
    a[4] = 0.01
    offset = DHRobot(
        a=a, alpha=ur3.alpha, d=d, lower=ur3.lower, upper=ur3.upper, home=ur3.home, name="offset"
    )
    with pytest.raises(NotAnalyticError, match=r"a5 = 0\.01.*d3 = 0\.05"):
        nearest_solution(offset, np.eye(4), ur3.home)
    with pytest.raises(NotAnalyticError):
        branch_of(offset, ur3.home)
    assert branch_if_any(offset, np.eye(4), ur3.home) == (None, None)
    # within 1e-9 is still the UR structure
    alpha = np.array(UR_ALPHA) + 5e-10
    ur_geometry(
        DHRobot(
            a=ur3.a,
            alpha=alpha,
            d=ur3.d,
            lower=ur3.lower,
            upper=ur3.upper,
            home=ur3.home,
            name="ok",
        )
    )


def test_non_default_limits_are_respected(ur3):
    shifted = DHRobot(
        a=ur3.a,
        alpha=ur3.alpha,
        d=ur3.d,
        lower=[0.0] * 6,
        upper=[2 * PI] * 6,
        home=ur3.home % (2 * PI),
        name="UR3 [0, 2pi]",
    )
    q = np.array([0.3, -1.0, 1.2, 0.4, 1.1, -0.7])
    sols = analytic_solutions(shifted, shifted.fk(q))
    assert len(sols) == len(analytic_solutions(ur3, ur3.fk(q)))
    Q = np.array([s.q for s in sols])
    assert np.all((Q >= 0.0) & (Q <= 2 * PI))
    assert wrapped_distance(Q, q).min() < 1e-7
    narrow = DHRobot(
        a=ur3.a,
        alpha=ur3.alpha,
        d=ur3.d,
        lower=[-PI] * 3 + [-0.5] * 3,
        upper=[PI] * 3 + [0.5] * 3,
        home=np.zeros(6),
        name="narrow wrist",
    )
    assert analytic_solutions(narrow, narrow.fk([0.3, -1.0, 1.2, 2.0, 2.0, 2.0])) == []


def test_bad_inputs(ur3):
    with pytest.raises(ValueError, match="4, 4"):
        analytic_solutions(ur3, np.eye(3))
    with pytest.raises(ValueError, match="NaN"):
        analytic_solutions(ur3, np.full((4, 4), np.nan))
    with pytest.raises(ValueError):
        nearest_solution(ur3, np.eye(4), np.zeros(5))


def test_nearest_solution_distance(ur3):
    rng = np.random.default_rng(3)
    qs = rng.uniform(-PI, PI, size=(20, 6))
    Ts = ur3.fk(qs)
    for q, T in zip(qs[:20], Ts[:20], strict=True):
        q0 = q + rng.normal(scale=0.05, size=6)
        branch, dist, sol = nearest_solution(ur3, T, q0)
        ref = min(analytic_solutions(ur3, T), key=lambda s: wrapped_distance(s.q, q0))
        assert branch == ref.branch and dist == pytest.approx(wrapped_distance(ref.q, q0))
        np.testing.assert_array_equal(sol.q, ref.q)
        assert branch_if_any(ur3, T, q0) == (branch, dist)
