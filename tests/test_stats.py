"""Tests of ikbench.statistics: hand-worked cases and direct scipy/statsmodels cross-checks."""

from __future__ import annotations

from itertools import combinations

import numpy as np
import pandas as pd
import pytest
from scipy import stats
from statsmodels.stats.diagnostic import normal_ad
from statsmodels.stats.multitest import multipletests

from ikbench.statistics.descriptive import ecdf_to_target, summary
from ikbench.statistics.diagnostics import levene, normality, normality_verdict
from ikbench.statistics.ranks import (
    friedman,
    friedman_statistic,
    holm,
    mean_ranks,
    nemenyi_cd,
    p_matrix,
    significant_pair_counts,
    wilcoxon_holm,
)
from ikbench.statistics.study_tables import compute_all, write_all
from ikbench.statistics.table_names import STATS_TABLES

pytestmark = pytest.mark.filterwarnings("error")  # no warning may escape the stats functions


def make_runs(
    columns: dict[str, list[float]],
    metric: str = "f_pose",
    pose: str = "home",
    study: str = "paper",
) -> pd.DataFrame:
    """A runs table with one solver per key; run i is the i-th value (None: no row for it)."""
    rows = []
    for solver, values in columns.items():
        for run, value in enumerate(values):
            if value is None:
                continue
            rows.append(
                {
                    "study": study,
                    "solver": solver,
                    "pose": pose,
                    "run": run,
                    "f_pose": 1.0,
                    "time_s": 1.0,
                    "position_mm": 0.0,
                    "rotation_deg": 0.0,
                    "evaluations": 100,
                    "sigma_min": 0.1,
                    metric: value,
                }
            )
    return pd.DataFrame(rows)


def random_runs(n_runs: int = 40, seed: int = 0) -> pd.DataFrame:
    """Three poses x four solvers with different location and spread, paired by run."""
    rng = np.random.default_rng(seed)
    frames = []
    for pose in ("home", "industrial_painting", "near_singular"):
        columns = {f"S{j}": list(rng.gamma(2.0 + j, 0.1 * (j + 1), n_runs)) for j in range(4)}
        frame = make_runs(columns, pose=pose)
        solver_index = frame["solver"].str[1:].astype(int)
        frame["time_s"] = rng.lognormal(0.0, 0.5, len(frame)) * (1 + solver_index)
        frames.append(frame)
    return pd.concat(frames, ignore_index=True)


def only(frame: pd.DataFrame, **where) -> pd.Series:
    """The single row of frame matching column == value for every keyword."""
    mask = np.ones(len(frame), dtype=bool)
    for column, value in where.items():
        mask &= frame[column].to_numpy() == value
    assert mask.sum() == 1, f"{mask.sum()} rows match {where}"
    return frame[mask].iloc[0]


# ---------------------------------------------------------------------------------------------
# summary and ECDF


def test_summary_hand_values_and_success_boundary():
    runs = make_runs({"A": [0.3, 0.1, 0.2], "B": [1.0, 3.0, 2.0]})
    runs["time_s"] = [1.0, 2.0, 3.0, 10.0, 10.0, 10.0]
    runs["evaluations"] = [10, 20, 60, 5, 5, 5]
    runs["position_mm"] = [1.0, 0.5, 2.0, 0.1, 0.1, 0.1]  # 1.0 is exactly at the threshold
    runs["rotation_deg"] = [0.2, 1.5, 0.1, 1.0, 1.0, 1.0000001]
    table = summary(runs, success_mm=1.0, success_deg=1.0)
    a, b = only(table, solver="A"), only(table, solver="B")
    assert list(table["solver"]) == ["A", "B"]
    assert a["n"] == 3 and a["best"] == 0.1 and a["median"] == 0.2
    assert a["mean"] == pytest.approx(0.2)
    assert a["std"] == pytest.approx(0.1)  # sqrt(((0.1)^2 + 0 + (0.1)^2) / 2)
    assert a["time_mean"] == pytest.approx(2.0) and a["time_std"] == pytest.approx(1.0)
    assert a["evaluations_mean"] == pytest.approx(30.0)
    assert a["success_rate"] == pytest.approx(1 / 3)  # only run 0 is within both thresholds
    assert b["success_rate"] == pytest.approx(2 / 3)
    assert b["time_std"] == 0.0 and b["flag"] == "ok"


