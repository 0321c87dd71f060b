"""Held-out discrepancy statistics: bootstrap intervals, budget fits
judged on held-out statistics and the paired same-n variant table (the calibration of the
decisions: tests/test_discrepancy_calibration.py)."""

from __future__ import annotations

import math

import numpy as np
import pandas as pd
import pytest

from ikbench.discrepancy import heldout as dh
from ikbench.discrepancy import resampling as dr
from ikbench.discrepancy.paired import MATCHED, paired_table


# ------------------------------------------------------------------------------ resampling
def test_replicate_moments_equal_numpy_on_each_resample():
    rng = np.random.default_rng(2)
    values = rng.normal(size=(30, 4))
    counts = dr.bootstrap_counts(rng, 5, 30)
    mean, std = dr.replicate_moments(counts, values)
    for b in range(5):
        drawn = np.repeat(values, counts[b].astype(int), axis=0)
        np.testing.assert_allclose(mean[b], drawn.mean(axis=0))
        np.testing.assert_allclose(std[b] ** 2, drawn.var(axis=0, ddof=0) * 30 / 29)
    np.testing.assert_allclose(mean[0], values.mean(axis=0))  # replicate 0 = the sample
    np.testing.assert_allclose(std[0], values.std(axis=0, ddof=1))


def test_widened_interval_and_overlap():
    low, high = dr.widened_interval(0.0, -0.3, 0.4, paper_se=0.2, z=2.0)
    assert (low, high) == (pytest.approx(-0.5), pytest.approx(math.sqrt(0.16 + 0.16)))
    assert dr.inside((0.0, 1.0), (1.0, 2.0)) and not dr.inside((0.0, 1.0), (1.1, 2.0))
    low, high = dr.paper_interval(0.100, 5e-4)
    assert (low, high) == (pytest.approx(math.log(0.0995)), pytest.approx(math.log(0.1005)))


# ------------------------------------------------------------------------------ budget fits
PER_ITERATION, POPULATION, T = 30, 30, 60


def _curves(rng, runs, spread, rates):
    """Best-so-far curves (runs, T + 1): scale x exp(-rate t) + a floor; ``spread`` is the
    lognormal sigma of the scale (the solver's run-to-run spread)."""
    scale = rng.lognormal(mean=0.0, sigma=spread, size=runs)
    rate = rng.uniform(*rates, size=runs)
    floor = 0.02 * rng.lognormal(sigma=0.3, size=runs)
    t = np.arange(T + 1)
    return scale[:, None] * np.exp(-rate[:, None] * t[None, :]) + floor[:, None]


SOLVERS = {"A": (0.6, (0.04, 0.12)), "B": (0.15, (0.08, 0.10))}
EVALUATIONS = POPULATION + PER_ITERATION * np.arange(T + 1)


def _table(values, t):
    column = values[:, t]
    return {"mean": round(column.mean(), 3), "std": round(column.std(ddof=1), 3),
            "best": round(column.min(), 3)}  # fmt: skip


@pytest.fixture(scope="module")
def synthetic():
    """Our cells (1000 runs) and 'paper tables' from fresh runs (seeds 1000+) at known t."""
    truth = {("A", "p"): 20, ("A", "q"): 20, ("B", "p"): 12, ("B", "q"): 12}
    cells, paper = {}, {}
    for i, ((solver, pose), t) in enumerate(sorted(truth.items())):
        spread, rates = SOLVERS[solver]
        cells[(solver, pose)] = (_curves(np.random.default_rng(i), 1000, spread, rates),
                                 EVALUATIONS)  # fmt: skip
        fresh = _curves(np.random.default_rng(1000 + i), 1000, spread, rates)
        paper[(solver, pose)] = _table(fresh, t)
    prepared = dh.prepare(cells, replicates=200, seed=7)
    return {"truth": truth, "cells": cells, "paper": paper, "prepared": prepared}


def _family(synthetic, name):
    return next(f for f in dh.budget_families(synthetic["cells"]) if f.name == name)


@pytest.mark.parametrize("name", ["per_solver", "per_cell"])
def test_recovery_on_synthetic_curves_with_two_poses(synthetic, name):
    # real solver runs: tests/test_discrepancy_recovery.py; here two poses for the LOPO check
    fitted = dh.fit_family(_family(synthetic, name), synthetic["prepared"], synthetic["paper"],
                           1000, 0.05)  # fmt: skip
    for row in fitted.itertuples():  # budgets at iteration resolution: within one iteration
        assert abs(row.iteration - synthetic["truth"][(row.solver, row.pose)]) <= 1
    assert fitted["explained"].all()  # std and best, neither used in the fit
    assert fitted.attrs["k"] == (2 if name == "per_solver" else 4)
    if name == "per_solver":  # leave one pose out: the other pose predicts the mean
        assert fitted["lopo_log_mean"].abs().max() < 0.1


