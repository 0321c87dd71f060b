"""The workflow's job functions: Monte Carlo shards, gather, LM baseline, pose sets, tuning and
the trajectory task (small budgets; the end-to-end runs are in test_workflow.py)."""

from __future__ import annotations

import copy
import json
from pathlib import Path

import numpy as np
import pandas as pd
import pyarrow.parquet as pq
import pytest

from ikbench import config as ikc
from ikbench.kinematics.pose import waypoint_poses
from ikbench.kinematics.robot import DHRobot
from ikbench.paper import montecarlo as montecarlo_job
from ikbench.paper import montecarlo as runner
from ikbench.paper import pose_sets as poses_job
from ikbench.paper import pose_sets as study_poses
from ikbench.paper import specs as ikspec
from ikbench.paper import trajectory, tuning
from ikbench.paper.gather import gather
from ikbench.paper.lm_baseline import lm_baseline
from ikbench.pipeline.rule_specs import any_study
from ikbench.solvers import seeding
from ikbench.solvers.warmup import warm_up_lock
from ikbench.storage import records

REPO = Path(__file__).resolve().parents[1]
WALL = ["time_s", "search_s"]


@pytest.fixture(scope="module")
def cfg() -> dict:
    cfg = ikc.load_config(REPO / "config" / "config.yaml")
    # one pose per shard (the default config runs the three in one job): single-pose blocks
    cfg["protocol"].update(population=10, max_iterations=30, stagnation=20, poses_per_shard=1)
    return cfg


@pytest.fixture(scope="module")
def robot(cfg) -> DHRobot:
    return DHRobot.from_config(cfg["robot"])


@pytest.fixture(scope="module")
def paper_poses(cfg, tmp_path_factory):
    path = tmp_path_factory.mktemp("poses") / "poses.yaml"
    study_poses.write_pose_set(
        study_poses.build_pose_set(ikspec.poses_spec(cfg, any_study(cfg, "paper"))), path, "paper"
    )
    return path


def _spec(cfg, solver="GWO", block="near_singular", runs=(0, 4)):
    spec = ikspec.montecarlo_spec(cfg, any_study(cfg, "paper"), solver, block, "0000")
    spec["runs"] = list(runs)
    return spec


def _shard(cfg, paper_poses, **kw):
    spec = _spec(cfg, **kw)
    return runner.run_shard(spec, study_poses.read_pose_set(paper_poses, spec["poses"]))


# ---------------------------------------------------------------------------- Monte Carlo
def test_shard_rows(cfg, paper_poses):
    runs, curves = _shard(cfg, paper_poses, runs=(3, 6))
    assert list(runs.columns) == records.RUNS_SCHEMA.names
    assert list(curves.columns) == records.CURVES_SCHEMA.names
    assert len(runs) == 3 and runs["run"].tolist() == [3, 4, 5]
    assert (runs["solver"] == "GWO").all() and (runs["pose"] == "near_singular").all()
    assert (runs["study"] == "paper").all()
    master = cfg["protocol"]["master_seed"]
    assert runs["seed"].tolist() == [
        seeding.run_seed(master, "near_singular", i) for i in (3, 4, 5)
    ]
    hp = json.loads(runs["hyperparameters"].iloc[0])
    assert hp["a_initial"] == 2.0 and hp["cascade"] is False
    for q in runs["q"]:
        assert len(q) == 6
    assert runs["branch"].str.startswith("shoulder=").all()
    assert np.isfinite(runs["ik_distance_rad"]).all()
    assert (runs["iterations"] <= 30).all()
    assert (runs["evaluations"] == 10 + 10 * runs["iterations"]).all()
    for i, row in curves.iterrows():
        assert len(row["best_fitness"]) == runs["iterations"].iloc[i] + 1
        assert row["best_f_pose"][-1] == pytest.approx(runs["f_pose"].iloc[i])


def test_shard_splits_do_not_change_numbers(cfg, paper_poses):
    whole, whole_curves = _shard(cfg, paper_poses, solver="JADE", runs=(0, 4))
    parts = [_shard(cfg, paper_poses, solver="JADE", runs=r) for r in ((0, 1), (1, 4))]
    split = pd.concat([p[0] for p in parts], ignore_index=True)
    pd.testing.assert_frame_equal(whole.drop(columns=WALL), split.drop(columns=WALL))
    split_curves = pd.concat([p[1] for p in parts], ignore_index=True)
    for a, b in zip(whole_curves["best_fitness"], split_curves["best_fitness"], strict=True):
        np.testing.assert_array_equal(a, b)


