"""Where a multi-attempt LSQ-LM-jit league call spends its time: the compiled attempts' own
work, their dispatch, the restarts' uniform draws, the seed library's lookup and the rest.

    python benchmarks/lsq_restart_profile.py [--queries 2000] [--robots baxter_left panda puma560]

Per robot, its first ``--queries`` random league queries are solved as a league shard solves
them (:mod:`league_goal`'s shard spec: nominal start, 5 ms, 1e-5 per axis, paired generators,
garbage collector off during a call), with timers wrapped around the names that
``CompiledLeastSquaresLM.solve`` calls in its module: every compiled call
(``restart_attempt``, and ``restart_run`` where it exists), ``initial_population`` (a uniform
draw) and ``_library_seeds`` (the lookup, where it runs in Python; inside ``restart_run`` it is
part of the kernel's work). A compiled call's time is split into its dispatch
(the median time of the same call refused at once: a NaN lower limit, so it returns before any
work; numba's checks and unboxing of every argument) and the kernel's own work (the rest of
it: LM, checks, curves, measures). "Rest" is the call's time (``perf_counter_ns`` around
``solve``) minus the parts: the Python of ``solve`` (settings, start, buffers, loop, result) and
the timers' own cost (two clock reads per timed piece, ~0.1 us). Rows: the calls that made >= 2
attempts, and those at or above the robot's 99th percentile of call time (all calls): medians
per call of each part (us), the median attempts and compiled calls per call, and the load.

``--paired N`` adds a second table where the present code runs against its Python loop in one
process: the first N queries, each solved in turn (the order alternating from query to query)
by ``solve`` as it is and by ``solve`` with ``restart_run`` replaced by :func:`python_loop`
(the loop ``solve`` ran before ``restart_run``: one compiled ``restart_attempt`` call per
attempt, the library lookup called from Python; the same answers, checked per query), each
call timed by this thread's CPU time (``time.thread_time_ns``) and by the wall clock: medians
and 99th percentiles over all N, over the calls of one attempt (where the two variants make
the same compiled call but for the stand-in's own Python and restart_run's three more
arguments) and over the calls with >= 2 attempts.
"""

from __future__ import annotations

import argparse
import gc
import os
import statistics
import sys
import time
from pathlib import Path

import numpy as np

REPO = Path(__file__).resolve().parents[1]
sys.path[:0] = [str(REPO / "src"), str(REPO / "benchmarks")]

from league_goal import print_table, random_queries, shard_of  # noqa: E402

from ikbench.config import load_config  # noqa: E402
from ikbench.kinematics.objective import PoseProblem  # noqa: E402
from ikbench.kinematics.robots import load_robot  # noqa: E402
from ikbench.league.queries import query_poses  # noqa: E402
from ikbench.solvers import Budget, get_solver, seeding  # noqa: E402
from ikbench.solvers.peers import least_squares, seed_library  # noqa: E402
from ikbench.solvers.warmup import warm_up_solver  # noqa: E402

ROBOTS = ("baxter_left", "panda", "puma560")
PARTS = ("kernel", "dispatch", "draws", "lookup", "rest")
KERNELS = ("restart_attempt", "restart_run")  # the compiled calls solve makes, where present


class Timers:
    """Wrappers of ``least_squares``' module-level names that add each call's ns to a tally."""

    def __init__(self) -> None:
        self.ns = dict.fromkeys(("compiled", "draws", "lookup"), 0)
        self.calls = 0
        self.saved = {}

    def wrap(self, name: str, part: str) -> None:
        if not hasattr(least_squares, name):  # e.g. no Python lookup: inside a compiled call
            return
        inner = self.saved[name] = getattr(least_squares, name)

        def timed(*args, **kwargs):
            t = time.perf_counter_ns()
            out = inner(*args, **kwargs)
            self.ns[part] += time.perf_counter_ns() - t
            self.calls += part == "compiled"
            return out

        setattr(least_squares, name, timed)

    def reset(self) -> None:
        self.ns = dict.fromkeys(self.ns, 0)
        self.calls = 0

    def restore(self) -> None:
        for name, inner in self.saved.items():
            setattr(least_squares, name, inner)


def dispatch_ns(kernel, args: tuple, repeats: int = 2000) -> float:
    """Median ns of ``kernel`` called with ``args`` (a refused call: no work)."""
    times = []
    for _ in range(repeats):
        t = time.perf_counter_ns()
        kernel(*args)
        times.append(time.perf_counter_ns() - t)
    return statistics.median(times)


class Recorder:
    """Records the arguments of the first compiled calls, to time their refused copies."""

    def __init__(self) -> None:
        self.args, self.inner = {}, {}

    def wrap(self, name: str) -> None:
        inner = self.inner[name] = getattr(least_squares, name)

        def recorded(*args):
            self.args.setdefault(name, tuple(a.copy() if isinstance(a, np.ndarray) else a
                                             for a in args))  # fmt: skip
            return inner(*args)

        setattr(least_squares, name, recorded)