def test_nested_families_fit_the_means_no_worse(synthetic):
    rows = {}
    for family in dh.budget_families(synthetic["cells"]):
        fitted = dh.fit_family(family, synthetic["prepared"], synthetic["paper"], 1000, 0.05)
        rows[family.name] = dh.family_row(fitted, {}, 0.05)
    assert [rows[n]["k"] for n in ("protocol", "common", "per_solver", "per_cell")] == [0, 1, 2, 4]
    # the maximised likelihood can only rise as parameters are added (nested models) ...
    neg2ll = [rows[n]["neg2ll"] for n in ("protocol", "common", "per_solver", "per_cell")]
    assert neg2ll == sorted(neg2ll, reverse=True)
    # ... and AICc is undefined where the parameters leave no degree of freedom (4 cells)
    assert math.isnan(rows["per_solver"]["aicc"]) and not math.isnan(rows["common"]["aicc"])
    assert rows["per_solver"]["explained"] == 4 and rows["protocol"]["explained"] == 0


def test_refitting_inside_the_bootstrap_widens_nothing_for_the_protocol(synthetic):
    protocol = _family(synthetic, "protocol")
    fitted = dh.fit_family(protocol, synthetic["prepared"], synthetic["paper"], 1000, 0.05)
    assert (fitted["iteration"] == T).all() and fitted.attrs["k"] == 0
    # protocol: the held-out LOPO "prediction" is the protocol itself
    np.testing.assert_allclose(fitted["lopo_log_mean"], fitted["log_mean"])
    row = dh.family_row(fitted, {"protocol": fitted}, 0.05)
    assert row["delta_std"] == row["delta_std_low"] == row["delta_std_high"] == 0.0
    assert math.isnan(row["delta_std_matched"])  # no mean-matched baseline given


def test_paper_times_family_has_one_shared_factor(synthetic):
    times = {("A", "p"): 0.6, ("A", "q"): 0.6, ("B", "p"): 0.3, ("B", "q"): 0.3}
    family = next(f for f in dh.budget_families(synthetic["cells"], times,
                                                 {"A": 1e-3, "B": 1e-3})
                  if f.name == "paper_times")  # fmt: skip
    fitted = dh.fit_family(family, synthetic["prepared"], synthetic["paper"], 1000, 0.05)
    assert fitted.attrs["k"] == 1
    budgets = fitted.set_index(["solver", "pose"])["evaluations"]
    # one phi: A's budget is twice B's (up to the iteration it falls in)
    assert abs(budgets[("A", "p")] / budgets[("B", "p")] - 2.0) < 0.15


# ------------------------------------------------------------------------- paired, same n
def _runs(values, solver, pose, runs):
    return pd.DataFrame({"solver": solver, "pose": pose, "run": np.arange(runs),
                         "f_pose": values[:runs]})  # fmt: skip


def test_same_n_identical_variant_scores_the_protocol_with_zero_width(synthetic):
    protocol, same, doubled = [], [], []
    for (solver, pose), (values, _) in synthetic["cells"].items():
        final = values[:, -1]
        protocol.append(_runs(final, solver, pose, 1000))
        same.append(_runs(final, solver, pose, 200))  # changes no run; only runs 0 .. 199
        doubled.append(_runs(2 * final, solver, pose, 200))
    variants = {"protocol": pd.concat(protocol), "same": pd.concat(same),
                "doubled": pd.concat(doubled)}  # fmt: skip
    rows, cells = paired_table(variants, synthetic["paper"], 300, 3, 1000, 0.05)
    rows = rows.set_index("variant")
    assert (rows["n"] == 200).all()  # the protocol is scored on the variants' 200 runs
    assert rows.loc["same", "score"] == rows.loc["protocol", "score"]
    assert rows.loc["same", "delta_low"] == rows.loc["same", "delta_high"] == 0.0
    assert not rows.loc["same", "supported"]
    assert rows.loc["doubled", "delta_low"] != rows.loc["doubled", "delta_high"]
    by = cells.set_index(["variant", "solver", "pose"])
    assert by.loc[("doubled", "A", "p"), "mean"] == pytest.approx(2 * by.loc[("same", "A", "p"),
                                                                              "mean"])  # fmt: skip
    # the mean-matched protocol: every mean is the paper's; its std score is |ln cv ratio|
    matched = rows.loc[MATCHED]
    assert matched["mean_score"] == pytest.approx(0.0, abs=1e-12) and not matched["supported"]
    cv_ratios = []
    for key, (values, _) in synthetic["cells"].items():
        column, paper = values[:200, -1], synthetic["paper"][key]
        cv_ratios.append(abs(math.log(column.std(ddof=1) / column.mean()
                                      / (paper["std"] / paper["mean"]))))  # fmt: skip
    assert matched["score"] == pytest.approx(np.mean(cv_ratios))
    # doubling every run doubles the std: its paired difference to the protocol is exact
    doubled = rows.loc["doubled"]
    protocol_std = [abs(math.log(v[0][:200, -1].std(ddof=1) / synthetic["paper"][k]["std"]))
                    for k, v in synthetic["cells"].items()]  # fmt: skip
    doubled_std = [abs(math.log(2 * v[0][:200, -1].std(ddof=1) / synthetic["paper"][k]["std"]))
                   for k, v in synthetic["cells"].items()]  # fmt: skip
    assert doubled["delta"] == pytest.approx(np.mean(doubled_std) - np.mean(protocol_std))