def test_block_of_poses(cfg, paper_poses):
    grouped = copy.deepcopy(cfg)
    grouped["protocol"]["poses_per_shard"] = 3
    block = "home-near_singular"
    spec = ikspec.montecarlo_spec(grouped, any_study(grouped, "paper"), "GA", block, "0000")
    spec["runs"] = [0, 2]
    runs, _ = runner.run_shard(spec, study_poses.read_pose_set(paper_poses, spec["poses"]))
    assert (
        runs["pose"].tolist() == ["home"] * 2 + ["industrial_painting"] * 2 + ["near_singular"] * 2
    )
    single, _ = _shard(cfg, paper_poses, solver="GA", block="industrial_painting", runs=(0, 2))
    pd.testing.assert_frame_equal(
        runs[runs["pose"] == "industrial_painting"].reset_index(drop=True).drop(columns=WALL),
        single.drop(columns=WALL),
    )


def test_hybrid_shard(cfg, paper_poses):
    runs, curves = _shard(cfg, paper_poses, solver="JADE+LM", block="home", runs=(0, 2))
    assert (runs["f_pose"] < 1e-6).all()
    assert (runs["position_mm"] < 1e-3).all()


def test_montecarlo_and_gather_files(cfg, paper_poses, tmp_path):
    paths = []
    for solver in ("PSO", "GWO"):
        for k, runs in enumerate(((0, 2), (2, 4))):
            spec = _spec(cfg, solver=solver, block="home", runs=runs)
            out = tmp_path / f"{solver}-{k}.parquet"
            curves = tmp_path / f"{solver}-{k}.curves.parquet"
            montecarlo_job.run(spec, {"poses": str(paper_poses), "tuned": None},
                               {"runs": str(out), "curves": str(curves)})  # fmt: skip
            paths.append((out, curves))
    gspec = {"study": "paper", "solvers": ["PSO", "GWO"], "poses": ["home"], "runs": 4}
    out, curves_out = tmp_path / "runs.parquet", tmp_path / "curves.parquet"
    gather(gspec, [p[0] for p in paths], [p[1] for p in paths], out, curves_out)
    table = pq.read_table(out)
    assert table.schema.field("position_mm").metadata[b"unit"] == b"mm"
    frame = records.read_table(out)
    assert len(frame) == 8 and frame[["solver", "run"]].value_counts().max() == 1
    assert pq.read_table(curves_out).num_rows == 8
    # an incomplete or duplicated set of shards is refused
    with pytest.raises(ValueError, match="missing"):
        gather(gspec, [p[0] for p in paths[:-1]], [p[1] for p in paths[:-1]],
                      tmp_path / "x.parquet", tmp_path / "y.parquet")  # fmt: skip
    with pytest.raises(ValueError, match="duplicate"):
        gather(gspec, [p[0] for p in paths] + [paths[0][0]],
                      [p[1] for p in paths] + [paths[0][1]], tmp_path / "x.parquet",
                      tmp_path / "y.parquet")  # fmt: skip
    assert not (tmp_path / "x.parquet").exists()


def test_tuned_hyperparameters(cfg, tmp_path):
    cfg = copy.deepcopy(cfg)
    cfg["solvers"]["JADE+LM"] = {"hyperparameters": {"polish_tolerance": 1e-11}}
    spec = _spec(cfg, solver="JADE+LM")
    assert runner.resolve_hyperparameters(spec) == spec["hyperparameters"]
    spec["hyperparameter_source"] = "tuned"
    with pytest.raises(ValueError, match="tuning result"):
        runner.resolve_hyperparameters(spec)
    tuned = tmp_path / "JADE.yaml"
    tuned.write_text("solver: JADE\nhyperparameters: {p: 0.2, mu_F0: 0.7}\n")
    hp = runner.resolve_hyperparameters(spec, tuned)
    assert hp["p"] == 0.2 and hp["mu_F0"] == 0.7 and hp["polish_tolerance"] == 1e-11


def test_lm_baseline(cfg, paper_poses):
    spec = ikspec.lm_spec(cfg, any_study(cfg, "paper"))
    spec["timing_repeats"] = 2
    frame = lm_baseline(spec, study_poses.read_pose_set(paper_poses))
    assert frame["pose"].tolist() == ["home", "industrial_painting", "near_singular"]
    assert frame["converged"].all() and (frame["iterations"] <= 20).all()
    assert (frame["residual"] < 1e-8).all() and (frame["f_pose"] < 1e-7).all()
    assert frame["branch"].str.startswith("shoulder=").all()


def test_warm_up_lock_is_exclusive_across_processes_and_reentrant(tmp_path):
    import subprocess
    import sys

    with warm_up_lock(), warm_up_lock():  # nesting does not deadlock
        code = (
            "from ikbench.solvers.warmup import warm_up_lock\nwith warm_up_lock(): print('got it')"
        )
        child = subprocess.Popen([sys.executable, "-c", code], stdout=subprocess.PIPE, text=True)
        with pytest.raises(subprocess.TimeoutExpired):
            child.wait(timeout=2)  # blocked while this process holds the lock
    out, _ = child.communicate(timeout=60)
    assert out.strip() == "got it"


