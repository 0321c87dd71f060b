"""The paper's study on a robot other than the UR3 (issue 18 item 5): which robot the paper's
values apply to, the checks that refuse the UR3's poses and ill-conditioned draws for it,
generated poses without a closed form, the redundancy columns of the run tables, the tables
that become general or "not applicable", and robot files as code inputs of the jobs."""

from __future__ import annotations

import copy
import hashlib

import numpy as np
import pandas as pd
import pytest

from conftest import REPO, config_error
from ikbench.config import load_config
from ikbench.kinematics.robots import load_robot, registry_robot
from ikbench.kinematics.urdf_load import resolve_source
from ikbench.kinematics.urdf_write import robot_urdf
from ikbench.paper import pose_sets
from ikbench.paper import specs as jobspecs
from ikbench.paper.montecarlo import run_shard
from ikbench.paper.numbers import is_paper_robot
from ikbench.paper.redundancy import solution_distances
from ikbench.pipeline.checks import check_workflow_config
from ikbench.pipeline.code_fingerprints import job_code_files
from ikbench.pipeline.code_inputs import robot_files
from ikbench.pipeline.rule_specs import any_study, job_spec
from ikbench.rendering.table_model import DIFF, PAPER
from ikbench.report.inputs import Inputs
from ikbench.report.tables.table_registry import table_spec

pytest.importorskip("rtbdata")  # the robots extra (CI installs it)

IIWA = "rtbdata:xacro/kuka_description/kuka_lbr_iiwa/urdf/lbr_iiwa_14_r820.urdf"


@pytest.fixture(scope="module")
def iiwa_config() -> dict:
    return load_config(REPO / "config" / "iiwa14.yaml")


@pytest.fixture(scope="module")
def iiwa(iiwa_config):
    return load_robot(iiwa_config["robot"])


# ---------------------------------------------------------------------------- the paper's robot
def test_the_paper_robot_is_the_ur3_from_dh_or_from_its_urdf(config, ur3, tmp_path):
    path = tmp_path / "ur3.urdf"
    path.write_text(robot_urdf(ur3))
    from_urdf = load_robot({"urdf": str(path), "base_link": "base_link", "tip_link": "flange"})
    assert is_paper_robot(ur3) and is_paper_robot(from_urdf)
    assert not is_paper_robot(registry_robot(config, "UR5"))
    assert not is_paper_robot(registry_robot(config, "iiwa14"))


def test_another_robot_with_the_paper_poses_is_refused(config):
    cfg = copy.deepcopy(config)
    cfg["robot"] = {**config["robots"]["iiwa14"], "name": "iiwa14"}
    config_error(check_workflow_config, cfg, "poses.home", "the paper's UR3 pose 'home'",
                 "robot iiwa14 is not the paper's UR3")  # fmt: skip


def test_the_shipped_iiwa14_config_passes_every_check(iiwa_config):
    check_workflow_config(copy.deepcopy(iiwa_config))


def test_ill_conditioned_draws_need_the_closed_form(iiwa_config):
    cfg = copy.deepcopy(iiwa_config)
    cfg["tuning"]["validation"]["ill_conditioned_fraction"] = 0.5
    config_error(check_workflow_config, cfg, "tuning.validation.ill_conditioned_fraction",
                 "no closed-form IK")  # fmt: skip


# ---------------------------------------------------------------------------- generated poses
def test_generated_poses_of_a_chain_are_the_fk_of_their_drawn_joints(iiwa):
    """Without a closed form a pose is FK(q) of the uniform q its stream draws first: one known
    solution, and the pose's conditioning is that solution's sigma_min."""
    records = pose_sets.generate_poses(iiwa, 3, 0.0, 0.01, master_seed=7, sigma_floor=0.0,
                                       key="tiny", prefix="ws")  # fmt: skip
    for i, record in enumerate(records):
        rng = pose_sets._pose_generator(7, "tiny", i)
        q = iiwa.lower + (iiwa.upper - iiwa.lower) * rng.random(7)
        np.testing.assert_allclose(record.pose.matrix, iiwa.fk(q), atol=1e-12)
        assert record.n_solutions == 1 and record.source == "generated"
        assert record.sigma_min_best == pytest.approx(float(iiwa.sigma_min(q)), rel=1e-12)
        assert not record.ill_conditioned


# ---------------------------------------------------------------------------- redundancy
def test_solution_distances_from_the_start_and_the_limit_centre():
    lower, upper = np.array([-2.0, 0.0, -1.0]), np.array([2.0, 4.0, 3.0])
    centre = 0.5 * (lower + upper)
    assert solution_distances(centre, centre, lower, upper) == (0.0, 0.0)
    start, on_limit = solution_distances(np.array([2.0, 2.0, 1.0]), [-1.0, -2.0, 1.0], lower, upper)
    assert start == pytest.approx(5.0) and on_limit == pytest.approx(1.0)  # 3-4-5; q1 = upper
    _, half_way = solution_distances(np.array([0.0, 3.0, 1.0]), centre, lower, upper)
    assert half_way == pytest.approx(0.5)  # q2: half of its half range above the centre


