"""The discrepancy stage: effective budget from curves, the match statistic, hypotheses."""

from __future__ import annotations

import copy
import math
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
import yaml

from ikbench import config as ikc
from ikbench.discrepancy import budget as db
from ikbench.discrepancy import hypotheses as dh
from ikbench.discrepancy import rank_checks as ds
from ikbench.discrepancy import variants as dv
from ikbench.paper import specs as ikspec
from ikbench.paper import studies as ikstudy
from ikbench.pipeline.checks import check_config
from ikbench.pipeline.rule_specs import any_study
from ikbench.solvers import Budget, FunctionProblem, get_solver

REPO = Path(__file__).resolve().parents[1]


# ---------------------------------------------------------------------------- rank agreement
def test_rank_agreement_by_hand():
    paper = {"GA": 1.6, "GWO": 2.3, "PSO": 3.1, "JADE": 3.6, "ALO": 4.3}
    assert ds.rank_agreement(paper, paper) == pytest.approx(1.0)
    reversed_ = {s: -r for s, r in paper.items()}
    assert ds.rank_agreement(reversed_, paper) == pytest.approx(-1.0)
    # one swap of neighbours among 5: (9 concordant - 1 discordant) / 10
    swapped = dict(paper, GA=2.4)
    assert ds.rank_agreement(swapped, paper) == pytest.approx(0.8)


# ---------------------------------------------------------------------------- effective budget
def test_padded_curves_extends_stopped_runs():
    frame = pd.DataFrame({"run": [0, 1], "best_f_pose": [[3.0, 2.0], [5.0, 4.0, 1.0]],
                          "evaluations": [[10, 20], [10, 20, 30]]})  # fmt: skip
    values, evaluations = db.padded_curves(frame)
    np.testing.assert_array_equal(values, [[3.0, 2.0, 2.0], [5.0, 4.0, 1.0]])
    np.testing.assert_array_equal(evaluations, [10, 20, 30])


# ---------------------------------------------------------------------------- stop-rule options


def _constant(x):
    return np.ones(x.shape[0])


@pytest.mark.parametrize(("solver", "per_iteration"), [("PSO", 30), ("GA", 28)])
def test_stagnation_in_evaluations_is_ceil_of_s_over_m(solver, per_iteration):
    # A constant function improves only at iteration 0: the window of 300 evaluations is
    # ceil(300 / m) iterations (10 for m = 30; 11 for GA's m = 28 with 2 elites).
    problem = FunctionProblem(_constant, [-1.0] * 3, [1.0] * 3)
    budget = Budget(population=30, max_iterations=500, stagnation=300,
                    stagnation_unit="evaluations")  # fmt: skip
    result = get_solver(solver).solve(problem, None, budget, 1)
    window = math.ceil(300 / per_iteration)
    assert result.stop_reason == "stagnation"
    assert result.iterations == window
    assert result.evaluations == 30 + window * per_iteration


def test_relative_tolerance_stops_at_the_first_small_relative_improvement():
    # f in [1, 1.003] on the box: relative improvements are all below 1 %.
    problem = FunctionProblem(lambda x: 1.0 + 1e-3 * np.sum(x * x, axis=1), [-1.0] * 3, [1.0] * 3)
    s, tau = 5, 0.01
    result = get_solver("GWO").solve(problem, None, Budget(30, 200, s, tolerance=tau), 4)
    curve = result.best_fitness
    assert result.iterations == s
    assert result.stop_reason == ("tolerance" if curve[0] > curve[s] else "stagnation")
    # tau = 0 is the strict rule: with an improvement in the window it does not stop at S.
    strict = get_solver("GWO").solve(problem, None, Budget(30, 200, s), 4)
    if curve[0] > curve[s]:
        assert strict.iterations > s
    # a function with large improvements: the rule holds at the stop and at no earlier t >= S
    sphere = FunctionProblem(lambda x: np.sum(x * x, axis=1), [-1.0] * 3, [1.0] * 3)
    result = get_solver("GWO").solve(sphere, None, Budget(30, 300, s, tolerance=0.5), 4)
    best = result.best_fitness
    t = result.iterations
    assert result.stop_reason == "tolerance" and s <= t < 300
    assert best[t - s] - best[t] <= 0.5 * best[t - s]
    assert all(best[u - s] - best[u] > 0.5 * best[u - s] for u in range(s, t))