# ---------------------------------------------------------------------------- pose sets
GEN = {"sigma_floor": 0.0, "prefix": "ws"}  # the schema's generator defaults


def test_generated_poses_are_reachable_with_the_ill_share(robot):
    records = study_poses.generate_poses(
        robot, 20, 0.25, 0.01, sigma_floor=0.0, master_seed=7, key="t", prefix="t"
    )
    assert [r.name for r in records] == [f"t{i:03d}" for i in range(20)]
    ill = [r.ill_conditioned for r in records]
    assert sum(ill) == 5 and ill[3] and ill[7] and not ill[0]
    from ikbench.kinematics.analytic import analytic_solutions

    for r in records:
        solutions = analytic_solutions(robot, r.pose.matrix)
        assert r.n_solutions >= 1 and len(solutions) >= r.n_solutions
        for s in solutions:
            np.testing.assert_allclose(robot.fk(s.q), r.pose.matrix, atol=1e-9)
        best = max(float(robot.sigma_min(s.q)) for s in solutions)
        assert best == pytest.approx(r.sigma_min_best)
        assert (best < 0.01) == r.ill_conditioned


def test_sigma_floor_keeps_every_pose_reachable_outside_the_barrier(robot):
    plain = study_poses.generate_poses(robot, 40, 1.0, 0.01, **GEN, master_seed=11, key="f")
    floored = study_poses.generate_poses(robot, 40, 1.0, 0.01, master_seed=11, key="f",
                                         prefix="ws", sigma_floor=1e-3)  # fmt: skip
    assert min(r.sigma_min_best for r in plain) < 1e-3  # the floor has something to reject
    assert all(1e-3 <= r.sigma_min_best < 0.01 for r in floored)
    kept = [a.name for a, b in zip(plain, floored, strict=True) if a.sigma_min_best >= 1e-3]
    assert kept and all(  # a pose the floor accepts is drawn unchanged
        np.array_equal(a.pose.matrix, b.pose.matrix)
        for a, b in zip(plain, floored, strict=True)
        if a.name in kept
    )


def test_generated_poses_are_deterministic_and_stable(robot):
    a = study_poses.generate_poses(robot, 6, 0.5, 0.01, **GEN, master_seed=3, key="k")
    b = study_poses.generate_poses(robot, 6, 0.5, 0.01, **GEN, master_seed=3, key="k")
    c = study_poses.generate_poses(robot, 10, 0.5, 0.01, **GEN, master_seed=3, key="k")
    d = study_poses.generate_poses(robot, 6, 0.5, 0.01, **GEN, master_seed=4, key="k")
    for x, y, z in zip(a, b, c, strict=False):
        np.testing.assert_array_equal(x.pose.matrix, y.pose.matrix)
        np.testing.assert_array_equal(x.pose.matrix, z.pose.matrix)
    assert not np.allclose(a[0].pose.matrix, d[0].pose.matrix)


def test_pose_set_file_round_trip(cfg, tmp_path):
    records = study_poses.build_pose_set(ikspec.validation_spec(cfg))
    path = tmp_path / "p.yaml"
    study_poses.write_pose_set(records, path, "x")
    back = study_poses.read_pose_set(path)
    assert list(back) == ["val000", "val001", "val002"]
    for r in records:
        np.testing.assert_array_equal(back[r.name].matrix, r.pose.matrix)
    entries = study_poses.read_pose_records(path)
    assert entries["val000"]["source"] == "generated" and entries["val000"]["n_solutions"] >= 1
    with pytest.raises(KeyError, match="nowhere"):
        study_poses.read_pose_set(path, ["nowhere"])
    paper = study_poses.build_pose_set(ikspec.poses_spec(cfg, any_study(cfg, "paper")))
    assert [r.n_solutions for r in paper] == [8, 4, 4]
    assert all(r.source == "configured" for r in paper)


def test_pose_set_cli(cfg, tmp_path):
    spec = ikspec.poses_spec(cfg, any_study(cfg, "workspace"))
    spec["generate"]["count"] = 5
    out = tmp_path / "ws.yaml"
    poses_job.run(spec, {}, {"poses": str(out)})
    assert list(study_poses.read_pose_records(out)) == [f"ws00{i}" for i in range(5)]


# ---------------------------------------------------------------------------- tuning
def _tune_spec(cfg, solver="GA"):
    spec = ikspec.tune_spec(cfg, solver)
    spec.update(particles=4, iterations=1, runs_per_pose=1)
    spec["budget"] = {"population": 8, "max_iterations": 15, "stagnation": 10}
    spec["validation"]["generate"]["count"] = 2
    return spec


