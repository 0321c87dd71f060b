"""The discrepancy stage: effective budget from curves, the match statistic, hypotheses."""

from __future__ import annotations

import math

import numpy as np
import pandas as pd
import pytest

from ikbench.discrepancy import budget as db
from ikbench.discrepancy import score as ds


# ---------------------------------------------------------------------------- match statistic
def test_expected_minimum_by_hand():
    # 3 values, 2 draws: P(min = 1) = 1 - (2/3)^2 = 5/9, P(min = 2) = (2/3)^2 - (1/3)^2 = 3/9,
    # P(min = 4) = 1/9  ->  E = (5 + 6 + 4) / 9.
    assert ds.expected_minimum([4.0, 1.0, 2.0], 2) == pytest.approx(15 / 9)
    assert ds.expected_minimum([4.0, 1.0, 2.0], 1) == pytest.approx(7 / 3)  # k = 1: the mean
    assert ds.expected_minimum([4.0, 1.0, 2.0], 10_000) == pytest.approx(1.0)  # -> the minimum


def test_expected_minimum_matches_resampling():
    rng = np.random.default_rng(3)
    x = rng.exponential(size=50)
    draws = rng.choice(x, size=(20_000, 7)).min(axis=1)
    assert ds.expected_minimum(x, 7) == pytest.approx(draws.mean(), rel=0.02)


def test_expected_minimum_columns_and_bad_k():
    values = np.array([[1.0, 10.0], [3.0, 30.0]])
    np.testing.assert_allclose(ds.expected_minimum(values, 1, axis=0), [2.0, 20.0])
    with pytest.raises(ValueError, match="k must be an integer"):
        ds.expected_minimum(values, 0)


def test_cell_scores_by_hand():
    paper = pd.DataFrame({"solver": ["A", "B"], "pose": ["p", "p"], "mean": [0.4, 0.2],
                          "std": [0.1, 0.1], "best": [0.1, 0.05]})  # fmt: skip
    # A: mean x2, std /2, best equal -> (ln 2 + ln 2 + 0) / 3; B: best 1e-16 < floor -> not
    # compared, mean equal, std x e -> (0 + 1) / 2.
    ours = pd.DataFrame({"solver": ["A", "B"], "pose": ["p", "p"], "mean": [0.8, 0.2],
                         "std": [0.05, 0.1 * math.e], "best": [0.1, 1e-16]})  # fmt: skip
    table = ds.cell_scores(ours, paper, best_floor=1e-3).set_index("solver")
    assert table.loc["A", "mismatch"] == pytest.approx(2 * math.log(2) / 3)
    assert table.loc["A", "log_mean"] == pytest.approx(math.log(2))
    assert table.loc["A", "log_std"] == pytest.approx(-math.log(2))
    assert table.loc["B", "mismatch"] == pytest.approx(0.5)
    assert np.isnan(table.loc["B", "log_best"])


def test_log_ratio_rejects_a_non_positive_paper_value():
    with pytest.raises(ValueError, match="must be > 0"):
        ds.log_ratio(1.0, 0.0)


def test_rank_agreement_and_verdicts_by_hand():
    paper = {"GA": 1.6, "GWO": 2.3, "PSO": 3.1, "JADE": 3.6, "ALO": 4.3}
    assert ds.rank_agreement(paper, paper) == pytest.approx(1.0)
    reversed_ = {s: -r for s, r in paper.items()}
    assert ds.rank_agreement(reversed_, paper) == pytest.approx(-1.0)
    # one swap of neighbours among 5: (9 concordant - 1 discordant) / 10
    swapped = dict(paper, GA=2.4)
    assert ds.rank_agreement(swapped, paper) == pytest.approx(0.8)
    assert ds.verdict_agreement({"a": "rejected", "b": "rejected"},
                                {"a": "rejected", "b": "not rejected", "c": "x"}) == (1, 2)


