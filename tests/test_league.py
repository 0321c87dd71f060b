"""The league: specs, paired queries, shards, gather, the league table, ECDFs, tests, page."""

from __future__ import annotations

import copy

import numpy as np
import pandas as pd
import pytest

from ikbench.config import ConfigError
from ikbench.kinematics.pose import Pose
from ikbench.kinematics.robots import load_robot
from ikbench.league import collect as gather
from ikbench.league import league_stats as summary
from ikbench.league import page, queries
from ikbench.league import per_robot as by_robot
from ikbench.league import query_shard as run
from ikbench.league import settings as spec
from ikbench.pipeline import checks
from ikbench.pipeline.code_inputs import robot_files
from ikbench.solvers import seeding
from ikbench.solvers.peers.analytic_floor import AnalyticFloor


@pytest.fixture
def league_config(config):
    cfg = copy.deepcopy(config)
    cfg["league"] = {
        "time_limit_s": 0.005, "epsilon": 1e-5, "start": "nominal", "poses": ["home"],
        "workspace_study": None, "pose_runs": 2, "random_queries": 6, "queries_per_shard": 4,
        "robots": ["UR3"], "solvers": {"LSQ-LM-jit": {}, "Analytic": {}, "GWO": {"queries": 2}},
        "exclusive_solvers": ["TRAC-IK", "LSQ-LM-jit"],
    }  # fmt: skip
    return cfg


def test_query_lists_and_shards(league_config):
    assert spec.query_counts(league_config, "UR3") == {"LSQ-LM-jit": 8, "Analytic": 8, "GWO": 4}
    assert spec.shard_names(league_config, "UR3", "LSQ-LM-jit") == ["0000", "0001"]
    assert spec.shard_names(league_config, "UR3", "GWO") == ["0000"]
    assert spec.shard_spec(league_config, "UR3", "LSQ-LM-jit", "0001")["queries"] == [4, 8]
    gwo = spec.shard_spec(league_config, "UR3", "GWO", "0000")
    assert gwo["budget"]["time_limit"] == 0.005 and gwo["hyperparameters"]["a_initial"] == 2.0


def test_exclusive_solvers_claim_every_core_and_the_others_one(league_config):
    assert league_config["league"]["exclusive_solvers"] == ["TRAC-IK", "LSQ-LM-jit"]
    threads = {s: spec.shard_threads(league_config, s, 2) for s in ("LSQ-LM-jit", "GWO", "TRAC-IK")}
    assert threads == {"LSQ-LM-jit": 2, "GWO": 1, "TRAC-IK": 2}
    league_config["league"]["exclusive_solvers"] = []
    assert spec.shard_threads(league_config, "LSQ-LM-jit", 2) == 1


@pytest.mark.parametrize(
    "change, key",
    [
        ({"poses": ["nowhere"]}, "league.poses"),
        ({"workspace_study": "missing"}, "league.workspace_study"),
        ({"solvers": {"LSQ-LM": {"hyperparameters": {"method": "dogbox"}}}}, "league.solvers"),
        ({"solvers": {"NOPE": {}}}, "league.solvers.NOPE"),
        ({"robots": ["UR3", "R2D2"]}, "league.robots: unknown robot 'R2D2'"),
        ({"robots": ["iiwa14"]}, "league.solvers.Analytic: no league robot has a closed form"),
        (
            {"exclusive_solvers": ["TRAC-IK", "TRACIK"]},
            "league.exclusive_solvers: unknown solver 'TRACIK'",
        ),
    ],
)
def test_bad_league_entries_name_the_key(league_config, change, key):
    league_config["league"].update(change)
    with pytest.raises(ConfigError, match=key):
        checks.check_league(league_config)


