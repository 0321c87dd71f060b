"""solve_batch(solver=NAME): any registered solver (a plugin's too) over many targets, one at a
time, seeded per query index; success by ikbench's own per-axis test."""

from __future__ import annotations

import subprocess
import sys

import numpy as np
import pandas as pd
import pytest

from ikbench import solve_batch
from ikbench.kinematics import pose_error
from ikbench.kinematics.objective import PoseProblem
from ikbench.kinematics.pose import Pose
from ikbench.solvers import Budget, get_solver, seeding
from ikbench.solvers.batch_solver import STREAM, default_budget
from ikbench.solvers.batch_targets import packaged_robot, start_configuration

pytest.importorskip("ikbench_de")  # the example plugin (make setup installs it)

ROBOT = packaged_robot()
BUDGET = {"population": 20, "max_iterations": 100, "stagnation": 50}


def _targets(m: int, seed: int = 3) -> tuple[np.ndarray, np.ndarray]:
    q = np.random.default_rng(seed).uniform(ROBOT.lower, ROBOT.upper, size=(m, 6))
    return q, ROBOT.fk(q)


def test_a_plugin_solves_every_valid_target_and_reports_the_invalid_one():
    _, T = _targets(3)
    T[1, 0, 0] = np.nan
    result = solve_batch(T, ROBOT, solver="DE+LM", budget=BUDGET)
    assert result.status.tolist() == ["solved", "invalid", "solved"]
    assert result.attempts.tolist() == [1, 0, 1] and result.workers == 1
    assert "NaN" in result.message[1] or "finite" in result.message[1]
    ok = [0, 2]
    errors = pose_error.axis_errors(T[ok], ROBOT.fk(result.q[ok]))  # independently of the batch
    np.testing.assert_array_equal(errors[:, 0], result.position_error_m[ok])
    assert (errors <= 1e-5).all() and np.isnan(result.q[1]).all()
    assert (result.evaluations[ok] > BUDGET["population"]).all()  # the solver's own count


def test_query_k_is_the_solvers_run_on_the_stream_of_its_index():
    """Row k equals one direct run of the solver with run_generator(seed, "batch", k), and a
    batch of target k alone at first_index k."""
    _, T = _targets(3, seed=5)
    result = solve_batch(T, ROBOT, solver="DE", budget=BUDGET, seed=11)
    solver = get_solver("DE")
    problem = PoseProblem.from_config(ROBOT, Pose.from_transform("k", T[2]), {})
    direct = solver.solve(problem, solver.resolve({}), Budget.from_mapping(BUDGET),
                          seeding.run_generator(11, STREAM, 2),
                          initial_points=start_configuration(ROBOT, None)[None, :])  # fmt: skip
    np.testing.assert_array_equal(result.q[2], direct.q)
    alone = solve_batch(T[2:3], ROBOT, solver="DE", budget=BUDGET, seed=11, first_index=2)
    np.testing.assert_array_equal(alone.q[0], result.q[2])
    other = solve_batch(T[2:3], ROBOT, solver="DE", budget=BUDGET, seed=12, first_index=2)
    assert not np.array_equal(other.q[0], result.q[2])  # the seed reaches the plugin


def test_the_default_budget_is_the_paper_protocols():
    assert default_budget() == Budget(population=30, max_iterations=500, stagnation=300)


def test_bad_solver_requests_are_named():
    _, T = _targets(1)
    with pytest.raises(ValueError, match="unknown solver 'NOPE'"):
        solve_batch(T, ROBOT, solver="NOPE")
    with pytest.raises(ValueError, match="give method or solver, not both"):
        solve_batch(T, ROBOT, solver="DE", method="analytic")
    with pytest.raises(ValueError, match="DE hyperparameter 'F'"):
        solve_batch(T, ROBOT, solver="DE", budget=BUDGET, hyperparameters={"F": 7.0})


def test_the_cli_solves_a_targets_file_with_a_plugin(tmp_path):
    _, T = _targets(2, seed=8)
    np.save(tmp_path / "targets.npy", T)
    out = tmp_path / "answers.parquet"
    done = subprocess.run(
        [sys.executable, "-m", "ikbench", "solve", "--targets", str(tmp_path / "targets.npy"),
         "--out", str(out), "--solver", "de+lm", "--population", "20", "--iterations", "100"],
        capture_output=True, text=True, timeout=600,
    )  # fmt: skip
    assert done.returncode == 0, done.stderr[-2000:]
    assert done.stdout.startswith("2 targets: 2 solved, 0 unsolved, 0 invalid")
    table = pd.read_parquet(out)
    assert table["query"].tolist() == [0, 1] and table["attempts"].tolist() == [1, 1]
    assert (table["position_error_m"] <= 1e-5).all()
