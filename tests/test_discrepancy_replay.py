"""Stop-rule hypotheses replayed from the paper study's curves (ikbench.discrepancy.replay)
instead of run: the replayed table equals the Monte Carlo's, and which hypotheses qualify
(ikbench.discrepancy.replayable)."""

from __future__ import annotations

import copy

import numpy as np
import pandas as pd
import pytest

from ikbench.config import load_yaml
from ikbench.discrepancy import replay, replayable
from ikbench.discrepancy.heldaside import calibration_spec
from ikbench.kinematics.pose import poses_from_config
from ikbench.paper.montecarlo import run_shard
from ikbench.pipeline.rule_specs import job_spec
from ikbench.solvers.solver_schema import validate

BLOCK = "home-near_singular"
# Three stop rules on config/test.yaml's protocol (N 10, T_max 40, a window of 30 iterations):
# a shorter window, a window in evaluations (ceil(30 / m): 3 iterations, 4 for GA's m = 8) and
# a relative tolerance over 6 iterations.
RULES = {
    "window_5": {"stagnation": 5},
    "evaluations_30": {"stagnation": 30, "stagnation_unit": "evaluations"},
    "tolerance": {"stagnation": 6, "tolerance": 0.05},
}


def _validated(raw: dict) -> dict:
    return validate(copy.deepcopy(raw))


@pytest.fixture(scope="module")
def small(repo_root) -> dict:
    """config/test.yaml with the RULES hypotheses (PSO and GA, 8 runs each, one shard)."""
    raw = load_yaml(repo_root / "config" / "test.yaml")
    raw["protocol"].update(solvers=["PSO", "GA"], runs=8, runs_per_shard=8)
    raw["discrepancy"].update(runs=8, runs_per_shard=8)
    raw["discrepancy"]["hypotheses"] = {name: dict(rule) for name, rule in RULES.items()}
    return _validated(raw)


def _monte_carlo(cfg: dict, root: str) -> tuple[pd.DataFrame, pd.DataFrame]:
    """The runs and curves of every shard of the study at ``root`` (PSO and GA), as the
    montecarlo jobs compute them."""
    poses = poses_from_config(cfg["poses"])
    parts = [run_shard(job_spec(cfg, "montecarlo", {"root": root, "solver": solver,
                                                     "block": BLOCK, "shard": "0000"}), poses)
             for solver in ("PSO", "GA")]  # fmt: skip
    return tuple(pd.concat(p, ignore_index=True) for p in zip(*parts, strict=True))


@pytest.fixture(scope="module")
def paper_curves(small) -> pd.DataFrame:
    return _monte_carlo(small, "results")[1]


@pytest.mark.parametrize("name", sorted(RULES))
def test_replayed_runs_equal_the_monte_carlo_runs(small, paper_curves, name):
    """Every column of the replayed table equals the hypothesis' own Monte Carlo runs, bit for
    bit; the rules act (runs stop earlier than the protocol's), the tolerance rule by its
    tolerance."""
    study = f"discrepancy/{name}"
    assert replayable.replayable(small, study)
    spec = job_spec(small, "discrepancy_replay", {"replayed": f"results/{study}"})
    replayed = replay.replayed_runs(paper_curves, spec)
    runs, _ = _monte_carlo(small, f"results/{study}")
    keys = ["solver", "pose", "run"]
    expected = runs.sort_values(keys).reset_index(drop=True)[replay.COLUMNS]
    assert len(replayed) == 2 * 3 * 8
    pd.testing.assert_frame_equal(replayed, expected, check_dtype=False, check_exact=True)
    paper_iterations = paper_curves.sort_values(keys)["best_fitness"].map(len).to_numpy() - 1
    assert (replayed["iterations"].to_numpy() < paper_iterations).mean() > 0.5
    if name == "tolerance":
        for solver in ("PSO", "GA"):
            mine = replayed[replayed["solver"] == solver]
            assert (mine["stop_reason"] == "tolerance").sum() > 0, solver


