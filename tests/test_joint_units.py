"""Every joint value in its unit (issue 33 item 1): a prismatic joint is in m in the model and
the Parquet tables' unit metadata, in mm in the report's joint tables (Tables 7, 9, 20) with the
unit in the header, and a robot's home is given in degrees only where every joint turns (else
``home``, rad or m per joint), checked with one line naming the key."""

from __future__ import annotations

import copy
import math

import numpy as np
import pandas as pd
import pyarrow.parquet as pq
import pytest
import yaml
from scipy.spatial.transform import Rotation

from conftest import config_error
from ikbench.cli.dispatch import main
from ikbench.kinematics.robots import load_robot
from ikbench.kinematics.units import display_units, norm_unit, si_units, to_display
from ikbench.paper import montecarlo, pose_sets
from ikbench.paper import specs as jobspecs
from ikbench.paper.gather import gather
from ikbench.pipeline.checks import check_workflow_config
from ikbench.pipeline.rule_specs import any_study
from ikbench.report.inputs import Inputs
from ikbench.report.tables.compare import Key, compare
from ikbench.report.tables.joints import joint_metrics
from ikbench.report.tables.table_registry import table_spec
from ikbench.storage import records

# A mobile manipulator's torso: a lift (prismatic, along z, 0 to 0.4 m) under six revolute joints.
TORSO = """<robot name="torso">
<link name="base"/><link name="l0"/><link name="l1"/><link name="l2"/><link name="l3"/>
<link name="l4"/><link name="l5"/><link name="tip"/>
<joint name="torso_lift" type="prismatic"><parent link="base"/><child link="l0"/>
  <origin xyz="0 0 0.3"/><axis xyz="0 0 1"/><limit lower="0" upper="0.4"/></joint>
<joint name="j1" type="revolute"><parent link="l0"/><child link="l1"/><origin xyz="0 0 0.1"/>
  <axis xyz="0 0 1"/><limit lower="-3" upper="3"/></joint>
<joint name="j2" type="revolute"><parent link="l1"/><child link="l2"/><origin xyz="0 0 0.1"/>
  <axis xyz="0 1 0"/><limit lower="-3" upper="3"/></joint>
<joint name="j3" type="revolute"><parent link="l2"/><child link="l3"/><origin xyz="0.2 0 0"/>
  <axis xyz="0 0 1"/><limit lower="-3" upper="3"/></joint>
<joint name="j4" type="revolute"><parent link="l3"/><child link="l4"/><origin xyz="0.2 0 0"/>
  <axis xyz="0 1 0"/><limit lower="-3" upper="3"/></joint>
<joint name="j5" type="revolute"><parent link="l4"/><child link="l5"/><origin xyz="0.1 0 0"/>
  <axis xyz="1 0 0"/><limit lower="-3" upper="3"/></joint>
<joint name="j6" type="revolute"><parent link="l5"/><child link="tip"/><origin xyz="0.1 0 0"/>
  <axis xyz="0 1 0"/><limit lower="-3" upper="3"/></joint>
</robot>
"""
HOME = [0.25, 0.1, -0.4, 0.3, 0.8, -0.5, 0.6]  # rad, but the lift in m
PRISMATIC = (True, False, False, False, False, False, False)


@pytest.fixture
def torso(tmp_path, config) -> dict:
    """The project's config with the torso as its robot (its home given with ``home``)."""
    (tmp_path / "torso.urdf").write_text(TORSO)
    cfg = copy.deepcopy(config)
    cfg["robot"] = {"name": "torso", "urdf": str(tmp_path / "torso.urdf"), "base_link": "base",
                    "tip_link": "tip", "home": list(HOME)}  # fmt: skip
    return cfg


# ---------------------------------------------------------------------------- the units
def test_each_joint_has_its_unit_and_its_printed_value():
    q = [0.1, math.pi / 6, -0.002]
    kinds = (True, False, True)
    assert si_units(kinds) == ("m", "rad", "m") and display_units(kinds) == ("mm", "deg", "mm")
    np.testing.assert_allclose(to_display(kinds, q), [100.0, 30.0, -2.0], rtol=1e-15)
    assert norm_unit(kinds) == "rad and m" and norm_unit((False,)) == "rad"
    assert norm_unit((True,)) == "m"
    revolute = np.random.default_rng(33).uniform(-3, 3, (4, 6))  # a UR3: exactly np.degrees
    assert np.array_equal(to_display((False,) * 6, revolute), np.degrees(revolute))


