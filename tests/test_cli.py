"""``ikbench solve``: JSON and text output, custom poses, runs and seeds, argument errors."""

from __future__ import annotations

import copy
import json
import os
import subprocess
import sys

import numpy as np
import pytest
import yaml
from scipy.spatial.transform import Rotation

from ikbench.cli import main
from ikbench.solvers import seeding, solver_names

REQUIRED_KEYS = {
    "q_deg",
    "f_pose",
    "position_mm",
    "rotation_deg",
    "sigma_min",
    "branch",
    "evaluations",
    "iterations",
    "time_s",
    "search_s",
}


@pytest.fixture(scope="module")
def config_path(repo_root):
    return str(repo_root / "config" / "config.yaml")


@pytest.fixture
def solve(config_path, capsys):
    """Run ``ikbench solve ARGS --config <repo config>`` in-process; return (stdout, stderr)."""

    def run(*args):
        status = main(["solve", *args, "--config", config_path])
        assert status == 0
        return capsys.readouterr()

    return run


@pytest.fixture
def solve_fails(config_path, capsys):
    """Run an erroneous command; assert exit status 2 and no traceback; return stderr."""

    def run(*args, config=config_path):
        with pytest.raises(SystemExit) as exc:
            main(["solve", *args, "--config", config])
        assert exc.value.code == 2
        err = capsys.readouterr().err
        assert "Traceback" not in err and "usage:" in err
        return err

    return run


def json_lines(text: str) -> list[dict]:
    return [json.loads(line) for line in text.splitlines() if line.strip()]


# ---------------------------------------------------------------------------- LM output
def master_seed(config) -> int:
    return (config.get("protocol") or {}).get("master_seed", 0)


def test_json_lm_on_home(solve, config):
    (record,) = json_lines(solve("--pose", "home", "--solver", "LM", "--json").out)
    assert REQUIRED_KEYS <= set(record)
    assert record["solver"] == "LM" and record["pose"] == "home" and record["run"] == 0
    assert record["seed"] == seeding.run_seed(master_seed(config), "home", 0)
    assert record["f_pose"] < 1e-8
    assert record["position_mm"] < 1e-5 and record["rotation_deg"] < 1e-6
    assert record["sigma_min"] > 1e-4
    np.testing.assert_allclose(
        record["q_deg"], [0.3788, -89.0745, -91.0512, -89.8745, 89.9998, 0.3788], atol=0.02
    )
    assert record["branch"] == "shoulder=left,elbow=up,wrist=noflip"
    assert record["branch_distance_deg"] < 1e-5
    assert record["evaluations"] == record["iterations"] + 1 and record["iterations"] <= 20
    assert record["stop_reason"] == "tolerance" and record["info"]["converged"] is True
    assert 0 < record["time_s"] < 0.05


def test_text_output_names_every_quantity(solve):
    out = solve("--pose", "near_singular", "--solver", "lm").out
    for word in (
        "LM on pose near_singular",
        "q_deg",
        "f_pose",
        "position",
        "mm",
        "rotation",
        "sigma_min",
        "branch",
        "joint distance",
        "evaluations",
        "iterations",
        "ms",
    ):
        assert word in out
    assert "-111.48" in out  # q2 of Table 7


def test_pose_vector_reaches_the_fk_of_a_known_q(solve, ur3, config):
    q = np.radians([20.0, -75.0, -100.0, -80.0, 70.0, 15.0])
    T = ur3.fk(q)
    vector = [*T[:3, 3], *Rotation.from_matrix(T[:3, :3]).as_rotvec()]
    out = solve("--pose-vector", *[repr(float(v)) for v in vector], "--solver", "LM", "--json")
    (record,) = json_lines(out.out)
    assert record["pose"] == "custom" and record["seed"] == seeding.run_seed(
        master_seed(config), "custom", 0
    )
    assert record["f_pose"] < 1e-8
    np.testing.assert_allclose(ur3.fk(np.radians(record["q_deg"])), T, atol=1e-8)


