"""``ikbench solve`` outside the repository: the packaged config, --config, --time-limit and the
NOT CONVERGED first line."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from importlib import resources

import numpy as np
import pytest
import yaml

from ikbench.kinematics.robot import DHRobot


def run_cli(cwd, *args):
    env = {**os.environ, "PYTHONPATH": os.pathsep.join(sys.path)}
    return subprocess.run(
        [sys.executable, "-m", "ikbench", "solve", *args],
        cwd=cwd,
        capture_output=True,
        text=True,
        env=env,
        timeout=300,
    )


def test_packaged_config_is_the_repository_config(repo_root):
    packaged = resources.files("ikbench").joinpath("data/config.yaml").read_bytes()
    assert packaged == (repo_root / "config" / "config.yaml").read_bytes()


def test_solve_from_a_temporary_directory_uses_the_packaged_config(tmp_path):
    done = run_cli(tmp_path, "--pose", "home", "--solver", "LM")
    assert done.returncode == 0, done.stderr
    lines = done.stdout.splitlines()
    assert lines[0].startswith("LM on pose home, run 0")  # converged: no warning first
    assert lines[-1].startswith("config: packaged paper config (")
    assert lines[-1].endswith(os.path.join("ikbench", "data", "config.yaml)"))


def test_config_option_overrides_and_is_reported(tmp_path, repo_root):
    config = yaml.safe_load((repo_root / "config" / "config.yaml").read_text())
    config["poses"] = {"only_here": config["poses"]["home"]}
    path = tmp_path / "mine.yaml"
    path.write_text(yaml.safe_dump(config))
    done = run_cli(tmp_path, "--pose", "only_here", "--solver", "LM", "--config", "mine.yaml")
    assert done.returncode == 0, done.stderr
    assert done.stdout.splitlines()[-1] == "config: mine.yaml"
    missing = run_cli(tmp_path, "--pose", "home", "--solver", "LM", "--config", "nope.yaml")
    assert missing.returncode == 2 and "config file not found: nope.yaml" in missing.stderr


def test_a_local_config_directory_wins_over_the_packaged_config(tmp_path, repo_root):
    (tmp_path / "config").mkdir()
    config = yaml.safe_load((repo_root / "config" / "config.yaml").read_text())
    config["poses"] = {"local_pose": config["poses"]["home"]}
    (tmp_path / "config" / "config.yaml").write_text(yaml.safe_dump(config))
    done = run_cli(tmp_path, "--pose", "local_pose", "--solver", "LM", "--json")
    assert done.returncode == 0, done.stderr
    assert json.loads(done.stdout)["config"] == "config/config.yaml"


def test_not_converged_is_the_first_line(tmp_path):
    """The paper's LM from home does not move on this reachable pose (a large orientation
    change): the first line says so, with the errors and the stop reason."""
    config = yaml.safe_load(resources.files("ikbench").joinpath("data/config.yaml").read_text())
    robot = DHRobot.from_config(config["robot"])
    T = robot.fk(np.radians([23.0, -71.0, 64.0, -100.0, -80.0, 40.0]))
    from scipy.spatial.transform import Rotation

    vector = [repr(float(v)) for v in (*T[:3, 3], *Rotation.from_matrix(T[:3, :3]).as_rotvec())]
    done = run_cli(tmp_path, "--pose-vector", *vector, "--solver", "LM")
    assert done.returncode == 0, done.stderr
    first = done.stdout.splitlines()[0]
    assert first.startswith("NOT CONVERGED: LM on custom, run 0: position error ")
    assert "(success: <= 1 mm and <= 1 deg; stop: " in first
    solved = run_cli(tmp_path, "--pose-vector", *vector, "--solver", "LSQ-LM-jit",
                     "--json")  # fmt: skip
    record = json.loads(solved.stdout)
    assert record["converged"] is True and record["position_mm"] < 1e-2


def test_time_limit_bounds_a_metaheuristic_run(tmp_path):
    done = run_cli(tmp_path, "--pose", "home", "--solver", "PSO", "--time-limit", "0.002",
                   "--iterations", "100000", "--stagnation", "0", "--json")  # fmt: skip
    assert done.returncode == 0, done.stderr
    record = json.loads(done.stdout)
    assert record["stop_reason"] == "time_limit" and record["iterations"] < 100000
    bad = run_cli(tmp_path, "--pose", "home", "--solver", "PSO", "--time-limit", "0")
    assert bad.returncode == 2 and "--time-limit" in bad.stderr and "must be > 0" in bad.stderr


@pytest.mark.parametrize("solver", ["LSQ-LM", "LM-restarts", "Analytic"])
def test_peers_solve_from_the_command_line(tmp_path, solver):
    done = run_cli(tmp_path, "--pose", "industrial_painting", "--solver", solver, "--json")
    assert done.returncode == 0, done.stderr
    record = json.loads(done.stdout)
    assert record["converged"] and record["position_mm"] < 1e-2 and record["rotation_deg"] < 1e-3
