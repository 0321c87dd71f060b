"""DHRobot: construction errors, batch shapes and analytic identities of the numpy reference."""

from __future__ import annotations

import numpy as np
import pytest

from ikbench.kinematics.robot import DHRobot, RobotConfigError


def planar_2r(l1=0.3, l2=0.2) -> DHRobot:
    return DHRobot(
        a=[l1, l2],
        alpha=[0, 0],
        d=[0, 0],
        lower=[-np.pi] * 2,
        upper=[np.pi] * 2,
        home=[0.3, 0.4],
        name="2R",
    )


def test_planar_2r_matches_closed_form():
    robot = planar_2r()
    q = np.array([0.7, -1.1])
    T = robot.fk(q)
    x = 0.3 * np.cos(0.7) + 0.2 * np.cos(0.7 - 1.1)
    y = 0.3 * np.sin(0.7) + 0.2 * np.sin(0.7 - 1.1)
    np.testing.assert_allclose(T[:3, 3], [x, y, 0.0], atol=1e-15)
    np.testing.assert_allclose(
        T[:3, :3],
        [[np.cos(-0.4), -np.sin(-0.4), 0], [np.sin(-0.4), np.cos(-0.4), 0], [0, 0, 1]],
        atol=1e-15,
    )
    # planar 2R: |det J_xy| = l1 l2 |sin q2|
    J = robot.jacobian(q)
    assert J.shape == (6, 2)
    assert abs(np.linalg.det(J[:2, :2])) == pytest.approx(0.3 * 0.2 * abs(np.sin(-1.1)), rel=1e-12)


def test_batch_shapes_are_preserved(ur3):
    q = np.random.default_rng(1).uniform(-np.pi, np.pi, size=(4, 3, 6))
    assert ur3.fk(q).shape == (4, 3, 4, 4)
    assert ur3.jacobian(q).shape == (4, 3, 6, 6)
    assert ur3.sigma_min(q).shape == (4, 3)
    np.testing.assert_allclose(ur3.fk(q)[2, 1], ur3.fk(q[2, 1]), atol=1e-15)


def test_fk_rotation_is_orthonormal(ur3):
    q = np.random.default_rng(2).uniform(-np.pi, np.pi, size=(100, 6))
    R = ur3.fk(q)[:, :3, :3]
    np.testing.assert_allclose(
        R @ R.transpose(0, 2, 1), np.broadcast_to(np.eye(3), R.shape), atol=1e-13
    )
    np.testing.assert_allclose(np.linalg.det(R), 1.0, atol=1e-13)


def test_ur3_zero_configuration_is_the_published_stretched_pose(ur3):
    # All joints at zero: the arm lies along -x: x = a2 + a3, y = -(d4 + d6)... from the DH table.
    T = ur3.fk(np.zeros(6))
    np.testing.assert_allclose(
        T[:3, 3], [-0.24365 - 0.21325, -(0.11235 + 0.0819), 0.1519 - 0.08535], atol=1e-12
    )


def test_home_is_well_conditioned(ur3):
    assert ur3.sigma_min(ur3.home) == pytest.approx(0.1234583, abs=1e-6)


@pytest.mark.parametrize(
    "kwargs, message",
    [
        (dict(alpha=[0.0]), "robot.dh.alpha has 1 entries but the DH table has 2"),
        (dict(d=[[0.0, 0.0]]), "robot.dh.d must be a flat list"),
        (dict(lower=[0.0, 0.0], upper=[0.0, 1.0]), "lower >= upper for joint(s) [0]"),
        (dict(a=[np.nan, 0.1]), "robot.dh.a contains a non-finite value"),
        (dict(a=[], alpha=[], d=[], lower=[], upper=[], home=[]), "at least one joint"),
    ],
)
def test_bad_dh_tables_are_rejected_with_the_key(kwargs, message):
    base = dict(a=[0.3, 0.2], alpha=[0, 0], d=[0, 0], lower=[-1, -1], upper=[1, 1], home=[0, 0])
    base.update(kwargs)
    with pytest.raises(RobotConfigError) as err:
        DHRobot(**base)
    assert message in str(err.value)


def test_from_config_missing_dh_key():
    with pytest.raises(RobotConfigError, match="robot.dh needs keys a, alpha and d"):
        DHRobot.from_config({"dh": {"a": [0.1], "d": [0.0]}})


def test_nan_and_wrong_width_joints_are_rejected(ur3):
    with pytest.raises(ValueError, match="NaN"):
        ur3.fk([0, 0, np.nan, 0, 0, 0])
    with pytest.raises(ValueError, match=r"shape \(\.\.\., 6\)"):
        ur3.fk(np.zeros(5))


def test_seven_joint_arm_works():
    robot = DHRobot(
        a=[0.1] * 7,
        alpha=[np.pi / 2, -np.pi / 2] * 3 + [0],
        d=[0.2] * 7,
        lower=[-np.pi] * 7,
        upper=[np.pi] * 7,
        home=[0.1] * 7,
    )
    q = np.random.default_rng(3).uniform(-1, 1, size=(5, 7))
    assert robot.jacobian(q).shape == (5, 6, 7)
    # a redundant arm has 6 non-zero singular values at a generic q
    assert np.all(robot.sigma_min(q) > 1e-6)
