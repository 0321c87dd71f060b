"""ikbench.solve_batch: M queries in one compiled call, answers independent of the cores used
and of the other queries, equal to LSQ-LM-jit's where the first attempt or a seed library's
attempt solves, bad targets reported per query."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest
from scipy.spatial.transform import Rotation

import ikbench
from ikbench.kinematics import pose_error
from ikbench.kinematics.objective import PoseProblem
from ikbench.kinematics.pose import Pose
from ikbench.solvers import batch, get_solver
from ikbench.solvers.peers.seed_library import library_for

EPS = 1e-5
QUERIES = 80
COMPARED = ("q", "success", "status", "position_error_m", "orientation_error_rad", "attempts",
            "evaluations", "message", "index")  # fmt: skip


@pytest.fixture(scope="module", autouse=True)
def warmed():
    batch.warm_up()


@pytest.fixture(scope="module")
def targets(ur3):
    qs = np.random.default_rng(7).uniform(ur3.lower, ur3.upper, (QUERIES, 6))
    return ur3.fk(qs)


def assert_same_queries(got, want, rows=slice(None)):
    for name in COMPARED:
        np.testing.assert_array_equal(getattr(got, name), getattr(want, name)[rows], err_msg=name)


def test_batch_equals_one_query_at_a_time_for_one_and_two_workers(ur3, targets):
    one = ikbench.solve_batch(targets, ur3, epsilon=EPS, seed=3, workers=1)
    two = ikbench.solve_batch(targets, ur3, epsilon=EPS, seed=3, workers=2)
    assert one.workers == 1 and len(one) == QUERIES
    assert (one.attempts > 1).sum() >= 5  # restarts are exercised, not only first attempts
    assert_same_queries(two, one)
    for k in range(QUERIES):
        single = ikbench.solve_batch(targets[k : k + 1], ur3, epsilon=EPS, seed=3, first_index=k)
        assert_same_queries(single, one, slice(k, k + 1))
    uniform = [ikbench.solve_batch(targets, ur3, epsilon=EPS, seed=s, workers=1,
                                   library_seeds=0) for s in (3, 4)]  # fmt: skip
    restarted = uniform[0].attempts > 1  # the uniform draws follow the seed
    assert not np.array_equal(uniform[1].q[restarted], uniform[0].q[restarted])


def test_reported_errors_and_success_are_those_of_the_answer(ur3, targets):
    result = ikbench.solve_batch(targets, ur3, epsilon=EPS)
    assert result.success.all() and (result.status == "solved").all()
    errors = pose_error.axis_errors(targets, ur3.fk(result.q))
    np.testing.assert_allclose(result.position_error_m, errors[:, 0], rtol=1e-6, atol=1e-15)
    np.testing.assert_allclose(result.orientation_error_rad, errors[:, 1], rtol=1e-6, atol=1e-12)
    assert np.all((result.q >= ur3.lower) & (result.q <= ur3.upper))
    assert np.all(result.time_s > 0) and result.wall_s >= result.time_s.max()


def test_first_and_library_attempt_answers_equal_the_lsq_lm_jit_solver(ur3, targets):
    """A query solved by its first attempt (from the nominal start) or by one of its seed
    library's attempts has LSQ-LM-jit's answer, attempts and evaluations, whatever the seeds
    of the uniform draws (the batch's and the solver's differ)."""
    result = ikbench.solve_batch(targets, ur3, epsilon=EPS, seed=11)
    solver = get_solver("LSQ-LM-jit")
    start = (0.5 * (ur3.lower + ur3.upper))[None, :]
    library = library_for(ur3)
    first = np.flatnonzero(result.attempts == 1)
    assert len(first) >= QUERIES // 2
    seeded = [k for k in np.flatnonzero(result.success & (result.attempts > 1))
              if result.attempts[k] - 1 <= len(library.seeds(targets[k, :3, 3],
                                                             targets[k, :3, :3].ravel(),
                                                             ur3.lower, ur3.upper))]  # fmt: skip
    assert len(seeded) >= 5
    for k in [*first, *seeded]:
        problem = PoseProblem(ur3, Pose.from_transform(f"t{k}", targets[k]))
        answer = solver.solve(problem, {"epsilon": EPS}, None, 0, initial_points=start)
        assert answer.info["attempts"] == result.attempts[k]
        np.testing.assert_array_equal(answer.q, result.q[k])
        assert answer.evaluations == result.evaluations[k]


def test_bad_targets_are_reported_per_query_and_the_rest_solved(ur3, targets):
    bad = targets[:8].copy()
    bad[1, 0, 0] = np.nan
    bad[3, :3, :3] *= 1.01  # not orthonormal
    bad[4, :3, :3] = bad[4, :3, :3] @ np.diag([1.0, 1.0, -1.0])  # a reflection
    bad[5, 3, 0] = 0.5  # not a homogeneous transform
    bad[6, :3, 3] = [5.0, 0.0, 0.0]  # 5 m away: unreachable
    result = ikbench.solve_batch(bad, ur3, epsilon=EPS, max_attempts=5)
    assert list(result.status) == ["solved", "invalid", "solved", "invalid", "invalid",
                                   "invalid", "unsolved", "solved"]  # fmt: skip
    assert "NaN" in result.message[1] and "not a rotation" in result.message[3]
    assert "det < 0" in result.message[4] and "bottom row" in result.message[5]
    assert result.message[6] == "" and result.attempts[6] == 5 and not result.success[6]
    assert result.position_error_m[6] > 4.0
    assert np.isnan(result.q[[1, 3, 4, 5]]).all() and (result.attempts[[1, 3, 4, 5]] == 0).all()
    for k in (0, 2, 7):
        single = ikbench.solve_batch(bad[k : k + 1], ur3, epsilon=EPS, max_attempts=5,
                                     first_index=k)  # fmt: skip
        assert_same_queries(single, result, slice(k, k + 1))


def test_rotation_vector_rows_are_the_same_targets(ur3, targets):
    rows = np.hstack([targets[:10, :3, 3], Rotation.from_matrix(targets[:10, :3, :3]).as_rotvec()])
    from_rows, from_transforms = (ikbench.solve_batch(t, ur3, epsilon=EPS, workers=1)
                                  for t in (rows, targets[:10]))  # fmt: skip
    np.testing.assert_allclose(from_rows.q, from_transforms.q, atol=1e-6)
    assert from_rows.success.all()


@pytest.mark.parametrize(
    "kwargs, fragment",
    [
        ({"targets": np.zeros((3, 3, 3))}, "targets must have shape"),
        ({"max_attempts": 0}, "max_attempts"),
        ({"epsilon": -1.0}, "epsilon"),
        ({"workers": 0}, "workers"),
        ({"start": [0.0] * 5}, "start"),
        ({"limit_weight": -1.0}, "limit_weight"),
        ({"stall_steps": -1}, "stall_steps"),
        ({"limit_stall_steps": -1}, "limit_stall_steps"),
        ({"library_seeds": 1.5}, "library_seeds"),
    ],
)
def test_bad_arguments_name_the_argument(ur3, targets, kwargs, fragment):
    call = {"targets": targets[:2], **kwargs}
    with pytest.raises(ValueError, match=fragment):
        ikbench.solve_batch(call.pop("targets"), ur3, **call)


def test_the_frame_has_one_row_per_query(ur3, targets):
    frame = ikbench.solve_batch(targets[:5], ur3, first_index=10).to_frame()
    assert list(frame["query"]) == [10, 11, 12, 13, 14]
    assert frame["success"].all() and len(frame["q"].iloc[0]) == 6


def test_cli_solves_a_targets_file_into_parquet(ur3, targets, tmp_path, capsys, repo_root):
    from ikbench.cli import dispatch as cli

    bad = targets[:6].copy()
    bad[2, :3, :3] *= 2.0
    config = str(repo_root / "config" / "config.yaml")
    np.save(tmp_path / "t.npy", bad)
    frame = pd.DataFrame({"position": list(bad[:, :3, 3]),
                          "rotation": list(bad[:, :3, :3].reshape(-1, 9))})  # fmt: skip
    frame.to_parquet(tmp_path / "t.parquet")
    for name in ("t.npy", "t.parquet"):
        out = tmp_path / f"{name}.out.parquet"
        argv = ["solve", "--targets", str(tmp_path / name), "--out", str(out), "--config", config]
        assert cli.main(argv) == 0
        assert "6 targets: 5 solved, 0 unsolved, 1 invalid" in capsys.readouterr().out
        answers = pd.read_parquet(out)
        assert list(answers["query"]) == list(range(6))
        assert list(answers["status"]) == ["solved"] * 2 + ["invalid"] + ["solved"] * 3
        want = ikbench.solve_batch(bad, ur3, epsilon=EPS, seed=20260140)
        np.testing.assert_array_equal(np.stack(answers["q"].to_numpy())[want.success],
                                      want.q[want.success])  # fmt: skip


@pytest.mark.parametrize(
    "out, extra, fragment",
    [
        (None, [], "--targets needs --out FILE.parquet"),
        ("x.csv", [], "x.csv: the answers' table is Parquet; give a name ending in .parquet"),
        ("x.parquet", ["--solver", "NOPE"], "unknown solver 'NOPE'"),
    ],
)
def test_cli_targets_errors_are_one_line(tmp_path, capsys, out, extra, fragment, targets):
    from ikbench.cli import dispatch as cli

    np.save(tmp_path / "t.npy", targets[:2])
    named = ["--out", str(tmp_path / out)] if out else []
    with pytest.raises(SystemExit) as stop:
        cli.main(["solve", "--targets", str(tmp_path / "t.npy"), *named, *extra])
    assert stop.value.code == 2 and fragment in capsys.readouterr().err.splitlines()[-1]
    assert sorted(p.name for p in tmp_path.iterdir()) == ["t.npy"]  # nothing written