def test_runs_and_seed(solve):
    records = json_lines(
        solve("--pose", "home", "--solver", "LM", "--runs", "3", "--seed", "7", "--json").out
    )
    assert [r["run"] for r in records] == [0, 1, 2]
    assert [r["seed"] for r in records] == [seeding.run_seed(7, "home", i) for i in range(3)]
    assert len({tuple(r["q_deg"]) for r in records}) == 1  # LM is deterministic


def test_several_runs_print_a_summary_line(solve):
    lines = solve("--pose", "home", "--solver", "LM", "--runs", "2").out.splitlines()
    assert len(lines) == 4 and lines[3].startswith("config: ")
    assert lines[0].startswith("run    0") and lines[1].startswith("run    1")
    assert "2 runs" in lines[2] and "median f_pose" in lines[2] and "min f_pose" in lines[2]
    assert "median time" in lines[2]


def write_config(tmp_path, config, **sections) -> str:
    """A copy of the repo config with some sections replaced; returns its path."""
    path = tmp_path / "config.yaml"
    path.write_text(yaml.safe_dump({**copy.deepcopy(config), **sections}))
    return str(path)


def test_master_seed_comes_from_the_config(tmp_path, config, capsys):
    protocol = {**(config.get("protocol") or {}), "master_seed": 12345}
    path = write_config(tmp_path, config, protocol=protocol)
    main(["solve", "--pose", "home", "--solver", "LM", "--json", "--config", path])
    (record,) = json_lines(capsys.readouterr().out)
    assert record["seed"] == seeding.run_seed(12345, "home", 0)


# ---------------------------------------------------------------------------- errors
def test_unknown_pose_lists_the_configured_ones(solve_fails):
    err = solve_fails("--pose", "kitchen", "--solver", "LM")
    assert "kitchen" in err
    for name in ("home", "industrial_painting", "near_singular"):
        assert name in err


def test_unknown_solver_lists_the_registered_ones(solve_fails):
    err = solve_fails("--pose", "home", "--solver", "SA")
    assert "unknown solver 'SA'" in err and "LM" in err


@pytest.mark.parametrize(
    "vector",
    [["0.3", "-0.1", "0.3"], ["0.3", "-0.1", "0.3", "0", "0", "0", "1"], ["a"] * 6],
)
def test_bad_pose_vector(solve_fails, vector):
    solve_fails("--pose-vector", *vector, "--solver", "LM")


@pytest.mark.parametrize("bad", ["nan", "inf", "-inf"])
def test_non_finite_pose_vector(solve_fails, bad):
    err = solve_fails("--pose-vector", "0.3", "-0.1", bad, "0", "0", "0", "--solver", "LM")
    assert "finite" in err


@pytest.mark.parametrize(
    "args",
    [
        ["--solver", "LM"],  # no pose
        ["--pose", "home"],  # no solver
        ["--pose", "home", "--pose-vector", "0", "0", "0", "0", "0", "0", "--solver", "LM"],
        ["--pose", "home", "--solver", "LM", "--runs", "0"],
        ["--pose", "home", "--solver", "LM", "--seed", "-1"],
        ["--pose", "home", "--solver", "LM", "--population", "two"],
        ["--pose", "home", "--solver", "LM", "--penalty", "huge"],
    ],
)
def test_bad_arguments_exit_2(solve_fails, args):
    solve_fails(*args)


def test_missing_config_file(solve_fails, tmp_path):
    err = solve_fails("--pose", "home", "--solver", "LM", config=str(tmp_path / "none.yaml"))
    assert "not found" in err


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("robot: [unclosed", "not valid YAML"),
        ("- 1\n- 2\n", "mapping"),
        ("poses: {}\n", "'robot'"),
        ("robot: {}\nposes: [home]\n", "config key robot: 'dh' is a required property"),
    ],
)
def test_malformed_config_file(solve_fails, tmp_path, text, message):
    path = tmp_path / "config.yaml"
    path.write_text(text)
    assert message in solve_fails("--pose", "home", "--solver", "LM", config=str(path))