def test_summary_single_run_has_nan_std_and_flag():
    table = summary(make_runs({"A": [0.5]}))
    row = only(table, solver="A")
    assert row["n"] == 1 and row["best"] == 0.5 and np.isnan(row["std"])
    assert row["flag"] == "too_few"


def test_ecdf_to_target_steps_count_never_reached_runs():
    x, fraction = ecdf_to_target(np.array([3.0, np.inf, 1.0, 3.0, 2.0]))
    np.testing.assert_array_equal(x, [1.0, 2.0, 3.0])
    np.testing.assert_allclose(fraction, [0.2, 0.4, 0.8])


def test_ecdf_to_target_degenerate_inputs():
    x, fraction = ecdf_to_target(np.array([np.inf, np.inf]))
    assert x.size == 0 and fraction.size == 0
    x, fraction = ecdf_to_target(np.array([]))
    assert x.size == 0 and fraction.size == 0
    with pytest.raises(ValueError, match="NaN"):
        ecdf_to_target(np.array([1.0, np.nan]))


# ---------------------------------------------------------------------------------------------
# normality and Levene


def test_normality_matches_scipy_and_statsmodels():
    runs = random_runs(n_runs=60)
    table = normality(runs, alpha=0.05)
    assert len(table) == 12
    for _, row in table.iterrows():
        x = runs[(runs.pose == row.pose) & (runs.solver == row.solver)]["f_pose"].to_numpy()
        w, p_sw = stats.shapiro(x)
        a2, p_ad = normal_ad(x)
        assert row["n"] == 60
        assert row["shapiro_W"] == pytest.approx(w, rel=1e-12)
        assert row["shapiro_p"] == pytest.approx(p_sw, rel=1e-12)
        assert row["ad_stat"] == pytest.approx(a2, rel=1e-12)
        assert row["ad_p"] == pytest.approx(p_ad, rel=1e-12)
        expected = "rejected" if min(p_sw, p_ad) < 0.05 else "not rejected"
        assert row["verdict"] == expected and row["flag"] == "ok"


def test_normality_verdict_rejects_when_either_test_rejects():
    rng = np.random.default_rng(3)
    runs = make_runs({"A": list(rng.exponential(1.0, 25))})
    x = runs["f_pose"].to_numpy()
    p_sw, p_ad = stats.shapiro(x).pvalue, normal_ad(x)[1]
    assert p_sw != p_ad
    between = (p_sw + p_ad) / 2  # one p below, one above this alpha
    assert only(normality(runs, alpha=between), solver="A")["verdict"] == "rejected"
    below_both = min(p_sw, p_ad) / 2
    assert only(normality(runs, alpha=below_both), solver="A")["verdict"] == "not rejected"


# The paper's Table 5 (Shapiro-Wilk p, Anderson-Darling p, verdict at 0.05); "<1e-300" as 0.
PAPER_TABLE_5 = [
    (2.19e-7, 3.18e-5, "rejected"), (1.42e-5, 3.97e-5, "rejected"),
    (1.76e-2, 4.48e-2, "rejected"), (2.61e-10, 4.42e-14, "rejected"),
    (2.03e-9, 4.35e-7, "rejected"), (2.55e-11, 9.89e-15, "rejected"),
    (7.00e-2, 5.90e-2, "not rejected"), (1.13e-1, 3.06e-1, "not rejected"),
    (2.58e-16, 6.39e-24, "rejected"), (3.44e-3, 3.78e-4, "rejected"),
    (3.46e-10, 1.19e-12, "rejected"), (2.33e-5, 1.54e-5, "rejected"),
    (1.72e-1, 7.35e-1, "not rejected"), (2.46e-18, 0.0, "rejected"),
    (7.32e-3, 3.61e-3, "rejected"),
]  # fmt: skip


