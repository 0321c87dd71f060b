"""ikbench.pipeline.checks: every check the config alone allows, each failing with one short
message that names the key and the value (the workflow runs them before building its DAG)."""

from __future__ import annotations

import copy
import math
import os
from pathlib import Path

import numpy as np
import pytest
import yaml

from conftest import config_error
from ikbench import config as ikc
from ikbench.kinematics.robot import DHRobot
from ikbench.pipeline import checks as cc

REPO = Path(__file__).resolve().parents[1]
TEST_CONFIG = REPO / "config" / "test.yaml"


@pytest.fixture(scope="module")
def raw() -> dict:
    return yaml.safe_load(TEST_CONFIG.read_text(encoding="utf-8"))


@pytest.fixture()
def cfg(raw) -> dict:
    return copy.deepcopy(raw)


def _fails(cfg: dict, *fragments: str) -> str:
    """The one-line message (< 300 characters) of the workflow's config check."""
    message = config_error(cc.check_workflow_config, cfg, *fragments)
    assert "\n" not in message and len(message) < 300, message
    return message


def test_repository_configs_pass():
    for name in ("config.yaml", "test.yaml"):
        cfg = cc.check_workflow_config(cc.load_yaml(REPO / "config" / name))
        assert cfg["protocol"]["master_seed"] == 20260140


# Run in a fresh interpreter: the ikbench modules whose compiled kernels were called (loaded
# from numba's cache or compiled), and whether scipy.optimize was imported.
_KERNELS_LOADED = """
import sys
from ikbench.pipeline.checks import check_workflow_config, load_yaml
for path in sys.argv[1:]:
    check_workflow_config(load_yaml(path))
from numba.core.registry import CPUDispatcher
called = sorted(f"{name}.{attr}" for name, module in list(sys.modules.items())
                if name.startswith("ikbench") for attr, value in vars(module).items()
                if isinstance(value, CPUDispatcher) and value.overloads)
print(called, "scipy.optimize" in sys.modules)
"""


def test_the_config_check_calls_no_compiled_kernel(tmp_path):
    """Snakemake's own process runs the check at every start (~110 times in the test suite):
    it must not load a kernel from numba's cache (~0.6 s of CPU: numba's registries, BLAS)
    nor import scipy.optimize (~0.2 s), which only the jobs need. The first check of a URDF
    robot in a checkout parses it with yourdfpy (which imports trimesh, and trimesh
    scipy.optimize) and fills the URDF memo; every start after it reads the memo. So the check
    runs twice on a memo of its own (the suite's other processes fill the package's memo at
    times of their own): the first fills it, the second is measured."""
    import subprocess
    import sys

    configs = [str(REPO / "config" / name) for name in ("config.yaml", "test.yaml", "iiwa14.yaml")]
    memo = tmp_path / "urdf-joints.json"
    env = {**os.environ, "IKBENCH_URDF_MEMO": str(memo)}
    for _ in range(2):
        proc = subprocess.run([sys.executable, "-c", _KERNELS_LOADED, *configs], cwd=REPO,
                              env=env, capture_output=True, text=True, timeout=300,
                              check=True)  # fmt: skip
        assert memo.is_file()
    assert proc.stdout.split() == ["[]", "False"], proc.stdout


# ---------------------------------------------------------------------------- YAML files
def test_duplicate_key_names_file_and_both_lines(tmp_path):
    path = tmp_path / "dup.yaml"
    path.write_text("robot: {}\nstudies:\n  a: {runs: 2}\n  b: {}\n  a: {runs: 4}\n")
    with pytest.raises(ikc.ConfigError) as info:
        cc.load_yaml(path)
    assert str(path) in str(info.value)
    assert ":5: duplicate key 'a' (first given on line 3)" in str(info.value)


def test_duplicate_top_level_key(tmp_path):
    path = tmp_path / "dup.yaml"
    path.write_text("statistics: {alpha: 0.05}\nreport: {}\nstatistics: {alpha: 0.01}\n")
    with pytest.raises(ikc.ConfigError, match=r"dup.yaml:3: duplicate key 'statistics'"):
        cc.load_yaml(path)


def test_syntax_error_names_file_line_and_column(tmp_path):
    path = tmp_path / "bad.yaml"
    path.write_text("robot:\n  name: [UR3\nposes: {}\n")
    with pytest.raises(ikc.ConfigError) as info:
        cc.load_yaml(path)
    assert str(info.value).startswith(f"{path}:3:6: not valid YAML: expected ','")


def test_not_a_mapping_and_empty_file(tmp_path):
    path = tmp_path / "list.yaml"
    path.write_text("- 1\n- 2\n")
    with pytest.raises(ikc.ConfigError, match="must be a mapping, got list"):
        cc.load_yaml(path)
    (tmp_path / "empty.yaml").write_text("")
    assert cc.load_yaml(tmp_path / "empty.yaml") == {}