# ---------------------------------------------------------------------------- home
def test_home_is_given_in_each_joints_own_unit(torso):
    robot = load_robot(torso["robot"])
    assert robot.chain.prismatic == PRISMATIC
    np.testing.assert_array_equal(robot.home, HOME)  # 0.25 m of lift, not 0.25 deg or rad


def test_home_deg_and_home_give_the_same_dh_robot(config):
    section = copy.deepcopy(config["robot"])
    home = np.radians(section.pop("home_deg")).tolist()
    in_rad = {**section, "home": home}
    np.testing.assert_array_equal(load_robot(in_rad).home, load_robot(config["robot"]).home)


@pytest.mark.parametrize(
    "edit, fragments",
    [
        ({"home_deg": [10.0] * 7}, ["config key robot:", "robot.home_deg[0]", "'torso_lift'",
                                     "is prismatic", "give robot.home"]),
        ({"home_deg": [0.0] * 7, "home": HOME}, ["robot.home and robot.home_deg are both given"]),
        ({"home": HOME[:6]}, ["robot.home has 6 entries; the chain has 7 joints"]),
        ({"home": [250.0, *HOME[1:]]},  # the lift in mm by mistake
         ["robot.home[0] = 250 m is outside the limits [0, 0.4] m of joint 'torso_lift'"]),
        ({"home": [*HOME[:3], 3.5, *HOME[4:]]},
         ["robot.home[3] = 3.5 rad is outside the limits [-3, 3] rad of joint 'j3'"]),
        ({"home": [*HOME[:6], float("nan")]}, ["robot.home[6] is not a finite number"]),
    ],
)  # fmt: skip
def test_a_bad_home_is_one_line_naming_the_key(torso, edit, fragments):
    cfg = copy.deepcopy(torso)
    cfg["robot"] = {**{k: v for k, v in cfg["robot"].items() if k != "home"}, **edit}
    message = config_error(check_workflow_config, cfg, *fragments)
    assert "\n" not in message


def test_a_dh_home_deg_outside_the_limits_names_it(config):
    cfg = copy.deepcopy(config)
    cfg["robot"]["home_deg"] = [0.0, -90.0, 200.0, -90.0, 90.0, 0.0]
    config_error(check_workflow_config, cfg,
                 "robot.home_deg[2] = 200 deg is outside the limits [-180, 180] deg of joint "
                 "'joint_3'")  # fmt: skip


# ---------------------------------------------------------------------------- Parquet tables
def _fk_target(robot, q) -> list[float]:
    T = robot.fk(np.asarray(q))
    return [*T[:3, 3], *Rotation.from_matrix(T[:3, :3]).as_rotvec()]


def test_the_batch_table_records_each_joints_unit(torso, config, tmp_path, monkeypatch, capsys):
    """``ikbench solve --targets`` on the torso: q's unit is m for the lift, rad for the rest,
    and the lift's answer is in m (its FK is the target); the UR3's table keeps "rad"."""
    monkeypatch.chdir(tmp_path)
    (tmp_path / "torso.yaml").write_text(yaml.safe_dump(torso))
    robot = load_robot(torso["robot"])
    qs = np.random.default_rng(7).uniform([0.05, *[-2.5] * 6], [0.35, *[2.5] * 6], (3, 7))
    np.save("t.npy", np.array([_fk_target(robot, q) for q in qs]))
    args = ["solve", "--targets", "t.npy", "--seed", "1"]
    assert main([*args, "--out", "a.parquet", "--config", "torso.yaml"]) == 0
    table = pq.read_table("a.parquet")
    assert table.schema.field("q").metadata[b"unit"] == b"m,rad,rad,rad,rad,rad,rad"
    for q, target in zip(table.column("q").to_pylist(), np.load("t.npy"), strict=True):
        np.testing.assert_allclose(_fk_target(robot, q)[:3], target[:3], atol=1e-5)
        assert 0.0 <= q[0] <= 0.4
    (tmp_path / "ur3.yaml").write_text(yaml.safe_dump({**torso, "robot": config["robot"]}))
    assert main([*args, "--out", "b.parquet", "--config", "ur3.yaml"]) == 0
    assert pq.read_table("b.parquet").schema.field("q").metadata[b"unit"] == b"rad"
    capsys.readouterr()


