"""Known-truth calibration of the discrepancy stage (issue 34): the two-sided best test, the
likelihood criterion without the paper's std, the stop-rule replay, the known-truth tables and
the rates of every decision on them. Synthetic curves (tests/discrepancy_synthetic.py) at known
parameters; the replay is checked against real solver runs."""

from __future__ import annotations

import math
from itertools import combinations

import numpy as np
import pandas as pd
import pytest
from scipy import stats as sps

import discrepancy_synthetic as syn
from ikbench.discrepancy import calibration as dc
from ikbench.discrepancy import heldout as dh
from ikbench.discrepancy import likelihood as dl
from ikbench.discrepancy import tail as dt
from ikbench.discrepancy import truths as dtr
from ikbench.discrepancy.verdict_tables import fitted_families
from ikbench.pipeline.rule_specs import any_study

RUNS, REPLICATES, ALPHA = 1000, 60, 0.05
SPEC = {"tables": 3, "budgets": [100, 1500], "seed": 5,
        "stop_rules": {"s5": {"stagnation": 5, "stagnation_unit": "iterations",
                              "tolerance": 0.0, "solvers": list(syn.SOLVERS)}}}  # fmt: skip


# ------------------------------------------------------------------------------- best test
def test_too_high_p_value_is_the_exact_exchangeable_count():
    # n = 4 of ours, m = 3 of theirs: P(J >= j) = P(the j smallest of the 7 are all ours)
    ours = np.array([0.1, 0.2, 0.3, 0.4])
    for best, j in ((0.05, 0), (0.15, 1), (0.25, 2), (0.45, 4)):
        share = np.mean([set(range(j)) <= set(c) for c in combinations(range(7), 4)])
        assert dt.p_too_high(ours, best, 3) == pytest.approx(share)


def test_best_test_rejects_a_best_planted_far_below_our_tail():
    rng = np.random.default_rng(0)
    ours = syn.curves(rng, RUNS, "A")[:, 15]
    tail = dt.fit_tail(ours)
    assert tail.fitted and tail.k == 50
    far = dt.best_test(tail, ours, 0.2 * ours.min(), 0.0, RUNS, ALPHA)
    # the ceiling case: below every run of ours, which the posterior of S^m could never reject
    assert far["best_below_all"] and far["best_too_low"] and not far["best_consistent"]
    # the minimum of 1000 fresh runs of the same solver is consistent (at its level: the
    # share of 40 draws that a two-sided 5 % test rejects stays small)
    fresh = [syn.curves(rng, RUNS, "A")[:, 15].min() for _ in range(40)]
    consistent = [dt.best_test(tail, ours, b, 0.0, RUNS, ALPHA)["best_consistent"] for b in fresh]
    assert np.mean(consistent) >= 0.9
    # a best above our 20 lowest runs is too high for 1000 runs of ours (exact side)
    high = dt.best_test(tail, ours, np.sort(ours)[20], 0.0, RUNS, ALPHA)
    assert high["best_too_high"] and high["p_too_high"] < 1e-5
    # rescaling the runs moves the tail with them
    scaled = tail.scaled(math.log(3.0))
    assert scaled.smallest == pytest.approx(tail.smallest + math.log(3.0))
    for b in fresh[:5]:
        assert (dt.best_test(scaled, 3 * ours, 3 * b, 0.0, RUNS, ALPHA)
                == dt.best_test(tail, ours, b, 0.0, RUNS, ALPHA))  # fmt: skip


def test_too_low_side_has_its_level_where_the_tail_is_the_models():
    # ln U of a uniform U has an exactly exponential lower tail (shape 0): the null of T
    rng = np.random.default_rng(1)
    rejected = []
    for _ in range(300):
        ours, theirs = rng.uniform(size=RUNS), rng.uniform(size=RUNS)
        rejected.append(dt.p_too_low(dt.fit_tail(ours), theirs.min(), RUNS) < ALPHA / 2)
    assert 0.005 <= np.mean(rejected) <= 0.05


def test_tail_shape_is_the_generalized_pareto_fit_on_its_grid():
    rng = np.random.default_rng(2)
    for shape in (0.0, 0.3, 0.5):
        excess = sps.genpareto.rvs(shape, scale=0.7, size=2000, random_state=rng)
        fitted = dt._shape(excess, excess.mean())
        assert abs(fitted - shape) <= 0.1 + 1e-9
    # a negative fitted shape (a lower end at our smallest run) is held at 0
    excess = sps.genpareto.rvs(-0.4, size=500, random_state=rng)
    assert dt._shape(excess, excess.mean()) == 0.0


