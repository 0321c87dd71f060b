"""Recovery and power of the held-out discrepancy test on real solver runs (issue 17, Tests).

Our cells are 1000 runs of two solvers on the UR3's home pose, seeded as the workflow seeds
them; the "paper tables" are summaries (rounded to the paper's three decimals) of 1000 fresh
runs of the same solvers (another master seed) cut at a known iteration. A budget fitted on the
means must recover that iteration within one iteration (budgets at iteration resolution) and be
explained held out (std and best); a table summarising the *other* solver must not be
explained, though its mean is matched. Small on purpose (one pose, 40 iterations: about 10 s
of runs). The rates of these decisions over many known truths: the calibration
(tests/test_discrepancy_calibration.py).
"""

from __future__ import annotations

import numpy as np
import pytest

from ikbench.discrepancy import heldout as dh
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
    family = next(f for f in dh.budget_families(cells) if f.name == "per_solver")
    return {"cells": cells, "fresh": fresh, "right": right, "wrong": wrong, "family": family,
            "prepared": dh.prepare(cells, replicates=200, seed=11)}  # fmt: skip


def test_the_paper_tables_come_from_other_runs(real):
    # fresh seeds: no run of the "paper" starts where one of ours does
    for solver in TRUE_ITERATION:
        ours, fresh = real["cells"][(solver, POSE)][0], real["fresh"][solver]
        assert ours.shape == fresh.shape == (RUNS, ITERATIONS + 1)
        assert not set(ours[:, 0]) & set(fresh[:, 0])


def test_recovery_of_a_known_budget_from_real_runs(real):
    fitted = dh.fit_family(real["family"], real["prepared"], real["right"], RUNS, 0.05)
    for row in fitted.itertuples():
        assert abs(row.iteration - TRUE_ITERATION[row.solver]) <= 1, (row.solver, row.iteration)
    # explained held out: std and best, neither of which the fit saw
    assert fitted["std_explained"].all() and fitted["best_consistent"].all()
    assert fitted["explained"].all()


def test_power_the_other_solvers_table_is_not_explained(real):
    fitted = dh.fit_family(real["family"], real["prepared"], real["wrong"], RUNS, 0.05)
    # the mean is matched (it is what is fitted) but the held-out statistics tell the solver
    assert fitted["log_mean"].abs().max() < 0.05
    assert not fitted["std_explained"].any() and not fitted["explained"].any()