# ---------------------------------------------------------------------------- effective budget
def _synthetic_cell(rng, runs=400, t_max=60, population=30, per_iteration=30, stop_some=True):
    """Decreasing best-so-far curves of known shape; some runs stop early (shorter lists)."""
    scale = rng.lognormal(mean=0.0, sigma=0.4, size=runs)
    rate = rng.uniform(0.05, 0.15, size=runs)
    t = np.arange(t_max + 1)
    values = scale[:, None] * np.exp(-rate[:, None] * t[None, :])
    evaluations = population + per_iteration * t
    stops = rng.integers(t_max // 2, t_max + 1, size=runs) if stop_some else np.full(runs, t_max)
    frame = pd.DataFrame(
        {"run": np.arange(runs),
         "best_f_pose": [values[r, : stops[r] + 1] for r in range(runs)],
         "evaluations": [evaluations[: stops[r] + 1] for r in range(runs)]}
    )  # fmt: skip
    return frame


def _paper_at(frame, t, best_of):
    values, _ = db.padded_curves(frame)
    column = values[:, t]
    return {"mean": column.mean(), "std": column.std(ddof=1),
            "best": float(ds.expected_minimum(column, best_of))}  # fmt: skip


@pytest.mark.parametrize("true_t", [0, 7, 23, 45, 60])
def test_cell_budget_recovers_the_true_truncation(true_t):
    frame = _synthetic_cell(np.random.default_rng(true_t))
    values, evaluations = db.padded_curves(frame)
    paper = _paper_at(frame, true_t, best_of=1000)
    match = db.cell_budget(values, evaluations, paper, best_of=1000, best_floor=1e-3)
    assert match["iteration"] == true_t
    assert match["evaluations"] == 30 + 30 * true_t
    assert match["mismatch"] == pytest.approx(0.0, abs=1e-12)


def test_padded_curves_extends_stopped_runs():
    frame = pd.DataFrame({"run": [0, 1], "best_f_pose": [[3.0, 2.0], [5.0, 4.0, 1.0]],
                          "evaluations": [[10, 20], [10, 20, 30]]})  # fmt: skip
    values, evaluations = db.padded_curves(frame)
    np.testing.assert_array_equal(values, [[3.0, 2.0, 2.0], [5.0, 4.0, 1.0]])
    np.testing.assert_array_equal(evaluations, [10, 20, 30])


def _cells(true_ts, per_iteration):
    rows, paper = [], []
    for i, ((solver, pose), t) in enumerate(true_ts.items()):
        frame = _synthetic_cell(np.random.default_rng(100 + i),
                                per_iteration=per_iteration[solver], stop_some=False)
        frame["solver"], frame["pose"] = solver, pose
        rows.append(frame)
        paper.append({"solver": solver, "pose": pose, **_paper_at(frame, t, 1000)})
    curves = pd.concat(rows, ignore_index=True)
    return db.curve_cells(curves), pd.DataFrame(paper)


def test_solver_and_common_budgets_recover_shared_budgets():
    # Solver A: 30 evaluations per iteration, true t 20 on both poses (630 evaluations);
    # solver B: 28 per iteration (GA with 2 elites), t 10 (310 evaluations).
    truth = {("A", "p"): 20, ("A", "q"): 20, ("B", "p"): 10, ("B", "q"): 10}
    cells, paper = _cells(truth, {"A": 30, "B": 28})
    per_solver = db.solver_budgets(cells, paper, 1000, 1e-3).set_index("solver")
    assert per_solver.loc["A", "evaluations"] == 630
    assert per_solver.loc["B", "evaluations"] == 310
    assert per_solver["mismatch"].max() == pytest.approx(0.0, abs=1e-12)
    table = db.budget_table(cells, paper, 1000, 1e-3)
    assert sorted(table["iteration"]) == [10, 10, 20, 20]
    # No single budget fits both solvers: the common one leaves a positive mismatch.
    common = db.common_budget(cells, paper, 1000, 1e-3)
    assert common["mismatch"] > 0.01
    truth_same = {("A", "p"): 12, ("B", "p"): 12}
    cells, paper = _cells(truth_same, {"A": 30, "B": 30})
    common = db.common_budget(cells, paper, 1000, 1e-3)
    assert common == {"evaluations": 30 + 30 * 12, "mismatch": pytest.approx(0.0, abs=1e-12)}
