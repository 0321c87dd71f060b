"""``ikbench solve``: one solver on one pose, run after run, each printed as it finishes.

A pose is either a configured one (``--pose NAME``, from the config's ``poses``) or any
``--pose-vector x y z rx ry rz`` (m and rotation vector in rad, UR's p[...] convention; its name
for seeding is "custom"). The runs are built as the Monte Carlo builds them
(:func:`ikbench.paper.specs.solver_spec`: the paper study's robot, objective, budget and
hyperparameters, then the command line's overrides): run i of a pose draws from
``seeding.run_generator(master_seed, pose_name, i)``, the stream the workflow uses. Timings
exclude numba compilation (kernels are warmed up first).

Config: ``--config PATH``, else ./config/config.yaml where it exists, else the paper's UR3
config shipped with the package (:func:`ikbench.cli.dispatch.config_source`); the output names the
one used. ``--time-limit S`` bounds each run's wall time (metaheuristics, hybrids, the restart
peers and TRAC-IK's timeout; LM and Analytic are single solves without one); the result then
depends on the machine's speed. A run whose pose error exceeds the config's success criterion
(statistics.success_position_mm / success_rotation_deg) says so on its first line.
"""

from __future__ import annotations

import argparse
import contextlib
import dataclasses
import json
import math
import signal
import statistics
import sys
from array import array
from collections.abc import Iterable, Iterator, Mapping, Sequence

import numpy as np

from ikbench import solvers
from ikbench.cli.bounds import population_problem, seed_problem
from ikbench.cli.joint_units import joint_fields, joint_text
from ikbench.cli.usage import CliError, config_source, load_config
from ikbench.config import success_limits
from ikbench.kinematics import analytic
from ikbench.kinematics.objective import PoseProblem
from ikbench.kinematics.pose import Pose, PoseError, poses_from_config
from ikbench.kinematics.reach import unreachable_reason
from ikbench.kinematics.robot import DHRobot, RobotConfigError
from ikbench.kinematics.robots import load_robot
from ikbench.paper.specs import solver_spec
from ikbench.paper.studies import PAPER, study
from ikbench.solvers import Budget, SolverResult, seeding
from ikbench.solvers import levenberg_marquardt as lm
from ikbench.solvers.registry import LM, POLISH_SUFFIX, is_metaheuristic
from ikbench.solvers.warmup import warm_up_solver

__all__ = ["solve_records", "stream_records", "solve_command", "Interrupted"]

CUSTOM_POSE = "custom"


def resolve_target(args: argparse.Namespace, config: Mapping) -> tuple[str, Pose]:
    """(pose name used for seeding, target Pose) from --pose or --pose-vector."""
    if args.pose_vector is not None:
        x, y, z, rx, ry, rz = args.pose_vector
        return CUSTOM_POSE, Pose.from_rotvec(CUSTOM_POSE, [x, y, z], [rx, ry, rz])
    poses = config["poses"]
    if args.pose not in poses:
        raise CliError(f"unknown pose {args.pose!r}; configured poses: {', '.join(poses)}")
    return args.pose, poses_from_config({args.pose: poses[args.pose]})[args.pose]


# ---------------------------------------------------------------------------- solvers
def pick_solver(name: str) -> str:
    """Registry name of ``name`` (matched case-insensitively); CliError listing the names."""
    names = solvers.solver_names()
    by_lower = {known.lower(): known for known in names}
    hybrid = name.upper().endswith(POLISH_SUFFIX)
    base = by_lower.get(name[: -len(POLISH_SUFFIX)].lower()) if hybrid else None
    try:  # a plugin metaheuristic's X+LM (its kind is known once it is imported)
        if name.lower() not in by_lower and base is not None and is_metaheuristic(base):
            return f"{base}{POLISH_SUFFIX}"
    except ValueError as exc:  # a plugin that cannot be used
        raise CliError(str(exc)) from None
    if name.lower() not in by_lower:
        raise CliError(f"unknown solver {name!r}; registered solvers: {', '.join(names)}")
    return by_lower[name.lower()]