def test_the_replay_job_writes_the_table_from_the_paper_curves(small, paper_curves, tmp_path):
    from ikbench.storage import records
    from ikbench.storage.parquet_read import read_parquet

    curves = tmp_path / "curves.parquet"
    records.write_table(paper_curves.assign(study="paper"), curves, records.CURVES_SCHEMA)
    spec = replayable.replay_spec(small, "window_5")
    out = tmp_path / "replayed.parquet"
    replay.run(spec, {"curves": str(curves)}, {"runs": str(out)})
    written = read_parquet(out)
    assert list(written.columns) == replay.COLUMNS
    pd.testing.assert_frame_equal(written, replay.replayed_runs(paper_curves, spec),
                                  check_dtype=False)  # fmt: skip
    assert (written["study"] == "discrepancy/window_5").all()


def _cell(curves: list[list[float]], m: int = 10, n: int = 10) -> pd.DataFrame:
    return pd.DataFrame({"solver": "PSO", "pose": "p", "run": range(len(curves)),
                         "best_fitness": [np.array(c) for c in curves],
                         "best_f_pose": [np.sqrt(c) for c in curves],
                         "evaluations": [n + m * np.arange(len(c)) for c in curves]})  # fmt: skip


def test_replay_refuses_a_stop_after_the_paper_runs_own():
    """Run 1 ended early at iteration 3 (T_max 6): a window of 4 would stop it later, at 4."""
    spec = {"max_iterations": 6, "stagnation": 4, "stagnation_unit": "iterations",
            "tolerance": 0.0}  # fmt: skip
    rows = _cell([[5, 4, 3, 2, 1, 1, 1], [5, 5, 5, 5]])
    with pytest.raises(ValueError, match=r"h PSO/p: run 1 would stop at iteration 4, after the "
                                         r"paper run's own stop at 3"):  # fmt: skip
        replay.replayed_cell(rows, spec, "h PSO/p")
    stopped = replay.replayed_cell(rows, {**spec, "stagnation": 2}, "h PSO/p")
    assert stopped["iterations"].tolist() == [6, 2]
    assert stopped["stop_reason"].tolist() == ["stagnation", "stagnation"]
    assert stopped["evaluations"].tolist() == [70, 30]
    assert stopped["fitness"].tolist() == [1.0, 5.0]


def test_stop_reasons_in_the_order_the_solver_tests_them():
    """Window 2, tolerance 0.3: run 0 improves by 25 % over 2 iterations (tolerance at t = 2),
    run 1 keeps improving by half (runs to T_max = 4), run 2 stalls (stagnation at t = 2)."""
    spec = {"max_iterations": 4, "stagnation": 2, "stagnation_unit": "iterations",
            "tolerance": 0.3}  # fmt: skip
    rows = _cell([[4, 3.5, 3, 1, 1], [16, 8, 4, 2, 1], [2, 2, 2, 2, 2]])
    out = replay.replayed_cell(rows, spec, "h")
    assert out["iterations"].tolist() == [2, 4, 2]
    assert out["stop_reason"].tolist() == ["tolerance", "max_iterations", "stagnation"]
    assert out["f_pose"].tolist() == [np.sqrt(3), 1.0, np.sqrt(2)]


# ------------------------------------------------------------------------------ which qualify
STOP_ONLY = ["stagnation_evaluations_100", "stagnation_evaluations", "stagnation_evaluations_1000",
             "stagnation_evaluations_3000", "stagnation_15", "stagnation_30", "stagnation_60",
             "relative_tolerance", "relative_tolerance_evaluations"]  # fmt: skip


def test_the_configs_stop_rule_hypotheses_are_replayed(config):
    assert replayable.replayed_hypotheses(config) == [f"discrepancy/{h}" for h in STOP_ONLY]
    # the calibration replays the same stop rules on the held-aside runs
    assert sorted(calibration_spec(config)["stop_rules"]) == sorted(STOP_ONLY)


def _with(config, entry, protocol=None, runs=None) -> dict:
    raw = copy.deepcopy(config)
    raw["discrepancy"]["hypotheses"] = {"h": entry}
    raw["protocol"].update(protocol or {})
    if runs is not None:
        raw["discrepancy"].update(runs=runs, runs_per_shard=runs)
    return _validated(raw)


