"""Issue 18's goal per robot, outside the workflow: success, median and p99 time of LSQ-LM-jit
(before and after a change of its attempt) and TRAC-IK on the league's own queries.

    python benchmarks/league_goal.py [--queries 10000] [--tracik 2000] [--robots panda UR3]
        [--peers TRAC-IK RTB-LM]

For every robot of ``league.robots`` in config/config.yaml: the robot's random league queries
(:func:`ikbench.league.queries.build_queries`, the first ``--queries``), each solved by
:func:`ikbench.league.query_shard.solve_queries` exactly as a league shard solves them (nominal
start, the league's 5 ms time limit and 1e-5 per axis, paired generators; success judged by the
shard). Rows: LSQ-LM-jit "before" (``--before`` hyperparameters, default limit_weight 0 and
stall_steps 0: the attempt without joint-limit rows and stall stop, bit for bit the method as it
was), LSQ-LM-jit "after" (its defaults), both on every query and run alternately per robot, and
each of ``--peers`` (default TRAC-IK; e.g. RTB-LM, the toolbox's LM) on the first ``--tracik``
queries. Columns: success %, median and p99 of ``time_s`` (the whole call, ms), the median, 99th
and 99.9th percentiles of evaluations (FK + Jacobian calls; load-independent), the share solved
by the first attempt, and the 1-minute load average when the robot's rows began (``uptime``'s
first number; times depend on it). Issue 29's goal holds on a robot when "after" reaches
>= 99.9 % at a median <= 0.5x the fastest peer's and a p99 <= that median.
"""

from __future__ import annotations

import argparse
import json
import os
import sys
from pathlib import Path

import numpy as np

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO / "src"))

from ikbench.config import load_config  # noqa: E402
from ikbench.league import settings as league_spec  # noqa: E402
from ikbench.league.queries import RANDOM, build_queries  # noqa: E402
from ikbench.league.query_shard import solve_queries  # noqa: E402
from ikbench.paper.studies import shard_name  # noqa: E402

BEFORE = {"limit_weight": 0.0, "stall_steps": 0}


def robot_rows(cfg, robot: str, count: int, tracik: int, before: dict,
               peers=("TRAC-IK",)) -> list[dict]:  # fmt: skip
    """The three rows of one robot (module docstring)."""
    spec = league_spec.queries_spec(cfg, robot)
    spec["random_queries"] = count
    queries = build_queries(spec)
    queries = queries[queries["set"] == RANDOM].reset_index(drop=True)
    load = os.getloadavg()[0]
    runs = [("LSQ-LM-jit", "before", before, count), ("LSQ-LM-jit", "after", {}, count),
            *((peer, "", {}, tracik) for peer in peers)]  # fmt: skip
    rows = []
    for solver, label, hp, n in runs:
        shard = league_spec.shard_spec(cfg, robot, solver, shard_name(0))
        shard.update(queries=[0, n], random_queries=n)
        shard["hyperparameters"] = {**shard["hyperparameters"], **hp}
        frame = solve_queries(shard, queries.iloc[:n])
        ms = 1e3 * frame["time_s"].to_numpy()
        evaluations = frame["evaluations"].to_numpy(dtype=float)
        rows.append({
            "robot": robot, "solver": f"{solver} {label}".strip(), "queries": n,
            "success_pct": 100.0 * float(frame["success"].mean()),
            "median_ms": float(np.median(ms)), "p99_ms": float(np.percentile(ms, 99)),
            **{f"evaluations_p{name}": float(np.nanpercentile(evaluations, q))
               if np.isfinite(evaluations).any() else float("nan")
               for name, q in (("50", 50), ("99", 99), ("999", 99.9))},
            "first_attempt_pct": 100.0 * float((frame["iterations"] == 0).mean()),
            "load_1min": load,
        })  # fmt: skip
    return rows


def print_rows(rows: list[dict]) -> None:
    print(
        "| robot | solver | queries | success % | median ms | p99 ms | evals p50 / p99 / p99.9 "
        "| first attempt % | load |"
    )
    print("|---|---|---|---|---|---|---|---|---|")
    for r in rows:
        print(f"| {r['robot']} | {r['solver']} | {r['queries']} | {r['success_pct']:.2f} | "
              f"{r['median_ms']:.3f} | {r['p99_ms']:.3f} | {r['evaluations_p50']:.0f} / "
              f"{r['evaluations_p99']:.0f} / {r['evaluations_p999']:.0f} | "
              f"{r['first_attempt_pct']:.1f} | {r['load_1min']:.2f} |")  # fmt: skip


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--queries", type=int, default=10000)
    parser.add_argument("--tracik", type=int, default=2000)
    parser.add_argument("--robots", nargs="*", default=None, help="default: league.robots")
    parser.add_argument("--peers", nargs="*", default=["TRAC-IK"],
                        help="peers run on the first --tracik queries")  # fmt: skip
    parser.add_argument("--before", type=json.loads, default=BEFORE,
                        help="LSQ-LM-jit hyperparameters of the 'before' row (JSON)")  # fmt: skip
    parser.add_argument("--json", type=Path, default=None, help="also write the rows here")
    args = parser.parse_args(argv)
    cfg = load_config(str(REPO / "config" / "config.yaml"))
    robots = args.robots or league_spec.league_robots(cfg)
    print(f"uptime load average at start: {os.getloadavg()}", flush=True)
    rows = []
    for robot in robots:
        rows += robot_rows(cfg, robot, args.queries, args.tracik, args.before, args.peers)
        print(f"{robot} done, load {os.getloadavg()}", file=sys.stderr, flush=True)
    print(f"uptime load average at end: {os.getloadavg()}")
    print_rows(rows)
    if args.json is not None:
        args.json.write_text(json.dumps(rows, indent=1) + "\n")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