# ------------------------------------------------------------------------------- criterion
def test_variance_of_ln_mean_from_our_runs_and_aicc_by_hand():
    # cv 0.5, n = 1000 a side, mean 0.2, half unit 5e-4
    v = dl.log_mean_variance(np.array(0.25), np.array(1 / 0.04), 1000, 1000)
    assert v == pytest.approx(0.25 * 2e-3 + 25 * (5e-4) ** 2 / 3)
    assert dl.aicc(10.0, 2, 15) == pytest.approx(10 + 4 + 12 / 12)
    assert math.isnan(dl.aicc(10.0, 14, 15))
    assert dl.chosen({"a": 3.0, "b": math.nan, "c": 1.0}) == "c"


def test_dispersion_is_the_maximum_likelihood_extra_variance():
    rng = np.random.default_rng(3)
    v, tau = 1e-3, 0.2
    residual = rng.normal(0.0, math.sqrt(v + tau**2), size=400)
    groups = [[(np.array([r]), np.array([v]))] for r in residual]  # one candidate each
    tau2 = dl.fit_dispersion(groups)
    assert tau2 == pytest.approx(np.mean(residual**2) - v, rel=0.15)
    assert dl.fit_dispersion([[(np.array([0.0]), np.array([v]))]]) == 0.0


@pytest.fixture(scope="module")
def ours():
    cells = syn.cells(1, RUNS)
    return {"cells": cells, "prepared": dh.prepare(cells, REPLICATES, 7),
            "families": dh.budget_families(cells)}  # fmt: skip


@pytest.fixture(scope="module")
def aside():
    cells = syn.cells(2, RUNS)
    last = {k: np.full(RUNS, syn.T) for k in cells}
    return {"cells": cells, "truths": dtr.known_truths(cells, syn.fitness_of(cells), last, SPEC)}


def _chosen(ours, table) -> str:
    summary, _ = fitted_families(ours["prepared"], table, ours["families"], RUNS, ALPHA)
    return str(summary.loc[summary["chosen"], "family"].iloc[0])


@pytest.mark.parametrize("kind", ["protocol", "common", "per_solver", "rescaled"])
def test_the_criterion_picks_the_planted_family(ours, aside, kind):
    planted = {"rescaled": "matched_solver"}.get(kind, kind)
    tables = [t for t in aside["truths"] if t.kind == kind]
    assert tables and all(_chosen(ours, t.table) == planted for t in tables)


def test_the_fit_never_sees_the_papers_std(ours, aside):
    """The leak test: the paper's std changes no fitted budget, factor or dispersion."""
    table = next(t.table for t in aside["truths"] if t.kind == "per_solver")
    for factor in (0.5, 2.0):
        other = {k: {**v, "std": v["std"] * factor} for k, v in table.items()}
        for family in ours["families"]:
            a = dh.fit_family(family, ours["prepared"], table, RUNS, ALPHA)
            b = dh.fit_family(family, ours["prepared"], other, RUNS, ALPHA)
            for column in ("iteration", "log_scale", "mean_low", "mean_high", "neg2ll"):
                np.testing.assert_array_equal(a[column], b[column])
            assert a.attrs["tau2"] == b.attrs["tau2"]
            assert not np.array_equal(a["log_std"], b["log_std"])  # the std did change


def test_budgets_are_at_iteration_resolution(ours, aside):
    truth = next(t for t in aside["truths"] if t.kind == "per_cell")
    family = next(f for f in ours["families"] if f.name == "per_cell")
    fitted = dh.fit_family(family, ours["prepared"], truth.table, RUNS, ALPHA)
    for row in fitted.itertuples():
        planted = int(dh.iteration_at(syn.EVALUATIONS, truth.planted[(row.solver, row.pose)]))
        assert abs(row.iteration - planted) <= 1, (row.solver, row.pose)


# ------------------------------------------------------------------------------ the truths
def test_known_truth_tables_are_printed_as_the_paper_prints(aside):
    kinds = [t.kind for t in aside["truths"]]
    assert kinds.count("protocol") == 1 and kinds.count("stop rule") == 1
    assert all(kinds.count(k) == 3 for k in ("common", "per_solver", "per_cell", "rescaled",
                                             "wrong solver"))  # fmt: skip
    cells = aside["cells"]
    truth = next(t for t in aside["truths"] if t.kind == "common")
    budget = truth.planted[("A", "p")]
    column = cells[("A", "p")][0][:, int(dh.iteration_at(syn.EVALUATIONS, budget))]
    assert truth.table[("A", "p")] == {"mean": round(column.mean(), 3),
                                       "std": round(column.std(ddof=1), 3),
                                       "best": round(column.min(), 3)}  # fmt: skip
    wrong = next(t for t in aside["truths"] if t.kind == "wrong solver")
    assert wrong.table[("A", "p")] != truth.table[("A", "p")]