def run_spec(config: Mapping, solver: str, args: argparse.Namespace) -> dict:
    """The runs' spec: the paper study's :func:`ikbench.paper.specs.solver_spec` (the configured
    hyperparameters, not a tuning result) with the command line's overrides: --seed,
    --penalty, --population, --iterations, --stagnation (0: no early stop), --time-limit. LM
    takes the config's ``lm`` section as its hyperparameters (--iterations: its max_iterations)."""
    spec = solver_spec(config, study(config, PAPER), solver)
    if args.seed is not None:
        spec["master_seed"] = args.seed
    if args.penalty is not None:
        spec["objective"] = {**spec["objective"], "penalty": args.penalty}
    overrides = {"population": args.population, "max_iterations": args.iterations,
                 "time_limit": args.time_limit}  # fmt: skip
    spec["budget"].update({k: v for k, v in overrides.items() if v is not None})
    checks = {"master_seed": seed_problem(int(spec["master_seed"])),
              "population": population_problem(int(spec["budget"]["population"]))}  # fmt: skip
    for key, problem in checks.items():  # the parser checked the command line's: the config's
        if problem:
            raise CliError(f"config key protocol.{key}: {problem}")
    if args.stagnation is not None:
        spec["budget"]["stagnation"] = args.stagnation or None
    if solver == LM:
        settings = lm.LMSettings.from_config(config["lm"])
        if args.iterations is not None:
            settings = dataclasses.replace(settings, max_iterations=args.iterations)
        spec["hyperparameters"] = dataclasses.asdict(settings)
    return spec


# ---------------------------------------------------------------------------- reporting
def _branch(robot: DHRobot, target: Pose, q: np.ndarray) -> tuple[str | None, float | None]:
    """(branch label, joint distance in deg) of the exact solution nearest to q, or
    (None, None) when the arm has no closed form or the pose is unreachable."""
    label, distance = analytic.branch_if_any(robot, target.matrix, q)
    return label, (math.degrees(distance) if label is not None else None)


def run_record(
    solver: str, pose: str, run: int, seed: int, problem: PoseProblem, result: SolverResult
) -> dict:
    """The JSON-ready description of one run (angles in deg, lengths in mm, time in s: time_s
    the whole solve call, search_s the search alone; joints: :mod:`ikbench.cli.joint_units`)."""
    measures = problem.measures(result.q)
    branch, distance = _branch(problem.robot, problem.target, result.q)
    record = {
        "solver": solver,
        "pose": pose,
        "run": run,
        "seed": seed,
        **joint_fields(problem.robot.chain.prismatic, result.q),
        **measures.as_dict(),
        "branch": branch,
        "branch_distance_deg": distance,
        "evaluations": result.evaluations,
        "iterations": result.iterations,
        "stop_reason": result.stop_reason,
        "time_s": result.time_s,
        "search_s": result.search_s,
        "info": result.info,
    }
    return _jsonable(record)


def _jsonable(value):
    """Plain Python values (dicts and lists recursively); NaN and inf become None."""
    if isinstance(value, Mapping):
        return {str(k): _jsonable(v) for k, v in value.items()}
    if isinstance(value, (list, tuple, np.ndarray)):
        return [_jsonable(v) for v in value]
    if isinstance(value, (bool, np.bool_)):
        return bool(value)
    if isinstance(value, (int, np.integer)):
        return int(value)
    if isinstance(value, (float, np.floating)):
        return float(value) if math.isfinite(value) else None
    return value


def _fmt(value, spec: str) -> str:
    return "n/a" if value is None else format(value, spec)


def _fmt_info(value) -> str:
    return format(value, ".6g") if isinstance(value, float) else str(value)