def test_unknown_config_key_fails_with_one_line(solve_fails, tmp_path, config):
    """The config is validated against the packaged schema: a misspelt key is named."""
    path = write_config(tmp_path, config, protocol={**config["protocol"], "runz": 10})
    err = solve_fails("--pose", "home", "--solver", "LM", config=path)
    errors = [line for line in err.splitlines() if "error:" in line]
    assert errors == [
        "ikbench solve: error: config key protocol.runz: unknown key; allowed here: "
        "hyperparameters, master_seed, max_iterations, population, poses, poses_per_shard, "
        "progress_every, runs, runs_per_shard, solvers, stagnation"
    ]


def test_bad_lm_section_names_the_key(solve_fails, tmp_path, config):
    path = write_config(tmp_path, config, lm={**config["lm"], "mu0": -1.0})
    assert "lm.mu0" in solve_fails("--pose", "home", "--solver", "LM", config=path)


def test_python_dash_m_entry_point(repo_root, config_path):
    env = {**os.environ, "PYTHONPATH": str(repo_root / "src")}
    cmd = [sys.executable, "-m", "ikbench", "solve", "--config", config_path, "--solver", "LM"]
    ok = subprocess.run(
        [*cmd, "--pose", "home", "--json"],
        capture_output=True,
        text=True,
        env=env,
        cwd=repo_root,
        timeout=300,
    )
    assert ok.returncode == 0, ok.stderr
    assert json.loads(ok.stdout)["f_pose"] < 1e-8
    bad = subprocess.run(
        [*cmd, "--pose", "nowhere"],
        capture_output=True,
        text=True,
        env=env,
        cwd=repo_root,
        timeout=300,
    )
    assert bad.returncode == 2 and "Traceback" not in bad.stderr
    assert "configured poses: home, industrial_painting, near_singular" in bad.stderr


# ---------------------------------------------------------------------------- metaheuristics
def test_every_registered_solver_is_accepted(solve_fails):
    err = solve_fails("--pose", "home", "--solver", "nonsense")
    for name in solver_names():
        assert name in err


def test_pso_runs_are_deterministic(solve):
    args = (
        "--pose",
        "home",
        "--solver",
        "PSO",
        "--runs",
        "3",
        "--json",
        "--population",
        "10",
        "--iterations",
        "20",
    )
    first, second = json_lines(solve(*args).out), json_lines(solve(*args).out)
    assert [r["run"] for r in first] == [0, 1, 2]
    assert all(r["solver"] == "PSO" for r in first)
    clocks = ("time_s", "search_s")
    strip = [{k: v for k, v in r.items() if k not in clocks} for r in first]
    assert strip == [{k: v for k, v in r.items() if k not in clocks} for r in second]
    assert len({tuple(r["q_deg"]) for r in first}) == 3  # different streams per run
    assert all(r["iterations"] <= 20 for r in first)


def test_negative_numbers_in_any_notation(solve, ur3):
    q = np.radians([-20.0, -95.0, -80.0, -100.0, 95.0, -15.0])
    T = ur3.fk(q)
    vector = [*T[:3, 3], *Rotation.from_matrix(T[:3, :3]).as_rotvec()]
    tokens = [f"{v:.17e}" for v in vector]
    assert any(t.startswith("-") for t in tokens)
    (record,) = json_lines(solve("--pose-vector", *tokens, "--solver", "LM", "--json").out)
    assert record["f_pose"] < 1e-8


def test_iterations_override_caps_lm(solve):
    (record,) = json_lines(
        solve("--pose", "home", "--solver", "LM", "--iterations", "1", "--json").out
    )
    assert record["iterations"] == 1 and record["stop_reason"] == "max_iterations"
    assert record["info"]["converged"] is False and record["f_pose"] > 1e-8


def test_budget_overrides(solve):
    args = ("--pose", "industrial_painting", "--solver", "PSO", "--json")
    budget = ("--population", "10", "--iterations", "20", "--stagnation", "0")
    (record,) = json_lines(solve(*args, *budget).out)
    assert record["iterations"] == 20 and record["stop_reason"] == "max_iterations"
    assert record["evaluations"] == 10 * 21  # initial population + one per iteration


def test_hybrid_names_match_case_insensitively(solve):
    out = solve(
        "--pose", "home", "--solver", "gwo+lm", "--population", "10", "--iterations", "30", "--json"
    ).out
    (record,) = json_lines(out)
    assert record["solver"] == "GWO+LM"
    assert record["info"]["search_iterations"] <= 30 and "lm_stop_reason" in record["info"]