@pytest.mark.parametrize(("entry", "protocol", "expected"), [
    ({"stagnation": 299}, None, True),
    ({"stagnation": 300, "tolerance": 0.01}, None, True),
    ({"stagnation_unit": "evaluations", "stagnation": 9000, "solvers": ["PSO"]}, None, True),
    # GA proposes m = 28 per iteration: ceil(9000 / 28) = 322 iterations > 300
    ({"stagnation_unit": "evaluations", "stagnation": 9000, "solvers": ["GA"]}, None, False),
    ({"stagnation_unit": "evaluations", "stagnation": 9000}, None, False),
    ({"stagnation": 301}, None, False),
    ({"stagnation": None}, None, False),
    ({"stagnation": 30, "max_iterations": 400}, None, False),  # schedules follow T_max
    ({"stagnation": 30, "max_iterations": 600}, None, False),
    ({"stagnation": 30, "population": 20}, None, False),
    ({"stagnation": 30, "objective": {"penalty": "smooth", "eta": 1.0e-3}}, None, False),
    ({"stagnation": 30, "solvers": ["GA"], "hyperparameters": {"GA": {"scheme": "matlab"}}},
     None, False),
    # tuned hyperparameters: m is unknown before tuning, bounded by 1
    ({"stagnation_unit": "evaluations", "stagnation": 300}, {"hyperparameters": "tuned"}, True),
    ({"stagnation_unit": "evaluations", "stagnation": 3000}, {"hyperparameters": "tuned"}, False),
])  # fmt: skip
def test_replayable_stop_rules(config, entry, protocol, expected):
    cfg = _with(config, entry, protocol)
    assert replayable.stop_rule_replayable(cfg, "discrepancy/h") is expected
    assert replayable.replayed_hypotheses(cfg) == (["discrepancy/h"] if expected else [])


def test_a_combination_replays_only_if_its_singles_change_only_the_stop_rule(config):
    names = replayable.replayed_hypotheses(config)
    assert "discrepancy/combined_best" not in names  # relative tolerance + smooth penalty
    raw = copy.deepcopy(config)
    raw["discrepancy"]["hypotheses"]["both_stops"] = {
        "combines": ["stagnation_evaluations", "relative_tolerance"]}  # fmt: skip
    assert replayable.replayable(_validated(raw), "discrepancy/both_stops")


def test_more_runs_than_the_paper_study_has_are_run(config):
    cfg = _with(config, {"stagnation": 30}, runs=2000)
    assert replayable.stop_rule_replayable(cfg, "discrepancy/h")
    assert not replayable.replayable(cfg, "discrepancy/h")
    with pytest.raises(ValueError, match="'discrepancy/h' cannot be replayed"):
        replayable.replay_spec(cfg, "h")


@pytest.mark.parametrize(("solver", "hp", "m"), [("PSO", {}, 10), ("GWO", {}, 10),
                                                  ("GA", {}, 8), ("GA", {"elites": 4}, 6),
                                                  ("JADE", {}, 10), ("ALO", {}, 10)])  # fmt: skip
def test_candidates_per_iteration_is_what_a_run_evaluates(solver, hp, m):
    from ikbench.solvers import Budget, get_solver
    from ikbench.solvers.base import FunctionProblem

    method = get_solver(solver)
    budget = Budget(population=10, max_iterations=3, stagnation=None)
    problem = FunctionProblem(lambda x: np.sum(x * x, axis=1), [-1.0] * 3, [1.0] * 3)
    result = method.solve(problem, hp, budget, 0)
    assert np.diff(result.evaluations_curve).tolist() == [m] * 3
    assert method.candidates_per_iteration(method.resolve(hp), budget) == m


def test_a_replayed_hypothesis_window_changes_only_its_replay_spec(small):
    """The replay job's spec holds the hypothesis' stop rule (a new window reruns the replay),
    and the paper study's Monte Carlo spec does not depend on it."""
    wildcards = {"replayed": "results/discrepancy/window_5"}
    shard = {"root": "results", "solver": "GA", "block": BLOCK, "shard": "0000"}
    raw = copy.deepcopy(small)
    raw["discrepancy"]["hypotheses"]["window_5"]["stagnation"] = 7
    edited = _validated(raw)
    before, after = (job_spec(c, "discrepancy_replay", wildcards) for c in (small, edited))
    assert {k for k in before if before[k] != after[k]} == {"stagnation"}
    assert job_spec(small, "montecarlo", shard) == job_spec(edited, "montecarlo", shard)
