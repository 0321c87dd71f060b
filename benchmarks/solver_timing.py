"""Wall time of full-budget solver runs on the UR3 home pose (early stop off).

    python benchmarks/solver_timing.py [--repeats 21]

``run(repeats)`` returns one row per solver, ``(solver, median_ms, evaluations_per_s)``: the
median of ``SolverResult.time_s`` (the search alone, after warm-up) over ``repeats`` runs with
different run indices (N 30, T_max 500, stagnation None: 15,030 evaluations; GA 14,030) and the
objective evaluations per second of the median run. ``benchmarks/bench.py`` shows it as its
"solvers" section.
"""

from __future__ import annotations

import argparse
import statistics
import sys
from pathlib import Path
from typing import NamedTuple

import yaml

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO / "src"))

from ikbench.objective import PoseProblem  # noqa: E402
from ikbench.poses import poses_from_config  # noqa: E402
from ikbench.robot import DHRobot  # noqa: E402
from ikbench.seeding import run_generator  # noqa: E402
from ikbench.solvers import Budget, get_solver, warm_up  # noqa: E402

SOLVERS = ("PSO", "GWO", "GA", "JADE", "ALO", "JADE+LM")
POSE = "home"
MASTER_SEED = 12345


class TimingRow(NamedTuple):
    solver: str
    median_ms: float
    evaluations_per_s: float


def home_problem(config_path: Path = REPO / "config" / "config.yaml") -> PoseProblem:
    config = yaml.safe_load(config_path.read_text())
    robot = DHRobot.from_config(config["robot"])
    return PoseProblem(robot, poses_from_config(config["poses"])[POSE])


def run(repeats: int = 21, solvers=SOLVERS) -> list[TimingRow]:
    """Median search time (ms) and evaluations/s of ``repeats`` full-budget runs per solver."""
    problem = home_problem()
    warm_up(problem)
    budget = Budget(population=30, max_iterations=500, stagnation=None)
    rows = []
    for name in solvers:
        solver = get_solver(name)
        results = [
            solver.solve(problem, None, budget, run_generator(MASTER_SEED, POSE, r))
            for r in range(repeats)
        ]
        seconds = statistics.median(r.time_s for r in results)
        evaluations = statistics.median(r.evaluations for r in results)
        rows.append(TimingRow(name, 1e3 * seconds, evaluations / seconds))
    return rows


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=21)
    args = parser.parse_args(argv)
    print(f"{'solver':8}  {'median':>9}  {'evaluations/s':>13}")
    for row in run(args.repeats):
        print(f"{row.solver:8}  {row.median_ms:7.2f}ms  {row.evaluations_per_s:13,.0f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
