"""A study's batch IK (config key studies.<name>.batch_ik, rule batch_ik): every pose of the
study solved once by ikbench.solve_batch, seeded from the config, and its report facts."""

from __future__ import annotations

import copy
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
import yaml

from conftest import config_error
from ikbench.config import ConfigError
from ikbench.kinematics.pose import Pose
from ikbench.paper.specs import batch_ik_spec
from ikbench.pipeline import checks
from ikbench.pipeline.rule_specs import any_study
from ikbench.solvers import seeding
from ikbench.solvers.batch import solve_batch
from ikbench.studies.batch_ik import COLUMNS, batch_ik_runs, batch_seed
from ikbench.studies.study_facts import batch_ik_facts

REPO = Path(__file__).resolve().parents[1]


@pytest.fixture(scope="module")
def cfg() -> dict:
    return checks.check_workflow_config(yaml.safe_load((REPO / "config/test.yaml").read_text()))


@pytest.fixture(scope="module")
def poses(ur3) -> dict[str, Pose]:
    """Four reachable poses of the UR3 (FK of seeded random joints) and one out of reach."""
    qs = np.random.default_rng(3).uniform(ur3.lower, ur3.upper, (4, 6))
    out = {f"p{k}": Pose.from_transform(f"p{k}", T) for k, T in enumerate(ur3.fk(qs))}
    far = np.eye(4)
    far[:3, 3] = [2.0, 0.0, 0.0]  # 2 m from the base: beyond the UR3's 0.5 m reach
    out["far"] = Pose.from_transform("far", far)
    return out


def spec_of(cfg, poses, **settings) -> dict:
    return {"study": "tiny", "robot": copy.deepcopy(cfg["robot"]), "poses": list(poses),
            "batch_ik": {"epsilon": 1e-5, "max_attempts": 5, **settings},
            "master_seed": 11}  # fmt: skip


def test_spec_names_study_poses_settings_and_seed(cfg):
    spec = batch_ik_spec(cfg, any_study(cfg, "tiny"))
    assert spec["poses"] == ["tw000", "tw001", "tw002", "tw003"]
    assert spec["batch_ik"] == {"epsilon": 1e-5, "max_attempts": 20}  # epsilon: schema default
    assert spec["master_seed"] == cfg["protocol"]["master_seed"] and spec["study"] == "tiny"


def test_a_study_without_batch_ik_has_no_spec(cfg):
    cfg = copy.deepcopy(cfg)
    del cfg["studies"]["tiny"]["batch_ik"]
    with pytest.raises(ConfigError, match="study 'tiny' has no batch_ik section"):
        batch_ik_spec(cfg, any_study(cfg, "tiny"))


@pytest.mark.parametrize(
    ("value", "fragment"),
    [({"max_attempts": 0}, "max_attempts"), ({"epsilon": 0}, "epsilon"),
     ({"restarts": 3}, "restarts")],
)  # fmt: skip
def test_bad_batch_ik_settings_name_the_key(value, fragment):
    raw = yaml.safe_load((REPO / "config/test.yaml").read_text())
    raw["studies"]["tiny"]["batch_ik"] = value
    message = config_error(checks.check_workflow_config, raw, "batch_ik", fragment)
    assert "\n" not in message


def test_rows_are_solve_batch_on_the_pose_set_with_the_study_seed(cfg, poses, ur3):
    spec = spec_of(cfg, poses)
    frame = batch_ik_runs(spec, poses, workers=1)
    assert list(frame.columns) == list(COLUMNS) and list(frame["pose"]) == list(poses)
    seed = seeding.run_seed(11, "batch_ik:tiny", 0)
    assert batch_seed(11, "tiny") == seed
    want = solve_batch(np.stack([p.matrix for p in poses.values()]), ur3, epsilon=1e-5,
                       max_attempts=5, seed=seed, workers=1)  # fmt: skip
    np.testing.assert_array_equal(np.stack(frame["q"]), want.q)
    np.testing.assert_array_equal(frame["position_mm"], want.position_error_m * 1e3)
    np.testing.assert_array_equal(frame["rotation_deg"], np.degrees(want.orientation_error_rad))
    np.testing.assert_array_equal(frame["attempts"], want.attempts)
    # the four reachable poses are solved to 1e-5 per axis, the far one is not, after 5 attempts
    assert list(frame["success"]) == [True] * 4 + [False]
    assert frame["status"].iat[-1] == "unsolved" and frame["attempts"].iat[-1] == 5
    assert (frame.loc[frame.success, ["position_mm"]].to_numpy() <= 1e-2).all()


def test_rows_do_not_depend_on_the_cores_but_on_the_study(cfg, poses):
    spec = spec_of(cfg, poses)
    one, two = batch_ik_runs(spec, poses, workers=1), batch_ik_runs(spec, poses, workers=2)
    solved = ["q", "success", "status", "position_mm", "rotation_deg", "attempts", "evaluations"]
    pd.testing.assert_frame_equal(one[solved], two[solved])
    # a new seed changes the uniform restarts only (attempts 1..8 start at the seed library's
    # configurations, the same for any seed): past them, the unreachable pose's draws differ
    longer = spec_of(cfg, poses, max_attempts=20)
    mine = batch_ik_runs(longer, poses, workers=1)
    other = batch_ik_runs({**longer, "study": "other"}, poses, workers=1)
    assert (mine["attempts"].iloc[-1], other["attempts"].iloc[-1]) == (20, 20)
    assert not np.array_equal(np.stack(other["q"])[-1], np.stack(mine["q"])[-1])


def test_facts_count_poses_by_conditioning():
    batch = pd.DataFrame({
        "pose": ["a", "b", "c", "d"], "success": [True, True, False, True],
        "time_s": [0.001, 0.003, 0.004, 0.002], "attempts": [1, 1, 100, 3],
        "wall_s": 0.5, "workers": 2,
    })  # fmt: skip
    poses = {"a": {"ill_conditioned": False}, "b": {"ill_conditioned": True},
             "c": {"ill_conditioned": True}, "d": {}}  # fmt: skip
    facts = batch_ik_facts(batch, poses, {"epsilon": 1e-5, "max_attempts": 100})
    assert (facts["n"], facts["solved"], facts["success"]) == (4, 3, 0.75)
    assert (facts["success_well"], facts["success_ill"]) == (1.0, 0.5)
    assert facts["median_ms"] == pytest.approx(2.5) and facts["median_attempts"] == 2.0
    assert (facts["per_s"], facts["workers"], facts["max_attempts"]) == (8.0, 2, 100)
