"""What LSQ-LM-jit's evaluations would be if its first attempt started at the seed library's
nearest configuration instead of the caller's start, computed exactly from today's method.

    python benchmarks/start_order.py [--queries 3000] [--robots UR5 panda kinova]

LSQ-LM-jit's run on a league query (:meth:`CompiledLeastSquaresLM.solve`): attempt 0 from the
caller's start (the league's nominal start), then attempts from the library's seeds s1, s2, ...
nearest the target (``library_seeds`` of them), then uniform draws, until one attempt's answer
passes the per-axis test. An attempt's LM depends on its start alone, so a run that starts at s1
and then takes the caller's start can be read off today's runs: per query, the shipped run (its
evaluations and attempts) and one attempt from s1 alone (``max_attempts`` 1, s1 as the initial
point). The reordered run costs

* s1's evaluations when s1's attempt succeeds;
* s1's plus the shipped run's when the shipped run's attempt 0 succeeded (s1 failed);
* the shipped run's otherwise: it tried s1 as its attempt 1 and failed there, so the reordered
  run makes the same attempts up to the same successful one.

The script checks the identity it rests on: where s1 succeeds, the shipped run ended at its
attempt 0 or at its attempt 1 with s1's evaluations. Evaluations (FK + Jacobian calls) do not
depend on the machine's load; the league's times follow them at ~1-3 us each plus the call's
fixed ~20-35 us. The runs have no time limit (the league's 5 ms cuts none on a quiet machine).
Prints, per robot: p50 / p99 / p99.9 of the evaluations, shipped and
reordered, and the share of queries solved by the first attempt.
"""

from __future__ import annotations

import argparse
import dataclasses
import sys
from pathlib import Path

import numpy as np

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO / "benchmarks"))

from league_goal import random_queries, shard_of  # noqa: E402

from ikbench.config import load_config  # noqa: E402
from ikbench.kinematics.objective import PoseProblem  # noqa: E402
from ikbench.kinematics.robots import load_robot  # noqa: E402
from ikbench.league.queries import query_poses  # noqa: E402
from ikbench.league.query_shard import league_start  # noqa: E402
from ikbench.solvers import Budget, get_solver, seeding  # noqa: E402
from ikbench.solvers.peers import seed_library  # noqa: E402

SOLVER = "LSQ-LM-jit"


def robot_evaluations(cfg, robot: str, count: int) -> dict[str, np.ndarray]:
    """{"shipped", "reordered": evaluations (count,), "shipped_first", "reordered_first":
    solved by the first attempt (count,) bool} on the robot's first ``count`` random queries."""
    shard = shard_of(cfg, robot, SOLVER, {}, count)
    solver = get_solver(SOLVER)
    hp = solver.resolve({**shard["hyperparameters"], "epsilon": float(shard["epsilon"])})
    alone = solver.resolve({**hp, "library_seeds": 0, "max_attempts": 1})
    # no time limit: a run cut by the clock on a loaded machine would not be today's method
    budget = dataclasses.replace(Budget.from_mapping(shard["budget"]), time_limit=None)
    model = load_robot(shard["robot"])
    start = league_start(shard, model)[None, :]
    library, m = seed_library.library_for(model), int(hp["library_seeds"])  # the solver's
    found = {key: np.empty(count) for key in ("shipped", "reordered")}
    firsts = {key: np.empty(count, dtype=bool) for key in ("shipped_first", "reordered_first")}
    for k, pose in enumerate(query_poses(random_queries(cfg, robot, count))):
        problem = PoseProblem.from_config(model, pose, shard["objective"])
        rng = seeding.run_generator(int(shard["master_seed"]), f"league:{robot}:{pose.name}", 0)
        shipped = solver.solve(problem, hp, budget, rng, initial_points=start)
        assert shipped.stop_reason == "tolerance", (robot, pose.name, shipped.stop_reason)
        target = problem.target
        s1 = library.seeds(target.position, target.rotation.ravel(), problem.lower,
                           problem.upper, m)[:1]  # fmt: skip
        first = solver.solve(problem, alone, budget, 0, initial_points=np.ascontiguousarray(s1))
        attempts = shipped.info["attempts"]
        if first.stop_reason == "tolerance":
            # the shipped run ended at its attempt 0 or at s1, its attempt 1, with s1's count
            assert attempts <= 2, (robot, pose.name, attempts)
            if attempts == 2:
                second = np.diff(shipped.evaluations_curve[:2])[0]
                assert second == first.evaluations, (robot, pose.name, second)
            found["reordered"][k] = first.evaluations
        elif attempts == 1:
            found["reordered"][k] = first.evaluations + shipped.evaluations
        else:
            found["reordered"][k] = shipped.evaluations
        found["shipped"][k] = shipped.evaluations
        firsts["shipped_first"][k] = attempts == 1
        firsts["reordered_first"][k] = first.stop_reason == "tolerance"
    return {**found, **firsts}


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--queries", type=int, default=3000)
    parser.add_argument("--robots", nargs="*", default=["UR5", "panda", "kinova"])
    args = parser.parse_args(argv)
    cfg = load_config(REPO / "config" / "config.yaml")
    print("| robot | order | evaluations p50 / p99 / p99.9 | first attempt % |")
    print("|---|---|---|---|")
    for robot in args.robots:
        found = robot_evaluations(cfg, robot, args.queries)
        for order in ("shipped", "reordered"):
            cuts = " / ".join(f"{np.percentile(found[order], p):.0f}" for p in (50, 99, 99.9))
            first = 100.0 * found[f"{order}_first"].mean()
            print(f"| {robot} | {order} | {cuts} | {first:.1f} |", flush=True)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