@pytest.mark.parametrize(("shapiro_p", "ad_p", "verdict"), PAPER_TABLE_5)
def test_normality_verdict_reproduces_paper_table_5(shapiro_p, ad_p, verdict):
    assert normality_verdict(shapiro_p, ad_p, 0.05) == verdict


def test_normality_degenerate_samples_are_flagged_not_warned():
    runs = make_runs(
        {
            "const": [0.2] * 10,
            "two": [0.1, 0.3],
            "nan": [0.1, np.nan, np.inf, 0.4],
            "ok": [0.1, 0.5, 0.2, 0.9, 0.4],
        }
    )
    table = normality(runs)
    const, two, nan = (
        only(table, solver="const"),
        only(table, solver="two"),
        only(table, solver="nan"),
    )
    assert const["flag"] == "constant" and const["n"] == 10
    assert two["flag"] == "too_few" and two["n"] == 2
    assert nan["flag"] == "too_few" and nan["n"] == 2  # NaN and inf are not counted
    for row in (const, two, nan):
        assert np.isnan([row["shapiro_W"], row["shapiro_p"], row["ad_stat"], row["ad_p"]]).all()
        assert row["verdict"] == "undetermined"
    assert only(table, solver="ok")["flag"] == "ok"


def test_levene_matches_scipy_per_pose():
    runs = random_runs(n_runs=50)
    table = levene(runs)
    assert list(table["pose"]) == ["home", "industrial_painting", "near_singular"]
    for _, row in table.iterrows():
        pose = runs[runs.pose == row.pose]
        samples = [pose[pose.solver == s]["f_pose"].to_numpy() for s in ("S0", "S1", "S2", "S3")]
        expected = stats.levene(*samples, center="median")
        assert row["k"] == 4 and row["n"] == 200 and row["flag"] == "ok"
        assert row["statistic"] == pytest.approx(expected.statistic, rel=1e-12)
        assert row["p"] == pytest.approx(expected.pvalue, rel=1e-12)
        assert row["verdict"] == ("rejected" if expected.pvalue < 0.05 else "not rejected")


def test_levene_keeps_underflowed_p_as_zero():
    rng = np.random.default_rng(1)
    tight, wide = rng.normal(0, 1e-3, 2000), rng.normal(0, 1, 2000)
    runs = make_runs({"tight": list(tight), "wide": list(wide)})
    row = only(levene(runs), pose="home")
    assert row["p"] == 0.0 and row["flag"] == "ok" and row["verdict"] == "rejected"
    assert row["statistic"] > 1000


def test_levene_degenerate_cases():
    single = only(levene(make_runs({"A": [0.1, 0.2, 0.3]})), pose="home")
    assert single["flag"] == "single_solver" and single["k"] == 1 and np.isnan(single["p"])
    constant = only(levene(make_runs({"A": [0.1] * 4, "B": [0.7] * 4})), pose="home")
    assert constant["flag"] == "constant" and np.isnan(constant["statistic"])
    assert constant["verdict"] == "undetermined"
    tiny = only(levene(make_runs({"A": [0.1], "B": [0.7]})), pose="home")
    assert tiny["flag"] == "too_few" and tiny["n"] == 2


# ---------------------------------------------------------------------------------------------
# Friedman, mean ranks, Nemenyi


# 4 blocks (runs) x 3 solvers, ranked by hand (rank 1 = lowest):
#   run 0: A 0.10 (1)  B 0.30 (3)  C 0.20 (2)
#   run 1: A 0.20 (1)  B 0.40 (2)  C 0.50 (3)
#   run 2: A 0.10 (1.5) B 0.10 (1.5) C 0.90 (3)    <- tie
#   run 3: A 0.30 (2)  B 0.60 (3)  C 0.10 (1)
HAND_TABLE = {"A": [0.1, 0.2, 0.1, 0.3], "B": [0.3, 0.4, 0.1, 0.6], "C": [0.2, 0.5, 0.9, 0.1]}
HAND_RANK_SUMS = {"A": 5.5, "B": 9.5, "C": 9.0}