def test_budget_option_errors():
    with pytest.raises(ValueError, match="stagnation_unit"):
        Budget(stagnation_unit="seconds")
    with pytest.raises(ValueError, match="tolerance"):
        Budget(tolerance=-0.1)
    with pytest.raises(ValueError, match="tolerance needs a stagnation window"):
        Budget(stagnation=None, tolerance=0.1)


# ---------------------------------------------------------------------------- root fitness
@pytest.fixture(scope="module")
def home_problem():
    from ikbench import config as ikc
    from ikbench.kinematics.pose import poses_from_config
    from ikbench.kinematics.robot import DHRobot

    cfg = ikc.load_config(REPO / "config" / "config.yaml")
    robot = DHRobot.from_config(cfg["robot"])
    return robot, poses_from_config(cfg["poses"])["home"]


def test_root_fitness_is_f_pose_plus_the_penalty(home_problem):
    from ikbench.kinematics.objective import Penalty, PoseProblem, Residual

    robot, pose = home_problem
    population = np.random.default_rng(0).uniform(-3, 3, (8, 6))
    squared = PoseProblem(robot, pose, Penalty("smooth", eta=1e-3), Residual())
    root = PoseProblem(robot, pose, Penalty("smooth", eta=1e-3), Residual(form="root"))
    f2, p2, f1, p1 = (np.empty(8) for _ in range(4))
    squared.evaluate(population, f2, p2)
    root.evaluate(population, f1, p1)
    np.testing.assert_allclose(p1, p2)
    np.testing.assert_allclose(f1 - p1, f2 - p2**2, rtol=1e-10)  # the same penalty
    assert root.measures(population[0]).fitness == pytest.approx(f1[0])
    with pytest.raises(ValueError, match="form 'root' needs"):
        Residual(kind="physical", form="root")


@pytest.mark.parametrize("solver", ["PSO", "GWO", "GA", "JADE"])
def test_rank_based_solvers_ignore_the_root_form(home_problem, solver):
    # The reason the root_fitness hypothesis runs ALO only: a monotone change of the fitness
    # leaves every comparison of these four solvers, hence every run, unchanged.
    from ikbench.kinematics.objective import Penalty, PoseProblem, Residual

    robot, pose = home_problem
    budget = Budget(population=12, max_iterations=30, stagnation=None)
    runs = [get_solver(solver).solve(PoseProblem(robot, pose, Penalty(), Residual(form=form)),
                                     None, budget, 5) for form in ("squared", "root")]  # fmt: skip
    np.testing.assert_array_equal(runs[0].q, runs[1].q)
    np.testing.assert_array_equal(runs[0].best_f_pose, runs[1].best_f_pose)


# ---------------------------------------------------------------------------- hypotheses


@pytest.fixture()
def raw():
    with open(REPO / "config" / "config.yaml", encoding="utf-8") as fh:
        return yaml.safe_load(fh)


def _hypothesis_fails(raw, entry, *fragments):
    cfg = copy.deepcopy(raw)
    cfg["discrepancy"]["hypotheses"] = {"bad": entry}
    with pytest.raises(ikc.ConfigError) as info:
        check_config(ikc.validate_config(cfg))
    for fragment in fragments:
        assert fragment in str(info.value), str(info.value)


