"""Target poses: rotation validation, rotation-vector input, the Table 4 rotation vectors."""

from __future__ import annotations

import numpy as np
import pytest

from ikbench.kinematics.pose import Pose, PoseError, poses_from_config

# Table 4's axis-angle vectors (degrees), signs restored.
TABLE4_ROTVEC_DEG = {
    "home": [127.28, -127.28, 0.0],
    "industrial_painting": [-69.28, 69.28, -69.28],
    "near_singular": [-69.28, 69.28, -69.28],
}


@pytest.mark.parametrize("name", sorted(TABLE4_ROTVEC_DEG))
def test_table4_rotation_vectors(paper_poses, name):
    np.testing.assert_allclose(
        np.degrees(paper_poses[name].rotvec), TABLE4_ROTVEC_DEG[name], atol=0.01
    )


def test_rotvec_and_matrix_agree(paper_poses):
    home = paper_poses["home"]
    again = Pose.from_rotvec("again", home.position, home.rotvec)
    np.testing.assert_allclose(again.rotation, home.rotation, atol=1e-12)
    np.testing.assert_allclose(again.matrix[:3, 3], [0.2954, -0.1104, 0.3131])
    assert again.matrix[3].tolist() == [0, 0, 0, 1]


def test_non_rotation_names_the_pose():
    with pytest.raises(PoseError, match="pose 'bad'.*not a rotation matrix"):
        Pose.from_matrix("bad", [0, 0, 0], [[1, 0, 0], [0, 1, 0], [0, 0, 1.01]])
    with pytest.raises(PoseError, match="pose 'mirror'.*det = -1"):
        Pose.from_matrix("mirror", [0, 0, 0], np.diag([1.0, 1.0, -1.0]))


def test_bad_shapes_and_missing_keys():
    with pytest.raises(PoseError, match="position must be 3 finite numbers"):
        Pose.from_matrix("p", [0, 0], np.eye(3))
    with pytest.raises(PoseError, match="position must be 3 finite numbers"):
        Pose.from_matrix("p", [0, np.nan, 0], np.eye(3))
    with pytest.raises(PoseError, match="pose 'x': missing key 'position'"):
        poses_from_config({"x": {"rotation": np.eye(3).tolist()}})
    with pytest.raises(PoseError, match="needs 'rotation'"):
        poses_from_config({"x": {"position": [0, 0, 0]}})


def test_printed_matrices_are_projected_within_a_loose_tolerance(config):
    waypoints = {w["name"]: w for w in config["trajectory"]["waypoints"]}
    with pytest.raises(PoseError, match="intermediate_2"):
        poses_from_config(waypoints)  # 4-decimal matrices fail the strict 1e-6 check
    poses = poses_from_config(waypoints, tolerance=config["trajectory"]["rotation_tolerance"])
    R = poses["final_approach"].rotation
    np.testing.assert_allclose(R.T @ R, np.eye(3), atol=1e-12)
    np.testing.assert_allclose(R, waypoints["final_approach"]["rotation"], atol=5e-4)


def test_poses_are_immutable(paper_poses):
    with pytest.raises(ValueError):
        paper_poses["home"].position[0] = 1.0