def textbook_friedman_chi2(rank_sums: list[float], n: int, k: int, tie_term: float) -> float:
    """12/(n k (k+1)) sum R_j^2 - 3 n (k+1), divided by 1 - sum(t^3 - t)/(n k (k^2 - 1))."""
    uncorrected = 12.0 / (n * k * (k + 1)) * sum(r * r for r in rank_sums) - 3.0 * n * (k + 1)
    return uncorrected / (1.0 - tie_term / (n * k * (k * k - 1)))


def test_friedman_hand_worked_4x3_with_a_tie():
    runs = make_runs(HAND_TABLE)
    row = only(friedman(runs, alpha=0.05), pose="home")
    # one tie of size 2: t^3 - t = 6; uncorrected 12/48 * 201.5 - 48 = 2.375; / (1 - 6/96)
    expected = textbook_friedman_chi2(list(HAND_RANK_SUMS.values()), n=4, k=3, tie_term=6.0)
    assert expected == pytest.approx(2.375 / (1 - 6 / 96))
    assert row["chi2"] == pytest.approx(expected, rel=1e-12)
    scipy_result = stats.friedmanchisquare(*np.array(list(HAND_TABLE.values())))
    assert row["chi2"] == pytest.approx(scipy_result.statistic, rel=1e-12)
    assert row["p"] == pytest.approx(stats.chi2.sf(expected, 2), rel=1e-12)
    assert row["p"] == pytest.approx(scipy_result.pvalue, rel=1e-12)
    assert row["df"] == 2 and row["k"] == 3 and row["n_blocks"] == 4
    assert row["n_blocks_dropped"] == 0
    assert row["kendall_w"] == pytest.approx(expected / (4 * 2), rel=1e-12)
    assert not row["significant"] and row["flag"] == "ok"


def test_mean_ranks_hand_worked():
    ranks = mean_ranks(make_runs(HAND_TABLE))
    for solver, rank_sum in HAND_RANK_SUMS.items():
        row = only(ranks, solver=solver)
        assert row["mean_rank"] == pytest.approx(rank_sum / 4) and row["n_blocks"] == 4


def test_friedman_two_solvers_equals_sign_test_formula():
    # k = 2 without ties: chi2 = (wins - losses)^2 / N; scipy's friedmanchisquare refuses k = 2.
    a = [0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7]
    b = [0.2, 0.3, 0.4, 0.5, 0.6, 0.0, 0.0]  # a lower in 5 runs, higher in 2
    chi2, p = friedman_statistic(np.column_stack([a, b]))
    assert chi2 == pytest.approx((5 - 2) ** 2 / 7, rel=1e-12)
    assert p == pytest.approx(stats.chi2.sf(9 / 7, 1), rel=1e-12)


def test_friedman_drops_incomplete_blocks_with_exact_counts():
    table = {
        "A": [0.1, 0.2, 0.1, 0.3, 0.5, 0.6],
        "B": [0.3, 0.4, 0.1, 0.6, np.nan, 0.1],
        "C": [0.2, 0.5, 0.9, 0.1, 0.2, None],
    }
    # run 4: B is NaN; run 5: C has no row -> 2 dropped, runs 0-3 are the hand table
    runs = make_runs(table)
    row = only(friedman(runs), pose="home")
    assert row["n_blocks"] == 4 and row["n_blocks_dropped"] == 2
    hand = only(friedman(make_runs(HAND_TABLE)), pose="home")
    assert row["chi2"] == pytest.approx(hand["chi2"], rel=1e-12)
    ranks = mean_ranks(runs)
    assert only(ranks, solver="A")["mean_rank"] == pytest.approx(5.5 / 4)
    pairs = wilcoxon_holm(runs)
    assert (pairs["n_blocks"] == 4).all()


