"""Workflow jobs: the functions every Snakemake rule calls, and their command line.

Each rule of workflow/rules/*.smk runs ``python -m ikbench.runner <command> --spec JSON ...``
where the spec is built by :mod:`ikbench.config` from the config and recorded by Snakemake as
the rule's ``params`` (so a changed value reruns exactly the jobs that use it). Commands:

    compile      warm up (compile or load) every numba kernel once, before the parallel jobs
    montecarlo   one shard: runs [start, stop) of one solver on a block of poses
    gather       all shards of a study -> {root}/runs.parquet and {root}/curves.parquet
    lm           the LM baseline on every pose of a study -> {root}/lm.parquet

The other jobs have their own entry points in the modules that hold their logic, so that a
rule's source inputs (ikbench.sources.rule_sources) are only the modules it imports:
``python -m ikbench.study_poses`` (a study's pose set), ``python -m ikbench.tuning`` (the wrapper
PSO of one solver), ``python -m ikbench.trajectory`` (the Table 18 task of one solver).

Seeds. Run i on pose p draws from ``seeding.run_generator(master_seed, p, i)`` only, so shard
sizes, job order, -c and the executor never change a number (only the time_s column).
Outputs are written atomically (temp file + rename): a killed job leaves no output file.
"""

from __future__ import annotations

import argparse
import contextlib
import hashlib
import json
import logging
import math
import os
import statistics
import sys
import tempfile
import time
from collections.abc import Callable, Mapping, Sequence
from pathlib import Path

import numpy as np
import pandas as pd

from ikbench import records, seeding
from ikbench.atomic import write_parquet_atomic, write_text_atomic
from ikbench.joblog import setup_logging
from ikbench.pose import Pose

__all__ = [
    "resolve_hyperparameters",
    "run_shard",
    "montecarlo",
    "gather",
    "lm_baseline",
    "compile_kernels",
    "main",
]

log = logging.getLogger("ikbench.runner")


# ---------------------------------------------------------------------------- helpers
def _robot(spec: Mapping):
    from ikbench.robot import DHRobot

    return DHRobot.from_config(spec["robot"])


def _budget(spec: Mapping):
    from ikbench.solvers import Budget

    b = spec["budget"]
    stagnation = b.get("stagnation")
    return Budget(
        population=int(b["population"]),
        max_iterations=int(b["max_iterations"]),
        stagnation=None if stagnation is None else int(stagnation),
        stagnation_unit=str(b.get("stagnation_unit", "iterations")),
        tolerance=float(b.get("tolerance", 0.0)),
    )


def read_tuned(path: str | os.PathLike) -> dict:
    """The tuned hyperparameters of a tuning result file (results/tuning/<solver>.yaml)."""
    import yaml

    with open(path, encoding="utf-8") as fh:
        document = yaml.safe_load(fh) or {}
    return dict(document.get("hyperparameters") or {})


def resolve_hyperparameters(spec: Mapping, tuned: str | os.PathLike | None = None) -> dict:
    """The hyperparameters a job passes to the solver.

    ``hyperparameter_source`` "paper": the config's values (spec["hyperparameters"]);
    "tuned": the tuning result of the solver (of X for a hybrid X+LM, whose polish settings
    still come from the config). The solver's own defaults fill any key left out.
    """
    values = dict(spec.get("hyperparameters") or {})
    if spec.get("hyperparameter_source", "paper") == "tuned":
        if tuned is None:
            raise ValueError(f"{spec['solver']}: hyperparameters 'tuned' need the tuning result")
        values.update(read_tuned(tuned))
    return values


def _hp_json(solver, hyperparameters: Mapping) -> str:
    resolved = solver.resolve(hyperparameters)
    return json.dumps(resolved, sort_keys=True, default=float)


def _nearest(robot, pose: Pose, q) -> tuple[str, float]:
    from ikbench.analytic import branch_if_any

    branch, distance = branch_if_any(robot, pose.matrix, q)
    return (branch or ""), (float(distance) if branch is not None else math.nan)


