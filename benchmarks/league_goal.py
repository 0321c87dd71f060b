"""Issue 29's goal per robot, outside the workflow: success, median and p99 time of LSQ-LM-jit
(before and after a change of its method) and the peers on the league's own queries.

    python benchmarks/league_goal.py [--queries 10000] [--tracik 2000] [--robots panda UR3]
        [--peers TRAC-IK RTB-LM] [--paired 2000] [--library]

For every robot of ``league.robots`` in config/config.yaml: the robot's random league queries
(:func:`ikbench.league.queries.build_queries`, the first ``--queries``), each solved by
:func:`ikbench.league.query_shard.solve_queries` exactly as a league shard solves them (nominal
start, the league's 5 ms time limit and 1e-5 per axis, paired generators; success judged by the
shard). Rows: LSQ-LM-jit "before" (``--before`` hyperparameters, default library_seeds 0 and
limit_stall_steps 0: uniform restarts and one stall window, bit for bit the method before the
seed library), LSQ-LM-jit "after" (its defaults), both on every query and run one after the
other per robot, and each of ``--peers`` (default TRAC-IK; e.g. RTB-LM, the toolbox's LM) on the
first ``--tracik`` queries. Columns: success %, median and p99 of ``time_s`` (the whole call,
ms), the median, 99th and 99.9th percentiles of evaluations (FK + Jacobian calls;
load-independent), the share solved by the first attempt (``iterations`` 0: the restart index
for LSQ-LM-jit and the shared loop's peers; a peer that reports none shows 100), and the
1-minute load average when the robot's rows began (``uptime``'s first number; times depend on
it). A peer that cannot load a robot has no row there (its reason is logged), never a 0 %
success.

On a loaded machine a wall-time p99 is the scheduler's (a call descheduled mid-way), so
``--paired N`` adds a second table: the first N queries solved by before, after and the peers in
turn (the order rotated from query to query, the shard's generators and harness: garbage
collector off during a call), each call timed by this thread's CPU time (``time.thread_time``,
which a descheduled call does not accumulate; TRAC-IK's second thread is not in it, so its CPU
time is a lower bound) beside its wall time: medians and p99s of one run, whose after/before
ratios compare like with like. ``--library`` adds a third: per robot, the seed library's build
(median of 3 builds, s), its stored arrays (MiB) and the peak Python-traced memory of one build
(``tracemalloc``, MiB); it is built once per robot, outside the timed calls (a shard's warm-up,
``solver.prepare``). Issue 29's goal holds on a robot when "after" reaches >= 99.9 % at a median
<= 0.5x the fastest peer's and a p99 <= that median.
"""

from __future__ import annotations

import argparse
import gc
import json
import os
import statistics
import sys
import time
import tracemalloc
from pathlib import Path

import numpy as np

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO / "src"))

from ikbench.config import load_config  # noqa: E402
from ikbench.kinematics import pose_error  # noqa: E402
from ikbench.kinematics.objective import PoseProblem  # noqa: E402
from ikbench.kinematics.robots import load_robot  # noqa: E402
from ikbench.league import settings as league_spec  # noqa: E402
from ikbench.league.queries import RANDOM, build_queries, query_poses  # noqa: E402
from ikbench.league.query_shard import CANNOT_LOAD, league_start, solve_queries  # noqa: E402
from ikbench.paper.studies import shard_name  # noqa: E402
from ikbench.solvers import Budget, get_solver, seeding  # noqa: E402
from ikbench.solvers.peers import seed_library  # noqa: E402
from ikbench.solvers.peers._loading import CannotLoadError  # noqa: E402
from ikbench.solvers.warmup import warm_up_solver  # noqa: E402

BEFORE = {"library_seeds": 0, "limit_stall_steps": 0}


def random_queries(cfg, robot: str, count: int):
    """The robot's first ``count`` random league queries (a DataFrame)."""
    spec = league_spec.queries_spec(cfg, robot)
    spec["random_queries"] = count
    queries = build_queries(spec)
    return queries[queries["set"] == RANDOM].reset_index(drop=True)


def runs_of(before: dict, count: int, tracik: int, peers) -> list[tuple]:
    """(solver, label, hyperparameter overrides, queries) of every row of a robot."""
    return [("LSQ-LM-jit", "before", before, count), ("LSQ-LM-jit", "after", {}, count),
            *((peer, "", {}, tracik) for peer in peers)]  # fmt: skip