def test_random_queries_are_reachable_targets_and_extend_a_shorter_set(league_config, ur3):
    table = queries.build_queries(spec.queries_spec(league_config, "UR3"))
    assert list(table["set"]) == ["paper"] * 2 + ["random"] * 6
    assert list(table["run"][:2]) == [0, 1] and table["pose"][2] == "r00000"
    seed = league_config["protocol"]["master_seed"]
    for row in table[table["set"] == "random"].itertuples():
        q = np.asarray(row.q_true)
        assert np.all(q >= ur3.lower) and np.all(q <= ur3.upper)
        T = ur3.fk(q)
        np.testing.assert_array_equal(np.asarray(row.position), T[:3, 3])
        np.testing.assert_array_equal(queries.random_configuration(ur3, seed, int(row.pose[1:])),
                                      q)  # fmt: skip
    league_config["league"]["random_queries"] = 3
    league_config["league"]["solvers"] = {"Analytic": {}}
    shorter = queries.build_queries(spec.queries_spec(league_config, "UR3"))
    pd.testing.assert_frame_equal(shorter, table.iloc[:5])


class Spy:
    """A stand-in solver recording what the league gives it: target, start, first draw."""

    name = "Spy"
    defaults: dict = {}
    seen: list = []

    def resolve(self, hp):
        return dict(hp)

    def solve(self, problem, hp, budget, rng, *, initial_points=None):
        Spy.seen.append((problem.target.matrix.copy(), initial_points.copy(), rng.random(),
                         budget.time_limit))  # fmt: skip
        return AnalyticFloor().solve(problem, None, None, 0)


def test_queries_are_paired_across_solvers(league_config, monkeypatch):
    """Every solver gets the same targets, the same start and the same random stream per
    query: the rows of two solvers line up query by query."""
    table = queries.build_queries(spec.queries_spec(league_config, "UR3"))
    monkeypatch.setattr(run, "get_solver", lambda name: Spy())
    seen = {}
    for solver in ("LSQ-LM-jit", "GWO"):
        Spy.seen = []
        shard = spec.shard_spec(league_config, "UR3", solver, "0000")
        frame = run.solve_queries(shard, table)
        seen[solver] = Spy.seen[1:]  # the first call is the untimed warm-up solve
        assert list(frame["query"]) == list(range(4))
    for a, b in zip(seen["LSQ-LM-jit"], seen["GWO"], strict=True):
        np.testing.assert_array_equal(a[0], b[0])
        np.testing.assert_array_equal(a[1], np.zeros((1, 6)))  # nominal: midway in +-pi
        assert a[2] == b[2] and a[3] == b[3] == 0.005
    first = seeding.run_generator(league_config["protocol"]["master_seed"], "league:UR3:home", 0)
    assert seen["GWO"][0][2] == first.random()


def test_shards_solve_and_gather(league_config):
    table = queries.build_queries(spec.queries_spec(league_config, "UR3"))
    frames = [run.solve_queries(spec.shard_spec(league_config, "UR3", s, k), table)
              for s in ("LSQ-LM-jit", "Analytic") for k in ("0000", "0001")]  # fmt: skip
    assert all(list(f.columns) == run.RUN_COLUMNS for f in frames)
    analytic = frames[2]
    assert analytic["success"].all() and (analytic["position_error_m"] < 1e-9).all()
    assert list(analytic["stop_reason"]) == ["tolerance"] * 4
    assert frames[0]["evaluations"].notna().all()
    assert (frames[0]["robot"] == "UR3").all()
    counts = {"UR3": {"LSQ-LM-jit": 8, "Analytic": 8}}
    gathered = gather.gather({"query_counts": counts},
                             [_write(f, i) for i, f in enumerate(frames)])  # fmt: skip
    assert len(gathered) == 16
    with pytest.raises(ValueError, match="Analytic on UR3: expected queries 0..7"):
        gather.gather({"query_counts": {"UR3": {"Analytic": 8}}}, [_write(frames[2], 9)])
    with pytest.raises(ValueError, match="UR3: unexpected solvers"):
        gather.gather({"query_counts": {"UR3": {"Analytic": 4}}}, [_write(frames[0], 10)])