def test_tuning_is_deterministic_and_in_the_box(cfg, tmp_path):
    spec = _tune_spec(cfg)
    doc, trace = tuning.tune(spec)
    again, trace2 = tuning.tune(spec)
    assert doc == again
    pd.testing.assert_frame_equal(trace, trace2)
    assert doc["solver"] == "GA" and set(doc["tuned"]) == {"pc", "pm"}
    for key, (lo, hi) in doc["box"].items():
        assert lo <= doc["tuned"][key] <= hi
    assert doc["hyperparameters"]["elites"] == 2  # untuned keys keep their values
    assert doc["objective_tuned"] == pytest.approx(trace["objective"].min())
    assert len(trace) == 4 * 2 == doc["candidates_evaluated"]
    assert doc["validation_poses"] == ["val000", "val001"]
    out, csv = tmp_path / "GA.yaml", tmp_path / "GA.trace.csv"
    tuning.write_tuning(doc, trace, out, csv)
    assert runner.read_tuned(out) == doc["hyperparameters"]
    assert len(pd.read_csv(csv)) == len(trace)


def test_tuning_infeasible_candidates_and_integers(cfg):
    spec = _tune_spec(cfg, "PSO")
    spec["box"] = {"w_max": [0.1, 0.3], "w_min": [0.5, 0.6]}  # w_max < w_min everywhere
    doc, trace = tuning.tune(spec)
    assert np.isinf(trace["objective"]).all() and trace["note"].str.contains("w_max").all()
    assert doc["tuned"] == doc["paper"]  # nothing feasible: the configured values stay
    hp = tuning.candidate_hyperparameters(
        ["elites", "pc"], np.array([2.6, 0.7]), {}, {"elites": 2, "pc": 0.5}
    )
    assert hp == {"elites": 3, "pc": 0.7}


# ---------------------------------------------------------------------------- trajectory
def test_trajectory_warm_start_is_never_worse_than_the_start(cfg, robot):
    from ikbench.kinematics.objective import PoseProblem

    spec = ikspec.trajectory_spec(cfg, "GWO")
    spec["runs"] = 1
    spec["budget"] = {"population": 10, "max_iterations": 0, "stagnation": None}
    frame = trajectory.run_trajectory(spec)
    poses = waypoint_poses(spec)
    for (_, row), pose in zip(frame.iterrows(), poses, strict=True):
        problem = PoseProblem.from_config(robot, pose, cfg["objective"])
        fitness, f_pose = np.empty(1), np.empty(1)
        problem.evaluate(np.asarray(row["q_start"])[None, :], fitness, f_pose)
        assert row["fitness"] <= fitness[0]


def test_trajectory_rows(cfg):
    for solver in ("LM", "PSO"):
        spec = ikspec.trajectory_spec(cfg, solver)
        spec["runs"] = 2
        frame = trajectory.run_trajectory(spec)
        assert list(frame.columns) == trajectory.TRAJECTORY_COLUMNS
        assert len(frame) == 2 * 4
        assert frame["waypoint"].tolist()[:4] == [w["name"] for w in cfg["trajectory"]["waypoints"]]
        first = frame[frame["waypoint_index"] == 0]
        np.testing.assert_allclose(
            np.stack(first["q_start"]),
            np.tile(np.array(DHRobot.from_config(cfg["robot"]).home), (2, 1)),
        )
        for a, b in zip(frame["q"][:3], frame["q_start"][1:4], strict=True):
            np.testing.assert_array_equal(a, b)
        if solver == "LM":  # deterministic: both runs equal
            np.testing.assert_array_equal(np.stack(frame["q"][:4]), np.stack(frame["q"][4:]))


def test_shard_of_an_arm_without_closed_form_writes(cfg, tmp_path):
    """No analytic IK (a1 != 0 breaks the UR structure): branch "" and a null ik distance,
    written and read back (the column is nullable; no write-time crash)."""
    from ikbench.kinematics.analytic import NotAnalyticError, ur_geometry
    from ikbench.kinematics.pose import Pose

    other = copy.deepcopy(cfg)
    other["robot"]["dh"]["a"][0] = 0.02
    robot = DHRobot.from_config(other["robot"])
    with pytest.raises(NotAnalyticError):
        ur_geometry(robot)
    target = Pose.from_transform("reachable", robot.fk(robot.home))
    spec = _spec(other, solver="PSO", block="home", runs=(0, 2))
    spec["poses"] = ["reachable"]
    runs, _ = runner.run_shard(spec, {"reachable": target})
    assert runs["branch"].tolist() == ["", ""] and runs["ik_distance_rad"].isna().all()
    records.write_table(runs, tmp_path / "runs.parquet", records.RUNS_SCHEMA)
    back = pq.read_table(tmp_path / "runs.parquet").to_pandas()
    assert back["ik_distance_rad"].isna().all() and len(back) == 2