def test_friedman_cross_checks_scipy_on_random_paired_runs():
    runs = random_runs(n_runs=80)
    table = friedman(runs, metric="time_s")
    for _, row in table.iterrows():
        pose = runs[runs.pose == row.pose]
        columns = [
            pose[pose.solver == s].sort_values("run")["time_s"].to_numpy()
            for s in ("S0", "S1", "S2", "S3")
        ]
        expected = stats.friedmanchisquare(*columns)
        assert row["chi2"] == pytest.approx(expected.statistic, rel=1e-10)
        assert row["p"] == pytest.approx(expected.pvalue, rel=1e-8)
        assert row["metric"] == "time_s" and row["n_blocks"] == 80
        ranks = mean_ranks(runs, metric="time_s")
        expected_ranks = stats.rankdata(np.column_stack(columns), axis=1).mean(axis=0)
        got = ranks[ranks.pose == row.pose]["mean_rank"].to_numpy()
        np.testing.assert_allclose(got, expected_ranks, rtol=1e-12)


def test_friedman_perfect_agreement_underflows_to_zero_p():
    n, k = 1000, 5
    runs = make_runs({f"S{j}": [float(j) + 0.001 * i for i in range(n)] for j in range(k)})
    row = only(friedman(runs), pose="home")
    assert row["chi2"] == pytest.approx(n * (k - 1), rel=1e-12)  # maximum chi2 = N (k - 1)
    assert row["kendall_w"] == pytest.approx(1.0, rel=1e-12)
    assert row["p"] == 0.0 and row["significant"] and row["flag"] == "ok"


def test_nemenyi_critical_difference_matches_demsar():
    for n_blocks in (10, 1000):
        assert nemenyi_cd(5, n_blocks, 0.05) == pytest.approx(
            2.728 * np.sqrt(5 * 6 / (6 * n_blocks)), rel=2e-4
        )
    # k = 2: the range of two standard normals over sqrt(2) is |Z|, so q = z_{0.975}
    assert nemenyi_cd(2, 30, 0.05) == pytest.approx(
        stats.norm.ppf(0.975) * np.sqrt(2 * 3 / (6 * 30)), rel=1e-6
    )
    assert np.isnan(nemenyi_cd(1, 30)) and np.isnan(nemenyi_cd(5, 0))
    row = only(friedman(make_runs(HAND_TABLE)), pose="home")
    assert row["nemenyi_cd"] == pytest.approx(nemenyi_cd(3, 4, 0.05))


def test_friedman_degenerate_inputs_are_flagged():
    tied = make_runs({"A": [0.5, 0.2, 0.7], "B": [0.5, 0.2, 0.7], "C": [0.5, 0.2, 0.7]})
    row = only(friedman(tied), pose="home")
    assert row["flag"] == "all_tied" and np.isnan(row["chi2"]) and np.isnan(row["p"])
    assert np.isnan(row["kendall_w"]) and not row["significant"]
    np.testing.assert_allclose(mean_ranks(tied)["mean_rank"], [2.0, 2.0, 2.0])

    one_block = only(friedman(make_runs({"A": [0.1], "B": [0.2], "C": [0.3]})), pose="home")
    assert one_block["flag"] == "too_few_blocks" and np.isnan(one_block["chi2"])
    assert one_block["n_blocks"] == 1

    single = only(friedman(make_runs({"A": [0.1, 0.2, 0.3]})), pose="home")
    assert single["flag"] == "single_solver" and single["k"] == 1 and np.isnan(single["chi2"])
    np.testing.assert_allclose(mean_ranks(make_runs({"A": [0.1, 0.2]}))["mean_rank"], [1.0])

    no_block = make_runs({"A": [0.1, None], "B": [None, 0.2]})
    assert only(friedman(no_block), pose="home")["n_blocks_dropped"] == 2
    assert mean_ranks(no_block)["mean_rank"].isna().all()