_LOCK_DEPTH = [0]


@contextlib.contextmanager
def warm_up_lock():
    """Hold an exclusive lock while compiling or loading numba kernels.

    Jobs that start at once after a code change would otherwise compile the same kernels in
    parallel and write the same numba cache files (index and data written separately, so a
    concurrent writer can pair an index entry with another signature's data). With the lock one
    process compiles and the others then load its cache. The lock file sits beside numba's cache
    (NUMBA_CACHE_DIR, else the package's __pycache__), or in the temporary directory (keyed by
    the package path) if that is not writable.
    """
    try:
        import fcntl
    except ImportError:  # pragma: no cover - not POSIX
        yield
        return
    if _LOCK_DEPTH[0]:  # re-entrant within one process
        _LOCK_DEPTH[0] += 1
        try:
            yield
        finally:
            _LOCK_DEPTH[0] -= 1
        return
    package = Path(__file__).resolve().parent
    key = hashlib.sha256(str(package).encode()).hexdigest()[:16]
    candidates = [Path(os.environ.get("NUMBA_CACHE_DIR") or package / "__pycache__"),
                  Path(tempfile.gettempdir())]  # fmt: skip
    handle = None
    for folder in candidates:
        try:
            folder.mkdir(parents=True, exist_ok=True)
            handle = open(folder / f".ikbench-numba-{key}.lock", "a+")
            break
        except OSError:
            continue
    if handle is None:  # pragma: no cover - nowhere to lock
        yield
        return
    with handle:
        fcntl.flock(handle.fileno(), fcntl.LOCK_EX)
        _LOCK_DEPTH[0] = 1
        try:
            yield
        finally:
            _LOCK_DEPTH[0] = 0
            fcntl.flock(handle.fileno(), fcntl.LOCK_UN)


def warm_up_solver(solver, problem) -> None:
    """Compile or load (numba cache) what one solver and the problem run, outside any timing:
    the objective's kernels, the solver's own (the base metaheuristic's for a hybrid) and LM's
    for LM and hybrids, under :func:`warm_up_lock`. Other solvers' kernels are not loaded."""
    from ikbench import kernels, lm

    with warm_up_lock():
        kernels.warm_up()
        base = getattr(solver, "base", solver)
        if hasattr(base, "warm_up"):
            base.warm_up()
        if base is not solver or solver.name == "LM":
            lm.warm_up()
        lower, upper = np.asarray(problem.lower), np.asarray(problem.upper)
        population = np.ascontiguousarray(np.linspace(lower, upper, 4))
        problem.evaluate(population, np.empty(4), np.empty(4))


def _problem(robot, pose: Pose, objective: Mapping):
    from ikbench.objective import PoseProblem

    return PoseProblem.from_config(robot, pose, objective)


def result_row(study, solver_name, pose: Pose, run, seed, hp_json, result, robot) -> dict:
    """One run-table row (records.RUNS_SCHEMA) of a SolverResult."""
    return {
        "study": study,
        "solver": solver_name,
        "pose": pose.name,
        "run": int(run),
        "seed": int(seed),
        "hyperparameters": hp_json,
        **result_columns(result, robot, pose),
    }


def result_columns(result, robot, pose: Pose) -> dict:
    """The measured columns of a SolverResult: errors of the best q (records units), budget
    used, stop reason, search wall time and the analytic branch nearest to q."""
    m = result.measures
    branch, distance = _nearest(robot, pose, result.q)
    return {
        "f_pose": float(result.f_pose),
        "fitness": float(result.fitness),
        "position_mm": float(m.position_mm),
        "rotation_deg": float(m.rotation_deg),
        "mse": float(m.mse),
        "sigma_min": float(m.sigma_min),
        "q": [float(x) for x in result.q],
        "evaluations": int(result.evaluations),
        "iterations": int(result.iterations),
        "stop_reason": str(result.stop_reason),
        "time_s": float(result.time_s),
        "branch": branch,
        "ik_distance_rad": distance,
    }


