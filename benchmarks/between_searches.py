"""What a run's bookkeeping costs between two searches: the same two numpy draws (a run's initial
population and its kernel stream's seed, as ``Solver.search`` makes them) timed right after
6 ms of other work, and back to back.

    python benchmarks/between_searches.py            # 200 samples per case, medians in us

Cases: after one PSO search of the paper's budget on the UR3's home pose (what a Monte Carlo job
does between two runs), after a 6 ms numba loop, a 6 ms Python loop, a 6 ms sleep, and after
nothing. On the shared 2-core machine of docs/costs.md the draws take 5-8x longer right after
a search than back to back (docs/costs.md, "A Monte Carlo job"): Python work done once per run
pays that, so the Monte Carlo job draws every run's generator before its runs and builds their
rows after them (ikbench.paper.montecarlo.shard_rows).
"""

from __future__ import annotations

import statistics
import sys
import time
from pathlib import Path

import numpy as np
import yaml

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO / "src"))

from numba import njit  # noqa: E402

from ikbench.config import validate_config  # noqa: E402
from ikbench.kinematics.objective import PoseProblem  # noqa: E402
from ikbench.kinematics.pose import poses_from_config  # noqa: E402
from ikbench.kinematics.robots import load_robot  # noqa: E402
from ikbench.solvers import Budget, get_solver, seeding  # noqa: E402
from ikbench.solvers._random import new_stream  # noqa: E402

GAP_S = 0.006


@njit(cache=False)
def _numba_loop(n):
    total = 0.0
    for i in range(n):
        total += np.sqrt(i)
    return total


def _python_loop():
    started = time.perf_counter()
    while time.perf_counter() - started < GAP_S:
        pass


def cases() -> dict:
    """{case: the work done before each timed pair of draws}."""
    cfg = validate_config(yaml.safe_load((REPO / "config" / "config.yaml").read_text()))
    robot = load_robot(cfg["robot"])
    problem = PoseProblem.from_config(robot, poses_from_config(cfg["poses"])["home"],
                                      cfg["objective"])  # fmt: skip
    solver, budget = get_solver("PSO"), Budget()
    _numba_loop(10)
    loop_n = 3_000_000  # ~6 ms here
    return {
        "after a PSO search": lambda: solver.solve(problem, {}, budget,
                                                   seeding.run_stream(1, "home", 0)[1]),
        "after a 6 ms numba loop": lambda: _numba_loop(loop_n),
        "after a 6 ms Python loop": _python_loop,
        "after a 6 ms sleep": lambda: time.sleep(GAP_S),
        "back to back": lambda: None,
    }  # fmt: skip


def measure(samples: int = 200) -> dict[str, float]:
    """{case: median us of the two draws (initial population (30, 6), stream seed)}."""
    lower, upper = np.full(6, -np.pi), np.full(6, np.pi)
    out = {}
    for name, work in cases().items():
        times = []
        for run in range(samples):
            _, rng = seeding.run_stream(1, "home", run)
            work()
            started = time.perf_counter()
            seeding.initial_population(rng, 30, lower, upper)
            new_stream(rng)
            times.append(time.perf_counter() - started)
        out[name] = statistics.median(times) * 1e6
    return out


if __name__ == "__main__":
    for case, us in measure().items():
        print(f"{case:26} {us:7.1f} us")