def test_monte_carlo_rows_record_the_distances_of_q(iiwa_config, iiwa):
    spec = jobspecs.montecarlo_spec(
        iiwa_config, any_study(iiwa_config, "paper"), "GWO", "home-near_singular", "0000"
    )
    spec = {**spec, "runs": [0, 2], "poses": ["home"], "max_iterations": 3}
    poses = pose_sets.configured_poses(iiwa, {"home": iiwa_config["poses"]["home"]}, 0.01)
    runs, _ = run_shard(spec, {r.name: r.pose for r in poses})
    assert len(runs) == 2
    for _, row in runs.iterrows():
        q = np.asarray(row["q"])
        assert q.shape == (7,)
        assert row["start_distance"] == pytest.approx(np.linalg.norm(q - iiwa.home), rel=1e-12)
        limit_use = np.max(np.abs(2 * q - iiwa.lower - iiwa.upper) / (iiwa.upper - iiwa.lower))
        assert row["centre_distance"] == pytest.approx(limit_use, rel=1e-12)


# ---------------------------------------------------------------------------- tables
def _table(cfg, number, runs=None):
    return table_spec(number).build(Inputs(config=cfg, runs=runs or pd.DataFrame()))


def test_table_2_of_a_urdf_robot_lists_its_chain_joints(iiwa_config, iiwa):
    table = _table(iiwa_config, "2")
    assert table.frame["name"].tolist() == [f"joint_a{i}" for i in range(1, 8)]
    np.testing.assert_allclose(table.frame["upper"], np.degrees(iiwa.upper), rtol=1e-12)
    np.testing.assert_allclose(table.frame["xyz"].iloc[1], iiwa.origins[1][:3, 3])
    assert not {c.role for c in table.columns} & {PAPER, DIFF}


def test_tables_of_another_robot_leave_out_the_paper(iiwa_config, config):
    best = _table(iiwa_config, "9")
    headers = [c.header for c in best.columns]
    assert "q7 (deg)" in headers and "‖q − home‖ (rad)" in headers and "limit use" in headers
    assert not {c.role for c in best.columns} & {PAPER, DIFF}
    assert any("left out" in n and "iiwa14 (7 joints)" in n for n in best.notes)
    assert any(n.startswith("Branch: not applicable") for n in best.notes)
    ur3 = _table(config, "9")  # the paper's robot keeps the paper's columns, six joints
    assert {PAPER, DIFF} <= {c.role for c in ur3.columns}
    assert "q7 (deg)" not in [c.header for c in ur3.columns]


def test_the_second_fk_table_is_not_applicable_without_the_ur_geometry(iiwa_config):
    table = _table(iiwa_config, "17")
    (reason,) = table.frame["reason"]
    assert reason.startswith("Not applicable: the second forward kinematics")
    assert "iiwa14 has no UR structure" in reason


# ---------------------------------------------------------------------------- code inputs
def test_the_robot_files_of_a_spec_are_the_resolved_package_files(iiwa_config, config):
    (name, path), = robot_files(job_spec(iiwa_config, "tables"))  # fmt: skip
    assert name == "rtbdata/" + IIWA.partition(":")[2] and path == resolve_source(IIWA)
    assert robot_files(job_spec(iiwa_config, "stats")) == []  # stats never loads the robot
    assert robot_files(job_spec(config, "tables")) == []  # a DH table is in the spec itself
    panda = {"robot": config["robots"]["panda"]}
    names = [n for n, _ in robot_files(panda)]
    assert names == ["rtbdata/xacro/qut_frankie_description/robots/panda_arm.urdf.xacro",
                     "rtbdata/xacro/qut_frankie_description/robots/panda_arm.xacro"]  # fmt: skip


def test_a_jobs_code_digest_covers_its_robot_file(iiwa_config):
    """The robot file a spec names is among the job's code files, by its bytes' SHA-256 and
    a location-independent name; a job whose spec names no robot file has none."""
    name = "robots/rtbdata/" + IIWA.partition(":")[2]
    files = job_code_files("tables", spec=job_spec(iiwa_config, "tables"))
    digest = hashlib.sha256(resolve_source(IIWA).read_bytes()).hexdigest()
    assert files[name] == digest
    assert not [n for n in job_code_files("stats", spec=job_spec(iiwa_config, "stats"))
                if n.startswith("robots/")]  # fmt: skip
