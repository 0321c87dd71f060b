"""``ikbench solve --targets FILE --out FILE.parquet``: many targets in one batch call
(:func:`ikbench.solvers.batch.solve_batch`, LSQ-LM-jit's method on every core; with
``--solver NAME`` any other registered solver, a plugin's too, one target at a time with the
paper study's budget, hyperparameters and objective and the command line's overrides, as
``ikbench solve --solver NAME`` runs it: :func:`ikbench.cli.solve.run_spec`).

Targets: a ``.npy`` array of (M, 4, 4) transforms or (M, 6) rows [x, y, z, rx, ry, rz] (m, rad,
UR's p[...]); or a Parquet table with list columns ``position`` (3,) and ``rotation`` (9,
row-major; the league's query table) or with columns x, y, z, rx, ry, rz; read with bounds by
:mod:`ikbench.cli.targets_file`. The robot is the config's (a DH table or a URDF chain);
``--seed`` (default the config's protocol.master_seed) seeds the restarts, epsilon is
the config's league.epsilon and the start the nominal configuration (TRAC-IK's protocol). The
answers go to a Parquet table (:data:`ikbench.storage.records.BATCH_SCHEMA`, written atomically;
q's unit in it is that of each joint: :func:`ikbench.storage.records.with_joint_units`), one row
per target; a bad target is a row with status "invalid" and its reason. One summary line goes
to stdout.
"""

from __future__ import annotations

import argparse
from pathlib import Path

from ikbench.cli.bounds import out_problem, seed_problem
from ikbench.cli.solve import pick_solver, run_spec
from ikbench.cli.targets_file import read_targets
from ikbench.cli.usage import CliError, config_source, load_config
from ikbench.kinematics.robots import load_robot
from ikbench.kinematics.units import si_units
from ikbench.solvers import batch
from ikbench.storage import records

__all__ = ["BATCH_SOLVER", "read_targets", "batch_summary", "run_batch", "targets_command"]

BATCH_SOLVER = "LSQ-LM-jit"


def batch_summary(result: batch.BatchResult, out: str | Path) -> str:
    """One line: queries, solved, unsolved, invalid, wall time and throughput, the output."""
    counts = {s: int((result.status == s).sum()) for s in batch.STATUS}
    return (f"{len(result)} targets: {counts['solved']} solved, {counts['unsolved']} unsolved, "
            f"{counts['invalid']} invalid, in {result.wall_s:.3f} s on {result.workers} "
            f"worker(s) ({result.throughput:,.0f} queries/s) -> {out}")  # fmt: skip


def run_batch(args: argparse.Namespace, config: dict, master_seed: int) -> str:
    """Solve ``args.targets`` into ``args.out`` (module docstring); the summary line.
    ValueError with a one-line message on bad input (nothing written)."""
    named = {}
    if args.solver not in (None, BATCH_SOLVER):
        name = pick_solver(args.solver)
        spec = run_spec(config, name, args)
        named = {"solver": name, "budget": spec["budget"], "objective": spec["objective"],
                 "hyperparameters": spec["hyperparameters"]}  # fmt: skip
    if args.out is None:
        raise ValueError("--targets needs --out FILE.parquet (the answers' table)")
    if Path(args.out).suffix != ".parquet":
        raise ValueError(f"--out {args.out}: the answers' table is Parquet; give a name ending "
                         "in .parquet")  # fmt: skip
    problem = out_problem(args.out)
    if problem:
        raise ValueError(problem)
    targets = read_targets(args.targets)
    robot = load_robot(config["robot"])
    if not named:
        batch.warm_up()
    result = batch.solve_batch(
        targets, robot, epsilon=float(config["league"]["epsilon"]), seed=master_seed,
        max_attempts=args.max_attempts, workers=args.workers, **named,
    )  # fmt: skip
    schema = records.with_joint_units(records.BATCH_SCHEMA, si_units(robot.chain.prismatic))
    records.write_table(result.to_frame(), args.out, schema)
    return batch_summary(result, args.out)


def _master_seed(config, args: argparse.Namespace) -> int:
    """--seed (checked by the parser), else the config's protocol.master_seed, checked here."""
    if args.seed is not None:
        return args.seed
    problem = seed_problem(int(config["protocol"]["master_seed"]))
    if problem:
        raise ValueError(f"config key protocol.master_seed: {problem}")
    return int(config["protocol"]["master_seed"])


def targets_command(args: argparse.Namespace) -> str:
    """``--targets``: :func:`run_batch` with the config and the master seed (``--seed``, else
    the config's); CliError on bad input."""
    path, _ = config_source(args.config)
    config = load_config(path)
    try:
        return run_batch(args, config, _master_seed(config, args))
    except (ValueError, OSError) as exc:
        raise CliError(str(exc)) from None