def _reference_rows(shard: dict, table: pd.DataFrame) -> pd.DataFrame:
    """The shard's rows computed one query at a time from the definitions (module docstring of
    league.query_shard): a problem per query, the league's seed, the per-axis errors of FK(q)
    and the two distances, each by its own numpy reference."""
    from ikbench.kinematics import pose_error
    from ikbench.kinematics.objective import PoseProblem
    from ikbench.paper.redundancy import solution_distances
    from ikbench.solvers import Budget, get_solver

    robot = load_robot(shard["robot"])
    solver = get_solver(shard["solver"])
    hp = dict(shard["hyperparameters"])
    if "epsilon" in solver.defaults:
        hp.setdefault("epsilon", shard["epsilon"])
    hp = solver.resolve(hp)
    q_start = 0.5 * (np.asarray(robot.lower) + np.asarray(robot.upper))
    start, stop = shard["queries"]
    chosen = run.solver_queries(table, shard["random_queries"]).iloc[start:stop]
    rows = []
    for k, row in enumerate(chosen.itertuples(index=False)):
        pose = Pose.from_matrix(row.pose, np.asarray(row.position),
                                np.asarray(row.rotation).reshape(3, 3))  # fmt: skip
        problem = PoseProblem.from_config(robot, pose, shard["objective"])
        rng = seeding.run_generator(shard["master_seed"], f"league:{robot.name}:{row.pose}",
                                    row.run)  # fmt: skip
        result = solver.solve(problem, hp, Budget(**shard["budget"]), rng,
                              initial_points=q_start[None, :])  # fmt: skip
        position, orientation = pose_error.axis_errors(pose.matrix, robot.fk(result.q))
        counted = result.info.get("evaluations_counted", True)
        from_start, from_centre = solution_distances(result.q, q_start, robot.lower, robot.upper)
        rows.append({
            "robot": robot.name, "solver": solver.name, "set": row.set, "pose": row.pose,
            "run": row.run, "query": start + k,
            "success": bool(max(position, orientation) <= shard["epsilon"]),
            "evaluations": float(result.evaluations) if counted else np.nan,
            "iterations": result.iterations, "stop_reason": result.stop_reason,
            "position_error_m": position, "orientation_error_rad": orientation,
            "f_pose": result.f_pose, "start_distance": from_start,
            "centre_distance": from_centre,
        })  # fmt: skip
    return pd.DataFrame.from_records(rows)


@pytest.mark.parametrize(
    "robot, solvers",
    [("UR3", ["Analytic", "LSQ-LM-jit", "LSQ-LM", "GWO+LM", "LM"]),
     ("iiwa14", ["LSQ-LM-jit", "PSO"])],
)  # fmt: skip
def test_shard_rows_equal_the_per_query_reference(league_config, robot, solvers):
    """Every non-time column of a shard equals the one-query-at-a-time reference, bit for bit
    (a 10 s limit: no answer depends on the machine's speed)."""
    if robot != "UR3":
        pytest.importorskip("rtbdata")
    league_config["league"].update(robots=[robot], queries_per_shard=6,
                                   solvers=dict.fromkeys(solvers, {"queries": 4}))  # fmt: skip
    table = queries.build_queries(spec.queries_spec(league_config, robot))
    timed = ["time_s", "search_s", "load_1min"]
    for solver in solvers:
        for shard_name in spec.shard_names(league_config, robot, solver):
            shard = spec.shard_spec(league_config, robot, solver, shard_name)
            shard["budget"]["time_limit"] = 10.0
            frame = run.solve_queries(shard, table)
            assert list(frame.columns) == run.RUN_COLUMNS
            assert (frame["time_s"] >= frame["search_s"]).all()
            expected = _reference_rows(shard, table)
            pd.testing.assert_frame_equal(frame.drop(columns=timed), expected,
                                          check_dtype=False, check_exact=True)  # fmt: skip


_TMP: list = []


