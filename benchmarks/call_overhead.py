"""LSQ-LM-jit's league call, this checkout against git ref REF, in one run: per robot, the call
(``time_s``), the call's CPU time (this thread's, ``time.thread_time``: a call descheduled
mid-way does not accumulate it, so on a loaded machine its p99 is the call's, not the
scheduler's), its overhead (``time_s - search_s``: the call beyond its compiled search) and its
search, medians and 99th percentiles, with success and evaluations.

    python benchmarks/call_overhead.py --baseline REF [--queries 2000] [--rounds 3]
        [--robots UR5 kinova puma560 panda]

Each (round, robot, tree) is one fresh process that solves the robot's first ``--queries``
random league queries as a league shard does (the loop of
:func:`ikbench.league.query_shard.solve_queries`: nominal start, the league's 5 ms time limit
and 1e-5 per axis, paired generators, garbage collector off during a call; success judged by
the per-axis errors of the answers), on that tree's code; the trees alternate robot by robot, so a
change of the machine's load falls on both. A cell is the median over rounds of the round's
statistic; the ratio is new / old of those. Before the rounds each tree's kernels are compiled
(or loaded) by an untimed run. ``same``: whether the most common digest of the rounds (every
answer q, its evaluations and stop reason) is the same on both trees, and how many
rounds differ from it (the 5 ms time limit can cut a query of a round on a loaded machine at
another attempt: such a round differs from the others of its own tree as well).
"""

from __future__ import annotations

import argparse
import os
import statistics
import sys
import tempfile
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO / "benchmarks"))

from bench import _child_json, _tree  # noqa: E402

ROBOTS = ("UR5", "kinova", "puma560", "panda")

_CHILD = """
import gc, hashlib, json, sys, time
import numpy as np
sys.path[:0] = [sys.argv[1] + "/src", sys.argv[1] + "/benchmarks"]
from league_goal import random_queries, shard_of
from ikbench.config import load_config
from ikbench.kinematics import pose_error
from ikbench.kinematics.objective import PoseProblem
from ikbench.kinematics.robots import load_robot
from ikbench.league.queries import query_poses
from ikbench.solvers import Budget, get_solver, seeding
from ikbench.solvers.warmup import warm_up_solver
cfg = load_config(sys.argv[1] + "/config/config.yaml")
robot, n = sys.argv[2], int(sys.argv[3])
shard = shard_of(cfg, robot, "LSQ-LM-jit", {}, n)
solver = get_solver("LSQ-LM-jit")
hp = solver.resolve({**shard["hyperparameters"], "epsilon": float(shard["epsilon"])})
model, budget = load_robot(shard["robot"]), Budget.from_mapping(shard["budget"])
start = (0.5 * (np.asarray(model.lower) + np.asarray(model.upper)))[None, :]
problems = [PoseProblem.from_config(model, pose, shard["objective"])
            for pose in query_poses(random_queries(cfg, robot, n))]
warm_up_solver(solver, problems[0])
solver.solve(problems[0], hp, budget, seeding.run_generator(0, "warm-up", 0), initial_points=start)
seed, out = int(shard["master_seed"]), np.empty((n, 3))
q, evaluations, digest = np.empty((n, model.n_joints)), np.empty(n), hashlib.sha256()
gc.collect()
for k, problem in enumerate(problems):
    rng = seeding.run_generator(seed, f"league:{model.name}:{problem.target.name}", 0)
    gc.disable()
    cpu = time.thread_time_ns()
    result = solver.solve(problem, hp, budget, rng, initial_points=start)
    cpu = time.thread_time_ns() - cpu
    gc.enable()
    out[k] = 1e6 * result.time_s, 1e6 * result.search_s, 1e-3 * cpu
    q[k], evaluations[k] = result.q, result.evaluations
    digest.update(result.q.tobytes() + f"{result.evaluations},{result.stop_reason}".encode())
errors = pose_error.axis_errors(np.array([p.target.matrix for p in problems]), model.fk(q))
call, search, cpu = out.T
print(json.dumps({
    "success_pct": 100.0 * float(np.mean(np.all(errors.reshape(n, 2) <= hp["epsilon"], 1))),
    **{f"{name}_p{pct}": float(np.percentile(x, pct)) for name, x in
       (("call", call), ("cpu", cpu), ("over", call - search), ("search", search))
       for pct in (50, 99)},
    "evals_p50": float(np.median(evaluations)), "evals_p99": float(np.percentile(evaluations, 99)),
    "load_1min": float(__import__("os").getloadavg()[0]), "digest": digest.hexdigest()[:16],
}))
"""