def mark_convergence(record: dict, limits: tuple[float, float], config_used: str) -> dict:
    """The record with ``converged`` (pose error within ``limits``), the limits and ``config``
    (what was used) added."""
    position, rotation = record["position_mm"], record["rotation_deg"]
    converged = (
        position is not None
        and rotation is not None
        and position <= limits[0]
        and rotation <= limits[1]
    )
    return {
        **record,
        "converged": converged,
        "success_position_mm": limits[0],
        "success_rotation_deg": limits[1],
        "config": config_used,
    }


def convergence_line(record: Mapping, limits: tuple[float, float]) -> str | None:
    """The first output line of a run that did not converge, else None."""
    if record.get("converged", True):
        return None
    return (
        f"NOT CONVERGED: {record['solver']} on {record['pose']}, run {record['run']}: position "
        f"error {_fmt(record['position_mm'], '.3g')} mm, rotation error "
        f"{_fmt(record['rotation_deg'], '.3g')} deg (success: <= {limits[0]:g} mm and "
        f"<= {limits[1]:g} deg; stop: {record['stop_reason']})"
    )


def format_record(record: Mapping) -> str:
    """Human-readable block for one run."""
    q_label, q = joint_text(record)
    branch = record["branch"] or "n/a"
    if record["branch_distance_deg"] is not None:
        branch += f" (joint distance {record['branch_distance_deg']:.3g} deg)"
    lines = [
        f"{record['solver']} on pose {record['pose']}, run {record['run']} (seed {record['seed']})",
        f"  {q_label:<12} {q}",
        f"  f_pose       {_fmt(record['f_pose'], '.3e')}",
        f"  position     {_fmt(record['position_mm'], '.3e')} mm",
        f"  rotation     {_fmt(record['rotation_deg'], '.3e')} deg",
        f"  sigma_min    {_fmt(record['sigma_min'], '.4g')}",
        f"  branch       {branch}",
        f"  evaluations  {record['evaluations']}",
        f"  iterations   {record['iterations']} ({record['stop_reason']})",
        *(f"  {key:<12} {_fmt_info(value)}" for key, value in record["info"].items()),
        f"  time         {1e3 * record['time_s']:.3f} ms (the call; search "
        f"{1e3 * record['search_s']:.3f} ms)",
    ]
    return "\n".join(lines)


def summary_line(solver: str, pose: str, runs: int, f_pose: Sequence[float],
                 times: Sequence[float]) -> str:  # fmt: skip
    """The summary of ``runs`` runs from their finite f_pose values and times (s)."""
    if not f_pose:
        return f"{solver} on {pose}: {runs} runs, no finite f_pose"
    return (
        f"{solver} on {pose}: {runs} runs, "
        f"median f_pose {statistics.median(f_pose):.3e}, min f_pose {min(f_pose):.3e}, "
        f"median time {1e3 * statistics.median(times):.3f} ms"
    )


def format_run_line(record: Mapping) -> str:
    """One line per run when several runs are printed."""
    return (
        f"run {record['run']:>4}  f_pose {_fmt(record['f_pose'], '.3e')}  "
        f"branch {record['branch'] or 'n/a'}  evals {record['evaluations']}  "
        f"iters {record['iterations']} ({record['stop_reason']})  "
        f"{1e3 * record['time_s']:.3f} ms"
    )


# ---------------------------------------------------------------------------- solve command
def check_reachable(robot: DHRobot, target: Pose) -> None:
    """CliError, with the distance, when the flange cannot reach ``target``: farther from the
    shoulder than the links reach, or (UR-type arm) no exact IK solution within the limits."""
    reason = unreachable_reason(robot, target)
    if reason:
        position = ", ".join(f"{v:.6g}" for v in target.position)
        raise CliError(f"pose {target.name!r} is unreachable: position [{position}] {reason}")