def test_hypotheses_resolve_as_studies(raw):
    from ikbench.solvers.solver_schema import validate

    cfg = validate(copy.deepcopy(raw))  # as the workflow: declared hyperparameters filled in
    s = any_study(cfg, "discrepancy/stagnation_evaluations")
    assert s.root == "results/discrepancy/stagnation_evaluations"
    assert s.runs == 200 and s.blocks() == {"home-near_singular": tuple(cfg["protocol"]["poses"])}
    assert s.budget() == {"population": 30, "max_iterations": 500, "stagnation": 300,
                          "stagnation_unit": "evaluations"}  # fmt: skip
    block = "home-near_singular"
    spec = ikspec.montecarlo_spec(
        cfg, any_study(cfg, "discrepancy/wrap_bounds"), "PSO", block, "0000"
    )
    assert spec["hyperparameters"]["boundary"] == "wrap"
    assert spec["study"] == "discrepancy/wrap_bounds"
    # the paper study's spec keeps its keys (its jobs are not rerun by the stage's options)
    paper = ikspec.montecarlo_spec(
        cfg, any_study(cfg, "paper"), "PSO", "home-near_singular", "0000"
    )
    assert paper["budget"] == {"population": 30, "max_iterations": 500, "stagnation": 300}
    assert paper["hyperparameters"]["boundary"] == "clip"
    # hypotheses are not extra studies (`snakemake studies` does not run them)
    assert not any(dh.is_hypothesis(n) for n in ikstudy.study_names(cfg))


def test_hypothesis_with_an_unknown_key_names_it(raw):
    _hypothesis_fails(raw, {"stagnation_unit": "evaluations", "budget": 3},
                      "discrepancy.hypotheses.bad", "budget")  # fmt: skip


def test_hypothesis_that_changes_nothing_names_it(raw):
    _hypothesis_fails(raw, {"title": "nothing"}, "discrepancy.hypotheses.bad", "changes nothing")
    _hypothesis_fails(raw, {"stagnation": 300, "objective": {"penalty": "barrier"}},
                      "discrepancy.hypotheses.bad", "changes nothing")  # fmt: skip
    _hypothesis_fails(raw, {"solvers": ["PSO"], "hyperparameters": {"PSO": {"boundary": "clip"}}},
                      "discrepancy.hypotheses.bad", "changes nothing")  # fmt: skip


def test_hypothesis_solver_errors(raw):
    _hypothesis_fails(raw, {"solvers": ["JADE+LM"], "tolerance": 0.1},
                      "discrepancy.hypotheses.bad.solvers", "JADE+LM")  # fmt: skip
    _hypothesis_fails(raw, {"solvers": ["GA"], "hyperparameters": {"PSO": {"boundary": "wrap"}}},
                      "discrepancy.hypotheses.bad.hyperparameters", "PSO")  # fmt: skip


def test_hypothesis_stage_checks_the_unknown_key_without_the_schema(raw):
    cfg = copy.deepcopy(raw)
    cfg["discrepancy"]["hypotheses"]["x"] = {"tolerance": 0.1, "speed": 2}
    message = r"discrepancy.hypotheses.x: unknown key\(s\) \['speed'\]"
    with pytest.raises(ikc.ConfigError, match=message):
        dh.hypothesis_study(cfg, "discrepancy/x")


def test_hypothesis_runs_take_the_other_solvers_from_the_paper_study():
    paper = pd.DataFrame({"solver": ["PSO"] * 3 + ["GA"] * 3, "pose": "p", "run": [0, 1, 2] * 2,
                          "f_pose": [1.0, 2, 3, 4, 5, 6], "time_s": 0.1,
                          "evaluations": 10})  # fmt: skip
    own = pd.DataFrame({"solver": ["PSO"] * 2, "pose": "p", "run": [0, 1], "f_pose": [7.0, 8],
                        "time_s": 0.2, "evaluations": 20})  # fmt: skip
    runs = dv.hypothesis_runs(own, paper, "h")
    assert runs[["solver", "run", "f_pose"]].values.tolist() == [
        ["GA", 0, 4.0], ["GA", 1, 5.0], ["PSO", 0, 7.0], ["PSO", 1, 8.0]]  # fmt: skip
    assert set(runs["study"]) == {"h"}