def test_duplicate_runs_are_rejected():
    runs = make_runs(HAND_TABLE)
    with pytest.raises(ValueError, match="duplicate"):
        friedman(pd.concat([runs, runs.iloc[[0]]], ignore_index=True))


def test_studies_and_categorical_solver_order_are_respected():
    first = make_runs(HAND_TABLE, study="paper")
    second = make_runs(
        {"A": [0.9, 0.8, 0.7, 0.6], "B": [0.1, 0.2, 0.3, 0.4], "C": [0.5, 0.5, 0.5, 0.5]},
        study="hybrids",
    )
    runs = pd.concat([first, second], ignore_index=True)
    runs["solver"] = pd.Categorical(runs["solver"], categories=["C", "B", "A", "unused"])
    table = friedman(runs)
    assert list(table["study"]) == ["hybrids", "paper"] and (table["pose"] == "home").all()
    hybrids = mean_ranks(runs).query("study == 'hybrids'")
    assert list(hybrids["solver"]) == ["C", "B", "A"]
    np.testing.assert_allclose(hybrids["mean_rank"], [2.0, 1.0, 3.0])
    assert only(table, study="paper")["chi2"] == pytest.approx(
        only(friedman(first), pose="home")["chi2"]
    )


# ---------------------------------------------------------------------------------------------
# Wilcoxon + Holm


def hand_holm(p_values: list[float]) -> list[float]:
    """Sorted p times (m - i) for i = 0..m-1, cumulative maximum, clipped at 1, unsorted back."""
    m = len(p_values)
    order = sorted(range(m), key=lambda i: p_values[i])
    adjusted, running = [0.0] * m, 0.0
    for position, index in enumerate(order):
        running = max(running, p_values[index] * (m - position))
        adjusted[index] = min(running, 1.0)
    return adjusted


def test_holm_hand_computation_and_not_holm_sidak():
    p = [0.01, 0.04, 0.03, 0.5]
    # sorted 0.01*4 = 0.04, 0.03*3 = 0.09, 0.04*2 = 0.08 -> 0.09 (cummax), 0.5*1 = 0.5
    adjusted, reject = holm(np.array(p), alpha=0.05)
    np.testing.assert_allclose(adjusted, [0.04, 0.09, 0.09, 0.5], rtol=1e-12)
    np.testing.assert_allclose(adjusted, hand_holm(p), rtol=1e-12)
    np.testing.assert_array_equal(reject, [True, False, False, False])
    holm_sidak = multipletests(p, alpha=0.05)[1]  # statsmodels' default method 'hs'
    assert abs(holm_sidak[0] - adjusted[0]) > 1e-4
    clipped, _ = holm(np.array([0.4, 0.45, 0.9]))
    np.testing.assert_array_equal(clipped, [1.0, 1.0, 1.0])