def solve_records(args: argparse.Namespace) -> Iterator[dict]:
    """The records of runs 0..args.runs-1, one at a time as each run finishes (nothing kept),
    each marked with its convergence and the config used; CliError on user errors, raised
    before the first run."""
    path, used = config_source(args.config)
    config = load_config(path)
    limits = success_limits(config)
    name = pick_solver(args.solver)
    try:
        pose_name, target = resolve_target(args, config)
        spec = run_spec(config, name, args)
        problem = PoseProblem.from_config(load_robot(spec["robot"]), target, spec["objective"])
        solver = solvers.get_solver(name)
        hp = solver.resolve(spec["hyperparameters"])
        budget = Budget.from_mapping(spec["budget"])
    except (PoseError, RobotConfigError, ValueError) as exc:
        raise CliError(str(exc)) from None
    check_reachable(problem.robot, target)
    warm_up_solver(solver, problem)
    master_seed = int(spec["master_seed"])
    for run in range(args.runs):
        seed, rng = seeding.run_stream(master_seed, pose_name, run)
        try:
            result = solver.solve(problem, hp, budget, rng)
        except (ValueError, ImportError) as exc:  # budget checks (GA's elites < N), pytracik
            raise CliError(str(exc)) from None
        record = run_record(name, pose_name, run, seed, problem, result)
        yield mark_convergence(record, limits, used)


@contextlib.contextmanager
def _sigint_deferred() -> Iterator[None]:
    """Hold Ctrl-C while a line is printed and counted, so the count in the interruption
    message is always the number of lines printed in full; a held Ctrl-C is raised on exit."""
    pending: list[object] = []
    try:
        previous = signal.signal(signal.SIGINT, lambda *sig: pending.append(sig))
    except ValueError:  # not the main thread: signals cannot be held there
        yield
        return
    try:
        yield
    finally:
        signal.signal(signal.SIGINT, previous)
    if pending:
        raise KeyboardInterrupt


class Interrupted(Exception):
    """Ctrl-C while runs were being printed; ``done`` runs were printed in full."""

    def __init__(self, done: int):
        super().__init__(done)
        self.done = done


def record_text(record: Mapping, as_json: bool, single: bool) -> str:
    """A record as printed: a JSON line; else, first, a NOT CONVERGED line if it missed the
    success criterion, then the detailed block (``single``) or a run line."""
    if as_json:
        return json.dumps(record)
    text = format_record(record) if single else format_run_line(record)
    if "success_position_mm" in record:
        limits = (record["success_position_mm"], record["success_rotation_deg"])
        line = convergence_line(record, limits)
        if line is not None:
            text = f"{line}\n{text}"
    return text


def stream_records(records: Iterable[Mapping], as_json: bool, single: bool, out=None) -> int:
    """Print each record as it arrives (flushed, see :func:`record_text`), then, in the
    human-readable form, a summary line over the runs and the config used; only f_pose and
    time are kept for the summary. Returns the number of runs printed; Ctrl-C raises
    :class:`Interrupted`."""
    out = sys.stdout if out is None else out
    f_pose, times = array("d"), array("d")
    done, first = 0, None
    try:
        for record in records:
            text = record_text(record, as_json, single)
            with _sigint_deferred():
                print(text, file=out, flush=True)
                done += 1
            first = first or record
            if record["f_pose"] is not None:
                f_pose.append(record["f_pose"])
            times.append(record["time_s"])
    except KeyboardInterrupt:
        raise Interrupted(done) from None
    if done and not as_json:
        if not single:
            summary = summary_line(first["solver"], first["pose"], done, f_pose, times)
            print(summary, file=out, flush=True)
        if "config" in first:
            print(f"config: {first['config']}", file=out, flush=True)
    return done


def solve_command(args: argparse.Namespace) -> int:
    """``ikbench solve`` without ``--targets``: every run printed as it finishes; the exit
    status (0, or 130 after Ctrl-C)."""
    if args.solver is None:
        raise CliError("--solver is required (except with --targets)")
    try:
        stream_records(solve_records(args), args.json, args.runs == 1)
    except Interrupted as stop:
        print(f"ikbench solve: interrupted after {stop.done} of {args.runs} runs",
              file=sys.stderr)  # fmt: skip
        return 130
    return 0
