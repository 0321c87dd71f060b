"""Recovery and power of the held-out discrepancy test on real solver runs (issue 17, Tests).

Our cells are 1000 runs of two solvers on the UR3's home pose, seeded as the workflow seeds
them; the "paper tables" are summaries (rounded to the paper's three decimals) of 1000 fresh
runs of the same solvers (another master seed) cut at a known iteration. A budget fitted on the
means must recover that iteration within one step of the budget grid and be explained held out
(std and best); a table summarising the *other* solver must not be explained, though its mean
is matched. At these budgets every one of our runs lies above the printed best, so the best
is consistent for right and wrong tables alike (posterior about 0.71 at both ends): the power
here comes from the std. Small on purpose (one pose, 40 iterations: about 10 s of runs).
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from ikbench.discrepancy import heldout as dh
from ikbench.discrepancy.power import power_check, power_rates
from ikbench.kinematics.objective import PoseProblem
from ikbench.kinematics.pose import poses_from_config
from ikbench.kinematics.robot import DHRobot
from ikbench.solvers import Budget, get_solver, seeding

POSE, RUNS, ITERATIONS, POPULATION = "home", 1000, 40, 30
OURS_SEED, FRESH_SEED = 20260140, 777  # the paper config's master seed; fresh seeds
TRUE_ITERATION = {"PSO": 12, "GWO": 24}  # the budgets the "paper" stopped at


def _runs(config, solver: str, master_seed: int) -> tuple[np.ndarray, np.ndarray]:
    """(best-so-far f_pose (RUNS, ITERATIONS + 1), evaluations (ITERATIONS + 1,)) of one cell."""
    robot = DHRobot.from_config(config["robot"])
    problem = PoseProblem.from_config(robot, poses_from_config(config["poses"])[POSE],
                                      config["objective"])  # fmt: skip
    budget = Budget(population=POPULATION, max_iterations=ITERATIONS, stagnation=None)
    method = get_solver(solver)
    results = [method.solve(problem, None, budget, seeding.run_generator(master_seed, POSE, r))
               for r in range(RUNS)]  # fmt: skip
    return (np.array([r.best_f_pose for r in results]),
            np.asarray(results[0].evaluations_curve, dtype=np.float64))  # fmt: skip


def _printed(column: np.ndarray) -> dict[str, float]:
    """A paper row as Tables 8/10/12 print it: mean, std, best to three decimals."""
    return {"mean": round(float(column.mean()), 3), "std": round(float(column.std(ddof=1)), 3),
            "best": round(float(column.min()), 3)}  # fmt: skip


@pytest.fixture(scope="module")
def real(config):
    cells, right, wrong = {}, {}, {}
    fresh = {s: _runs(config, s, FRESH_SEED)[0] for s in TRUE_ITERATION}
    for solver, t in TRUE_ITERATION.items():
        cells[(solver, POSE)] = _runs(config, solver, OURS_SEED)
        right[(solver, POSE)] = _printed(fresh[solver][:, t])
    for solver in TRUE_ITERATION:
        other = next(s for s in TRUE_ITERATION if s != solver)
        wrong[(solver, POSE)] = right[(other, POSE)]
    grid = dh.budget_grid(cells, 48)
    family = next(f for f in dh.budget_families(cells, grid) if f.name == "per_solver")
    return {"cells": cells, "fresh": fresh, "right": right, "wrong": wrong, "grid": grid,
            "family": family, "prepared": dh.prepare(cells, replicates=200, seed=11)}  # fmt: skip


def test_the_paper_tables_come_from_other_runs(real):
    # fresh seeds: no run of the "paper" starts where one of ours does
    for solver in TRUE_ITERATION:
        ours, fresh = real["cells"][(solver, POSE)][0], real["fresh"][solver]
        assert ours.shape == fresh.shape == (RUNS, ITERATIONS + 1)
        assert not set(ours[:, 0]) & set(fresh[:, 0])


def test_recovery_of_a_known_budget_from_real_runs(real):
    fitted = dh.fit_family(real["family"], real["prepared"], real["right"], RUNS, 0.05)
    step = math.log(real["grid"][1] / real["grid"][0])
    for row in fitted.itertuples():
        evaluations = real["cells"][(row.solver, row.pose)][1]
        true = evaluations[TRUE_ITERATION[row.solver]]
        assert abs(math.log(row.evaluations / true)) <= step + 1e-9, (row.solver, row.evaluations)
    # explained held out: std and best, neither of which the fit saw
    assert fitted["std_explained"].all() and fitted["best_consistent"].all()
    assert fitted["explained"].all()


def test_power_the_other_solvers_table_is_not_explained(real):
    fitted = dh.fit_family(real["family"], real["prepared"], real["wrong"], RUNS, 0.05)
    # the mean is matched (it is what is fitted) but the held-out statistics tell the solver
    assert fitted["log_mean"].abs().max() < 0.05
    assert not fitted["std_explained"].any() and not fitted["explained"].any()


def test_power_check_rates_on_real_runs(real):
    check = power_check(real["family"], real["prepared"], real["right"], RUNS, 0.05)
    rates = power_rates(check).set_index("kind")
    assert list(rates.index) == ["right", "wrong solver"]  # one pose: no wrong-pose targets
    assert rates.loc["right", "rate"] == 1.0 and rates.loc["wrong solver", "rate"] == 0.0