@pytest.mark.parametrize("seed", range(6))
def test_holm_gives_statsmodels_bits(seed):
    """ranks.holm is statsmodels' multipletests(method='holm') without its gc.collect(): the
    same adjusted p-values and decisions, bit for bit, on families with ties, ones, values on
    both sides of alpha / (m - i) and p-values at the boundary itself."""
    rng = np.random.default_rng(seed)
    m = int(rng.integers(1, 40))
    p = rng.choice([rng.uniform(0, 0.2, m), rng.uniform(0, 1, m), 10.0 ** -rng.uniform(1, 8, m)])
    p[rng.integers(0, m, m // 3)] = p[0]  # ties
    p[rng.integers(0, m, m // 5)] = 1.0
    p[rng.integers(0, m)] = 0.05 / m  # on the first step's boundary
    for alpha in (0.05, 0.01, 0.2):
        want_reject, want_adjusted, _, _ = multipletests(p, alpha=alpha, method="holm")
        adjusted, reject = holm(p, alpha=alpha)
        np.testing.assert_array_equal(adjusted, want_adjusted)
        np.testing.assert_array_equal(reject, want_reject)


def test_holm_leaves_nan_out_of_the_family():
    adjusted, reject = holm(np.array([0.01, np.nan, 0.02]), alpha=0.05)
    np.testing.assert_allclose(adjusted[[0, 2]], hand_holm([0.01, 0.02]), rtol=1e-12)
    assert np.isnan(adjusted[1]) and not reject[1] and reject[0] and reject[2]
    empty, none = holm(np.array([]))
    assert empty.size == 0 and none.size == 0


def test_wilcoxon_holm_matches_scipy_and_hand_holm():
    runs = random_runs(n_runs=30)
    pairs = wilcoxon_holm(runs, alpha=0.05)
    assert len(pairs) == 3 * 6
    for pose, family in pairs.groupby("pose"):
        rows = runs[runs.pose == pose]
        columns = {
            s: rows[rows.solver == s].sort_values("run")["f_pose"].to_numpy()
            for s in ("S0", "S1", "S2", "S3")
        }
        expected_p = []
        for (a, b), (_, row) in zip(combinations(columns, 2), family.iterrows(), strict=True):
            assert (row["solver_a"], row["solver_b"]) == (a, b)
            expected = stats.wilcoxon(columns[a], columns[b], zero_method="wilcox")
            assert row["statistic"] == pytest.approx(expected.statistic)
            assert row["p_raw"] == pytest.approx(expected.pvalue, rel=1e-12)
            assert row["median_diff"] == pytest.approx(np.median(columns[a] - columns[b]))
            expected_p.append(expected.pvalue)
        np.testing.assert_allclose(family["p_holm"], hand_holm(expected_p), rtol=1e-12)
        np.testing.assert_array_equal(
            family["significant"], np.array(hand_holm(expected_p)) <= 0.05
        )


def test_wilcoxon_zero_method_is_passed_through():
    a = [0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1.0]
    b = [0.1, 0.2, 0.3, 0.35, 0.45, 0.5, 0.65, 0.9, 0.7, 0.6]  # three zero differences
    runs = make_runs({"A": a, "B": b})
    p_values = {}
    for zero_method in ("wilcox", "pratt", "zsplit"):
        row = only(wilcoxon_holm(runs, zero_method=zero_method), pose="home")
        expected = stats.wilcoxon(a, b, zero_method=zero_method)
        assert row["p_raw"] == pytest.approx(expected.pvalue, rel=1e-12)
        assert row["zero_method"] == zero_method
        p_values[zero_method] = row["p_raw"]
    assert p_values["wilcox"] != pytest.approx(p_values["zsplit"])
    with pytest.raises(ValueError, match="zero_method"):
        wilcoxon_holm(runs, zero_method="bogus")


def test_wilcoxon_degenerate_pairs_are_flagged_and_leave_the_family():
    runs = make_runs(
        {
            "A": [0.1, 0.2, 0.3, 0.4, 0.5, 0.6],
            "B": [0.1, 0.2, 0.3, 0.4, 0.5, 0.6],
            "C": [0.9, 0.8, 0.7, 1.6, 1.5, 1.4],
        }
    )
    pairs = wilcoxon_holm(runs)
    tied = only(pairs, solver_a="A", solver_b="B")
    assert tied["flag"] == "all_tied" and np.isnan(tied["p_raw"]) and np.isnan(tied["p_holm"])
    assert not tied["significant"] and tied["median_diff"] == 0.0
    tested = pairs[pairs.flag == "ok"]
    assert len(tested) == 2
    np.testing.assert_allclose(tested["p_holm"], hand_holm(list(tested["p_raw"])), rtol=1e-12)
    counts = only(significant_pair_counts(pairs), pose="home")
    assert (counts["n_pairs"], counts["n_tested"]) == (3, 2)

    one_block = only(wilcoxon_holm(make_runs({"A": [0.1], "B": [0.2]})), pose="home")
    assert one_block["flag"] == "too_few_blocks" and np.isnan(one_block["p_raw"])
    assert wilcoxon_holm(make_runs({"A": [0.1, 0.2]})).empty


def test_p_matrix_and_significant_pair_counts():
    runs = make_runs(
        {
            "A": list(np.arange(12) * 0.1),
            "B": list(np.arange(12) * 0.1 + 5.0),
            "C": list(np.arange(12) * 0.1 + np.r_[0.5, -0.5].repeat(6)),
        }
    )
    pairs = wilcoxon_holm(runs)
    matrix = p_matrix(pairs)
    assert list(matrix.index) == ["A", "B", "C"] and list(matrix.columns) == ["A", "B", "C"]
    assert np.isnan(np.diag(matrix.to_numpy())).all()
    np.testing.assert_array_equal(matrix.to_numpy(), matrix.to_numpy().T)
    assert matrix.loc["C", "A"] == only(pairs, solver_a="A", solver_b="C")["p_holm"]
    raw = p_matrix(pairs, column="p_raw")
    assert raw.loc["B", "A"] == only(pairs, solver_a="A", solver_b="B")["p_raw"]
    counts = only(significant_pair_counts(pairs), pose="home")
    assert counts["n_pairs"] == 3
    assert counts["n_significant"] == int(pairs["significant"].sum())
    assert counts["n_significant"] == 2  # A-B and B-C differ in every run; A-C differences +-0.5
    with pytest.raises(ValueError, match="one"):
        p_matrix(wilcoxon_holm(random_runs(n_runs=10)))


# ---------------------------------------------------------------------------------------------
# compute_all and write_all

EXPECTED_TABLES = {
    "normality",
    "levene",
    "friedman_objective",
    "friedman_time",
    "ranks_objective",
    "ranks_time",
    "wilcoxon_objective",
    "wilcoxon_time",
    "summary",
}


def test_compute_all_tables_and_metrics():
    runs = random_runs(n_runs=25)
    results = compute_all(runs, alpha=0.01, zero_method="pratt")
    assert set(results) == EXPECTED_TABLES and tuple(results) == STATS_TABLES
    for table in results.values():
        assert {"study", "pose"} <= set(table.columns) and len(table) > 0
    assert (results["friedman_time"]["metric"] == "time_s").all()
    assert (results["wilcoxon_objective"]["zero_method"] == "pratt").all()
    pd.testing.assert_frame_equal(results["friedman_time"], friedman(runs, "time_s", 0.01))
    pd.testing.assert_frame_equal(results["ranks_objective"], mean_ranks(runs, "f_pose"))
    assert (results["normality"]["alpha"] == 0.01).all()


def test_compute_all_on_degenerate_runs_does_not_warn():
    runs = make_runs({"A": [0.5] * 4, "B": [0.5] * 4})
    results = compute_all(runs)
    assert only(results["friedman_objective"], pose="home")["flag"] == "all_tied"
    assert only(results["levene"], pose="home")["flag"] == "constant"
    assert set(results["normality"]["flag"]) == {"constant"}


def test_write_all_round_trips_and_leaves_no_temp_files(tmp_path):
    results = compute_all(random_runs(n_runs=12))
    outdir = tmp_path / "stats"
    (outdir).mkdir()
    (outdir / "summary.csv").write_text("stale\n")
    written = write_all(results, outdir)
    assert len(written) == 2 * len(EXPECTED_TABLES)
    digests = [f"{p.name}.sha256" for p in written if p.suffix == ".parquet"]  # their records
    assert sorted(p.name for p in outdir.iterdir()) == sorted([p.name for p in written] + digests)
    for name, table in results.items():
        from_parquet = pd.read_parquet(outdir / f"{name}.parquet")
        pd.testing.assert_frame_equal(from_parquet, table, check_dtype=False)
        from_csv = pd.read_csv(outdir / f"{name}.csv")
        assert list(from_csv.columns) == list(table.columns) and len(from_csv) == len(table)
    summary_csv = pd.read_csv(outdir / "summary.csv")
    np.testing.assert_allclose(summary_csv["mean"], results["summary"]["mean"], rtol=1e-15)
    with pytest.raises(ValueError, match="file stem"):
        write_all({"../escape": results["summary"]}, outdir)