def shard_of(cfg, robot: str, solver: str, hp: dict, count: int) -> dict:
    """The league shard spec of ``solver`` on the first ``count`` queries, ``hp`` added."""
    shard = league_spec.shard_spec(cfg, robot, solver, shard_name(0))
    shard.update(queries=[0, count], random_queries=count)
    shard["hyperparameters"] = {**shard["hyperparameters"], **hp}
    return shard


def robot_rows(cfg, robot: str, count: int, tracik: int, before: dict,
               peers=("TRAC-IK",)) -> list[dict]:  # fmt: skip
    """The rows of one robot (module docstring)."""
    queries = random_queries(cfg, robot, count)
    load = os.getloadavg()[0]
    rows = []
    for solver, label, hp, n in runs_of(before, count, tracik, peers):
        frame = solve_queries(shard_of(cfg, robot, solver, hp, n), queries.iloc[:n])
        if frame["stop_reason"].str.startswith(CANNOT_LOAD).all():
            continue  # stderr says why; never a 0 % success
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


def paired_rows(cfg, robot: str, count: int, before: dict, peers) -> list[dict]:
    """The paired CPU-time rows of one robot (module docstring, ``--paired``)."""
    queries = random_queries(cfg, robot, count)
    poses = query_poses(queries)
    runs = []
    for solver_name, label, hp, _ in runs_of(before, count, count, peers):
        shard = shard_of(cfg, robot, solver_name, hp, count)
        solver = get_solver(solver_name)
        hp = dict(shard["hyperparameters"])
        if "epsilon" in solver.defaults:
            hp.setdefault("epsilon", float(shard["epsilon"]))
        runs.append((f"{solver_name} {label}".strip(), solver, solver.resolve(hp), shard))
    shard = runs[0][3]
    model = load_robot(shard["robot"])
    budget = Budget.from_mapping(shard["budget"])
    start = league_start(shard, model)[None, :]
    problems = [PoseProblem.from_config(model, pose, shard["objective"]) for pose in poses]
    loaded = []
    for run in runs:  # kernels, libraries, models: outside the timing
        warm_up_solver(run[1], problems[0])
        try:
            run[1].solve(problems[0], run[2], budget, seeding.run_generator(0, "warm-up", 0),
                         initial_points=start)  # fmt: skip
        except CannotLoadError:  # its rows of the first table say why
            continue
        loaded.append(run)
    runs = loaded
    seed = int(shard["master_seed"])
    cpu, wall = np.empty((len(runs), count)), np.empty((len(runs), count))
    q = np.empty((len(runs), count, model.n_joints))
    load = os.getloadavg()[0]
    gc.collect()
    for k, problem in enumerate(problems):
        for j in np.roll(np.arange(len(runs)), k):
            _, solver, hp, _ = runs[j]
            rng = seeding.run_generator(seed, f"league:{model.name}:{problem.target.name}", 0)
            gc.disable()
            c0, w0 = time.thread_time_ns(), time.perf_counter_ns()
            result = solver.solve(problem, hp, budget, rng, initial_points=start)
            wall[j, k], cpu[j, k] = time.perf_counter_ns() - w0, time.thread_time_ns() - c0
            gc.enable()
            q[j, k] = result.q
    targets = np.array([p.target.matrix for p in problems])
    rows = []
    for j, (label, *_rest) in enumerate(runs):
        errors = pose_error.axis_errors(targets, model.fk(q[j])).reshape(count, 2)
        rows.append({
            "robot": robot, "solver": label, "queries": count,
            "success_pct": 100.0 * float(np.mean(np.all(errors <= float(shard["epsilon"]), 1))),
            **{f"{kind}_{name}_ms": 1e-6 * float(np.percentile(values[j], pct))
               for kind, values in (("cpu", cpu), ("wall", wall))
               for name, pct in (("median", 50), ("p99", 99))},
            "load_1min": load,
        })  # fmt: skip
    return rows


