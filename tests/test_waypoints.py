"""Trajectory waypoints: one parser (ikbench.kinematics.pose.waypoint_poses) for the task, Table 18
and Figure 8, in both config forms (rotation matrix or rotation vector)."""

from __future__ import annotations

import copy
from dataclasses import replace

import numpy as np
import pandas as pd
import pytest
import yaml

from ikbench.kinematics.pose import Pose, PoseError, waypoint_poses
from ikbench.report.figures.build_figures import build_figures
from ikbench.report.inputs import load_inputs
from ikbench.report.tables.table_registry import table_spec
from synthetic_results import shared_bundle


def as_rotvec(trajectory: dict, names: set[str]) -> dict:
    """The trajectory section with the waypoints in ``names`` stated by rotvec (rad)."""
    out = copy.deepcopy(trajectory)
    for w in out["waypoints"]:
        if w["name"] in names:
            pose = Pose.from_matrix(w["name"], w["position"], w.pop("rotation"), 1e-3)
            w["rotvec"] = pose.rotvec.tolist()
    return out


@pytest.fixture(scope="module")
def inputs(repo_root):
    built = shared_bundle(str(repo_root / "config" / "config.yaml"))
    with open(repo_root / "config" / "config.yaml", encoding="utf-8") as fh:
        config = yaml.safe_load(fh)
    return load_inputs(config, built["runs"], lm=built["lm"], trajectory=built["trajectory"],
                       stats=built["stats"])  # fmt: skip


def test_waypoints_in_either_form_are_the_same_poses(config):
    names = [w["name"] for w in config["trajectory"]["waypoints"]]
    matrices = waypoint_poses(config["trajectory"])
    mixed = waypoint_poses(as_rotvec(config["trajectory"], set(names[1:3])))
    assert [p.name for p in mixed] == names
    for a, b in zip(matrices, mixed, strict=True):
        np.testing.assert_array_equal(a.position, b.position)
        np.testing.assert_allclose(a.rotation, b.rotation, atol=1e-12)


def test_waypoint_section_errors_and_absence():
    assert waypoint_poses(None) == [] and waypoint_poses({"waypoints": []}) == []
    with pytest.raises(PoseError, match=r"trajectory.waypoints\[1\]: missing key 'name'"):
        waypoint_poses({"waypoints": [{"name": "a", "position": [0, 0, 0], "rotvec": [0, 0, 0]},
                                      {"position": [0, 0, 0], "rotvec": [0, 0, 0]}]})  # fmt: skip
    with pytest.raises(PoseError, match="pose 'a': needs 'rotation'"):
        waypoint_poses({"waypoints": [{"name": "a", "position": [0, 0, 0]}]})
    with pytest.raises(PoseError, match="pose 'a'"):  # beyond rotation_tolerance: rejected
        waypoint_poses({"rotation_tolerance": 1e-6, "waypoints": [
            {"name": "a", "position": [0, 0, 0], "rotation": [[1, 0, 0], [0, 1, 0], [0, 0, 1.01]]}
        ]})  # fmt: skip


def test_rotvec_waypoints_through_table_18_and_figure_8(inputs):
    names = {w["name"] for w in inputs.config["trajectory"]["waypoints"]}
    config = copy.deepcopy(inputs.config)
    config["trajectory"] = as_rotvec(config["trajectory"], names)
    rotvec_inputs = replace(inputs, config=config)
    table18 = table_spec("18")
    table, reference = table18.build(rotvec_inputs), table18.build(inputs)
    assert len(table.frame) == len(names)
    pd.testing.assert_frame_equal(table.frame, reference.frame)
    targets = [{"position_mm": 10.0, "rotation_deg": 1.0}]
    figure = build_figures(rotvec_inputs, targets=targets, stems={"fig-08-trajectory"})[
        "fig-08-trajectory"
    ]
    titles = [ax.get_title() for ax in figure.axes if ax.get_title()]
    assert titles == [
        f"({chr(97 + j)}) {w['name'].replace('_', ' ')}"
        for j, w in enumerate(config["trajectory"]["waypoints"])
    ]
