"""ikbench micro-benchmarks: median timings after warm-up (time.perf_counter, many repeats).

    python benchmarks/bench.py                      # every section
    python benchmarks/bench.py --only fitness lm    # some sections
    python benchmarks/bench.py --json bench.json    # also write the rows as JSON
    python benchmarks/bench.py --only fullbudget --baseline main   # old vs new, one run

The machine may be shared and noisy: compare rows of ONE run (ratios), not runs.

Adding a section: write ``def bench_<name>(ctx: Context) -> list[Row]`` and decorate it with
``@section("<name>")``; it then appears in ``--only`` and in the table.
"""

from __future__ import annotations

import argparse
import json
import platform
import statistics
import sys
import time
from collections.abc import Callable
from dataclasses import asdict, dataclass
from pathlib import Path

import numpy as np
import yaml

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO / "src"))
sys.path.insert(0, str(REPO / "benchmarks"))  # the helper modules beside this script

from ikbench.kinematics import chain_kernels, dh_kernels, linalg_kernels  # noqa: E402
from ikbench.kinematics.objective import Penalty, PoseProblem  # noqa: E402
from ikbench.kinematics.pose import Pose, poses_from_config  # noqa: E402
from ikbench.kinematics.robot import DHRobot  # noqa: E402


@dataclass(frozen=True)
class Row:
    """One timing: ``median_us`` per ``unit`` (e.g. per candidate), over ``repeats`` samples."""

    section: str
    name: str
    median_us: float
    unit: str
    repeats: int
    note: str = ""


@dataclass(frozen=True)
class Context:
    """What every section gets: the robot, the configured poses and the repeat count."""

    robot: DHRobot
    poses: dict[str, Pose]
    config: dict
    repeats: int
    seed: int
    baseline: str | None = None


SECTIONS: dict[str, Callable[[Context], list[Row]]] = {}


def section(name: str):
    """Register ``func(ctx) -> list[Row]`` as benchmark section ``name``."""

    def register(func):
        SECTIONS[name] = func
        return func

    return register


def median_seconds(call: Callable[[], object], repeats: int, warm: int = 20) -> float:
    """Median wall time (s) of ``call()`` over ``repeats`` timed calls after ``warm`` untimed."""
    for _ in range(warm):
        call()
    samples = []
    for _ in range(repeats):
        start = time.perf_counter()
        call()
        samples.append(time.perf_counter() - start)
    return statistics.median(samples)


# ----------------------------------------------------------------------------- fitness
POPULATION = 30


def _kernel_call(problem: PoseProblem, pop: np.ndarray, fitness, f_pose) -> Callable[[], None]:
    """The raw kernel call PoseProblem.evaluate makes, without its Python checks."""
    args = (pop, *problem._args, *problem._params, fitness, f_pose, problem._work)
    return lambda: chain_kernels.evaluate_population(*args)