def curve_row(study, solver_name, pose_name, run, result) -> dict:
    return {
        "study": study,
        "solver": solver_name,
        "pose": pose_name,
        "run": int(run),
        "best_fitness": np.asarray(result.best_fitness, dtype=np.float64),
        "best_f_pose": np.asarray(result.best_f_pose, dtype=np.float64),
        "evaluations": np.asarray(result.evaluations_curve, dtype=np.int64),
    }


# ---------------------------------------------------------------------------- Monte Carlo
def run_shard(
    spec: Mapping,
    poses: Mapping[str, Pose],
    hyperparameters: Mapping | None = None,
    progress: Callable[[str], None] | None = None,
    every: int = 50,
) -> tuple[pd.DataFrame, pd.DataFrame]:
    """Runs spec["runs"] = [start, stop) of spec["solver"] on every pose of spec["poses"].

    Returns (runs, curves) frames with the columns of RUNS_SCHEMA and CURVES_SCHEMA, one row
    per (pose, run), in pose order then run order. ``hyperparameters`` defaults to the spec's.
    """
    from ikbench.solvers import get_solver

    robot = _robot(spec)
    solver = get_solver(spec["solver"])
    budget = _budget(spec)
    hp = (
        dict(spec.get("hyperparameters") or {})
        if hyperparameters is None
        else dict(hyperparameters)
    )
    hp_json = _hp_json(solver, hp)
    start, stop = (int(x) for x in spec["runs"])
    master_seed = int(spec["master_seed"])
    every = max(1, int(every))
    say = progress or (lambda text: None)
    rows, curves = [], []
    total = (stop - start) * len(spec["poses"])
    done, started = 0, time.perf_counter()
    for pose_name in spec["poses"]:
        pose = poses[pose_name]
        problem = _problem(robot, pose, spec["objective"])
        warm_up_solver(solver, problem)  # compile or load kernels outside any timed region
        f_values = []
        for run in range(start, stop):
            rng = seeding.run_generator(master_seed, pose_name, run)
            result = solver.solve(problem, hp, budget, rng)
            seed = seeding.run_seed(master_seed, pose_name, run)
            rows.append(result_row(spec["study"], spec["solver"], pose, run, seed, hp_json,
                                   result, robot))  # fmt: skip
            curves.append(curve_row(spec["study"], spec["solver"], pose_name, run, result))
            f_values.append(result.f_pose)
            done += 1
            if done % every == 0 or run == stop - 1:
                say(
                    f"{spec['solver']} {pose_name}: run {run} done ({done}/{total} of the shard, "
                    f"{time.perf_counter() - started:.1f} s); median f_pose so far "
                    f"{statistics.median(f_values):.4g}"
                )
    runs = pd.DataFrame(rows, columns=records.RUNS_SCHEMA.names)
    # 64-bit seeds: build the column as uint64 (pandas would infer int64, or float64 for a mix)
    runs["seed"] = np.array([row["seed"] for row in rows], dtype=np.uint64)
    curves_frame = pd.DataFrame(curves, columns=records.CURVES_SCHEMA.names)
    return runs, curves_frame


def montecarlo(
    spec: Mapping,
    poses_file: str | os.PathLike,
    out_runs: str | os.PathLike,
    out_curves: str | os.PathLike,
    tuned: str | os.PathLike | None = None,
    progress_every: int = 50,
) -> None:
    """One Monte Carlo job: read the pose set, run the shard, write both tables atomically;
    a progress line is logged every ``progress_every`` runs."""
    from ikbench.study_poses import read_pose_set

    poses = read_pose_set(poses_file, spec["poses"])
    hp = resolve_hyperparameters(spec, tuned)
    log.info("shard %s %s runs %s..%s poses %s", spec["study"], spec["solver"], spec["runs"][0],
             spec["runs"][1] - 1, ", ".join(spec["poses"]))  # fmt: skip
    log.info("hyperparameters %s", json.dumps(hp, sort_keys=True))
    runs, curves = run_shard(spec, poses, hp, progress=log.info, every=progress_every)
    # curves first: the run table is the shard's "done" marker for a reader
    records.write_table(curves, out_curves, records.CURVES_SCHEMA)
    records.write_table(runs, out_runs, records.RUNS_SCHEMA)
    log.info("wrote %d rows to %s", len(runs), out_runs)