def _write(frame, i):
    import tempfile
    from pathlib import Path

    directory = Path(tempfile.mkdtemp())
    _TMP.append(directory)
    path = directory / f"{i}.parquet"
    frame.to_parquet(path)
    return str(path)


# ---------------------------------------------------------------------------- summary
def synthetic_runs() -> pd.DataFrame:
    """Two solvers on 4 random queries (B also on 2 more) and 1 paper query."""
    rows = []
    plan = {
        "A": ([1.0, 2.0, 3.0, 10.0], [True, True, True, False]),
        "B": ([0.5, 0.5, 4.0, 5.0, 6.0, 7.0], [True, False, True, True, True, True]),
    }
    for solver, (ms, ok) in plan.items():
        rows.append(
            {
                "solver": solver,
                "set": "paper",
                "pose": "home",
                "run": 0,
                "query": 0,
                "success": True,
                "time_s": 1e-3,
                "evaluations": 10.0,
            }
        )
        for i, (t, s) in enumerate(zip(ms, ok, strict=True)):
            rows.append(
                {
                    "solver": solver,
                    "set": "random",
                    "pose": f"r{i:05d}",
                    "run": 0,
                    "query": i + 1,
                    "success": s,
                    "time_s": t * 1e-3,
                    "evaluations": 5.0,
                }
            )
    frame = pd.DataFrame(rows)
    frame["stop_reason"] = np.where(frame["success"], "tolerance", "time_limit")
    frame["position_error_m"] = np.where(frame["success"], 1e-9, 1e-2)
    frame["orientation_error_rad"] = 1e-8
    frame["f_pose"] = 0.0
    frame["search_s"] = 0.25 * frame["time_s"]
    frame["robot"] = "UR3"
    return frame  # fmt: skip


def test_league_table_values():
    table = summary.league_table(synthetic_runs(), ["B", "A"]).set_index("solver")
    assert list(table.index) == ["B", "A"]
    assert table.loc["A", "queries"] == 5 and table.loc["A", "success_rate"] == pytest.approx(0.8)
    assert table.loc["A", "time_median_ms"] == pytest.approx(2.0)
    assert table.loc["A", "time_mean_ms"] == pytest.approx((1 + 1 + 2 + 3 + 10) / 5)
    assert table.loc["A", "time_p99_ms"] == pytest.approx(np.quantile([1, 1, 2, 3, 10], 0.99))
    assert table.loc["A", "search_median_ms"] == pytest.approx(0.25 * 2.0)
    assert table.loc["A", "queries_per_s"] == pytest.approx(1e3 / ((1 + 1 + 2 + 3 + 10) / 5))
    assert table.loc["A", "success_random"] == pytest.approx(0.75)
    assert table.loc["B", "success_paper"] == 1.0
    assert table.loc["A", "stops"] == "tolerance 4, time_limit 1"


def test_success_ecdf_counts_solved_queries_within_t():
    runs = synthetic_runs()
    fraction = summary.success_ecdf(runs, "A", np.array([0.9e-3, 1e-3, 2.5e-3, 1.0]))
    np.testing.assert_allclose(fraction, [0.0, 0.25, 0.5, 0.75])


def test_paired_families_use_the_common_queries():
    paired = summary.paired_frame(synthetic_runs())
    families = {
        name: rows["solver"].value_counts().to_dict() for name, rows in paired.groupby("pose")
    }
    assert families["random, first 4 (2 solvers)"] == {"A": 4, "B": 4}
    assert families["random, first 6 (1 solvers)"] == {"B": 6}
    assert families["paper"] == {"A": 1, "B": 1}
    missed = paired[(paired["solver"] == "A") & ~paired["success"]]
    assert (missed["time_to_success_s"] == summary.FAILED_TIME).all()
    tests = summary.paired_tests(synthetic_runs(), 0.05, "wilcox")
    ranks = tests["ranks"]
    row = ranks[(ranks["pose"] == "random, first 4 (2 solvers)")].set_index("solver")
    # per query ranks (A, B): (2, 1), (1, 2: B missed), (1, 2), (2: A missed, 1)
    assert row.loc["A", "mean_rank"] == pytest.approx(1.5)