def refused(args: tuple, lower_index: int = 1) -> tuple:
    """``args`` with a NaN first lower limit (and attempt index 0): the kernel returns at once."""
    args = list(args)
    lower = args[lower_index].copy()
    lower[0] = np.nan
    args[lower_index] = lower
    return tuple(args)


def league_calls(cfg, robot: str, count: int) -> tuple:
    """(solver, hp, budget, start, problems, rng_of): LSQ-LM-jit's league calls on the robot's
    first ``count`` random queries, its kernels and library warmed up; ``rng_of(problem)`` is
    the query's generator (a league shard's)."""
    shard = shard_of(cfg, robot, "LSQ-LM-jit", {}, count)
    solver = get_solver("LSQ-LM-jit")
    hp = solver.resolve({**shard["hyperparameters"], "epsilon": float(shard["epsilon"])})
    model, budget = load_robot(shard["robot"]), Budget.from_mapping(shard["budget"])
    start = (0.5 * (np.asarray(model.lower) + np.asarray(model.upper)))[None, :]
    problems = [PoseProblem.from_config(model, pose, shard["objective"])
                for pose in query_poses(random_queries(cfg, robot, count))]  # fmt: skip
    warm_up_solver(solver, problems[0])
    seed = int(shard["master_seed"])

    def rng_of(problem):
        return seeding.run_generator(seed, f"league:{model.name}:{problem.target.name}", 0)

    return solver, hp, budget, start, problems, rng_of


def robot_rows(cfg, robot: str, count: int) -> list[dict]:
    """The profile rows of one robot (module docstring)."""
    solver, hp, budget, start, problems, rng_of = league_calls(cfg, robot, count)
    recorder = Recorder()
    kernels = [name for name in KERNELS if hasattr(least_squares, name)]
    for name in kernels:
        recorder.wrap(name)
    for problem in problems[:200]:  # records every compiled call's arguments once
        solver.solve(problem, hp, budget, rng_of(problem), initial_points=start)
    for name, inner in recorder.inner.items():
        setattr(least_squares, name, inner)
    floors = {}
    for name, args in recorder.args.items():
        k_index = {"restart_attempt": 23}.get(name)
        args = refused(args)
        if k_index is not None:
            args = (*args[:k_index], 0, *args[k_index + 1 :])
        floors[name] = dispatch_ns(getattr(least_squares, name), args)
    timers = Timers()
    for name in kernels:
        timers.wrap(name, "compiled")
    timers.wrap("initial_population", "draws")
    timers.wrap("_library_seeds", "lookup")
    load = os.getloadavg()[0]
    records = []
    gc.collect()
    try:
        for problem in problems:
            rng = rng_of(problem)
            timers.reset()
            gc.disable()
            t = time.perf_counter_ns()
            result = solver.solve(problem, hp, budget, rng, initial_points=start)
            total = time.perf_counter_ns() - t
            gc.enable()
            records.append((total, dict(timers.ns), timers.calls, result.info["attempts"]))
    finally:
        timers.restore()
    floor = statistics.median(floors.values()) if floors else 0.0
    totals = np.array([r[0] for r in records])
    p99 = np.percentile(totals, 99)
    rows = []
    for label, chosen in (("attempts >= 2", [r for r in records if r[3] >= 2]),
                          ("call >= p99", [r for r in records if r[0] >= p99])):  # fmt: skip
        parts = {p: [] for p in PARTS}
        for total, ns, calls, _ in chosen:
            dispatch = calls * floor
            parts["dispatch"].append(dispatch)
            parts["kernel"].append(ns["compiled"] - dispatch)
            parts["draws"].append(ns["draws"])
            parts["lookup"].append(ns["lookup"])
            parts["rest"].append(total - ns["compiled"] - ns["draws"] - ns["lookup"])
        rows.append({
            "robot": robot, "calls": label, "count": len(chosen),
            "total_us": 1e-3 * statistics.median(r[0] for r in chosen),
            **{f"{p}_us": 1e-3 * statistics.median(parts[p]) for p in PARTS},
            "attempts": statistics.median(r[3] for r in chosen),
            "compiled_calls": statistics.median(r[2] for r in chosen),
            "dispatch_floor_us": 1e-3 * floor, "load_1min": load,
        })  # fmt: skip
    return rows