def test_strict_loader_reads_what_safe_load_reads():
    text = TEST_CONFIG.read_text(encoding="utf-8")
    assert cc.load_yaml(TEST_CONFIG) == yaml.safe_load(text)


def test_check_files_skips_missing_files(tmp_path):
    cc.check_files([tmp_path / "absent.yaml", TEST_CONFIG])  # no error


def test_load_config_uses_the_strict_loader(tmp_path):
    path = tmp_path / "dup.yaml"
    path.write_text(TEST_CONFIG.read_text() + "\nreport: {title: again}\n")
    with pytest.raises(ikc.ConfigError, match="duplicate key 'report'"):
        ikc.load_config(path)


# ---------------------------------------------------------------------------- schema messages
def test_unknown_key_is_named_with_the_keys_allowed_there(cfg):
    cfg["protocol"]["runz"] = 3
    message = _fails(cfg, "config key protocol.runz: unknown key")
    assert "runs_per_shard" in message and "description" not in message


def test_unknown_top_level_key(cfg):
    cfg["protokol"] = {}
    _fails(cfg, "config key protokol: unknown key", "protocol")


def test_long_schema_messages_are_cut(cfg):
    cfg["poses"]["home"] = {"position": [0.1, 0.2, 0.3], "rotation": [[1, 0, 0]] * 3,
                            "rotvec": [0.0, 0.0, 0.1]}  # fmt: skip
    _fails(cfg, "config key poses.home")


def test_study_named_paper_is_reserved(cfg):
    cfg["studies"]["paper"] = copy.deepcopy(cfg["studies"]["tiny"])
    _fails(cfg, "config key studies.paper", "reserved")


# ---------------------------------------------------------------------------- robot
def test_short_dh_column_is_named(cfg):
    cfg["robot"]["dh"]["a"] = cfg["robot"]["dh"]["a"][:5]
    _fails(cfg, "config key robot.dh.a has 5 entries", "have 6")


def test_short_dh_column_alpha(cfg):
    cfg["robot"]["dh"]["alpha"].append(0.0)
    _fails(cfg, "config key robot.dh.alpha has 7 entries", "have 6")


def test_short_home_and_limits(cfg):
    bad = copy.deepcopy(cfg)
    bad["robot"]["home_deg"] = [0.0] * 5
    _fails(bad, "config key robot.home_deg has 5 entries", "6 joints")
    bad = copy.deepcopy(cfg)
    bad["robot"]["joint_limits"]["upper"] = [3.0] * 7
    _fails(bad, "config key robot.joint_limits.upper has 7 entries")


def test_inverted_limit_names_joint_and_values(cfg):
    cfg["robot"]["joint_limits"]["lower"][2] = 4.0
    _fails(cfg, "config key robot.joint_limits: joint 3 has lower 4.0 >= upper 3.14159")


def test_non_finite_dh_entry(cfg):
    cfg["robot"]["dh"]["d"][0] = float("nan")
    _fails(cfg, "robot.dh.d", "non-finite")


def test_check_robot_returns_the_arm(cfg):
    robot = cc.check_robot(cfg["robot"])
    assert isinstance(robot, DHRobot) and robot.n_joints == 6
    np.testing.assert_allclose(np.degrees(robot.home), cfg["robot"]["home_deg"])


# ---------------------------------------------------------------------------- poses
def test_reflection_is_not_a_rotation(cfg):
    cfg["poses"]["home"]["rotation"] = [[1, 0, 0], [0, 1, 0], [0, 0, -1]]
    _fails(cfg, "config key poses.home", "det = -1")


def test_non_orthonormal_rotation(cfg):
    cfg["poses"]["industrial_painting"]["rotation"] = [[1, 0.5, 0], [0, 1, 0], [0, 0, 1]]
    _fails(cfg, "config key poses.industrial_painting", "max |R^T R - I| = 0.5")


def test_nan_position(cfg):
    cfg["poses"]["home"]["position"][0] = float("nan")
    _fails(cfg, "config key poses.home", "position must be 3 finite numbers", "nan")


def test_far_pose_is_unreachable_with_its_distance(cfg):
    cfg["poses"]["home"]["position"] = [2.0, 0.0, 0.3]
    robot = cc.check_robot(cfg["robot"])
    distance = math.dist([2.0, 0.0, 0.3], [0.0, 0.0, 0.1519])
    assert robot.shoulder_distance([2.0, 0.0, 0.3]) == pytest.approx(distance)
    _fails(cfg, "config key poses.home: position [2.0, 0.0, 0.3]", f"{distance:.4g} m",
           "reaches at most 0.7365 m")  # fmt: skip