def test_goal_compares_with_the_reference_median():
    goal = summary.goal(synthetic_runs().replace({"solver": {"A": "TRAC-IK"}}), "TRAC-IK", 0.8)
    goal = goal.set_index("solver")
    assert goal.loc["TRAC-IK", "median_ms"] == pytest.approx(2.5)
    assert goal.loc["B", "median_ms"] == pytest.approx(4.5)
    assert not goal.loc["B", "meets_goal"]  # 83 % success but slower
    assert summary.goal(synthetic_runs(), "TRAC-IK", 0.9).empty


def test_page_is_written(tmp_path):
    runs = synthetic_runs().replace({"solver": {"A": "TRAC-IK"}})
    league_spec = {"title": "League", "robots": ["UR3"], "solvers": ["TRAC-IK", "B"],
                   "random_counts":
                   {"TRAC-IK": 4, "B": 6}, "time_limit_s": 0.005, "epsilon": 1e-5,
                   "start": "nominal", "alpha": 0.05, "zero_method": "wilcox"}  # fmt: skip
    html = tmp_path / "league.html"
    page.write_league(league_spec, runs, str(tmp_path), str(html))
    text = html.read_text()
    assert "<h1>League</h1>" in text and "data:image/png;base64," in text
    assert "Goal not met on any robot in this run" in text and "depend on the machine" in text
    assert "TRAC-IK 4, B 6" in text and "tag v1.5.1" in text  # the published numbers' source
    published = pd.read_csv(tmp_path / "published.csv")
    assert list(published["robot"]) == ["UR3"] and published["published_success"][0] == 0.986
    for name in ("league_table", "robots_table", "goal", "friedman", "ranks", "wilcoxon"):
        assert (tmp_path / f"{name}.csv").is_file()
    assert (tmp_path / "league_ecdf.png").stat().st_size > 10_000


# ---------------------------------------------------------------------------- robots
def test_robots_get_their_own_queries_and_solvers(league_config):
    """The study robot gets the configured poses, another robot random queries only; the floor
    runs only where a closed form exists; a robot's random stream depends on its name only."""
    league_config["league"]["robots"] = ["iiwa14", "UR3"]
    assert spec.league_robots(league_config) == ["iiwa14", "UR3"]
    assert spec.query_counts(league_config, "iiwa14") == {"LSQ-LM-jit": 6, "GWO": 2}
    assert spec.query_counts(league_config, "UR3") == {"LSQ-LM-jit": 8, "Analytic": 8, "GWO": 4}
    assert spec.gather_spec(league_config)["query_counts"]["iiwa14"] == {"LSQ-LM-jit": 6, "GWO": 2}
    iiwa = queries.build_queries(spec.queries_spec(league_config, "iiwa14"))
    assert list(iiwa["set"]) == ["random"] * 6 and len(iiwa["q_true"][0]) == 7
    robot = load_robot(spec.robot_section(league_config, "iiwa14"))
    seed = league_config["protocol"]["master_seed"]
    rng = seeding.run_generator(seed, "league/iiwa14/random", 3)
    expected = robot.lower + (robot.upper - robot.lower) * rng.random(7)
    np.testing.assert_array_equal(np.asarray(iiwa["q_true"][3]), expected)
    np.testing.assert_array_equal(np.asarray(iiwa["position"][3]), robot.fk(expected)[:3, 3])
    league_config["league"]["robots"] = ["UR3", "iiwa14"]  # the order changes no query
    again = queries.build_queries(spec.queries_spec(league_config, "iiwa14"))
    pd.testing.assert_frame_equal(again, iiwa)
    # the robot's URDF is a code input of its jobs (pipeline.code_inputs.robot_files)
    assert robot_files(spec.queries_spec(league_config, "UR3")) == []
    ((name, path),) = robot_files(spec.queries_spec(league_config, "iiwa14"))
    assert name.endswith("lbr_iiwa_14_r820.urdf") and path.is_file()