def test_penalty_override_changes_the_search_fitness(solve):
    base = (
        "--pose",
        "near_singular",
        "--solver",
        "GA",
        "--population",
        "10",
        "--iterations",
        "5",
        "--json",
    )
    (smooth,) = json_lines(solve(*base, "--penalty", "smooth").out)
    (none,) = json_lines(solve(*base, "--penalty", "none").out)
    assert smooth["fitness"] > none["fitness"] > 0  # smooth adds eta / (sigma_min + eps)


def test_too_small_population_is_a_usage_error(solve_fails):
    assert "population" in solve_fails("--pose", "home", "--solver", "PSO", "--population", "2")


# ---------------------------------------------------------------------------- faults
def test_far_pose_is_unreachable_up_front(solve_fails):
    err = solve_fails("--pose-vector", "2.0", "0", "0.3", "0", "0", "0", "--solver", "LM")
    distance = float(np.hypot(2.0, 0.3 - 0.1519))
    assert f"pose 'custom' is unreachable: position [2, 0, 0.3] is {distance:.4g} m" in err
    assert "reaches at most 0.7365 m" in err


def test_absurd_position_is_a_clear_error_without_numpy_warnings(solve_fails, recwarn):
    err = solve_fails("--pose-vector", "1e308", "0", "0", "0", "0", "0", "--solver", "PSO")
    assert "position [1e+308, 0, 0] is 1e+308 m from the shoulder" in err
    assert not [w for w in recwarn if issubclass(w.category, RuntimeWarning)]


def test_absurd_rotation_vector_is_a_clear_error(solve_fails, recwarn):
    err = solve_fails("--pose-vector", "0.3", "0", "0.3", "1e308", "0", "0", "--solver", "LM")
    assert "rotation must be a finite 3x3 matrix" in err
    assert not [w for w in recwarn if issubclass(w.category, RuntimeWarning)]


def test_stream_prints_each_record_as_it_arrives_and_stops_on_ctrl_c():
    import io

    from ikbench.cli.solve import Interrupted, stream_records

    out = io.StringIO()
    seen = []

    def records():
        for run in range(5):
            if run == 3:
                raise KeyboardInterrupt
            seen.append(out.getvalue().count("\n"))  # lines printed before this run
            yield {"run": run, "f_pose": 0.5, "time_s": 0.001, "solver": "X", "pose": "p"}

    with pytest.raises(Interrupted) as info:
        stream_records(records(), as_json=True, single=False, out=out)
    assert info.value.done == 3
    assert seen == [0, 1, 2]  # run k starts after the k earlier lines were printed
    assert [r["run"] for r in json_lines(out.getvalue())] == [0, 1, 2]


def test_json_streams_and_ctrl_c_exits_130_keeping_the_lines(repo_root, config_path):
    """100 million LM runs: the first lines arrive at once, SIGINT stops with one line."""
    import signal
    import time

    env = {**os.environ, "PYTHONPATH": str(repo_root / "src")}
    cmd = [sys.executable, "-m", "ikbench", "solve", "--config", config_path, "--solver", "LM",
           "--pose", "home", "--runs", "100000000", "--json"]  # fmt: skip
    proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            env=env, cwd=repo_root)  # fmt: skip
    try:
        first = [proc.stdout.readline() for _ in range(3)]
        time.sleep(0.2)
        proc.send_signal(signal.SIGINT)
        # read through the same buffered file objects: communicate() reads the raw pipes and
        # would drop what readline() already buffered (stderr holds one line, no deadlock)
        rest, err = proc.stdout.read(), proc.stderr.read()
        proc.wait(timeout=60)
    finally:
        if proc.poll() is None:
            proc.kill()
    assert proc.returncode == 130
    records = json_lines("".join(first) + rest)
    assert [r["run"] for r in records] == list(range(len(records))) and len(records) >= 3
    assert all(r["f_pose"] < 1e-8 for r in records)
    assert err.strip().splitlines() == [
        f"ikbench solve: interrupted after {len(records)} of 100000000 runs"
    ]
