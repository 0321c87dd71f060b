"""Command line: ``ikbench solve``, ``ikbench verify`` and ``ikbench solvers`` (also
``python -m ikbench ...``).

Examples::

    ikbench solve --pose home --solver LM
    ikbench solve --pose-vector 0.2954 -0.1104 0.3131 2.2214 -2.2214 0 --solver LM --json
    ikbench solve --pose near_singular --solver PSO --runs 5 --seed 1
    ikbench solve --targets poses.npy --out answers.parquet    # many targets, every core
    ikbench verify results/
    ikbench solvers                  # every solver: kind, origin (built-in or plugin), summary
    ikbench solvers PSO DE           # their declared hyperparameters

``verify`` checks every recorded digest and Parquet page checksum of a results folder
(:mod:`ikbench.runs.verify`), prints one line per damaged or missing file and exits 1 if there
is any (0 when all is good, 2 when the folder does not exist).

A pose is either a configured one (``--pose NAME``, from the config's ``poses``) or any
``--pose-vector x y z rx ry rz`` (m and rotation vector in rad, UR's p[...] convention; its name
for seeding is "custom"). Run i of a pose draws from
``seeding.run_generator(master_seed, pose_name, i)``, the stream the workflow uses. Timings
exclude numba compilation (kernels are warmed up first).

Config: ``--config PATH``, else ./config/config.yaml where it exists, else the paper's UR3
config shipped with the package (ikbench/data/config.yaml, the repository's config/config.yaml);
the output names the one used. It is validated against the packaged schema (defaults filled); a
wrong key stops with one line naming it. ``--time-limit S`` bounds each run's wall time
(metaheuristics, hybrids, the restart peers and TRAC-IK's timeout; LM and Analytic are single
solves without one); the result then depends on the machine's speed. A run whose pose error
exceeds the config's success criterion (statistics.success_position_mm / success_rotation_deg)
says so on its first line.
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
from importlib import resources
from pathlib import Path

import numpy as np

from ikbench import solvers
from ikbench.kinematics import analytic
from ikbench.kinematics.objective import Penalty, PoseProblem, Residual
from ikbench.kinematics.pose import Pose, PoseError, poses_from_config
from ikbench.kinematics.robot import DHRobot, RobotConfigError
from ikbench.kinematics.robots import load_robot
from ikbench.runs import seeding
from ikbench.runs import verify as verify_module
from ikbench.runs.warmup import warm_up_solver
from ikbench.setup import config as config_module
from ikbench.setup.config import success_limits
from ikbench.setup.studies import config_hyperparameters
from ikbench.solvers import SolverResult
from ikbench.solvers import levenberg_marquardt as lm
from ikbench.solvers.registry import LM, POLISH_SUFFIX, is_metaheuristic

__all__ = ["build_parser", "main"]

DEFAULT_CONFIG = "config/config.yaml"
PACKAGED_CONFIG = "data/config.yaml"
CUSTOM_POSE = "custom"


class CliError(Exception):
    """A user error, reported through ``parser.error`` (exit status 2)."""


# ---------------------------------------------------------------------------- arguments
def _non_negative_int(text: str) -> int:
    value = int(text)
    if value < 0:
        raise argparse.ArgumentTypeError(f"must be >= 0, got {value}")
    return value


def _positive_int(text: str) -> int:
    value = int(text)
    if value < 1:
        raise argparse.ArgumentTypeError(f"must be >= 1, got {value}")
    return value


def _finite_float(text: str) -> float:
    value = float(text)
    if not math.isfinite(value):
        raise argparse.ArgumentTypeError(f"must be a finite number, got {text.strip()!r}")
    return value


def _shield_negative_numbers(argv: Sequence[str]) -> list[str]:
    """Prefix a space to every token that is a negative number (" -1e-3", " -inf").

    argparse only recognises plain negative decimals ("-0.5") as values, so "-1e-3" or "-inf"
    after ``--pose-vector`` would be taken for an option; float() and int() ignore the space.
    """
    return [" " + arg if arg.startswith("-") and _is_float(arg) else arg for arg in argv]


def _positive_float(text: str) -> float:
    value = _finite_float(text)
    if value <= 0:
        raise argparse.ArgumentTypeError(f"must be > 0, got {value}")
    return value


def _is_float(text: str) -> bool:
    try:
        float(text)
    except ValueError:
        return False
    return True


# argparse reports a type error as "invalid <__name__> value"
_non_negative_int.__name__ = "non-negative integer"
_positive_int.__name__ = "positive integer"
_finite_float.__name__ = "finite number"
_positive_float.__name__ = "positive number"


def build_parser() -> argparse.ArgumentParser:
    """The ``ikbench`` argument parser (subcommands ``solve`` and ``verify``)."""
    parser = argparse.ArgumentParser(
        prog="ikbench", description="Inverse-kinematics benchmark of the UR3 paper reproduction."
    )
    sub = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")
    solve = sub.add_parser(
        "solve",
        help="solve the IK of one pose with one solver",
        description="Solve the inverse kinematics of one pose and report the solution.",
    )
    solve.set_defaults(subparser=solve)
    target = solve.add_mutually_exclusive_group(required=True)
    target.add_argument("--pose", metavar="NAME", help="a pose of the config's 'poses' section")
    target.add_argument(
        "--pose-vector",
        nargs=6,
        type=_finite_float,
        metavar=("X", "Y", "Z", "RX", "RY", "RZ"),
        help="position (m) and rotation vector (rad), UR's p[x, y, z, rx, ry, rz]",
    )
    target.add_argument(
        "--targets",
        metavar="FILE",
        help="many targets in one batch call (.npy (M, 4, 4) or (M, 6) array, or Parquet); "
        "needs --out",
    )
    solve.add_argument("--solver", help="solver name, e.g. LM, PSO, GWO+LM (not with --targets)")
    solve.add_argument("--out", metavar="FILE.parquet", help="--targets: the answers' table")
    solve.add_argument(
        "--workers", type=_positive_int, help="--targets: cores to use (default: all)"
    )
    solve.add_argument(
        "--max-attempts",
        type=_positive_int,
        default=100,
        help="--targets: LM attempts per target, restarts included (default 100)",
    )
    solve.add_argument(
        "--config",
        help=f"config file (YAML; default: {DEFAULT_CONFIG} if it exists, else the packaged "
        "paper config)",
    )
    solve.add_argument(
        "--time-limit",
        type=_positive_float,
        metavar="SECONDS",
        help="wall-time limit of each run (s; not LM or Analytic, single solves; results then "
        "depend on the machine's speed)",
    )
    solve.add_argument("--json", action="store_true", help="one JSON object per run")
    solve.add_argument(
        "--seed",
        type=_non_negative_int,
        help="master seed (default: the config's protocol.master_seed)",
    )
    solve.add_argument("--runs", type=_positive_int, default=1, help="runs 0..N-1 (default 1)")
    solve.add_argument("--population", type=_positive_int, help="population size override")
    solve.add_argument(
        "--iterations", type=_positive_int, help="iteration budget override (LM: its iteration cap)"
    )
    solve.add_argument(
        "--stagnation",
        type=_non_negative_int,
        help="iterations without improvement before stopping (0: never stop early)",
    )
    solve.add_argument(
        "--penalty",
        choices=Penalty.KINDS,
        help="singularity penalty of the search fitness (metaheuristics; LM always uses the "
        "eq. 19 guard of the config's lm section)",
    )
    check = sub.add_parser(
        "verify",
        help="check the recorded digests and Parquet checksums of a results folder",
        description="Check every recorded SHA-256 digest and Parquet page checksum under a "
        "results folder; list damaged and missing files; exit 1 if there are any.",
    )
    check.set_defaults(subparser=check)
    check.add_argument(
        "folder", nargs="?", default="results", help="results folder (default: results)"
    )
    listing = sub.add_parser(
        "solvers",
        help="list every solver (built-in or from a plugin) or the hyperparameters of some",
        description="List every solver with its kind and origin (built-in, or a plugin's "
        "package and version); with names, their declared hyperparameters. Exit 1 if an "
        "installed plugin cannot be used.",
    )
    listing.set_defaults(subparser=listing)
    listing.add_argument("names", nargs="*", metavar="NAME", help="solvers to describe")
    return parser


def verify_command(args: argparse.Namespace, out=None) -> int:
    """Print the verification of ``args.folder``; 0 when all is good, 1 otherwise."""
    out = sys.stdout if out is None else out
    try:
        report = verify_module.verify_folder(args.folder)
    except FileNotFoundError as exc:
        raise CliError(str(exc)) from None
    for line in verify_module.report_lines(args.folder, report):
        print(line, file=out)
    return 0 if report.ok else 1


# ---------------------------------------------------------------------------- configuration
def config_source(given: str | None) -> tuple[Path, str]:
    """(path, description) of the config to use: ``given``, else ./config/config.yaml, else the
    packaged paper config."""
    if given is not None:
        return Path(given), str(given)
    if Path(DEFAULT_CONFIG).is_file():
        return Path(DEFAULT_CONFIG), DEFAULT_CONFIG
    packaged = resources.files("ikbench").joinpath(PACKAGED_CONFIG)
    return Path(str(packaged)), f"packaged paper config ({packaged})"


def load_config(path: str | Path) -> dict:
    """The config at ``path``, validated against the schema with its defaults filled
    (:func:`ikbench.setup.config.load_config`); :class:`CliError` with the one-line message if it is
    missing, malformed or invalid."""
    path = Path(path)
    if not path.is_file():
        raise CliError(f"config file not found: {path}")
    try:
        return config_module.load_config(path)
    except config_module.ConfigError as exc:
        raise CliError(str(exc)) from None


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


def hyperparameters(config: Mapping, solver: str, args: argparse.Namespace) -> dict:
    """The configured hyperparameters of ``solver``; LM takes the config's ``lm`` section
    (``--iterations`` replaces its max_iterations)."""
    if solver != LM:
        return config_hyperparameters(config, solver)
    settings = lm.LMSettings.from_config(config["lm"])
    if args.iterations is not None:
        settings = dataclasses.replace(settings, max_iterations=args.iterations)
    return dataclasses.asdict(settings)


def budget(config: Mapping, args: argparse.Namespace) -> solvers.Budget:
    """protocol's population / max_iterations / stagnation with the command-line overrides
    (``--stagnation 0``: no early stop)."""
    protocol = config["protocol"]
    stagnation = protocol["stagnation"]
    if args.stagnation is not None:
        stagnation = args.stagnation or None
    return solvers.Budget(
        population=args.population or protocol["population"],
        max_iterations=args.iterations or protocol["max_iterations"],
        stagnation=stagnation,
        time_limit=args.time_limit,
    )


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
    the whole solve call, search_s the search alone)."""
    measures = problem.measures(result.q)
    branch, distance = _branch(problem.robot, problem.target, result.q)
    record = {
        "solver": solver,
        "pose": pose,
        "run": run,
        "seed": seed,
        "q_deg": np.degrees(result.q).tolist(),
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
    q = ", ".join(f"{v:.4f}" for v in record["q_deg"])
    branch = record["branch"] or "n/a"
    if record["branch_distance_deg"] is not None:
        branch += f" (joint distance {record['branch_distance_deg']:.3g} deg)"
    lines = [
        f"{record['solver']} on pose {record['pose']}, run {record['run']} (seed {record['seed']})",
        f"  q_deg        [{q}]",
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
def _problem(config: Mapping, args: argparse.Namespace, target: Pose) -> PoseProblem:
    robot = load_robot(config["robot"])
    objective = dict(config["objective"])
    if args.penalty is not None:
        objective["penalty"] = args.penalty
    return PoseProblem(
        robot, target, Penalty.from_config(objective), Residual.from_config(objective)
    )


def _master_seed(config: Mapping, args: argparse.Namespace) -> int:
    if args.seed is not None:
        return args.seed
    return int(config["protocol"]["master_seed"])


def check_reachable(robot: DHRobot, target: Pose) -> None:
    """CliError, with the distance, when the flange cannot reach ``target``: farther from the
    shoulder than the links reach, or (UR-type arm) no exact IK solution within the limits."""
    from ikbench.setup.checks import unreachable_reason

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
        problem = _problem(config, args, target)
        solver = solvers.get_solver(name)
        hp = solver.resolve(hyperparameters(config, name, args))
        run_budget = budget(config, args)
        master_seed = _master_seed(config, args)
    except (PoseError, RobotConfigError, ValueError) as exc:
        raise CliError(str(exc)) from None
    check_reachable(problem.robot, target)
    warm_up_solver(solver, problem)
    for run in range(args.runs):
        rng = seeding.run_generator(master_seed, pose_name, run)
        try:
            result = solver.solve(problem, hp, run_budget, rng)
        except (ValueError, ImportError) as exc:  # budget checks (GA's elites < N), pytracik
            raise CliError(str(exc)) from None
        seed = seeding.run_seed(master_seed, pose_name, run)
        record = run_record(name, pose_name, run, seed, problem, result)
        yield mark_convergence(record, limits, used)


def batch_command(args: argparse.Namespace) -> str:
    """``--targets``: :func:`ikbench.cli_batch.run_batch` with the config and seed; CliError on
    bad input."""
    from ikbench import cli_batch

    path, _ = config_source(args.config)
    config = load_config(path)
    try:
        return cli_batch.run_batch(args, config, _master_seed(config, args))
    except (ValueError, OSError) as exc:
        raise CliError(str(exc)) from None


def solve_command(args: argparse.Namespace) -> list[dict]:
    """Every record of :func:`solve_records` as a list."""
    return list(solve_records(args))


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


def print_records(records: Sequence[Mapping], as_json: bool, out=None) -> None:
    """JSON lines, a detailed block (one run) or run lines plus a summary line."""
    stream_records(records, as_json, len(records) == 1, out)


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of ``ikbench``; returns the exit status (2 on usage errors, via SystemExit;
    130 after Ctrl-C, with every run printed so far kept)."""
    parser = build_parser()
    argv = sys.argv[1:] if argv is None else argv
    args = parser.parse_args(_shield_negative_numbers(argv))
    if args.command == "verify":
        try:
            return verify_command(args)
        except CliError as exc:
            args.subparser.error(str(exc))
    if args.command == "solvers":
        from ikbench.cli_solvers import solvers_text

        text, status = solvers_text(args.names)
        print(text)
        return status
    try:
        if args.targets is not None:
            print(batch_command(args))
            return 0
        if args.solver is None:
            raise CliError("--solver is required (except with --targets)")
        stream_records(solve_records(args), args.json, args.runs == 1)
    except CliError as exc:
        args.subparser.error(str(exc))
    except Interrupted as stop:
        print(f"ikbench solve: interrupted after {stop.done} of {args.runs} runs",
              file=sys.stderr)  # fmt: skip
        return 130
    return 0