def test_null_robots_are_every_registry_entry_at_hand(league_config, monkeypatch):
    league_config["league"]["robots"] = None
    assert spec.league_robots(league_config) == list(league_config["robots"])
    league_config["robots"]["arm"] = {"urdf": "nosuchmodule:arm.urdf", "base_link": "a",
                                      "tip_link": "b"}  # fmt: skip
    assert "arm" not in spec.league_robots(league_config)
    # no registry (e.g. config/iiwa14.yaml): the league runs the config's own robot
    del league_config["robots"]
    assert spec.league_robots(league_config) == [league_config["robot"]["name"]] == ["UR3"]
    assert spec.robot_section(league_config, "UR3") == league_config["robot"]


def _random_rows(robot, solver, ms, ok):
    return pd.DataFrame({"robot": robot, "solver": solver, "set": "random",
                         "time_s": np.asarray(ms) * 1e-3, "success": ok})  # fmt: skip


def test_random_table_and_pivot_per_robot():
    runs = pd.concat([
        _random_rows("UR3", "TRAC-IK", [1.0, 2.0, 9.0], [True, True, False]),
        _random_rows("UR3", "LSQ-LM-jit", [0.1, 0.2, 0.3], [True, True, True]),
        _random_rows("iiwa14", "TRAC-IK", [4.0, 6.0], [True, True]),
        pd.DataFrame({"robot": ["UR3"], "solver": ["TRAC-IK"], "set": ["paper"],
                      "time_s": [1.0], "success": [False]}),  # not a random query
    ], ignore_index=True)  # fmt: skip
    table = by_robot.random_table(runs, ["iiwa14", "UR3"], ["TRAC-IK", "LSQ-LM-jit"])
    assert list(zip(table["robot"], table["solver"], strict=True)) == [
        ("iiwa14", "TRAC-IK"), ("UR3", "TRAC-IK"), ("UR3", "LSQ-LM-jit")]  # fmt: skip
    ur3 = table.iloc[1]
    assert ur3["queries"] == 3 and ur3["success_rate"] == pytest.approx(2 / 3)
    assert ur3["time_mean_ms"] == pytest.approx(4.0) and ur3["time_median_ms"] == 2.0
    assert ur3["time_p99_ms"] == pytest.approx(np.quantile([1.0, 2.0, 9.0], 0.99))
    wide = by_robot.pivot(table, "time_median_ms", ["UR3", "iiwa14"], ["TRAC-IK", "LSQ-LM-jit"])
    assert list(wide.columns) == ["robot", "TRAC-IK", "LSQ-LM-jit"]
    assert wide["TRAC-IK"].tolist() == [2.0, 5.0]
    assert wide["LSQ-LM-jit"].iloc[0] == pytest.approx(0.2) and np.isnan(wide["LSQ-LM-jit"][1])


def test_published_numbers_join_our_robots():
    table = pd.DataFrame({
        "robot": ["UR3", "UR3", "UR3", "kr16"],
        "solver": ["TRAC-IK", "LSQ-LM-jit", "LM", "TRAC-IK"],
        "queries": 10, "success_rate": [0.99, 1.0, 0.999, 1.0],
        "time_mean_ms": [0.9, 0.3, 0.2, 1.0], "time_median_ms": [0.5, 0.1, 0.05, 1.0],
        "time_p99_ms": 5.0,
    })  # fmt: skip
    published = by_robot.load_published()
    assert published["robots"]["iiwa14"] == {"chain": "KUKA LBR iiwa 14 R820", "dofs": 7,
                                             "success": 0.9992, "mean_ms": 0.28}  # fmt: skip
    joined = by_robot.published_comparison(table, published["robots"], "TRAC-IK",
                                           ["LSQ-LM-jit", "LM"], 0.9995)  # fmt: skip
    assert list(joined["robot"]) == ["UR3"]  # kr16 is not in TRAC-IK's evaluation
    row = joined.iloc[0]
    assert row["published_success"] == 0.986 and row["published_mean_ms"] == 0.45
    assert row["reference_mean_ms"] == 0.9 and row["machine_ratio"] == pytest.approx(2.0)
    # LM misses 99.95 % success, so the best is LSQ-LM-jit although LM is faster
    assert row["best"] == "LSQ-LM-jit" and row["best_to_reference"] == pytest.approx(1 / 3)