# ---------------------------------------------------------------------------- gather
def _check_complete(table, spec: Mapping, what: str) -> None:
    keys = table.select(["solver", "pose", "run"]).to_pandas()
    expected = pd.MultiIndex.from_product(
        [spec["solvers"], spec["poses"], range(int(spec["runs"]))], names=["solver", "pose", "run"]
    )
    got = pd.MultiIndex.from_frame(keys)
    if got.has_duplicates:
        dup = got[got.duplicated()][:5].tolist()
        raise ValueError(f"{what}: duplicate (solver, pose, run) keys, e.g. {dup}")
    missing = expected.difference(got)
    extra = got.difference(expected)
    if len(missing) or len(extra):
        raise ValueError(
            f"{what}: {len(missing)} missing and {len(extra)} unexpected (solver, pose, run) "
            f"keys, e.g. missing {missing[:3].tolist()} unexpected {extra[:3].tolist()}"
        )


def gather(
    spec: Mapping,
    shard_runs: Sequence[str | os.PathLike],
    shard_curves: Sequence[str | os.PathLike],
    out_runs: str | os.PathLike,
    out_curves: str | os.PathLike,
) -> None:
    """Concatenate a study's shards (pyarrow, no pandas round trip), check that every
    (solver, pose, run) appears exactly once, sort by the key columns, write atomically."""
    import pyarrow as pa
    import pyarrow.parquet as pq

    order = [(k, "ascending") for k in records.KEY_COLUMNS]
    for paths, out, schema, what in (
        (shard_curves, out_curves, records.CURVES_SCHEMA, "curves"),
        (shard_runs, out_runs, records.RUNS_SCHEMA, "runs"),
    ):
        tables = [pq.read_table(p, schema=schema) for p in paths]
        table = pa.concat_tables(tables) if tables else schema.empty_table()
        _check_complete(table, spec, f"{spec['study']} {what}")
        write_parquet_atomic(table.sort_by(order), out)
        log.info("%s: %d rows from %d shards -> %s", what, table.num_rows, len(tables), out)


# ---------------------------------------------------------------------------- LM baseline
LM_COLUMNS = [
    "study", "pose", "q", "iterations", "residual", "converged", "stop_reason", "time_s",
    "time_first_s", "evaluations", "f_pose", "position_mm", "rotation_deg", "mse", "sigma_min",
    "branch", "ik_distance_rad", "q0",
]  # fmt: skip


def lm_baseline(spec: Mapping, poses: Mapping[str, Pose]) -> pd.DataFrame:
    """The LM baseline from robot.home on every pose (Table 7): one row per pose; time_s is the
    median of ``timing_repeats`` identical solves (the first solve's time is time_first_s)."""
    from ikbench import lm, pose_error

    robot = _robot(spec)
    settings = lm.LMSettings.from_config(spec.get("lm") or {})
    lm.warm_up()
    repeats = int(spec.get("timing_repeats", 25))
    rows = []
    for name in spec["poses"]:
        pose = poses[name]
        result = lm.solve_lm(robot, pose, robot.home, settings)
        times = [result.time_s] + [
            lm.solve_lm(robot, pose, robot.home, settings).time_s for _ in range(repeats - 1)
        ]
        T, T_d = robot.fk(result.q), pose.matrix
        branch, distance = _nearest(robot, pose, result.q)
        rows.append(
            {
                "study": spec["study"],
                "pose": name,
                "q": [float(x) for x in result.q],
                "iterations": int(result.iterations),
                "residual": float(result.residual),
                "converged": bool(result.converged),
                "stop_reason": str(result.stop_reason),
                "time_s": float(statistics.median(times)),
                "time_first_s": float(times[0]),
                "evaluations": int(result.evaluations),
                "f_pose": float(result.f_pose),
                "position_mm": float(pose_error.translation_mm(T_d[:3, 3], T[:3, 3])),
                "rotation_deg": float(pose_error.rotation_deg(T_d[:3, :3], T[:3, :3])),
                "mse": float(pose_error.mse(T_d, T)),
                "sigma_min": float(robot.sigma_min(result.q)),
                "branch": branch,
                "ik_distance_rad": distance,
                "q0": [float(x) for x in robot.home],
            }
        )
        log.info("LM %s: %s in %d iterations, residual %.3g", name, result.stop_reason,
                 result.iterations, result.residual)  # fmt: skip
    return pd.DataFrame(rows, columns=LM_COLUMNS)