# ---------------------------------------------------------------------------- combinations
def test_combination_merges_the_run_keys_of_its_singles(raw):
    cfg = ikc.validate_config(copy.deepcopy(raw))
    combined = any_study(cfg, "discrepancy/combined_best")
    assert combined.solvers == tuple(cfg["protocol"]["solvers"])  # smooth_rescaled runs all
    assert combined.budget() == {"population": 30, "max_iterations": 500, "stagnation": 300,
                                 "stagnation_unit": "evaluations", "tolerance": 0.01}  # fmt: skip
    assert combined.objective["penalty"] == "smooth" and combined.objective["eta"] == 1e-3
    assert combined.hyperparameter_overrides == {}
    spec = ikspec.montecarlo_spec(cfg, combined, "GA", "home-near_singular", "0000")
    paper = ikspec.montecarlo_spec(cfg, any_study(cfg, "paper"), "GA", "home-near_singular", "0000")
    assert spec["hyperparameters"] == paper["hyperparameters"]  # the configured GA
    assert dh.stage_spec(cfg)["combines"] == {
        "combined_best": ["relative_tolerance_evaluations", "smooth_rescaled"]
    }
    # only the singles GA runs in: a combination of two GA-only singles runs GA only
    entry = {"combines": ["ga_matlab", "wrap_bounds"]}
    cfg["discrepancy"]["hypotheses"]["ga_both"] = entry
    both = dh.hypothesis_study(cfg, "discrepancy/ga_both")
    assert both.solvers == ("GA", "PSO")
    assert both.hyperparameter_overrides["GA"] == {"scheme": "matlab", "boundary": "wrap"}


def _combination_fails(raw, entry, *fragments):
    cfg = copy.deepcopy(raw)
    cfg["discrepancy"]["hypotheses"]["bad"] = entry
    with pytest.raises(ikc.ConfigError) as info:
        check_config(ikc.validate_config(cfg))
    for fragment in fragments:
        assert fragment in str(info.value), str(info.value)


def test_combination_errors_name_the_key(raw):
    where = "discrepancy.hypotheses.bad"
    _combination_fails(raw, {"combines": ["stagnation_30", "stagnation_evaluations_100"]},
                       where, "stagnation to 30 and 100")  # fmt: skip
    _combination_fails(raw, {"combines": ["ga_matlab", "nope"]}, f"{where}.combines", "'nope'")
    _combination_fails(raw, {"combines": ["ga_matlab", "combined_best"]},
                       f"{where}.combines", "'combined_best' is not a single")  # fmt: skip
    _combination_fails(raw, {"combines": ["ga_matlab", "stagnation_30"], "tolerance": 0.1},
                       where, "run keys ['tolerance'] beside combines")  # fmt: skip


def test_mechanism_parts():
    assert dh.mechanism_parts({"stagnation": 30, "tolerance": 0.1}) == ["stop rule"]
    assert dh.mechanism_parts({"objective": {"penalty": "smooth", "residual": {"kind": "x"}},
                               "hyperparameters": {"GA": {"scheme": "matlab"}}}) == [
        "GA.scheme", "objective.penalty", "objective.residual.kind"]  # fmt: skip
    assert dh.mechanism_parts({"title": "text only"}) == []