# ---------------------------------------------------------------------------- throughput
def test_throughput_rows_on_the_robots_random_queries(league_config):
    pytest.importorskip("pytracik")
    from ikbench.league import throughput as league_throughput
    from ikbench.solvers.batch import solve_batch

    league_config["league"]["solvers"] = {"TRAC-IK": {}, "LSQ-LM-jit": {}}
    league_config["league"]["throughput"] = {"queries": 5, "workers": 2, "max_attempts": 3}
    assert spec.throughput_robots(league_config) == ["UR3"]
    job = spec.throughput_spec(league_config, "UR3")
    table = queries.build_queries(spec.queries_spec(league_config, "UR3"))
    rows = league_throughput.measure(job, table)
    assert list(rows.columns) == league_throughput.THROUGHPUT_COLUMNS
    assert list(zip(rows["method"], rows["workers"], strict=True)) == [
        ("TRAC-IK", 1), ("TRAC-IK", 2), ("solve_batch", 2)]  # fmt: skip
    assert (rows["queries"] == 5).all() and (rows["robot"] == "UR3").all()
    np.testing.assert_allclose(rows["queries_per_s"], 5 / rows["wall_s"])
    random = table[table["set"] == "random"].iloc[:5]
    T = np.tile(np.eye(4), (5, 1, 1))
    T[:, :3, 3] = np.stack(random["position"].to_numpy())
    T[:, :3, :3] = np.stack(random["rotation"].to_numpy()).reshape(5, 3, 3)
    again = solve_batch(T, load_robot(spec.robot_section(league_config, "UR3")), epsilon=1e-5,
                        seed=league_config["protocol"]["master_seed"], max_attempts=3)  # fmt: skip
    assert rows["success_rate"].iloc[2] == again.success.mean()
    league_config["league"]["throughput"] = None
    assert spec.throughput_robots(league_config) == []


def test_throughput_table_compares_batch_with_tracik_on_all_cores():
    rows = pd.DataFrame({
        "robot": "UR3", "method": ["TRAC-IK", "TRAC-IK", "solve_batch"], "workers": [1, 2, 2],
        "queries": 100, "success_rate": [0.99, 0.98, 1.0], "wall_s": [0.1, 0.05, 0.01],
        "queries_per_s": [1000.0, 2000.0, 10000.0],
    })  # fmt: skip
    table = page.throughput_table(rows, ["iiwa14", "UR3"]).iloc[0]
    assert table["robot"] == "UR3" and table["tracik_per_s"] == 1000.0
    assert table["tracik_all_per_s"] == 2000.0 and table["tracik_success"] == 0.98
    assert table["batch_to_tracik"] == pytest.approx(5.0) and table["workers"] == 2


def test_tracik_has_the_robots_limits_on_the_panda(config):
    """pytracik reads the Panda's joints (each with a <safety_controller>) as limited to [0, 0];
    the peer sets the robot's limits, so TRAC-IK searches the same box as every solver."""
    pytracik = pytest.importorskip("pytracik")
    from ikbench.solvers.peers.tracik import _chain

    robot = load_robot(spec.robot_section(config, "panda"))
    chain = _chain(robot, 0.005, 1e-5, "Speed")
    np.testing.assert_allclose(pytracik.get_joint_lower_bounds(chain), robot.lower, atol=1e-6)
    np.testing.assert_allclose(pytracik.get_joint_upper_bounds(chain), robot.upper, atol=1e-6)