def test_stop_rule_replay_equals_the_solvers_own_stop(config):
    """A stop rule only stops (schedules depend on t and T_max alone): replayed on the curves
    of runs without it, it gives the stopped runs' iterations and f_pose bit for bit."""
    from ikbench.kinematics.objective import PoseProblem
    from ikbench.kinematics.pose import poses_from_config
    from ikbench.kinematics.robot import DHRobot
    from ikbench.solvers import Budget, get_solver, seeding

    robot = DHRobot.from_config(config["robot"])
    problem = PoseProblem.from_config(robot, poses_from_config(config["poses"])["home"],
                                      config["objective"])  # fmt: skip
    for solver in ("PSO", "GA"):
        method = get_solver(solver)
        seeds = [seeding.run_generator(11, "home", r) for r in range(12)]
        free = [method.solve(problem, None, Budget(10, 60, None), s) for s in seeds]
        fitness = np.array([r.best_fitness for r in free])
        for rule in (Budget(10, 60, 4), Budget(10, 60, 25, stagnation_unit="evaluations"),
                     Budget(10, 60, 6, tolerance=0.05)):  # fmt: skip
            seeds = [seeding.run_generator(11, "home", r) for r in range(12)]
            stopped = [method.solve(problem, None, rule, s) for s in seeds]
            per_iteration = free[0].evaluations_curve[1] - free[0].evaluations_curve[0]
            window = (math.ceil(rule.stagnation / per_iteration)
                      if rule.stagnation_unit == "evaluations" else rule.stagnation)  # fmt: skip
            stop = dtr.stop_iterations(fitness, window, rule.tolerance)
            assert stop.tolist() == [r.iterations for r in stopped]
            replayed = np.array([r.best_f_pose for r in free])[np.arange(12), stop]
            assert replayed.tolist() == [r.f_pose for r in stopped]


# ------------------------------------------------------------------------------ the rates
@pytest.fixture(scope="module")
def trials(ours, aside):
    return dc.family_trials(aside["truths"], ours["prepared"], ours["families"], RUNS, ALPHA)


def test_classes_of_truth_by_family():
    assert dc.truth_class("common", "per_solver") == "right"
    assert dc.truth_class("per_cell", "per_solver") is None  # a larger family: not counted
    assert dc.truth_class("rescaled", "common") == "wrong"
    assert dc.truth_class("common", "matched_cell") == "wrong"
    assert dc.truth_class("stop rule", "per_cell") == "wrong"
    assert dc.truth_class("protocol", "matched_solver") == "right"


def test_calibration_recovers_a_planted_budget(trials):
    rates = dc.rates(trials, ALPHA).set_index(["decision", "family"])
    # where the test has power (budgets inside the curves' decay): explained >= 0.9
    for family in ("common", "per_solver", "per_cell"):
        assert rates.loc[("std_explained", family), "tp_rate"] >= 0.9
        assert rates.loc[("explained", family), "tp_rate"] >= 0.9
    assert rates.loc[("kept", "per_solver"), "tp_rate"] == 1.0
    # the counts are those of the trials
    mine = trials[(trials["decision"] == "explained") & (trials["family"] == "per_solver")]
    right = mine[mine["truth_class"] == "right"]
    row = rates.loc[("explained", "per_solver")]
    assert (row["tp"], row["tp_trials"]) == (right["positive"].sum(), len(right))
    ci = sps.binomtest(int(row["tp"]), int(row["tp_trials"])).proportion_ci(0.95, "exact")
    assert (row["tp_low"], row["tp_high"]) == (pytest.approx(ci.low), pytest.approx(ci.high))


def test_wrong_mechanisms_are_rejected_at_the_stated_rate(ours, trials):
    """The false-positive rate the calibration states is the rate on fresh wrong tables: other
    solvers' runs from another seed, never seen by the calibration."""
    stated = dc.rates(trials[trials["kind"] == "wrong solver"], ALPHA)
    stated = stated.set_index(["decision", "family"])
    separated = dc.rates(trials, ALPHA).set_index(["decision", "family"])
    cells = syn.cells(9, RUNS)
    last = {k: np.full(RUNS, syn.T) for k in cells}
    fresh = [t for t in dtr.known_truths(cells, syn.fitness_of(cells), last,
                                         {**SPEC, "seed": 99, "stop_rules": {}})
             if t.kind == "wrong solver"]  # fmt: skip
    observed = dc.rates(dc.family_trials(fresh, ours["prepared"], ours["families"], RUNS, ALPHA),
                        ALPHA).set_index(["decision", "family"])  # fmt: skip
    for family in ("per_solver", "per_cell"):
        rate = stated.loc[("explained", family), "fp_rate"]
        row = observed.loc[("explained", family)]
        assert separated.loc[("explained", family), "separates"]
        assert sps.binomtest(int(row["fp"]), int(row["fp_trials"]), rate).pvalue > 0.01