def test_run_tables_carry_the_units_from_shard_to_gathered_file(torso, tmp_path):
    """A Monte Carlo shard of the torso records q in m and rad, start_distance in "rad and m",
    and gather keeps them; the values are those of the run (the lift inside its limits)."""
    robot = load_robot(torso["robot"])
    q_pose = [0.2, 0.3, -0.6, 0.4, 1.0, -0.3, 0.2]
    pose = {"position": robot.fk(np.asarray(q_pose))[:3, 3].tolist(),
            "rotation": robot.fk(np.asarray(q_pose))[:3, :3].tolist()}  # fmt: skip
    cfg = {**torso, "poses": {"reach": pose}}
    cfg["protocol"] = {**torso["protocol"], "population": 10, "max_iterations": 20}
    pose_file = tmp_path / "poses.yaml"
    pose_sets.write_pose_set(pose_sets.configured_poses(robot, cfg["poses"], 0.01), pose_file)
    spec = jobspecs.montecarlo_spec(cfg, any_study(torso, "paper"), "PSO", "home-near_singular",
                                    "0000")  # fmt: skip
    spec.update(poses=["reach"], runs=[0, 2])
    shard, curves = tmp_path / "s.parquet", tmp_path / "s.curves.parquet"
    montecarlo.run(spec, {"poses": str(pose_file), "tuned": None},
                   {"runs": str(shard), "curves": str(curves)})  # fmt: skip
    out, out_curves = tmp_path / "runs.parquet", tmp_path / "curves.parquet"
    gather({"study": "paper", "solvers": ["PSO"], "poses": ["reach"], "runs": 2}, [shard], [curves],
           out, out_curves)  # fmt: skip
    for path in (shard, out):
        schema = pq.read_schema(path)
        assert schema.field("q").metadata[b"unit"] == b"m,rad,rad,rad,rad,rad,rad"
        assert schema.field("start_distance").metadata[b"unit"] == b"rad and m"
        assert schema.field("position_mm").metadata[b"unit"] == b"mm"
    frame = records.read_table(out)
    for q, distance in zip(frame["q"], frame["start_distance"], strict=True):
        assert 0.0 <= q[0] <= 0.4
        assert distance == pytest.approx(np.linalg.norm(np.asarray(q) - HOME), rel=1e-12)


def test_a_revolute_schema_is_left_as_it_is():
    assert records.with_joint_units(records.RUNS_SCHEMA, ("rad",) * 6) is records.RUNS_SCHEMA
    stamped = records.with_joint_units(records.BATCH_SCHEMA, ("rad", "m"))
    assert records.joint_units(stamped) == ("rad", "m")
    assert records.joint_units(records.BATCH_SCHEMA) == ("rad",)
    one_slide = records.with_joint_units(records.RUNS_SCHEMA, ("m",))
    assert records.joint_units(one_slide) == ("m",)
    assert one_slide.field("start_distance").metadata[b"unit"] == b"m"


# ---------------------------------------------------------------------------- report tables
def _torso_inputs(torso) -> Inputs:
    q = np.asarray(HOME) + [0.1, 0.2, -0.1, 0.05, 0.1, -0.2, 0.3]  # lift at 0.35 m
    runs = pd.DataFrame({"pose": ["home", "home"], "solver": ["PSO", "PSO"], "run": [0, 1],
                         "f_pose": [1e-3, 5e-3], "q": [q.tolist(), np.zeros(7).tolist()],
                         "branch": ["", ""], "start_distance": [0.1, 0.2],
                         "centre_distance": [0.3, 0.4]})  # fmt: skip
    lm = pd.DataFrame({"pose": ["home"], "q": [q.tolist()], "iterations": [4],
                       "residual": [1e-9], "time_s": [1e-3], "branch": [""]})  # fmt: skip
    trajectory = pd.DataFrame({"solver": "GWO", "run": 0, "waypoint_index": [0, 1],
                               "waypoint": ["w0", "w1"], "q": [q.tolist(), HOME],
                               "f_pose": [1e-4, 1e-4], "mse": [1e-9, 1e-9]})  # fmt: skip
    return Inputs(config=torso, runs=runs, lm=lm, trajectory=trajectory), q