# ---------------------------------------------------------------------------- compile
def compile_kernels(flag: str | os.PathLike | None = None) -> None:
    """Compile (or load from numba's on-disk cache) every kernel of the objective, LM and the
    solvers in this one process, so that jobs started in parallel afterwards only read the
    cache. Writes ``flag`` (a small text file with the numba version) when done."""
    import numba

    from ikbench import kernels, lm
    from ikbench.solvers import warm_up

    started = time.perf_counter()
    with warm_up_lock():
        kernels.warm_up()
        lm.warm_up()
        warm_up()
    text = f"numba {numba.__version__}; warm-up {time.perf_counter() - started:.2f} s\n"
    log.info(text.strip())
    if flag is not None:
        write_text_atomic(text, flag)


# ---------------------------------------------------------------------------- command line
def spec_argument(text: str) -> dict:
    """argparse type of --spec: a JSON object."""
    spec = json.loads(text)
    if not isinstance(spec, dict):
        raise argparse.ArgumentTypeError("--spec must be a JSON object")
    return spec


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="python -m ikbench.runner", description=__doc__.split("\n")[0]
    )
    sub = parser.add_subparsers(dest="command", required=True)

    p = sub.add_parser("compile", help="warm up every numba kernel")
    p.add_argument("--out", required=True)

    p = sub.add_parser("montecarlo", help="one Monte Carlo shard")
    p.add_argument("--spec", type=spec_argument, required=True)
    p.add_argument("--poses", required=True, help="pose-set file ({root}/poses.yaml)")
    p.add_argument("--tuned", default=None, help="tuning result (hyperparameters 'tuned')")
    p.add_argument("--progress-every", type=int, default=50, help="log a line every N runs")
    p.add_argument("--out", required=True, help="run table of the shard")
    p.add_argument("--curves", required=True, help="curve table of the shard")

    p = sub.add_parser("gather", help="all shards of a study into one run and curve table")
    p.add_argument("--spec", type=spec_argument, required=True)
    p.add_argument("--runs", nargs="*", default=[], help="shard run tables")
    p.add_argument("--curves", nargs="*", default=[], help="shard curve tables")
    p.add_argument("--out", required=True)
    p.add_argument("--curves-out", required=True)

    p = sub.add_parser("lm", help="LM baseline on a study's poses")
    p.add_argument("--spec", type=spec_argument, required=True)
    p.add_argument("--poses", required=True)
    p.add_argument("--out", required=True)

    return parser


def main(argv: Sequence[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    setup_logging()
    started = time.perf_counter()
    if args.command == "compile":
        compile_kernels(args.out)
    elif args.command == "montecarlo":
        montecarlo(args.spec, args.poses, args.out, args.curves, args.tuned, args.progress_every)
    elif args.command == "gather":
        gather(args.spec, args.runs, args.curves, args.out, args.curves_out)
    elif args.command == "lm":
        from ikbench.study_poses import read_pose_set

        poses = read_pose_set(args.poses, args.spec["poses"])
        write_parquet_atomic(lm_baseline(args.spec, poses), args.out)
    log.info("%s done in %.1f s", args.command, time.perf_counter() - started)
    return 0


if __name__ == "__main__":
    sys.exit(main())
