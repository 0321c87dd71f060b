"""Wall time of full-budget solver runs on the UR3 home pose (early stop off), and how often a
hybrid reaches an exact solution on the paper poses.

    python benchmarks/solver_timing.py [--repeats 21]
    python benchmarks/solver_timing.py --reach 60 [--solver JADE+LM]

``run(repeats)`` returns one row per solver, ``(solver, median_ms, evaluations_per_s)``: the
median of ``SolverResult.time_s`` (the whole call, after warm-up; ``search_ms`` the median
``search_s``) over ``repeats`` runs with
different run indices (N 30, T_max 500, stagnation None: 15,030 evaluations; GA 14,030) and the
objective evaluations per second of the median run. ``benchmarks/bench.py`` shows it as its
"solvers" section.

``reach(runs, solver)`` returns one row per paper pose, ``(pose, reached, first_polish,
median_ms, median_evaluations, max_polishes, max_restarts)``: the share of runs 0 .. runs - 1
(``seeding.run_generator(2026, pose, i)``, the paper's budget with early stop) whose f_pose is
<= 1e-9, the share whose first LM polish (from X's best) converged (hybrids; NaN for others),
the median ``time_s`` and evaluations, and the most LM polishes and polish restarts (fresh
uniform starts) a run used (hybrids; 1 and 0 for others).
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

from ikbench.kinematics.objective import PoseProblem  # noqa: E402
from ikbench.kinematics.pose import poses_from_config  # noqa: E402
from ikbench.kinematics.robot import DHRobot  # noqa: E402
from ikbench.solvers import Budget, get_solver  # noqa: E402
from ikbench.solvers.seeding import run_generator  # noqa: E402
from ikbench.solvers.warmup import warm_up_all as warm_up  # noqa: E402

SOLVERS = ("PSO", "GWO", "GA", "JADE", "ALO", "JADE+LM")
POSE = "home"
MASTER_SEED = 12345
REACH_MASTER_SEED = 2026
EXACT = 1e-9


class TimingRow(NamedTuple):
    solver: str
    median_ms: float
    evaluations_per_s: float
    search_ms: float


class ReachRow(NamedTuple):
    pose: str
    reached: float
    first_polish: float
    median_ms: float
    median_evaluations: float
    max_polishes: int
    max_restarts: int


def paper_problems(config_path: Path = REPO / "config" / "config.yaml") -> dict[str, PoseProblem]:
    """The paper's poses as PoseProblems of the configured robot (paper objective)."""
    config = yaml.safe_load(config_path.read_text())
    robot = DHRobot.from_config(config["robot"])
    return {
        name: PoseProblem(robot, pose) for name, pose in poses_from_config(config["poses"]).items()
    }


def home_problem() -> PoseProblem:
    return paper_problems()[POSE]


def run(repeats: int = 21, solvers=SOLVERS) -> list[TimingRow]:
    """Median call time (ms), evaluations/s (of the call) and median search time (ms) of
    ``repeats`` full-budget runs per solver."""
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
        search = statistics.median(getattr(r, "search_s", r.time_s) for r in results)
        evaluations = statistics.median(r.evaluations for r in results)
        rows.append(TimingRow(name, 1e3 * seconds, evaluations / seconds, 1e3 * search))
    return rows


def reach(runs: int = 60, solver: str = "JADE+LM") -> list[ReachRow]:
    """Share of runs reaching f_pose <= 1e-9 (module docstring), per paper pose."""
    rows = []
    for pose, problem in paper_problems().items():
        warm_up(problem)
        results = [
            get_solver(solver).solve(
                problem, None, Budget(), run_generator(REACH_MASTER_SEED, pose, i)
            )
            for i in range(runs)
        ]
        reached = sum(r.f_pose <= EXACT for r in results) / runs
        first = [r.info["polishes"] == 1 and r.info["polish_converged"] for r in results
                 if "polishes" in r.info]  # fmt: skip
        seconds = statistics.median(r.time_s for r in results)
        evaluations = statistics.median(r.evaluations for r in results)
        polishes = max(r.info.get("polishes", 1) for r in results)
        restarts = max(r.info.get("polish_restarts_run", 0) for r in results)
        first_share = sum(first) / runs if first else float("nan")
        rows.append(
            ReachRow(pose, reached, first_share, 1e3 * seconds, evaluations, polishes, restarts)
        )
    return rows


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=21)
    parser.add_argument("--reach", type=int, metavar="RUNS", help="measure reach rates instead")
    parser.add_argument("--solver", default="JADE+LM", help="the solver of --reach")
    args = parser.parse_args(argv)
    if args.reach:
        print(f"{args.solver}: f_pose <= {EXACT:g} over {args.reach} runs per pose")
        for row in reach(args.reach, args.solver):
            print(
                f"{row.pose:20}  {100 * row.reached:5.1f}%  first polish"
                f" {100 * row.first_polish:5.1f}%  median {row.median_ms:7.2f}ms"
                f" {row.median_evaluations:,.0f} evaluations  max polishes {row.max_polishes}"
                f" (restarts {row.max_restarts})"
            )
        return 0
    print(f"{'solver':8}  {'median':>9}  {'evaluations/s':>13}")
    for row in run(args.repeats):
        print(f"{row.solver:8}  {row.median_ms:7.2f}ms  {row.evaluations_per_s:13,.0f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