@pytest.mark.parametrize("number", ["7", "9", "20"])
def test_joint_tables_print_a_prismatic_joint_in_mm(torso, number):
    inputs, q = _torso_inputs(torso)
    table = table_spec(number).build(inputs)
    headers = {c.key: c.header for c in table.columns}
    assert headers["q1"] == "q1 (mm)" and headers["q2"] == "q2 (deg)"
    assert headers["q7"] == "q7 (deg)"
    assert number == "9" or "(deg; mm for a prismatic joint)" in table.title
    row = table.frame.iloc[0]
    assert row["q1"] == pytest.approx(350.0, rel=1e-12)  # 0.35 m
    np.testing.assert_allclose(row[[f"q{i}" for i in range(2, 8)]].astype(float),
                               np.degrees(q[1:]), rtol=1e-12)  # fmt: skip
    if number == "9":  # redundant (7 joints): the distance from home mixes rad and m
        assert headers["start_distance"] == "‖q − home‖ (rad and m)"


def test_a_prismatic_joints_difference_is_not_wrapped():
    """Δ of a slide is ours minus the paper's in mm (350 - 100 = 250, where wrapping it as an
    angle would give -110); a revolute joint's is wrapped (170 - (-170) = -20 deg)."""
    ours = pd.DataFrame({"k": [1], "q1": [350.0], "q2": [170.0]})
    paper = pd.DataFrame({"k": [1], "q1": [100.0], "q2": [-170.0]})
    frame, _ = compare(ours, paper, [Key("k", "k")], joint_metrics((True, False)))
    assert frame.loc[0, "q1_diff"] == pytest.approx(250.0)
    assert frame.loc[0, "q2_diff"] == pytest.approx(-20.0)


def _tall_torso(tmp_path, torso):
    """The torso with a lift of up to 5 m (a slide's value beyond pi is not an angle)."""
    path = tmp_path / "tall.urdf"
    path.write_text(TORSO.replace('<limit lower="0" upper="0.4"/>', '<limit lower="0" upper="5"/>'))
    return load_robot({**torso["robot"], "urdf": str(path), "home": [3.9, *HOME[1:]]})


def test_lm_and_the_trajectory_step_keep_a_slide_beyond_pi(tmp_path, torso):
    """LM returns the lift at 4.0 m, not wrapped to 4.0 - 2 pi; the hybrid's start distance
    and the trajectory's step take the slide unwrapped and leave it out of the angle columns."""
    from ikbench.kinematics.angles import prismatic_mask
    from ikbench.kinematics.pose import Pose
    from ikbench.solvers.hybrid import _joint_distance
    from ikbench.solvers.levenberg_marquardt import solve_lm

    robot = _tall_torso(tmp_path, torso)
    q = np.array([4.0, 0.1, -0.4, 0.3, 0.8, -0.5, 0.6])
    target = Pose.from_transform("t", robot.fk(q))
    result = solve_lm(robot, target, q0=q + np.array([-0.05, 0.02, 0.02, -0.02, 0.02, 0.02, 0.0]))
    assert result.converged and result.q[0] > np.pi  # the lift where it is (4.0 m, redundant)
    np.testing.assert_allclose(robot.fk(result.q), robot.fk(q), atol=1e-7)
    slides = prismatic_mask(robot)
    distance = _joint_distance(np.array([[4.0 - 2 * np.pi, *q[1:]]]), q, slides)
    assert distance[0] == pytest.approx(2 * np.pi)  # 2 pi m apart, not the same angle