def python_loop(library):
    """A stand-in for ``least_squares.restart_run`` (same arguments and result) that runs its
    attempts as ``solve``'s Python loop did before it: one ``restart_attempt`` call each, the
    lookup (``seed_library.library_seeds`` on ``library.lookup_args``) called from Python."""
    restart_attempt = least_squares.restart_attempt

    def run(starts, *args):
        head, (deadline, seeded, population, *tail) = args[:21], args[21:29]
        m, diversity = args[31], args[32]
        ran, ended = restart_attempt(starts, *head, deadline, 0, seeded, population, *tail)
        k = 1
        if ran != 0 or m == 0:
            return ran, ended, k
        lower, upper, p_target, R_target = head[0], head[1], head[6], head[7]
        seeds = np.empty((m, lower.shape[0]))
        found = seed_library.library_seeds(p_target, R_target, *library.lookup_args, lower,
                                           upper, diversity, seeds)  # fmt: skip
        seeds = seeds[:found]
        while ran == 0 and k <= seeds.shape[0]:
            ran, ended = restart_attempt(seeds[k - 1 : k], *head, deadline, k, False, 1, *tail)
            k += 1
        return ran, ended, k

    return run


def paired_rows(cfg, robot: str, count: int) -> list[dict]:
    """The paired rows of one robot (module docstring, ``--paired``)."""
    solver, hp, budget, start, problems, rng_of = league_calls(cfg, robot, count)
    compiled = least_squares.restart_run
    variants = {"python loop": python_loop(seed_library.library_for(problems[0].robot)),
                "restart_run": compiled}  # fmt: skip
    cpu, wall = np.empty((2, count)), np.empty((2, count))
    attempts = np.empty(count)
    load = os.getloadavg()[0]
    gc.collect()
    try:
        for k, problem in enumerate(problems):
            answers = []
            for j in (0, 1) if k % 2 == 0 else (1, 0):
                least_squares.restart_run = list(variants.values())[j]
                rng = rng_of(problem)
                gc.disable()
                c0, w0 = time.thread_time_ns(), time.perf_counter_ns()
                result = solver.solve(problem, hp, budget, rng, initial_points=start)
                wall[j, k], cpu[j, k] = time.perf_counter_ns() - w0, time.thread_time_ns() - c0
                gc.enable()
                answers.append((result.q.tobytes(), result.evaluations, result.stop_reason))
            if answers[0] != answers[1] and "time_limit" not in (answers[0][2], answers[1][2]):
                raise AssertionError(f"{robot} query {k}: the two variants differ")
            attempts[k] = result.info["attempts"]
    finally:
        least_squares.restart_run = compiled
    rows = []
    for label, chosen in (("all", attempts >= 1), ("attempts 1", attempts == 1),
                          ("attempts >= 2", attempts >= 2)):  # fmt: skip
        for j, variant in enumerate(variants):
            rows.append({
                "robot": robot, "calls": label, "variant": variant, "count": int(chosen.sum()),
                **{f"{kind}_{name}_us": 1e-3 * float(np.percentile(values[j, chosen], pct))
                   for kind, values in (("cpu", cpu), ("wall", wall))
                   for name, pct in (("median", 50), ("p99", 99))},
                "load_1min": load,
            })  # fmt: skip
    return rows


PAIRED = [("robot", lambda r: r["robot"]), ("calls", lambda r: r["calls"]),
          ("variant", lambda r: r["variant"]), ("count", lambda r: f"{r['count']}"),
          *((f"{kind} {name} us", lambda r, key=f"{key}_{name}_us": f"{r[key]:.1f}")
            for kind, key in (("CPU", "cpu"), ("wall", "wall")) for name in ("median", "p99")),
          ("load", lambda r: f"{r['load_1min']:.2f}")]  # fmt: skip
COLUMNS = [("robot", lambda r: r["robot"]), ("calls", lambda r: r["calls"]),
           ("count", lambda r: f"{r['count']}"), ("call us", lambda r: f"{r['total_us']:.1f}"),
           *((f"{p} us", lambda r, p=p: f"{r[f'{p}_us']:.1f}") for p in PARTS),
           ("attempts", lambda r: f"{r['attempts']:.0f}"),
           ("compiled calls", lambda r: f"{r['compiled_calls']:.0f}"),
           ("one dispatch us", lambda r: f"{r['dispatch_floor_us']:.2f}"),
           ("load", lambda r: f"{r['load_1min']:.2f}")]  # fmt: skip


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--queries", type=int, default=2000, help="0: no profile table")
    parser.add_argument("--robots", nargs="*", default=list(ROBOTS))
    parser.add_argument("--paired", type=int, default=0,
                        help="also this many queries, both variants (docstring)")  # fmt: skip
    args = parser.parse_args(argv)
    cfg = load_config(str(REPO / "config" / "config.yaml"))
    print(f"uptime load average at start: {os.getloadavg()}", flush=True)
    rows, paired = [], []
    for robot in args.robots:
        rows += robot_rows(cfg, robot, args.queries) if args.queries else []
        paired += paired_rows(cfg, robot, args.paired) if args.paired else []
        print(f"{robot} done, load {os.getloadavg()}", file=sys.stderr, flush=True)
    print(f"uptime load average at end: {os.getloadavg()}")
    for table, columns in ((rows, COLUMNS), (paired, PAIRED)):
        if table:
            print_table(table, columns)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