def test_supported_trials_classify_variants_by_the_part_they_change():
    runs = []
    for (solver, pose), (values, _) in syn.cells(4, 200, solvers=("A",), poses=("p",)).items():
        final = values[:, -1]
        stopped = values[np.arange(200), dtr.stop_iterations(values**2, 5)]
        for name, column in (("protocol", final), ("s5", stopped), ("other", final * 1.5)):
            runs.append(pd.DataFrame({"variant": name, "solver": solver, "pose": pose,
                                      "run": np.arange(200), "f_pose": column}))  # fmt: skip
    frame = pd.concat(runs)
    variants = {n: rows.drop(columns="variant") for n, rows in frame.groupby("variant")}
    aside = syn.cells(5, 1000, solvers=("A",), poses=("p",))
    truths = dtr.known_truths(aside, syn.fitness_of(aside), {("A", "p"): np.full(1000, syn.T)},
                              {**SPEC, "tables": 1})  # fmt: skip
    parts = {"s5": ["stop rule"], "other": ["objective.penalty"]}
    trials = dc.variant_trials(truths, variants, parts, 100, 3, 1000, ALPHA)
    by = trials.set_index(["truth", "family"])["truth_class"]
    assert by[("stop rule of s5", "s5")] == "right"
    assert by[("stop rule of s5", "other")] == "wrong"
    assert by[("protocol as printed", "s5")] == "wrong"
    assert set(trials["truth"]) == {"protocol as printed", "stop rule of s5"}
    # its own stop rule replayed: the variant is supported
    supported = trials.set_index(["truth", "family"])["positive"]
    assert supported[("stop rule of s5", "s5")]


# ------------------------------------------------------------------------------- the setup
def test_held_aside_runs_are_the_protocol_under_a_seed_of_their_own(config):
    from ikbench.discrepancy import heldaside as ha
    from ikbench.paper import specs as jobspecs
    from ikbench.paper.studies import PAPER, study

    aside, paper = ha.heldaside_study(config), study(config, PAPER)
    seed = config["protocol"]["master_seed"]
    assert aside.root == "results/discrepancy/_heldaside" and aside.runs == 1000
    assert aside.master_seed == ha.heldaside_seed(seed) != seed
    assert ha.heldaside_seed(seed + 1) != aside.master_seed  # it derives from the config
    assert (aside.budget(), aside.objective, aside.solvers) == (paper.budget(), paper.objective,
                                                               paper.solvers)  # fmt: skip
    block = next(iter(aside.blocks()))
    last = aside.shards()[-1]  # the protocol's shard size: 1000 runs per job
    spec = jobspecs.montecarlo_spec(config, any_study(config, ha.HELDASIDE), "PSO", block, last)
    assert spec["master_seed"] == aside.master_seed and spec["runs"][1] == 1000
    assert (
        jobspecs.montecarlo_spec(
            config, any_study(config, PAPER), "PSO", next(iter(paper.blocks())), paper.shards()[-1]
        )["master_seed"]
        == seed
    )


def test_calibration_replays_only_the_variants_that_change_nothing_but_the_stop_rule(config):
    from ikbench.discrepancy.heldaside import calibration_spec

    spec = calibration_spec(config)
    stop_rules = spec["stop_rules"]
    assert sorted(stop_rules) == sorted(
        h for h in spec["hypotheses"] if h.startswith(("stagnation", "relative_tolerance"))
    )
    assert stop_rules["stagnation_evaluations"] == {
        "stagnation": 300, "stagnation_unit": "evaluations", "tolerance": 0.0,
        "solvers": list(config["protocol"]["solvers"])}  # fmt: skip
    assert (spec["tables"], spec["budgets"]) == (5, [150.0, 4500.0])


def test_held_aside_runs_come_in_whole_shards(config):
    import copy

    from conftest import config_error
    from ikbench.pipeline.checks import check_config

    cfg = copy.deepcopy(config)
    cfg["discrepancy"]["calibration"]["runs"] = 700
    config_error(check_config, cfg, "config key discrepancy.calibration.runs: 700",
                 "multiple of runs_per_shard (1000)")  # fmt: skip