@section("fitness")
def bench_fitness(ctx: Context) -> list[Row]:
    """evaluate_population on a 30-candidate population: cost per candidate by penalty."""
    rng = np.random.default_rng(ctx.seed)
    target = ctx.poses["near_singular"]
    pop = rng.uniform(ctx.robot.lower, ctx.robot.upper, (POPULATION, ctx.robot.n_joints))
    fitness, f_pose = np.empty(POPULATION), np.empty(POPULATION)
    cases = [
        ("barrier", "sigma_min certified > eps by Cholesky, else Jacobi SVD"),
        ("smooth", "full Jacobi sigma_min of every candidate"),
        ("none", "FK + residual only"),
    ]
    rows = []
    for kind, note in cases:
        problem = PoseProblem(ctx.robot, target, Penalty(kind))
        wrapped = median_seconds(lambda p=problem: p.evaluate(pop, fitness, f_pose), ctx.repeats)
        raw = median_seconds(_kernel_call(problem, pop, fitness, f_pose), ctx.repeats)
        per = 1e6 / POPULATION
        rows.append(
            Row(
                "fitness",
                f"PoseProblem.evaluate {kind}",
                wrapped * per,
                "candidate",
                ctx.repeats,
                note,
            )
        )
        rows.append(
            Row(
                "fitness",
                f"evaluate_population {kind}",
                raw * per,
                "candidate",
                ctx.repeats,
                "kernel only",
            )
        )
    J = ctx.robot.jacobian(pop)
    reference = median_seconds(lambda: np.linalg.svd(J, compute_uv=False), ctx.repeats // 4)
    rows.append(
        Row(
            "fitness",
            "numpy svd of 30 Jacobians",
            reference * 1e6 / POPULATION,
            "candidate",
            ctx.repeats // 4,
            "reference scale only",
        )
    )
    return rows


# ----------------------------------------------------------------------------- chain
def _chain_robots(ctx: Context, tmp: Path) -> list[tuple[str, object]]:
    """(label, robot): the UR3 from DH, from the URDF written from it, and every 7-joint arm of
    the registry (skipped when the robots extra is missing)."""
    from ikbench.kinematics.robots import load_robot, registry_robot
    from ikbench.kinematics.urdf_write import robot_urdf

    path = tmp / "ur3.urdf"
    path.write_text(robot_urdf(ctx.robot))
    urdf = load_robot({"urdf": str(path), "base_link": "base_link", "tip_link": "flange"})
    robots = [("UR3 from DH", ctx.robot), ("UR3 from URDF", urdf)]
    for name in ctx.config.get("robots") or {}:
        try:
            robot = registry_robot(ctx.config, name)
        except ValueError as exc:  # e.g. rtb-data not installed
            print(f"chain: skipping {name}: {exc}", file=sys.stderr)
            continue
        if robot.n_joints == 7:
            robots.append((f"{name} (7 joints, URDF)", robot))
    return robots


@section("chain")
def bench_chain(ctx: Context) -> list[Row]:
    """Population fitness (barrier penalty, 30 candidates) per candidate: the DH kernel on the
    UR3's DH arrays, and the general chain kernel on the UR3 from DH, from its URDF and on the
    7-joint arms. The DH kernel and the chain kernel on the UR3 from DH alternate call by call
    (the ratio of one load). The issue's bar: UR3 from URDF within 1.3x of the DH kernel."""
    import tempfile

    rng = np.random.default_rng(ctx.seed)
    fitness, f_pose = np.empty(POPULATION), np.empty(POPULATION)
    work = np.empty(linalg_kernels.workspace_size(7))
    rows = []
    target = ctx.poses["near_singular"]
    dh_problem = PoseProblem(ctx.robot, target, Penalty("barrier"))
    pop = rng.uniform(ctx.robot.lower, ctx.robot.upper, (POPULATION, 6))
    dh_args = (pop, *dh_kernels.dh_arrays(ctx.robot), *dh_problem._args[4:], *dh_problem._params)
    calls = {"dh": lambda: dh_kernels.evaluate_population(*dh_args, fitness, f_pose, work),
             "chain": _kernel_call(dh_problem, pop, fitness, f_pose)}  # fmt: skip
    for call in calls.values():  # warm
        call()
    alternated = _alternate(calls, ctx.repeats)  # the two kernels on the same UR3, alternating
    dh, per = alternated["dh"], 1e6 / POPULATION
    rows.append(Row("chain", "DH kernel, UR3", dh * per, "candidate", ctx.repeats, "reference"))
    rows.append(Row("chain", "chain kernel, UR3 from DH, alternating with the DH kernel",
                    alternated["chain"] * per, "candidate", ctx.repeats,
                    f"{alternated['chain'] / dh:.3f}x the DH kernel"))  # fmt: skip
    with tempfile.TemporaryDirectory() as tmp:
        robots = _chain_robots(ctx, Path(tmp))
    for label, robot in robots:
        if label.startswith("UR3"):  # the DH row's target and candidates
            problem, candidates = PoseProblem(robot, target, Penalty("barrier")), pop
        else:
            T = robot.fk(rng.uniform(robot.lower, robot.upper))
            problem = PoseProblem(robot, Pose("q*", T[:3, 3], T[:3, :3]), Penalty("barrier"))
            candidates = rng.uniform(robot.lower, robot.upper, (POPULATION, robot.n_joints))
        seconds = median_seconds(_kernel_call(problem, candidates, fitness, f_pose), ctx.repeats)
        note = f"{seconds / dh:.2f}x the DH kernel"
        rows.append(Row("chain", f"chain kernel, {label}", seconds * per, "candidate",
                        ctx.repeats, note))  # fmt: skip
    return rows


# ----------------------------------------------------------------------------- lm
@section("lm")
def bench_lm(ctx: Context) -> list[Row]:
    """ikbench.solvers.levenberg_marquardt.solve_lm from home on each configured pose (skipped if
    lm.py is absent)."""
    try:
        from ikbench.solvers import levenberg_marquardt as lm
    except ImportError as exc:
        return [Row("lm", "solve_lm", float("nan"), "solve", 0, f"skipped: {exc}")]
    if hasattr(lm, "warm_up"):
        lm.warm_up()
    rows = []
    for name, pose in ctx.poses.items():
        result = lm.solve_lm(ctx.robot, pose)
        seconds = median_seconds(lambda p=pose: lm.solve_lm(ctx.robot, p), ctx.repeats // 10, 3)
        note = f"{result.iterations} iterations, residual {result.residual:.2e}"
        rows.append(Row("lm", f"solve_lm {name}", seconds * 1e6, "solve", ctx.repeats // 10, note))
    return rows


# ----------------------------------------------------------------------------- random
@section("random")
def bench_random(ctx: Context) -> list[Row]:
    """One uniform draw inside a numba call: from a numpy Generator passed in (unboxed on every
    call) against the solvers' xoshiro256** stream (ikbench.solvers._random)."""
    from numba import njit

    from ikbench.solvers import _random

    generator = np.random.default_rng(ctx.seed)
    stream = _random.new_stream(generator)
    with_generator = njit(lambda g: g.random())
    with_stream = njit(lambda s: _random.uniform(s))
    cases = (
        ("Generator argument", lambda: with_generator(generator), "what the stream avoids"),
        ("xoshiro stream", lambda: with_stream(stream), "what the solvers' kernels use"),
    )
    rows = []
    for label, call, note in cases:
        seconds = median_seconds(call, ctx.repeats)
        rows.append(Row("random", f"numba call, {label}", 1e6 * seconds, "call", ctx.repeats, note))
    return rows


# ----------------------------------------------------------------------------- solvers
@section("solvers")
def bench_solvers(ctx: Context) -> list[Row]:
    """Full-budget runs (N 30, T_max 500, early stop off) per solver, via solver_timing.run:
    the median call time (the row) and the median search time (the note)."""
    sys.path.insert(0, str(REPO / "benchmarks"))
    import solver_timing

    repeats = max(11, ctx.repeats // 100)
    return [
        Row(
            "solvers",
            f"{row.solver} run",
            row.median_ms * 1e3,
            "run",
            repeats,
            f"{row.evaluations_per_s / 1e6:.2f} M evaluations/s; search {row.search_ms:.2f} ms",
        )
        for row in solver_timing.run(repeats)
    ]


# ----------------------------------------------------------------------------- fullbudget
FULL_BUDGET = ("PSO", "GWO", "GA", "JADE", "ALO")
FULL_BUDGET_GOALS_MS = {"PSO": 8.0, "GWO": 8.0, "GA": 8.0, "JADE": 8.0, "ALO": 25.0}  # issue 20
FULL_BUDGET_ROUNDS = 5

_TIMING_CHILD = """
import json, statistics, sys, time
sys.path[:0] = [sys.argv[1] + "/src", sys.argv[1] + "/benchmarks"]
import solver_timing
from ikbench.solvers.seeding import run_generator
from ikbench.solvers.warmup import warm_up_all
from ikbench.solvers import Budget, get_solver
problem = solver_timing.home_problem()
warm_up_all(problem)
budget = Budget(population=30, max_iterations=500, stagnation=None)
found = {}
for name in sys.argv[3].split(","):
    solver, walls, cpus = get_solver(name), [], []
    for r in range(int(sys.argv[2])):
        rng = run_generator(solver_timing.MASTER_SEED, solver_timing.POSE, r)
        wall, cpu = time.perf_counter(), time.process_time()
        solver.solve(problem, None, budget, rng)
        cpus.append(time.process_time() - cpu)
        walls.append(time.perf_counter() - wall)
    found[name] = [1e3 * statistics.median(walls), 1e3 * statistics.median(cpus)]
print(json.dumps(found))
"""


def _alternating_rounds(ctx, n_rounds: int, run_round) -> dict[str, list[dict]]:
    """{"new": [...], and "old" with --baseline}: ``run_round(tree)`` n_rounds times per tree,
    the trees alternating (this checkout, and git ref ctx.baseline in a temporary worktree)."""
    import tempfile

    with tempfile.TemporaryDirectory() as tmp:
        trees = {"new": REPO}
        if ctx.baseline:
            trees["old"] = _tree(ctx.baseline, Path(tmp))
        rounds: dict[str, list[dict]] = {label: [] for label in trees}
        for _ in range(n_rounds):
            for label, tree in trees.items():
                rounds[label].append(run_round(tree))
    return rounds


def _child_json(script: str, *args) -> dict:
    """The JSON object a child script prints last, run as ``python -c script *args`` (a fresh
    process: the tree named in args is the code it imports)."""
    import subprocess

    command = [sys.executable, "-c", script, *map(str, args)]
    out = subprocess.run(command, check=True, capture_output=True, text=True).stdout
    return json.loads(out.strip().splitlines()[-1])


def _tree(ref: str, into: Path) -> Path:
    """The src/, benchmarks/ and config/ of git ref ``ref`` of this repository, under ``into``."""
    import subprocess

    archive = subprocess.run(["git", "-C", str(REPO), "archive", ref, "src", "benchmarks",
                              "config"], check=True, capture_output=True).stdout  # fmt: skip
    subprocess.run(["tar", "-x", "-C", str(into)], input=archive, check=True)
    return into


def _timing_round(tree: Path, repeats: int) -> dict[str, list[float]]:
    """{solver: [median wall ms, median CPU ms]} of ``repeats`` full-budget runs per solver (a
    clock around each solve call), run on ``tree``'s code in a fresh process."""
    return _child_json(_TIMING_CHILD, tree, repeats, ",".join(FULL_BUDGET))


@section("fullbudget")
def bench_fullbudget(ctx: Context) -> list[Row]:
    """Full-budget runs (N 30, T_max 500, early stop off, the UR3 home pose, solver_timing's
    seeds) of PSO, GWO, GA, JADE and ALO: the median wall time of the solve call per solver
    (the row) and its median process CPU time (less sensitive to a loaded machine), against the
    issue's goal; with ``--baseline REF`` also git ref REF's code, in the same run: rounds of
    one fresh process per tree, alternating, medians over all runs of a tree, and the ratios
    new / old (wall and CPU)."""
    repeats = max(7, ctx.repeats // 400)
    rounds = _alternating_rounds(ctx, FULL_BUDGET_ROUNDS, lambda tree: _timing_round(tree, repeats))
    medians = {label: {s: [statistics.median(r[s][k] for r in found) for k in (0, 1)]
                       for s in FULL_BUDGET} for label, found in rounds.items()}  # fmt: skip
    rows = []
    for solver in FULL_BUDGET:
        wall, cpu = medians["new"][solver]
        note = f"CPU {cpu:.2f} ms; goal <= {FULL_BUDGET_GOALS_MS[solver]:g} ms (issue's machine)"
        if "old" in medians:
            old_wall, old_cpu = medians["old"][solver]
            note = (f"{ctx.baseline}: {old_wall:.2f} ms (CPU {old_cpu:.2f}); new / old: wall "
                    f"{wall / old_wall:.3f}, CPU {cpu / old_cpu:.3f}; {note}")  # fmt: skip
        rows.append(Row("fullbudget", f"{solver} full-budget run", wall * 1e3, "run",
                        repeats * FULL_BUDGET_ROUNDS, note))  # fmt: skip
    return rows


# ----------------------------------------------------------------------------- analytic
ANALYTIC_ROUNDS = 5  # alternating rounds of the Python reference and the compiled closed form
ANALYTIC_QUERIES = 10_000  # targets of one solve_batch(method="analytic") call


def _alternating_medians(calls: dict[str, Callable[[], object]], repeats: int) -> dict:
    """{label: median s} of each call over ANALYTIC_ROUNDS rounds, the calls alternating round
    by round (the median of the rounds' medians: the same load for every call)."""
    found: dict[str, list[float]] = {label: [] for label in calls}
    for _ in range(ANALYTIC_ROUNDS):
        for label, call in calls.items():
            found[label].append(median_seconds(call, max(20, repeats // ANALYTIC_ROUNDS), 3))
    return {label: statistics.median(values) for label, values in found.items()}


def _floor_spec(ctx: Context, folder: Path) -> Path:
    """The league child's spec (see :func:`_league_spec`) with the Analytic solver alone on the
    league's first random queries, no solve_batch."""
    path = _league_spec(ctx, folder)
    spec = json.loads(path.read_text())
    spec.update(solvers={"Analytic": [{}, LEAGUE_QUERIES["fast"]]}, workers=[])
    path.write_text(json.dumps(spec))
    return path


@section("analytic")
def bench_analytic(ctx: Context) -> list[Row]:
    """The closed-form UR IK on the UR3: the Monte Carlo's per-run label (the Python reference
    analytic.branch_columns against the compiled analytic_kernels.branch_columns) and all
    solutions of one pose (analytic.analytic_solutions against the compiled kernel called from
    Python), alternating in one process on random configurations; solve_batch(method="analytic")
    per query on ANALYTIC_QUERIES of the league's random targets on 1 and 2 workers; and the
    league's "Analytic" call (its ``time_s``, league protocol, one fresh process per round, with
    ``--baseline REF`` REF's code alternating in the same run) against the issue's goals."""
    import tempfile

    from ikbench.kinematics import analytic, analytic_kernels
    from ikbench.solvers import analytic_batch
    from ikbench.solvers.batch import solve_batch

    robot = ctx.robot
    analytic_kernels.warm_up()
    rng = np.random.default_rng(ctx.seed)
    qs = rng.uniform(robot.lower, robot.upper, size=(64, robot.n_joints))
    targets = robot.fk(qs)
    answers = qs + rng.normal(scale=0.05, size=qs.shape)  # a solver's answer near a solution
    geometry, lower, upper = analytic_kernels.ur_arrays(robot)
    Q, codes = np.empty((8, 6)), np.empty(8, dtype=np.int64)
    kernel_targets = [linalg_kernels.kernel_array(T) for T in targets]
    calls = iter(range(10**9))

    def cycling(function):
        def one() -> None:
            i = next(calls) % len(qs)
            function(i)

        return one

    medians = _alternating_medians({
        "labels Python": cycling(lambda i: analytic.branch_columns(robot, targets[i], answers[i])),
        "labels compiled": cycling(lambda i: analytic_kernels.branch_columns(robot, targets[i],
                                                                             answers[i])),
        "all Python": cycling(lambda i: analytic.analytic_solutions(robot, targets[i])),
        "all compiled": cycling(lambda i: analytic_kernels.ur_solutions(
            geometry, lower, upper, kernel_targets[i], Q, codes)),
    }, ctx.repeats)  # fmt: skip
    us = {label: seconds * 1e6 for label, seconds in medians.items()}
    repeats = ANALYTIC_ROUNDS * max(20, ctx.repeats // ANALYTIC_ROUNDS)
    rows = [
        Row("analytic", "branch_columns, Python reference", us["labels Python"], "call", repeats,
            "analytic.branch_columns (nearest_solution): the Monte Carlo's labels before"),
        Row("analytic", "branch_columns, compiled", us["labels compiled"], "call", repeats,
            f"the Monte Carlo's labels now; {us['labels Python'] / us['labels compiled']:.1f}x "
            "faster in the same run"),
        Row("analytic", "analytic_solutions, Python reference", us["all Python"], "pose", repeats,
            "every solution, labels and residuals"),
        Row("analytic", "ur_solutions kernel, called from Python", us["all compiled"], "pose",
            repeats, f"every solution and label; {us['all Python'] / us['all compiled']:.0f}x"),
    ]  # fmt: skip
    from ikbench.league.queries import random_configuration

    seed = int(ctx.config["protocol"]["master_seed"])
    league_qs = [random_configuration(robot, seed, i) for i in range(ANALYTIC_QUERIES)]
    league_targets = robot.fk(np.array(league_qs))
    analytic_batch.warm_up()
    found = {1: [], 2: []}  # workers -> per call (wall, CPU, median query) s per query
    for _ in range(ANALYTIC_ROUNDS):
        for workers, calls in found.items():
            cpu = time.process_time()
            result = solve_batch(league_targets, robot, method="analytic", workers=workers)
            cpu = time.process_time() - cpu
            M = len(result)
            calls.append((result.wall_s / M, cpu / M, float(np.median(result.time_s)),
                          float(result.success.mean())))  # fmt: skip
    for workers, calls in found.items():
        wall, cpu, query, success = (statistics.median(c[k] for c in calls) for k in range(4))
        rows.append(Row("analytic", f"solve_batch(method='analytic'), {workers} worker(s)",
                        wall * 1e6, "query", ANALYTIC_ROUNDS,
                        f"{ANALYTIC_QUERIES} league targets per call, wall of the call / M "
                        f"(median of the calls); CPU {cpu * 1e6:.2f} us per query, median "
                        f"query on its worker {query * 1e6:.2f} us; success {100 * success:.2f} "
                        "%; goal <= 5 us per query"))  # fmt: skip
    with tempfile.TemporaryDirectory() as tmp:
        spec = _floor_spec(ctx, Path(tmp))
        rounds = _alternating_rounds(ctx, LEAGUE_ROUNDS, lambda tree: _league_round(tree, spec))
    floor = {label: _round_medians(found).get("Analytic") for label, found in rounds.items()}
    call, search, overhead, qps = _league_cells(floor["new"])
    note = (f"search {search} us, overhead {overhead}, mean CPU time of a call "
            f"{floor['new']['cpu'] * 1e6:.1f} us; goal <= 15 us")  # fmt: skip
    if floor.get("old"):
        old = _call_s(floor["old"])
        note += (f"; {ctx.baseline}: {old * 1e6:.1f} us (CPU {floor['old']['cpu'] * 1e6:.1f} us),"
                 f" new / old {_call_s(floor['new']) / old:.3f}")  # fmt: skip
    rows.append(Row("analytic", "Analytic league call", _call_s(floor["new"]) * 1e6, "query",
                    LEAGUE_QUERIES["fast"] * LEAGUE_ROUNDS, note))  # fmt: skip
    return rows


# ----------------------------------------------------------------------------- peers
@section("peers")
def bench_peers(ctx: Context) -> list[Row]:
    """The league's peers from the nominal start on random reachable targets (one solve each,
    no time limit; TRAC-IK with its 5 ms timeout; a peer whose package is missing is skipped)."""
    from ikbench.solvers import get_solver
    from ikbench.solvers.warmup import warm_up_all as warm_up

    rng = np.random.default_rng(ctx.seed)
    qs = rng.uniform(ctx.robot.lower, ctx.robot.upper, size=(64, ctx.robot.n_joints))
    problems = [PoseProblem(ctx.robot, Pose.from_transform(f"q{i}", ctx.robot.fk(q)))
                for i, q in enumerate(qs)]  # fmt: skip
    warm_up(problems[0])
    start = (0.5 * (ctx.robot.lower + ctx.robot.upper))[None]
    rows = []
    for name in ("LSQ-LM-jit", "LSQ-LM", "LM-restarts", "Analytic", "TRAC-IK", "RTB-LM", "RTB-GN",
                 "RTB-NR", "Pinocchio-CLIK"):  # fmt: skip
        solver = get_solver(name)
        try:
            solver.solve(problems[0], None, None, 0, initial_points=start)
        except ImportError as exc:
            rows.append(Row("peers", name, float("nan"), "solve", 0, f"skipped: {exc}"))
            continue
        times = [solver.solve(p, None, None, i, initial_points=start).time_s
                 for i, p in enumerate(problems * max(1, ctx.repeats // 640))]  # fmt: skip
        rows.append(
            Row(
                "peers",
                name,
                float(np.median(times)) * 1e6,
                "solve",
                len(times),
                "random reachable targets, nominal start",
            )
        )
    return rows


# ----------------------------------------------------------------------------- league
LEAGUE_QUERIES = {"fast": 400, "slow": 40}  # random queries per solver: peers / metaheuristics


def league_problems(ctx: Context, count: int) -> tuple[list[PoseProblem], list[str]]:
    """The league's first ``count`` random queries (TRAC-IK's protocol: FK of uniform
    configurations) as problems with the config's objective, and their pose names."""
    from ikbench.league.queries import random_configuration

    seed = int(ctx.config["protocol"]["master_seed"])
    objective = ctx.config["objective"]
    problems, names = [], []
    for i in range(count):
        name = f"r{i:05d}"
        pose = Pose.from_transform(name, ctx.robot.fk(random_configuration(ctx.robot, seed, i)))
        problems.append(PoseProblem.from_config(ctx.robot, pose, objective))
        names.append(name)
    return problems, names


LEAGUE_ROUNDS = 3
LEAGUE_WORKERS = (1, 2)  # solve_batch's workers in the league section

_LEAGUE_CHILD = """
import gc, json, statistics, sys, time
sys.path[:0] = [sys.argv[1] + "/src"]
import numpy as np
from ikbench.kinematics.objective import PoseProblem
from ikbench.kinematics.pose import Pose
from ikbench.kinematics.robot import DHRobot
from ikbench.solvers import seeding
from ikbench.solvers.warmup import warm_up_all
from ikbench.solvers import Budget, get_solver
spec = json.loads(open(sys.argv[2]).read())
robot, transforms = DHRobot.from_config(spec["robot"]), np.load(spec["transforms"])
names = [f"r{i:05d}" for i in range(spec["queries"])]
problems = [PoseProblem.from_config(robot, Pose.from_transform(n, T), spec["objective"])
            for n, T in zip(names, transforms)]
warm_up_all(problems[0])
budget, start = Budget(time_limit=spec["time_limit"]), 0.5 * (robot.lower + robot.upper)
found = {}
for name, (hp, count) in spec["solvers"].items():
    try:
        solver = get_solver(name)
        if "epsilon" in solver.defaults:
            hp.setdefault("epsilon", spec["epsilon"])
        hp = solver.resolve(hp)
        solver.solve(problems[0], hp, budget, 0, initial_points=start[None])
    except (ImportError, KeyError, ValueError):  # not in this tree, or its package missing
        continue
    walls, calls, searches = [], [], []
    gc.collect()
    rngs = [seeding.run_generator(spec["seed"], f"league:{n}", 0) for n in names[:count]]
    cpu = time.thread_time()  # this thread's CPU time over all the calls (numba's idle workers
    for rng, problem in zip(rngs, problems):  # would count in the process's)
        gc.disable()
        wall = time.perf_counter()
        result = solver.solve(problem, hp, budget, rng, initial_points=start[None])
        walls.append(time.perf_counter() - wall)
        gc.enable()
        calls.append(result.time_s)
        searches.append(getattr(result, "search_s", None))
    cpu = (time.thread_time() - cpu) / count
    found[name] = {"wall": statistics.median(walls), "cpu": cpu,
                   "time_s": statistics.median(calls),
                   "search_s": None if None in searches else statistics.median(searches),
                   "qps": count / sum(walls), "queries": count}
try:
    from ikbench.solvers import batch
except ImportError:
    batch = None
for workers in spec["workers"] if batch else ():
    batch.warm_up()
    out = batch.solve_batch(np.load(spec["batch_transforms"]), robot, epsilon=spec["epsilon"],
                            seed=spec["seed"], workers=workers)
    found[f"solve_batch, {workers} worker(s)"] = {"qps": out.throughput, "queries": len(out),
                                                  "success": float(out.success.mean())}
print(json.dumps(found))
"""


def _league_spec(ctx: Context, folder: Path) -> Path:
    """The league section's child spec (JSON in ``folder``): robot, objective, time limit,
    epsilon, seed, per solver (hyperparameters, queries), the league's first random queries
    and :data:`BATCH_QUERIES` of them for solve_batch (.npy), written once so that every tree
    solves the same targets."""
    from ikbench.league.queries import random_configuration

    league = ctx.config["league"]
    seed = int(ctx.config["protocol"]["master_seed"])
    qs = np.array([random_configuration(ctx.robot, seed, i) for i in range(BATCH_QUERIES)])
    transforms = ctx.robot.fk(qs)
    np.save(folder / "batch.npy", transforms)
    np.save(folder / "league.npy", transforms[: LEAGUE_QUERIES["fast"]])
    solvers = {}
    for name, entry in league["solvers"].items():  # a tenth of a subset solver's queries
        entry = dict(entry or {})
        subset = entry.pop("queries", None)
        count = LEAGUE_QUERIES["fast"] if subset is None else min(LEAGUE_QUERIES["slow"],
                                                                  subset // 10)  # fmt: skip
        solvers[name] = (entry, count)
    spec = {"robot": ctx.config["robot"], "objective": ctx.config["objective"], "seed": seed,
            "time_limit": float(league["time_limit_s"]), "epsilon": float(league["epsilon"]),
            "solvers": solvers, "queries": LEAGUE_QUERIES["fast"], "workers": LEAGUE_WORKERS,
            "transforms": str(folder / "league.npy"),
            "batch_transforms": str(folder / "batch.npy")}  # fmt: skip
    path = folder / "league.json"
    path.write_text(json.dumps(spec))
    return path


def _league_round(tree: Path, spec: Path) -> dict[str, dict]:
    """{solver: {wall, time_s, search_s (None where the tree has none), qps, queries} and
    {"solve_batch, W worker(s)": {qps, queries, success}}: one round of every league solver one
    call at a time (medians over its queries) and solve_batch, on ``tree``'s code in a fresh
    process."""
    return _child_json(_LEAGUE_CHILD, tree, spec)


def _round_medians(found: list[dict]) -> dict[str, dict]:
    """Per solver, the median over rounds of each of its numbers (None stays None)."""
    medians = {}
    for solver, first in found[0].items():
        medians[solver] = {k: None if v is None else statistics.median(r[solver][k] for r in found)
                           for k, v in first.items()}  # fmt: skip
    return medians


def _call_s(numbers: dict) -> float:
    """One solver's median call (s) on one tree: its ``time_s``; where the tree has no
    ``search_s`` (time_s was the search then), the clock around the call; for solve_batch the
    wall time per query."""
    if "wall" not in numbers:
        return 1 / numbers["qps"]
    return numbers["time_s"] if numbers["search_s"] is not None else numbers["wall"]


def _league_cells(numbers: dict | None) -> list[str]:
    """Markdown cells call, search (us), overhead (%), queries/s of one solver on one tree;
    "—" where the tree has no such solver or no search_s."""
    if numbers is None:
        return ["—"] * 4
    qps = f"{numbers['qps']:,.0f}"
    if "wall" not in numbers:  # solve_batch: throughput only
        return ["—", "—", "—", qps]
    call, search = _call_s(numbers), numbers["search_s"]
    if search is None:
        return [f"{call * 1e6:.1f}", "—", "—", qps]
    return [f"{call * 1e6:.1f}", f"{search * 1e6:.1f}", f"{100 * (call - search) / call:.0f} %",
            qps]  # fmt: skip


def league_markdown(medians: dict[str, dict[str, dict]], baseline: str | None) -> str:
    """The before/after table: per solver (and solve_batch) call (median time_s), search
    (median search_s), overhead ((call - search) / call) and queries per second, for
    ``baseline`` and this tree, and this tree's call / the baseline's."""
    labels = [label for label in ("old", "new") if label in medians]
    heads = {"old": baseline, "new": "this tree"}
    metrics = ("call us", "search us", "overhead", "queries/s")
    columns = [f"{m} ({heads[label]})" for m in metrics for label in labels]
    lines = ["| solver | queries | " + " | ".join(columns) + " | call new / old |"]  # per query
    lines.append("|" + "---|" * (len(columns) + 3))
    for solver, numbers in medians["new"].items():
        cells = {label: _league_cells(medians[label].get(solver)) for label in labels}
        row = [cells[label][i] for i in range(len(metrics)) for label in labels]
        old = medians.get("old", {}).get(solver)
        ratio = "—" if old is None else f"{_call_s(numbers) / _call_s(old):.2f}"
        lines.append(f"| {solver} | {numbers['queries']} | " + " | ".join(row) + f" | {ratio} |")
    return "\n".join(lines)


@section("league")
def bench_league(ctx: Context) -> list[Row]:
    """Every league solver on the league's protocol (the UR3's random queries, nominal start,
    epsilon and time limit of the config's league section, one call at a time as
    league.query_shard calls it; subset solvers on a tenth of their league queries, at most
    40): per solver the median call (``time_s``), median search (``search_s``), the overhead
    (call - search) as a share of the call and the queries per second; and solve_batch's
    throughput on 1 and 2 workers. Rounds of one fresh process per tree; with ``--baseline
    REF`` git ref REF's code too, alternating, in the same run. Prints a markdown table of
    the medians over rounds (old and new side by side)."""
    import tempfile

    with tempfile.TemporaryDirectory() as tmp:
        spec = _league_spec(ctx, Path(tmp))
        rounds = _alternating_rounds(ctx, LEAGUE_ROUNDS, lambda tree: _league_round(tree, spec))
    medians = {label: _round_medians(found) for label, found in rounds.items()}
    print(league_markdown(medians, ctx.baseline), end="\n\n")
    rows = []
    for solver, numbers in medians["new"].items():
        call, search, overhead, qps = _league_cells(numbers)
        note = f"search {search} us, overhead {overhead}, {qps} queries/s"
        if "old" in medians:
            note += f"; {ctx.baseline}: " + ", ".join(_league_cells(medians["old"].get(solver)))
        rows.append(Row("league", solver, _call_s(numbers) * 1e6, "query",
                        numbers["queries"] * LEAGUE_ROUNDS, note))  # fmt: skip
    return rows


# ----------------------------------------------------------------------------- call floor
CALL_FLOOR_ROUNDS = 5
REPORT_REPEATS = 20  # frame_measures runs per timing, inside one compiled loop


def _repeated(kernel):
    """A compiled ``loop(repeats, *args)`` running ``kernel(*args)`` that many times: a kernel's
    own time as a compiled caller pays it, without numba's per-call dispatch from Python."""
    from numba import njit

    @njit
    def loop(repeats, *args):
        for _ in range(repeats):
            kernel(*args)

    return loop


def _answered_solver():
    """A Solver whose solve returns its ``answer`` attribute at once: what any solve call costs
    before a solver does anything (the timed wrapper, the call and its arguments)."""
    from ikbench.solvers.base import Solver

    class Answered(Solver):
        name = "answered"
        answer = None

        def solve(self, problem, hyperparameters=None, budget=None, rng=None, *,
                  initial_points=None):  # fmt: skip
            return self.answer

    return Answered()


@section("call_floor")
def bench_call_floor(ctx: Context) -> list[Row]:
    """Where an LSQ-LM-jit call on the league protocol goes beyond its search: on the league's
    first random queries (nominal start, the league's epsilon and time limit), per query and
    round, the call (``time_s``), its search (``search_s``), the answer's report as the call
    computes it (``measure_kernels.frame_measures`` from the last check's FK and J: the errors
    and sigma_min's Jacobi SVD; inside the compiled attempt, so timed in a compiled loop
    without Python's dispatch), one SolverResult record, and a bare call (a Solver returning
    a finished result: the floor of any solve call); medians over queries and rounds, one
    process. The floor row adds the last three: what a call that returns the answer with its
    measures costs beyond its search at least, and its share of search + floor."""
    from ikbench.kinematics import chain_kernels, measure_kernels
    from ikbench.solvers import Budget, get_solver, seeding
    from ikbench.solvers.base import SolverResult
    from ikbench.solvers.warmup import warm_up_all

    league = ctx.config["league"]
    problems, names = league_problems(ctx, LEAGUE_QUERIES["fast"])
    warm_up_all(problems[0])
    solver = get_solver("LSQ-LM-jit")
    hp = solver.resolve({"epsilon": float(league["epsilon"])})
    budget = Budget(time_limit=float(league["time_limit_s"]))
    start = (0.5 * (ctx.robot.lower + ctx.robot.upper))[None]
    seed = int(ctx.config["protocol"]["master_seed"])
    samples = {key: [] for key in ("call", "search", "report", "record", "bare")}
    clock, bare = time.perf_counter, _answered_solver()
    report = _repeated(measure_kernels.frame_measures)
    for _ in range(CALL_FLOOR_ROUNDS):
        for name, problem in zip(names, problems, strict=True):
            rng = seeding.run_generator(seed, f"league:{name}", 0)
            result = solver.solve(problem, hp, budget, rng, initial_points=start)
            samples["call"].append(result.time_s)
            samples["search"].append(result.search_s)
            q, out = result.q, np.empty(6)
            T, J = np.empty((4, 4)), np.empty((6, q.shape[0]))
            chain_kernels.fk_jacobian(q, *problem.kernel_args[:4], T, J)
            args = (T, J, *problem.kernel_args[4:], *problem.kernel_params, False, out)
            began = clock()
            report(REPORT_REPEATS, *args)
            samples["report"].append((clock() - began) / REPORT_REPEATS)
            began = clock()
            SolverResult(q=q, fitness=result.fitness, f_pose=result.f_pose,
                         measures=result.measures, best_fitness=result.best_fitness,
                         best_f_pose=result.best_f_pose, evaluations_curve=result.evaluations_curve,
                         evaluations=result.evaluations, iterations=result.iterations,
                         stop_reason=result.stop_reason, search_s=result.search_s,
                         solver=result.solver, info=result.info)  # fmt: skip
            samples["record"].append(clock() - began)
            bare.answer = result
            began = clock()
            bare.solve(problem, hp, budget, rng, initial_points=start)
            samples["bare"].append(clock() - began)
    med = {key: 1e6 * statistics.median(values) for key, values in samples.items()}
    med["floor"] = med["report"] + med["record"] + med["bare"]
    count = len(samples["call"])
    overhead = med["call"] - med["search"]
    share, least = 100 * overhead / med["call"], 100 * med["floor"] / (med["search"] + med["floor"])
    notes = {
        "call": f"overhead (call - search) {overhead:.1f} us = {share:.0f} %",
        "search": "search_s: the attempts, draws and checks",
        "report": "the answer's measures from the check's FK and J (sigma_min's SVD)",
        "record": "one SolverResult",
        "bare": "a solve that returns at once: the floor of a call",
        "floor": f"report + record + bare call = {least:.0f} % of search + floor",
    }  # fmt: skip
    labels = {"call": "LSQ-LM-jit call (time_s)", "search": "LSQ-LM-jit search (search_s)",
              "report": "answer's report (frame_measures)", "record": "SolverResult record",
              "bare": "bare solve call", "floor": "least overhead of a call"}  # fmt: skip
    return [Row("call_floor", labels[key], med[key], "query", count, notes[key]) for key in med]


# ----------------------------------------------------------------------------- league shard
SHARD_SOLVERS = ("LSQ-LM-jit", "TRAC-IK", "Analytic")
SHARD_QUERIES, SHARD_ROUNDS = 1000, 3

_SHARD_CHILD = """
import copy, json, sys, time
sys.path[:0] = [sys.argv[1] + "/src"]
from ikbench.league import queries as league_queries
from ikbench.league import query_shard as league_shard
from ikbench.league import settings as league_spec
from ikbench.config import load_config
cfg = copy.deepcopy(load_config(sys.argv[1] + "/config/config.yaml"))
n = int(sys.argv[2])
cfg["league"].update(random_queries=n, queries_per_shard=n, workspace_study=None, poses=[],
                     solvers={s: {} for s in sys.argv[3].split(",")})
table = league_queries.build_queries(league_spec.queries_spec(cfg, "UR3"))
found = {}
for name in sys.argv[3].split(","):
    shard = league_spec.shard_spec(cfg, "UR3", name, "0000")
    try:
        league_shard.solve_queries(shard, table.iloc[:3])
    except ImportError:
        continue
    wall = time.perf_counter()
    frame = league_shard.solve_queries(shard, table)
    wall = time.perf_counter() - wall
    found[name] = [1e3 * wall / n, 1e3 * (wall - frame["time_s"].sum()) / n]
print(json.dumps(found))
"""


def _shard_round(tree: Path) -> dict[str, list[float]]:
    """{solver: [wall ms per query, harness ms per query]} of one league shard of
    :data:`SHARD_QUERIES` UR3 queries per solver, run on ``tree``'s code in a fresh process."""
    return _child_json(_SHARD_CHILD, tree, SHARD_QUERIES, ",".join(SHARD_SOLVERS))


@section("league_shard")
def bench_league_shard(ctx: Context) -> list[Row]:
    """league.query_shard.solve_queries on the UR3's first random queries: per solver the
    median wall time per query of the whole shard (row) and its harness (the shard's wall time
    minus the reported solve calls, per query: problems, seeds, errors, the frame); with
    ``--baseline REF`` also git ref REF's code, alternating fresh processes, and new / old."""
    rounds = _alternating_rounds(ctx, SHARD_ROUNDS, _shard_round)
    rows = []
    for solver in rounds["new"][0]:
        medians = {label: [statistics.median(r[solver][k] for r in found) for k in (0, 1)]
                   for label, found in rounds.items()}  # fmt: skip
        wall, harness = medians["new"]
        note = f"harness {harness * 1e3:.0f} us per query"
        if "old" in medians:
            old_wall, old_harness = medians["old"]
            note += (f"; {ctx.baseline}: wall {old_wall * 1e3:.0f} us, harness "
                     f"{old_harness * 1e3:.0f} us; new / old: wall {wall / old_wall:.2f}, "
                     f"harness {harness / old_harness:.2f}")  # fmt: skip
        rows.append(Row("league_shard", solver, wall * 1e3, "query",
                        SHARD_QUERIES * SHARD_ROUNDS, note))  # fmt: skip
    return rows


# ----------------------------------------------------------------------------- batch
BATCH_QUERIES = 20000
SERIAL_QUERIES = 2000


def _tracik_share(payload) -> float:
    """Wall time (s) of one process solving its share of targets with TRAC-IK, one call each
    (the league's protocol); run in a child process (one per core)."""
    from ikbench.kinematics.objective import PoseProblem as Problem
    from ikbench.solvers import Budget, get_solver

    robot, transforms, time_limit, epsilon = payload
    solver = get_solver("TRAC-IK")
    hp = solver.resolve({"epsilon": epsilon})
    budget = Budget(time_limit=time_limit)
    start = (0.5 * (robot.lower + robot.upper))[None, :]
    problems = [Problem(robot, Pose.from_transform(f"t{k}", T)) for k, T in enumerate(transforms)]
    solver.solve(problems[0], hp, budget, 0, initial_points=start)
    started = time.perf_counter()
    for k, problem in enumerate(problems):
        solver.solve(problem, hp, budget, k, initial_points=start)
    return time.perf_counter() - started


@section("batch")
def bench_batch(ctx: Context) -> list[Row]:
    """Throughput (queries / s) on the league's random queries (TRAC-IK's protocol, the UR3):
    ikbench.solve_batch on every core and on one, LSQ-LM-jit one call at a time (the league's
    path, its time limit), and TRAC-IK one call at a time in one process per core, all in this
    run (the machine is shared: compare the ratios)."""
    import multiprocessing
    import os
    from concurrent.futures import ProcessPoolExecutor

    from ikbench.solvers import Budget, batch, get_solver, seeding

    spec = ctx.config["league"]
    epsilon, time_limit = float(spec["epsilon"]), float(spec["time_limit_s"])
    seed = int(ctx.config["protocol"]["master_seed"])
    from ikbench.league.queries import random_configuration

    qs = np.array([random_configuration(ctx.robot, seed, i) for i in range(BATCH_QUERIES)])
    transforms = ctx.robot.fk(qs)
    batch.warm_up()
    rows = []
    for workers in (None, 1):
        result = batch.solve_batch(transforms, ctx.robot, epsilon=epsilon, seed=seed,
                                   workers=workers)  # fmt: skip
        label = f"solve_batch, {result.workers} worker{'s' * (result.workers > 1)}"
        note = (f"{result.throughput:,.0f} queries/s, success {100 * result.success.mean():.3f} %"
                f", median query {np.median(result.time_s) * 1e6:.1f} us, "
                f"{result.attempts.mean():.3f} attempts per query")  # fmt: skip
        rows.append(Row("batch", label, 1e6 * result.wall_s / len(result), "query",
                        len(result), note))  # fmt: skip
    problems, names = league_problems(ctx, SERIAL_QUERIES)
    solver = get_solver("LSQ-LM-jit")
    hp = solver.resolve({"epsilon": epsilon})
    budget = Budget(time_limit=time_limit)
    start = (0.5 * (ctx.robot.lower + ctx.robot.upper))[None, :]
    solver.solve(problems[0], hp, budget, 0, initial_points=start)
    solved, started = 0, time.perf_counter()
    for problem, name in zip(problems, names, strict=True):
        rng = seeding.run_generator(seed, f"league:{name}", 0)
        solved += solver.solve(problem, hp, budget, rng, initial_points=start).stop_reason == (
            "tolerance"
        )
    serial = time.perf_counter() - started
    ratio = serial / len(problems) / (rows[0].median_us * 1e-6)
    rows.append(Row("batch", "LSQ-LM-jit one call at a time", 1e6 * serial / len(problems),
                    "query", len(problems),
                    f"{len(problems) / serial:,.0f} queries/s on one core, {solved} solved; "
                    f"solve_batch on every core: {ratio:.1f}x its throughput"))  # fmt: skip
    cores = os.cpu_count() or 1
    shares = np.array_split(transforms[:SERIAL_QUERIES], cores)
    payloads = [(ctx.robot, share, time_limit, epsilon) for share in shares]
    try:
        spawn = multiprocessing.get_context("spawn")  # no fork after numba's OpenMP threads
        with ProcessPoolExecutor(cores, mp_context=spawn) as pool:
            walls = list(pool.map(_tracik_share, payloads))
    except ImportError as exc:
        rows.append(Row("batch", "TRAC-IK", float("nan"), "query", 0, f"skipped: {exc}"))
        return rows
    throughput = SERIAL_QUERIES / max(walls)
    rows.append(Row("batch", f"TRAC-IK, {cores} processes", 1e6 / throughput, "query",
                    SERIAL_QUERIES, f"{throughput:,.0f} queries/s (one call at a time per "
                    f"process; the slowest process's wall); solve_batch: "
                    f"{1e6 / rows[0].median_us / throughput:.1f}x"))  # fmt: skip
    return rows


# ----------------------------------------------------------------------------- mealpy
MEALPY = (
    ("PSO", "PSO", "LDW_PSO"),
    ("GWO", "GWO", "OriginalGWO"),
    ("GA", "GA", "BaseGA"),
    ("JADE", "DE", "JADE"),
    ("ALO", "ALO", "OriginalALO"),
)  # (ours, module, class)
MEALPY_RUNS = 3


def _one_candidate(problem: PoseProblem) -> Callable[[np.ndarray], float]:
    """The obj_func mealpy calls: one joint vector (n,) -> fitness, via PoseProblem.evaluate."""
    pop, fitness, f_pose = np.empty((1, problem.n_dims)), np.empty(1), np.empty(1)

    def fitness_of(q: np.ndarray) -> float:
        pop[0] = q
        problem.evaluate(pop, fitness, f_pose)
        return float(fitness[0])

    return fitness_of


@section("mealpy")
def bench_mealpy(ctx: Context) -> list[Row]:
    """mealpy 3 vs our solvers: same UR3 home problem and budget (N 30, T_max 500, no early stop).

    Optional: mealpy is not a dependency; the section is skipped unless it is importable.
    """
    try:
        import mealpy
    except ImportError:
        return [
            Row(
                "mealpy",
                "mealpy runs",
                float("nan"),
                "run",
                0,
                "skipped: mealpy not importable (pip install mealpy into the venv)",
            )
        ]
    sys.path.insert(0, str(REPO / "benchmarks"))
    import solver_timing

    problem = solver_timing.home_problem()  # paper fitness: barrier penalty
    fitness_of = _one_candidate(problem)
    q = np.random.default_rng(ctx.seed).uniform(-np.pi, np.pi, problem.n_dims)
    per_call = median_seconds(lambda: fitness_of(q), ctx.repeats)
    rows = [
        Row(
            "mealpy",
            "one-candidate fitness",
            per_call * 1e6,
            "call",
            ctx.repeats,
            "the obj_func given to mealpy",
        )
    ]
    repeats = max(11, ctx.repeats // 100)
    ours = {r.solver: r.median_ms for r in solver_timing.run(repeats, [m[0] for m in MEALPY])}
    bounds = mealpy.FloatVar(lb=(-np.pi,) * problem.n_dims, ub=(np.pi,) * problem.n_dims)
    for name, module, cls in MEALPY:
        samples = []
        for seed in range(MEALPY_RUNS):
            model = getattr(getattr(mealpy, module), cls)(epoch=500, pop_size=30)
            task = {"bounds": bounds, "obj_func": fitness_of, "minmax": "min", "log_to": None}
            start = time.perf_counter()
            model.solve(task, seed=seed)
            samples.append(time.perf_counter() - start)
        seconds = statistics.median(samples)
        objective = model.nfe_counter * per_call / seconds
        rows.append(
            Row(
                "mealpy",
                f"{module}.{cls} run",
                seconds * 1e6,
                "run",
                MEALPY_RUNS,
                f"{seconds:.2f} s vs ours {ours[name]:.1f} ms ({name}):"
                f" {seconds * 1e3 / ours[name]:.0f}x; {model.nfe_counter} evaluations,"
                f" objective ~{objective:.0%} of the time",
            )
        )
    return rows


# ----------------------------------------------------------------------------- driver
# ----------------------------------------------------------------------------- sources
def _paper_job_lookups(config: dict) -> list[tuple[str, tuple[str, ...]]]:
    """(job, solvers) of every code-input lookup the paper DAG makes: one per Monte Carlo
    shard, tune and trajectory job, and one per single job (as common.smk asks)."""
    import copy

    from ikbench.config import validate_config
    from ikbench.paper import studies

    cfg = validate_config(copy.deepcopy(config))  # specs need the schema's defaults
    paper = studies.study(cfg, studies.PAPER)
    shards = [("montecarlo", (s,)) for s in paper.solvers for _ in paper.blocks() for _ in
              paper.shards()]  # fmt: skip
    tune = [("tune", (s,)) for s in cfg["tuning"]["solvers"]]
    trajectory = [("trajectory", (s,)) for s in cfg["trajectory"]["solvers"]]
    single = [(job, ()) for job in ("compile", "poses", "gather", "lm", "stats", "tables",
                                    "figures", "trajectory_gather")]  # fmt: skip
    return [*shards, *tune, *trajectory, *single, ("report", tuple(paper.solvers))]


@section("sources")
def bench_sources(ctx: Context) -> list[Row]:
    """sources.job_sources for every lookup of the paper DAG: cold (a fresh process: each
    module parsed once) and warm (memoised), per lookup."""
    from ikbench.pipeline import code_inputs as sources

    lookups = _paper_job_lookups(ctx.config)
    caches = [getattr(sources, n) for n in ("_read", "_imports", "_closure", "_named",
                                            "_job_files")]  # fmt: skip

    def cold() -> None:
        for cache in caches:
            cache.cache_clear()
        for job, solvers in lookups:
            sources.job_sources(job, solvers)

    def warm() -> None:
        for job, solvers in lookups:
            sources.job_sources(job, solvers)

    repeats = max(3, ctx.repeats // 50)
    n = len(lookups)
    return [
        Row("sources", "cold (all lookups)", median_seconds(cold, repeats, 1) * 1e6 / n,
            "lookup", repeats, f"{n} lookups of the paper DAG"),
        Row("sources", "warm (memoised)", median_seconds(warm, repeats, 1) * 1e6 / n,
            "lookup", repeats, f"{n} lookups"),
    ]  # fmt: skip


# ----------------------------------------------------------------------------- replay
REPLAY_JOB = """
import resource, sys, time
started = time.perf_counter()
import json
from ikbench.discrepancy import replay
spec, curves, out = json.loads(sys.argv[1]), sys.argv[2], sys.argv[3]
replay.run(spec, {"curves": curves}, {"runs": out})
usage = resource.getrusage(resource.RUSAGE_SELF)
print(json.dumps({"wall": time.perf_counter() - started,
                  "cpu": usage.ru_utime + usage.ru_stime}))
"""


@section("replay")
def bench_replay(ctx: Context) -> list[Row]:
    """A stop-rule hypothesis replayed from the paper study's curves (rule discrepancy_replay,
    ikbench.discrepancy.replay.run) in a fresh process, as its job runs it minus Snakemake's
    script preamble: paper-sized curves (the config's solvers x poses x protocol runs, every
    run to T_max, 142 best-so-far levels each, see _synthetic_shard), the config's hypothesis
    stagnation_15 (or the first replayed one); wall and CPU of the process (imports included),
    3 rounds, medians."""
    import copy
    import subprocess
    import tempfile

    import pandas as pd

    from ikbench.config import validate_config
    from ikbench.discrepancy.replayable import replay_spec, replayed_hypotheses
    from ikbench.paper import studies
    from ikbench.storage import records

    cfg = validate_config(copy.deepcopy(ctx.config))
    names = replayed_hypotheses(cfg)
    if not names:
        return []
    name = "discrepancy/stagnation_15" if "discrepancy/stagnation_15" in names else names[0]
    spec = replay_spec(cfg, name)
    paper = studies.study(cfg, studies.PAPER)
    rng = np.random.default_rng(ctx.seed)
    length = paper.max_iterations + 1
    cells = [(s, p) for s in paper.solvers for p in paper.poses]
    n = paper.runs * len(cells)
    curves = pd.DataFrame({
        "study": "paper", "solver": np.repeat([s for s, _ in cells], paper.runs),
        "pose": np.repeat([p for _, p in cells], paper.runs),
        "run": np.tile(np.arange(paper.runs, dtype=np.int32), len(cells)),
        "best_fitness": [_synthetic_curve(rng, length, 142) for _ in range(n)],
        "best_f_pose": [_synthetic_curve(rng, length, 142) for _ in range(n)],
        "evaluations": [paper.population * np.arange(1, length + 1)] * n})  # fmt: skip
    samples = []
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "curves.parquet"
        records.write_table(curves, path, records.CURVES_SCHEMA)
        megabytes = path.stat().st_size / 1e6
        for _ in range(3):
            proc = subprocess.run(
                [sys.executable, "-c", REPLAY_JOB, json.dumps(spec), str(path),
                 str(Path(tmp) / "replayed.parquet")],
                capture_output=True, text=True, check=True)  # fmt: skip
            samples.append(json.loads(proc.stdout.splitlines()[-1]))
    wall = statistics.median(s["wall"] for s in samples)
    cpu = statistics.median(s["cpu"] for s in samples)
    note = (f"{name}: {len(spec['solvers']) * len(spec['poses']) * spec['runs']} runs replayed "
            f"from {n} curves ({megabytes:.0f} MB); CPU {cpu:.2f} s")  # fmt: skip
    return [Row("replay", "replay job (fresh process)", wall * 1e6, "job", 3, note)]


# ----------------------------------------------------------------------------- compile
@section("compile")
def bench_compile(ctx: Context) -> list[Row]:
    """What a cold compile costs (benchmarks/compile_cost.py): each warm-up piece cold and warm
    (one process, an empty numba cache of its own), and the compile job's work cold before
    (warm_up_all, one process) and now (compile_groups, two processes), in one run."""
    import compile_cost

    found, jobs = compile_cost.pieces(), compile_cost.jobs(rounds=1)
    rows = []
    for name, (wall, cpu) in found["cold"].items():
        warm_wall, warm_cpu = found["warm"][name]
        note = f"cold CPU {cpu:.2f} s; warm (cache load) {warm_wall:.3f} s, CPU {warm_cpu:.3f} s"
        rows.append(Row("compile", f"{name} cold", wall * 1e6, "piece", 1, note))
    for name, ((wall, cpu),) in jobs.items():
        rows.append(Row("compile", f"job cold: {name}", wall * 1e6, "job", 1, f"CPU {cpu:.1f} s"))
    return rows


# ----------------------------------------------------------------------------- shard job
@section("shard_job")
def bench_shard_job(ctx: Context) -> list[Row]:
    """A 500-run PSO shard job on the home pose, as Snakemake runs it (benchmarks/shard_job.py):
    the job's wall and CPU against the sum of its runs' search_s, in one run (3 rounds, medians),
    and its phases in one fresh process (wall)."""
    import shard_job

    result = shard_job.measure("PSO", ("home",), 500, rounds=3)
    m, marks = result["median"], result["phases"]["marks"]
    note = (f"CPU {m['cpu_s']:.2f} s; sum search_s {m['search_s']:.2f} s, time_s "
            f"{m['time_s']:.2f} s; wall / search {m['wall_s'] / m['search_s']:.3f}, CPU / "
            f"search {m['cpu_s'] / m['search_s']:.3f}; load {m['load']:.2f}")  # fmt: skip
    rows = [
        Row("shard_job", "job wall (benchmark file)", m["wall_s"] * 1e6, "job", 3, note),
        Row("shard_job", "interpreter start", result["interpreter_s"] * 1e6, "job", 5),
    ]
    for name, (wall, cpu) in marks.items():
        rows.append(Row("shard_job", name, wall * 1e6, "job", 1, f"CPU {cpu:.3f} s"))
    return rows


# ----------------------------------------------------------------------------- integrity
def _synthetic_curve(rng: np.random.Generator, length: int, distinct: int) -> np.ndarray:
    """A best-so-far curve of ``length`` entries holding ``distinct`` decreasing levels."""
    changes = np.sort(rng.choice(np.arange(1, length), distinct - 1, replace=False))
    levels = np.sort(rng.random(distinct))[::-1]
    return levels[np.searchsorted(changes, np.arange(length), side="right")]


def _synthetic_shard(shard, rng: np.random.Generator, iterations: int, distinct: int) -> None:
    """Write one shard of ``shard.rows`` runs as the Monte Carlo job does (records.write_table:
    page checksums, SHA-256 record) with paper-sized content: curves of ``iterations`` + 1
    entries holding ``distinct`` best-so-far levels each (a measured paper PSO shard: 501
    entries, 142 distinct levels, 0.93 MB for 250 runs), random measures and joint vectors."""
    import pandas as pd

    from ikbench.storage import records

    n = shard.rows
    length = iterations + 1

    def curve() -> np.ndarray:
        return _synthetic_curve(rng, length, distinct)

    keys = {"study": ["paper"] * n, "solver": ["PSO"] * n, "pose": ["home"] * n,
            "run": np.arange(n, dtype=np.int32)}  # fmt: skip
    curves = pd.DataFrame({**keys, "best_fitness": [curve() for _ in range(n)],
                           "best_f_pose": [curve() for _ in range(n)],
                           "evaluations": [30 * np.arange(1, length + 1)] * n})  # fmt: skip
    floats = {c: rng.random(n) for c in ("f_pose", "fitness", "position_mm", "rotation_deg", "mse",
                                         "sigma_min", "time_s", "ik_distance_rad")}  # fmt: skip
    runs = pd.DataFrame({**keys, "seed": rng.integers(0, 2**63, n, dtype=np.uint64),
                         "hyperparameters": ['{"c1": 1.8, "c2": 2.0}'] * n, **floats,
                         "q": list(rng.uniform(-np.pi, np.pi, (n, 6))),
                         "evaluations": np.full(n, 30 * length),
                         "iterations": np.full(n, iterations, dtype=np.int32),
                         "stop_reason": ["max_iterations"] * n,
                         "branch": ["shoulder=left,elbow=up,wrist=down"] * n})  # fmt: skip
    records.write_table(curves, shard.curves, records.CURVES_SCHEMA)
    records.write_table(runs, shard.runs, records.RUNS_SCHEMA)


@section("integrity")
def bench_integrity(ctx: Context) -> list[Row]:
    """The DAG-build check (shards.plan_rebuild: footer, schema, rows and SHA-256 of each file)
    of the paper's 60 shards and the discrepancy stage's 23 (83 shards, 166 files), synthetic
    at paper size (see _synthetic_shard), in a temporary folder (page cache warm: the files
    were just written); then the same files' SHA-256 alone and their footers alone. Budget
    (issue 21): 0.5 s."""
    import copy
    import tempfile

    import pyarrow as pa
    import pyarrow.parquet as pq

    from ikbench.config import validate_config
    from ikbench.discrepancy.hypotheses import hypothesis_studies
    from ikbench.paper import shards, studies
    from ikbench.storage import digests, integrity
    from ikbench.storage.atomic import write_arrow

    cfg = validate_config(copy.deepcopy(ctx.config))
    chosen = {"paper": studies.study(cfg, studies.PAPER), **hypothesis_studies(cfg)}
    rng = np.random.default_rng(ctx.seed)
    iterations = int(cfg["protocol"]["max_iterations"])
    repeats = max(5, ctx.repeats // 400)
    with tempfile.TemporaryDirectory() as tmp:
        found = [
            shards.Shard(f"{tmp}/{s.runs}", f"{tmp}/{s.curves}", s.rows)
            for study in chosen.values()
            for s in shards.shards_of(study)
        ]
        for shard in found:
            Path(shard.runs).parent.mkdir(parents=True, exist_ok=True)
            _synthetic_shard(shard, rng, iterations, distinct=142)
        files = [p for s in found for p in (s.runs, s.curves)]
        megabytes = sum(Path(p).stat().st_size for p in files) / 1e6

        def check() -> None:
            plan = shards.plan_rebuild(found, f"{tmp}/results/runs.parquet")
            assert not plan.targets, plan.messages

        def digest() -> None:
            for path in files:
                digests.file_sha256(path)

        def footer() -> None:
            for path in files:
                pq.read_metadata(path)

        # each study's gathered tables (rule gather): checked at DAG build as well
        gathered = []
        for study in chosen.values():
            mine = [s for s in found if s.runs.startswith(f"{tmp}/{study.root}/shards/")]
            for name in ("runs", "curves"):
                table = pa.concat_tables([pq.read_table(getattr(s, name)) for s in mine])
                gathered.append(f"{tmp}/{study.root}/{name}.parquet")
                write_arrow(table, gathered[-1])

        def check_gathered() -> None:
            assert not integrity.plan_rebuild_files(gathered).targets

        def cpu_seconds() -> float:
            """CPU time of one check (all threads): what the machine's load does not change."""
            start = time.process_time()
            check()
            return time.process_time() - start

        note = f"{len(found)} shards, {len(files)} files, {megabytes:.0f} MB"
        cpu = statistics.median(cpu_seconds() for _ in range(repeats))
        return [
            Row("integrity", "DAG-build check", median_seconds(check, repeats, 1) * 1e6,
                "83 shards", repeats, note),
            Row("integrity", "DAG-build check, CPU time", cpu * 1e6, "83 shards", repeats,
                "process CPU time, all threads"),
            Row("integrity", "gathered tables", median_seconds(check_gathered, repeats, 1) * 1e6,
                "7 studies", repeats, f"{len(gathered)} files: runs and curves of each study"),
            Row("integrity", "SHA-256 alone", median_seconds(digest, repeats, 1) * 1e6,
                "83 shards", repeats, f"{megabytes / len(files):.2f} MB per file"),
            Row("integrity", "footer alone", median_seconds(footer, repeats, 1) * 1e6,
                "83 shards", repeats, "pq.read_metadata of each file (the check before)"),
        ]  # fmt: skip


# ----------------------------------------------------------------------------- robot files
def big_urdf(links: int) -> str:
    """A URDF document of a 2-joint chain base -> tip plus ``links`` links off it (each with
    a box visual, hung from the base by a fixed joint): issue 33's 100,000-link file."""
    chain = (
        '<link name="base"/><link name="l1"/><link name="tip"/>'
        '<joint name="j1" type="revolute"><parent link="base"/><child link="l1"/>'
        '<origin xyz="0 0 0.1"/><axis xyz="0 0 1"/><limit lower="-1" upper="1"/></joint>'
        '<joint name="j2" type="revolute"><parent link="l1"/><child link="tip"/>'
        '<origin xyz="0 0 0.5"/><axis xyz="0 1 0"/><limit lower="-1" upper="1"/></joint>'
    )
    off = "".join(
        f'<link name="x{i}"><visual><geometry><box size="1 1 1"/></geometry></visual></link>'
        f'<joint name="jx{i}" type="fixed"><parent link="base"/><child link="x{i}"/>'
        f'<origin xyz="0 0 {i}"/></joint>'
        for i in range(links)
    )
    return f'<robot name="big">{chain}{off}</robot>\n'


def _alternate(calls: dict[str, Callable[[], object]], rounds: int) -> dict[str, float]:
    """Median wall time (s) of each call, the calls alternating round by round."""
    samples: dict[str, list[float]] = {name: [] for name in calls}
    for _ in range(rounds):
        for name, call in calls.items():
            start = time.perf_counter()
            call()
            samples[name].append(time.perf_counter() - start)
    return {name: statistics.median(values) for name, values in samples.items()}


@section("robot_files")
def bench_robot_files(ctx: Context) -> list[Row]:
    """Reading robot files with bounds (issue 33), each against its floor in the same run:
    load_urdf_chain of a 100,000-link file against lxml parsing its bytes; the Panda xacro
    expanded in its limited child process against xacro in this process; load_yaml of the
    config (alias bound, UTF-8, size) against yaml.safe_load."""
    import tempfile

    import xacro
    from lxml import etree

    from ikbench.config import load_yaml
    from ikbench.kinematics import urdf_load, xacro_child, xacro_expand

    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "big.urdf"
        path.write_text(big_urdf(100_000))
        data = path.read_bytes()

        def ours() -> None:
            urdf_load._load.cache_clear()
            urdf_load.load_urdf_chain(str(path), "base", "tip")

        med = _alternate({"load": ours, "parse": lambda: etree.fromstring(data)}, 5)
        note = f"{len(data) / 2**20:.1f} MB; {med['load'] / med['parse']:.2f}x the bare parse"
        rows += [Row("robot_files", "URDF 100k links: load_urdf_chain", med["load"] * 1e6,
                     "file", 5, note),
                 Row("robot_files", "URDF 100k links: lxml parse alone", med["parse"] * 1e6,
                     "file", 5, "the floor")]  # fmt: skip
    source = ctx.config["robots"]["panda"]["urdf"]
    panda = urdf_load.resolve_source(source)
    folder = xacro_expand.package_folder(panda, urdf_load._module_folder(source))
    xacro_child._confine(xacro, xacro_child.Confinement(str(panda), [str(folder)], 2**26))

    def child() -> None:
        xacro_expand._expand.cache_clear()
        urdf_load.read_urdf_text(ctx.config["robots"]["panda"]["urdf"])

    med = _alternate({"child": child, "inline": lambda: xacro.process_file(str(panda))}, 9)
    rows += [Row("robot_files", "xacro Panda: limited child", med["child"] * 1e6, "file", 9,
                 f"{med['child'] / med['inline']:.1f}x xacro in this process"),
             Row("robot_files", "xacro Panda: in this process", med["inline"] * 1e6, "file", 9,
                 "the same confinement, no process, no limits")]  # fmt: skip
    config = REPO / "config" / "config.yaml"
    med = _alternate({"bounded": lambda: load_yaml(config),
                      "plain": lambda: yaml.safe_load(config.read_text())}, 21)  # fmt: skip
    rows += [Row("robot_files", "config: load_yaml (bounded)", med["bounded"] * 1e6, "file", 21,
                 f"{med['bounded'] / med['plain']:.2f}x yaml.safe_load"),
             Row("robot_files", "config: yaml.safe_load", med["plain"] * 1e6, "file", 21,
                 "no bounds, no duplicate-key check")]  # fmt: skip
    return rows


# ----------------------------------------------------------------------------- seed library
SEED_LIBRARY_QUERIES = 2000  # the league's random UR3 queries whose restarts are timed


@section("seed_library")
def bench_seed_library(ctx: Context) -> list[Row]:
    """LSQ-LM-jit's seed library on the UR3 (solvers/peers/seed_library.py): its build (once
    per robot), one lookup of a target's seeds, the FK + Jacobian evaluation of an LM attempt
    for scale (a first attempt's time / its evaluations), and LSQ-LM-jit's call on the league's
    first random queries with the library (library_seeds 8, limit_stall_steps 2) and without
    (both 0: the method before), alternating query by query in this run: median and p99 of
    this thread's CPU time (a descheduled call does not accumulate it) and of the evaluations."""
    from ikbench.kinematics import linalg_kernels as kern
    from ikbench.solvers import Budget, get_solver, seeding
    from ikbench.solvers.peers import seed_library
    from ikbench.solvers.peers.least_squares import (
        LIMIT_STALL_STEPS,
        LIMIT_WEIGHT,
        STALL_STEPS,
        compiled_lm,
    )

    robot = ctx.robot
    seed_library.warm_up()
    get_solver("LSQ-LM-jit").warm_up()
    builds = [seed_library.build_library(robot).build_s for _ in range(5)]
    library = seed_library.library_for(robot)
    problems, names = league_problems(ctx, SEED_LIBRARY_QUERIES)
    lower, upper = (kern.kernel_array(x) for x in (robot.lower, robot.upper))
    start = 0.5 * (lower + upper)
    targets = [p.kernel_args[4:6] for p in problems]
    chain = problems[0].kernel_args[:4]
    settings = (1e-10, 50, lower, upper, LIMIT_WEIGHT, STALL_STEPS, LIMIT_STALL_STEPS)
    lookups, attempts, used = [], [], []
    for p_target, R_target in targets[: ctx.repeats]:
        began = time.perf_counter_ns()
        library.seeds(p_target, R_target, lower, upper)
        lookups.append(time.perf_counter_ns() - began)
        q = start.copy()
        began = time.perf_counter_ns()
        used.append(compiled_lm(q, *chain, p_target, R_target, *settings))
        attempts.append(time.perf_counter_ns() - began)
    per_evaluation = statistics.median(t / e for t, e in zip(attempts, used, strict=True))
    lookup = statistics.median(lookups)
    rows = [
        Row("seed_library", "build (16,384 configurations)", 1e6 * statistics.median(builds),
            "robot", 5, f"{library.configs.nbytes + library.features.nbytes >> 10} KiB"),
        Row("seed_library", "lookup of 8 seeds", 1e-3 * lookup, "call", len(lookups),
            f"~{lookup / per_evaluation:.1f} LM evaluations"),
        Row("seed_library", "LM evaluation (an attempt / its evaluations)", 1e-3 * per_evaluation,
            "evaluation", len(used), f"median attempt {statistics.median(used):.0f} evaluations"),
    ]  # fmt: skip
    variants = {"library": {}, "uniform": {"library_seeds": 0, "limit_stall_steps": 0}}
    solvers = {label: get_solver("LSQ-LM-jit") for label in variants}
    hps = {label: solvers[label].resolve(hp) for label, hp in variants.items()}
    budget = Budget(time_limit=float(ctx.config["league"]["time_limit_s"]))
    seed = int(ctx.config["protocol"]["master_seed"])
    cpu = {label: [] for label in variants}
    evaluations = {label: [] for label in variants}
    for label, solver in solvers.items():
        solver.warm_up()
        solver.solve(problems[0], hps[label], budget, 0, initial_points=start[None])
    for k, (problem, name) in enumerate(zip(problems, names, strict=True)):
        for label in list(variants) if k % 2 else list(variants)[::-1]:
            rng = seeding.run_generator(seed, f"league:{name}", 0)
            began = time.thread_time_ns()
            result = solvers[label].solve(problem, hps[label], budget, rng,
                                          initial_points=start[None])  # fmt: skip
            cpu[label].append(time.thread_time_ns() - began)
            evaluations[label].append(result.evaluations)
    for label in variants:
        p50, p99 = (1e-3 * float(np.percentile(cpu[label], q)) for q in (50, 99))
        e50, e99 = (float(np.percentile(evaluations[label], q)) for q in (50, 99))
        rows.append(Row("seed_library", f"LSQ-LM-jit call, {label} restarts (CPU)", p50, "call",
                        len(cpu[label]), f"p99 {p99:.1f} us ({p99 / p50:.1f}x); evaluations "
                        f"p50 {e50:.0f}, p99 {e99:.0f}"))  # fmt: skip
    return rows


def print_table(rows: list[Row]) -> None:
    width = max(len(r.name) for r in rows)
    print(f"{'section':8}  {'benchmark':{width}}  {'median':>10}  {'per':10}  note")
    for r in rows:
        print(f"{r.section:8}  {r.name:{width}}  {r.median_us:8.3f}us  {r.unit:10}  {r.note}")


def parse_args(argv=None) -> argparse.Namespace:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument(
        "--only",
        nargs="+",
        choices=sorted(SECTIONS),
        default=sorted(SECTIONS),
        help="sections to run (default: all)",
    )
    parser.add_argument("--repeats", type=int, default=2000, help="timed calls per benchmark")
    parser.add_argument("--config", type=Path, default=REPO / "config" / "config.yaml")
    parser.add_argument("--seed", type=int, default=12345)
    parser.add_argument("--json", type=Path, help="write the rows and machine info here")
    parser.add_argument("--baseline", metavar="REF", help="git ref the fullbudget, league, "
                        "league_shard and analytic sections also time in the same run (old vs "
                        "new)")  # fmt: skip
    args = parser.parse_args(argv)
    if args.repeats < 40:
        parser.error("--repeats must be at least 40")
    return args


def main(argv=None) -> int:
    args = parse_args(argv)
    config = yaml.safe_load(args.config.read_text())
    robot = DHRobot.from_config(config["robot"])
    poses = poses_from_config(config["poses"])
    chain_kernels.warm_up()
    ctx = Context(robot, poses, config, args.repeats, args.seed, args.baseline)
    rows = [row for name in args.only for row in SECTIONS[name](ctx)]
    print_table(rows)
    if args.json:
        info = {
            "python": platform.python_version(),
            "machine": platform.processor(),
            "numpy": np.__version__,
        }
        payload = {"info": info, "rows": [asdict(r) for r in rows]}
        args.json.write_text(json.dumps(payload, indent=2))
    return 0


if __name__ == "__main__":
    sys.exit(main())