def test_reach_bound_is_the_sum_of_link_lengths(cfg):
    robot = cc.check_robot(cfg["robot"])
    # UR3: |a2| + |a3| + d4 + d5 + d6 (a1 = d2 = d3 = 0; d1 is the shoulder height)
    assert robot.reach() == pytest.approx(0.24365 + 0.21325 + 0.11235 + 0.08535 + 0.0819)
    rng = np.random.default_rng(7)
    q = rng.uniform(-np.pi, np.pi, size=(2000, 6))
    flange = robot.fk(q)[:, :3, 3]
    distances = [robot.shoulder_distance(p) for p in flange]
    assert max(distances) <= robot.reach()
    assert max(distances) > 0.75 * robot.reach()  # a bound, but not a loose one


def test_within_the_bound_but_no_exact_solution(cfg):
    # inside the reach sphere, but the wrist centre (0.0819 behind the flange along -z) is
    # out of the arm's reach for this orientation: only the analytic IK sees that
    cfg["poses"]["home"]["position"] = [0.0, 0.0, 0.1519 + 0.70]
    cfg["poses"]["home"]["rotation"] = [[1, 0, 0], [0, -1, 0], [0, 0, -1]]
    _fails(cfg, "config key poses.home", "no exact IK solution within the joint limits")


def test_without_cross_checks_only_the_schema_is_applied(cfg):
    """What a SLURM job's Snakemake does: the schema fills the defaults and refuses a wrong
    type; the cross checks (an unreachable waypoint here) are its main process's."""
    cfg["trajectory"]["waypoints"][1]["position"] = [0.0, 1.5, 0.3]
    del cfg["statistics"]["alpha"]
    checked = cc.check_workflow_config(copy.deepcopy(cfg), cross_checks=False)
    assert checked["statistics"]["alpha"] == 0.05
    _fails(cfg, "config key trajectory.waypoints[1] (intermediate_1)", "from the shoulder")
    cfg["statistics"]["alpha"] = "often"
    with pytest.raises(cc.ConfigError, match="statistics.alpha"):
        cc.check_workflow_config(cfg, cross_checks=False)


def test_unused_pose_is_checked_for_validity_only(cfg):
    cfg["poses"]["spare"] = {"position": [2.0, 0.0, 0.3], "rotation": np.eye(3).tolist()}
    cc.check_workflow_config(cfg)
    cfg["poses"]["spare"]["rotation"] = [[1, 0, 0], [0, 1, 0], [0, 0, -1]]
    _fails(cfg, "config key poses.spare", "det = -1")


def test_unreachable_waypoint(cfg):
    cfg["trajectory"]["waypoints"][1]["position"] = [0.0, 1.5, 0.3]
    _fails(cfg, "config key trajectory.waypoints[1] (intermediate_1)", "from the shoulder")


def test_waypoint_rotation_uses_the_trajectory_tolerance(cfg):
    # printed to 4 decimals: accepted at 1e-3, refused at 1e-6
    cc.check_workflow_config(copy.deepcopy(cfg))
    cfg["trajectory"]["rotation_tolerance"] = 1e-6
    _fails(cfg, "config key trajectory.waypoints[2] (intermediate_2)", "not a rotation")


# ---------------------------------------------------------------------------- hyperparameters
def _set_hyperparameter(cfg: dict, solver: str, key: str, value) -> None:
    section = cfg["solvers"].setdefault(solver, {})
    section.setdefault("hyperparameters", {})[key] = value


def test_negative_pso_c1(cfg):
    """The schema's PSO section (written from PSO's declarations) holds c1's bound."""
    _set_hyperparameter(cfg, "PSO", "c1", -5)
    _fails(cfg, "config key solvers.PSO.hyperparameters.c1", "-5 is less than the minimum of 0")


def test_ga_elites_above_the_population(cfg):
    _set_hyperparameter(cfg, "GA", "elites", 50)
    _fails(cfg, "config key solvers.GA.hyperparameters", "'elites' must be <= population - 2 (8)",
           "got 50", "population of protocol is 10")  # fmt: skip


def test_ga_elites_against_a_study_population(cfg):
    cfg["protocol"]["solvers"] = ["PSO"]
    cfg["tuning"]["solvers"] = ["PSO"]
    cfg["trajectory"]["solvers"] = ["PSO", "LM"]
    _set_hyperparameter(cfg, "GA", "elites", 7)
    cfg["studies"]["tiny"]["solvers"] = ["GA+LM"]
    cc.check_workflow_config(copy.deepcopy(cfg))  # population 10: elites 7 <= 8
    cfg["studies"]["tiny"]["population"] = 8
    _fails(cfg, "config key solvers.GA.hyperparameters", "population of studies.tiny is 8")


def test_tuning_box_end_out_of_range(cfg):
    cfg["solvers"]["GA"]["tuning"]["pm"] = [0.01, 1.5]
    _fails(cfg, "config key solvers.GA.tuning.pm", "'pm' must be in [0, 1], got 1.5")


def test_hybrid_polish_settings(cfg):
    _set_hyperparameter(cfg, "JADE+LM", "polish_max_iterations", -1)
    _fails(cfg, "config key solvers.JADE+LM.hyperparameters", "polish_max_iterations")