CELLS = ("call_p50", "call_p99", "cpu_p50", "cpu_p99", "over_p50", "over_p99", "search_p50")


def rounds_of(baseline: str, robots, queries: int, n_rounds: int) -> dict:
    """{robot: {"new": [round dict], "old": [...]}}, the trees alternating per robot."""
    found = {robot: {"new": [], "old": []} for robot in robots}
    with tempfile.TemporaryDirectory() as tmp:
        trees = {"new": REPO, "old": _tree(baseline, Path(tmp))}
        for tree in trees.values():  # compile (or load) each tree's kernels: no timed round does
            _child_json(_CHILD, tree, robots[0], 10)
        for r in range(n_rounds):
            for robot in robots:
                order = list(trees.items()) if r % 2 == 0 else list(trees.items())[::-1]
                for label, tree in order:
                    found[robot][label].append(_child_json(_CHILD, tree, robot, queries))
                print(f"round {r + 1}: {robot} done, load {os.getloadavg()}", file=sys.stderr,
                      flush=True)  # fmt: skip
    return found


def table(found: dict, baseline: str) -> str:
    """The Markdown table of :func:`rounds_of`'s rounds (module docstring)."""
    head = ["robot", "tree", "success %", "evals p50 / p99",
            *(f"{cell.replace('_', ' ')} us" for cell in CELLS), "load", "same"]  # fmt: skip
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for robot, trees in found.items():
        med = {label: {key: statistics.median(r[key] for r in rounds)
                       for key in (*CELLS, "success_pct", "evals_p50", "evals_p99", "load_1min")}
               for label, rounds in trees.items()}  # fmt: skip
        modal = {label: statistics.mode(r["digest"] for r in rounds)
                 for label, rounds in trees.items()}  # fmt: skip
        odd = sum(r["digest"] != modal["new"] for rounds in trees.values() for r in rounds)
        same = ("yes" if modal["new"] == modal["old"] else "NO") + (f" ({odd} odd)" if odd else "")
        for label in ("old", "new"):
            m = med[label]
            name = baseline if label == "old" else "this checkout"
            lines.append("| " + " | ".join([
                robot, name, f"{m['success_pct']:.2f}",
                f"{m['evals_p50']:.0f} / {m['evals_p99']:.0f}",
                *(f"{m[cell]:.1f}" for cell in CELLS), f"{m['load_1min']:.2f}",
                same,
            ]) + " |")  # fmt: skip
        ratio = [f"{med['new'][cell] / med['old'][cell]:.3f}" for cell in CELLS]
        lines.append("| " + " | ".join([robot, "new / old", "", "", *ratio, "", ""]) + " |")
    return "\n".join(lines)


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--baseline", metavar="REF", required=True, help="git ref to compare")
    parser.add_argument("--queries", type=int, default=2000)
    parser.add_argument("--rounds", type=int, default=3)
    parser.add_argument("--robots", nargs="*", default=list(ROBOTS))
    args = parser.parse_args(argv)
    print(f"uptime load average at start: {os.getloadavg()}", flush=True)
    found = rounds_of(args.baseline, args.robots, args.queries, args.rounds)
    print(f"uptime load average at end: {os.getloadavg()}")
    print(table(found, args.baseline))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