def test_the_combination_rule_by_hand():
    from ikbench.discrepancy.combination import follows_rule, rule_choice

    rows = pd.DataFrame({
        "variant": ["protocol", "s300", "s100", "ga", "smooth", "wrap", "combo"],
        "supported": [False, True, True, True, True, False, True],
        "delta": [0.0, -0.38, -0.40, -0.04, -0.03, 0.07, -0.5],
        "delta_low": [0.0, -0.42, -0.43, -0.06, -0.05, 0.05, -0.6]})  # fmt: skip
    parts = {"s300": ["stop rule"], "s100": ["stop rule"], "ga": ["GA.scheme"],
             "smooth": ["objective.eta", "objective.penalty"], "wrap": ["PSO.boundary"],
             "combo": ["GA.scheme", "stop rule"]}  # fmt: skip
    combines = {"combo": ["s100", "ga"]}
    # most negative first, one per part: s100 (s300 is the same part), ga, smooth; wrap and
    # the combination itself are no candidates
    choice = rule_choice(rows, parts, combines)
    assert choice == ["s100", "ga", "smooth"]
    assert not follows_rule(combines["combo"], choice)
    assert follows_rule(["smooth", "s100", "ga"], choice)
    # one supported part only: no combination
    rows["supported"] = [False, True, True, False, False, False, True]
    assert rule_choice(rows, parts, combines) == [] and not follows_rule(["s100"], [])


# The held-out paired differences of config.yaml's singles to the protocol on the earlier full
# run the combination was chosen on, by hand (delta, low, high; results/discrepancy/paired.csv,
# n = 200, under the earlier mean + std score; issue 34 made the std score the criterion).
FULL_RUN_DELTAS = {
    "stagnation_evaluations_100": (-0.1709, -0.2070, -0.1456),
    "stagnation_evaluations": (-0.3775, -0.4180, -0.3521),
    "stagnation_evaluations_1000": (-0.1708, -0.1889, -0.1535),
    "stagnation_evaluations_3000": (-0.0102, -0.0129, -0.0076),
    "stagnation_15": (-0.3663, -0.3988, -0.3420),
    "stagnation_30": (-0.2063, -0.2260, -0.1836),
    "stagnation_60": (-0.0374, -0.0431, -0.0321),
    "relative_tolerance": (0.0002, -0.0001, 0.0006),
    "relative_tolerance_evaluations": (-0.3895, -0.4332, -0.3629),
    "smooth_rescaled": (-0.0328, -0.0700, -0.0062),
    "root_fitness": (0.0064, -0.0065, 0.0194),
    "ga_matlab": (0.0012, -0.0064, 0.0085),
    "wrap_bounds": (0.0734, 0.0544, 0.0926),
    "physical_residual": (0.4642, 0.4102, 0.5558),
}


def _paired_rows(deltas) -> pd.DataFrame:
    return pd.DataFrame([{"variant": v, "delta": d, "delta_low": low, "delta_high": high,
                          "supported": high < 0}
                         for v, (d, low, high) in deltas.items()])  # fmt: skip


def test_the_configured_combination_is_the_rules_pick(raw):
    """config.yaml's combined_best is what the rule picks from its singles' differences on the
    earlier full run it was chosen on by hand (every single has one), with the parts the
    config gives each single; a single that loses its support changes the pick, and the
    configured one no longer follows (the report checks it on the current run's singles)."""
    from ikbench.discrepancy.combination import follows_rule, rule_choice

    spec = dh.stage_spec(ikc.validate_config(copy.deepcopy(raw)))
    singles = [h for h in spec["hypotheses"] if h not in spec["combines"]]
    assert sorted(FULL_RUN_DELTAS) == sorted(singles)
    configured = spec["combines"]["combined_best"]
    choice = rule_choice(_paired_rows(FULL_RUN_DELTAS), spec["parts"], spec["combines"])
    assert choice == ["relative_tolerance_evaluations", "smooth_rescaled"]
    assert follows_rule(configured, choice)
    # MATLAB's GA supported (as with the Gaussian stand-in, -0.038): the rule would add it
    supported_ga = {**FULL_RUN_DELTAS, "ga_matlab": (-0.038, -0.05, -0.02)}
    choice = rule_choice(_paired_rows(supported_ga), spec["parts"], spec["combines"])
    assert choice == ["relative_tolerance_evaluations", "ga_matlab", "smooth_rescaled"]
    assert not follows_rule(configured, choice)