def library_row(cfg, robot: str) -> dict:
    """The seed library's build cost on one robot (module docstring, ``--library``)."""
    model = load_robot(shard_of(cfg, robot, "LSQ-LM-jit", {}, 1)["robot"])
    seed_library.warm_up()
    builds = [seed_library.build_library(model.chain) for _ in range(3)]
    tracemalloc.start()
    seed_library.build_library(model.chain)
    peak = tracemalloc.get_traced_memory()[1]
    tracemalloc.stop()
    library = builds[0]
    stored = sum(x.nbytes for x in (library.configs, library.features, library.angles))
    stored += library.grid[3].nbytes
    return {"robot": robot, "joints": model.n_joints, "configurations": len(library.configs),
            "build_s": statistics.median(b.build_s for b in builds), "stored_mib": stored / 2**20,
            "peak_mib": peak / 2**20, "load_1min": os.getloadavg()[0]}  # fmt: skip


def print_table(rows: list[dict], columns: list[tuple]) -> None:
    """A Markdown table of ``rows``: ``columns`` = [(header, row -> cell text)]."""
    print("\n| " + " | ".join(header for header, _ in columns) + " |")
    print("|" + "---|" * len(columns))
    for r in rows:
        print("| " + " | ".join(cell(r) for _, cell in columns) + " |")


def _number(key: str, spec: str):
    """The cell of row[key] formatted by ``spec``."""
    return lambda r: format(r[key], spec)


ROBOT_SOLVER = [("robot", lambda r: r["robot"]), ("solver", lambda r: r["solver"]),
                ("queries", _number("queries", "d")),
                ("success %", _number("success_pct", ".2f"))]  # fmt: skip
LOAD = ("load", _number("load_1min", ".2f"))
ROWS = [*ROBOT_SOLVER, ("median ms", _number("median_ms", ".3f")),
        ("p99 ms", _number("p99_ms", ".3f")),
        ("evals p50 / p99 / p99.9", lambda r: " / ".join(
            f"{r[f'evaluations_p{q}']:.0f}" for q in ("50", "99", "999"))),
        ("first attempt %", _number("first_attempt_pct", ".1f")), LOAD]  # fmt: skip
PAIRED = [*ROBOT_SOLVER, *((f"{kind} {name} ms", _number(f"{key}_{name}_ms", ".4f"))
                           for kind, key in (("CPU", "cpu"), ("wall", "wall"))
                           for name in ("median", "p99")), LOAD]  # fmt: skip
LIBRARY = [("robot", lambda r: r["robot"]), ("joints", _number("joints", "d")),
           ("configurations", _number("configurations", "d")),
           ("build ms", lambda r: f"{1e3 * r['build_s']:.1f}"),
           ("stored MiB", _number("stored_mib", ".2f")),
           ("peak MiB", _number("peak_mib", ".1f")), LOAD]  # fmt: skip


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--queries", type=int, default=10000, help="0: no first table")
    parser.add_argument("--tracik", type=int, default=2000)
    parser.add_argument("--robots", nargs="*", default=None, help="default: league.robots")
    parser.add_argument("--peers", nargs="*", default=["TRAC-IK"],
                        help="peers run on the first --tracik queries")  # fmt: skip
    parser.add_argument("--before", type=json.loads, default=BEFORE,
                        help="LSQ-LM-jit hyperparameters of the 'before' row (JSON)")  # fmt: skip
    parser.add_argument("--paired", type=int, default=0,
                        help="also time this many queries per robot by CPU time, solvers in "
                             "turn (module docstring)")  # fmt: skip
    parser.add_argument("--library", action="store_true",
                        help="also measure the seed library's build per robot")  # fmt: skip
    parser.add_argument("--json", type=Path, default=None, help="also write the rows here")
    args = parser.parse_args(argv)
    cfg = load_config(str(REPO / "config" / "config.yaml"))
    robots = args.robots or league_spec.league_robots(cfg)
    print(f"uptime load average at start: {os.getloadavg()}", flush=True)
    rows, paired, libraries = [], [], []
    for robot in robots:
        if args.library:
            libraries.append(library_row(cfg, robot))
        if args.queries:
            rows += robot_rows(cfg, robot, args.queries, args.tracik, args.before, args.peers)
        if args.paired:
            paired += paired_rows(cfg, robot, args.paired, args.before, args.peers)
        print(f"{robot} done, load {os.getloadavg()}", file=sys.stderr, flush=True)
    print(f"uptime load average at end: {os.getloadavg()}")
    for table, columns in ((rows, ROWS), (paired, PAIRED), (libraries, LIBRARY)):
        if table:
            print_table(table, columns)
    if args.json is not None:
        args.json.write_text(json.dumps({"rows": rows, "paired": paired, "library": libraries},
                                        indent=1) + "\n")  # fmt: skip
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
