"""The league: specs, paired queries, shards, gather, the league table, ECDFs, tests, page."""

from __future__ import annotations

import copy

import numpy as np
import pandas as pd
import pytest

from ikbench.analysis.league import page, summary
from ikbench.runs import league_gather as gather
from ikbench.runs import league_queries as queries
from ikbench.runs import league_shard as run
from ikbench.runs import seeding
from ikbench.setup import checks
from ikbench.setup import league_spec as spec
from ikbench.setup.config import ConfigError
from ikbench.solvers.peers.analytic_floor import AnalyticFloor


@pytest.fixture
def league_config(config):
    cfg = copy.deepcopy(config)
    cfg["league"] = {
        "time_limit_s": 0.005, "epsilon": 1e-5, "start": "nominal", "poses": ["home"],
        "workspace_study": None, "pose_runs": 2, "random_queries": 6, "queries_per_shard": 4,
        "solvers": {"LSQ-LM-jit": {}, "Analytic": {}, "GWO": {"queries": 2}},
    }  # fmt: skip
    return cfg


def test_query_lists_and_shards(league_config):
    assert spec.query_counts(league_config) == {"LSQ-LM-jit": 8, "Analytic": 8, "GWO": 4}
    assert spec.shard_names(league_config, "LSQ-LM-jit") == ["0000", "0001"]
    assert spec.shard_names(league_config, "GWO") == ["0000"]
    assert spec.shard_spec(league_config, "LSQ-LM-jit", "0001")["queries"] == [4, 8]
    gwo = spec.shard_spec(league_config, "GWO", "0000")
    assert gwo["budget"]["time_limit"] == 0.005 and gwo["hyperparameters"]["a_initial"] == 2.0


@pytest.mark.parametrize(
    "change, key",
    [
        ({"poses": ["nowhere"]}, "league.poses"),
        ({"workspace_study": "missing"}, "league.workspace_study"),
        ({"solvers": {"LSQ-LM": {"hyperparameters": {"method": "dogbox"}}}}, "league.solvers"),
        ({"solvers": {"NOPE": {}}}, "league.solvers.NOPE"),
    ],
)
def test_bad_league_entries_name_the_key(league_config, change, key):
    league_config["league"].update(change)
    with pytest.raises(ConfigError, match=key):
        checks.check_league(league_config)


def test_random_queries_are_reachable_targets_and_extend_a_shorter_set(league_config, ur3):
    table = queries.build_queries(spec.queries_spec(league_config))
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
    shorter = queries.build_queries(spec.queries_spec(league_config))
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
    table = queries.build_queries(spec.queries_spec(league_config))
    monkeypatch.setattr(run, "get_solver", lambda name: Spy())
    seen = {}
    for solver in ("LSQ-LM-jit", "GWO"):
        Spy.seen = []
        shard = spec.shard_spec(league_config, solver, "0000")
        frame = run.solve_queries(shard, table)
        seen[solver] = Spy.seen[1:]  # the first call is the untimed warm-up solve
        assert list(frame["query"]) == list(range(4))
    for a, b in zip(seen["LSQ-LM-jit"], seen["GWO"], strict=True):
        np.testing.assert_array_equal(a[0], b[0])
        np.testing.assert_array_equal(a[1], np.zeros((1, 6)))  # nominal: midway in +-pi
        assert a[2] == b[2] and a[3] == b[3] == 0.005
    first = seeding.run_generator(league_config["protocol"]["master_seed"], "league:home", 0)
    assert seen["GWO"][0][2] == first.random()


def test_shards_solve_and_gather(league_config):
    table = queries.build_queries(spec.queries_spec(league_config))
    frames = [run.solve_queries(spec.shard_spec(league_config, s, k), table)
              for s in ("LSQ-LM-jit", "Analytic") for k in ("0000", "0001")]  # fmt: skip
    assert all(list(f.columns) == run.RUN_COLUMNS for f in frames)
    analytic = frames[2]
    assert analytic["success"].all() and (analytic["position_error_m"] < 1e-9).all()
    assert list(analytic["stop_reason"]) == ["tolerance"] * 4
    assert frames[0]["evaluations"].notna().all()
    gathered = gather.gather({"query_counts": {"LSQ-LM-jit": 8, "Analytic": 8}},
                          [_write(f, i) for i, f in enumerate(frames)])  # fmt: skip
    assert len(gathered) == 16
    with pytest.raises(ValueError, match="expected queries 0..7"):
        gather.gather({"query_counts": {"Analytic": 8}}, [_write(frames[2], 9)])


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
    league_spec = {"title": "League", "solvers": ["TRAC-IK", "B"], "random_counts":
                   {"TRAC-IK": 4, "B": 6}, "time_limit_s": 0.005, "epsilon": 1e-5,
                   "start": "nominal", "alpha": 0.05, "zero_method": "wilcox"}  # fmt: skip
    html = tmp_path / "league.html"
    page.write_league(league_spec, runs, str(tmp_path), str(html))
    text = html.read_text()
    assert "<h1>League</h1>" in text and "data:image/png;base64," in text
    assert "Goal not met in this run" in text and "depend on the machine" in text
    assert "TRAC-IK 4, B 6" in text
    for name in ("league_table", "goal", "friedman", "ranks", "wilcoxon"):
        assert (tmp_path / f"{name}.csv").is_file()
    assert (tmp_path / "league_ecdf.png").stat().st_size > 10_000
