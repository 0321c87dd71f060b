"""``ikbench solve --targets FILE --out FILE.parquet``: many targets in one batch call
(:func:`ikbench.solvers.batch.solve_batch`, LSQ-LM-jit's method on every core).

Targets: a ``.npy`` array of (M, 4, 4) transforms or (M, 6) rows [x, y, z, rx, ry, rz] (m, rad,
UR's p[...]); or a Parquet table with list columns ``position`` (3,) and ``rotation`` (9,
row-major; the league's query table) or with columns x, y, z, rx, ry, rz. The robot is the
config's; ``--seed`` (default the config's protocol.master_seed) seeds the restarts, epsilon is
the config's league.epsilon and the start the nominal configuration (TRAC-IK's protocol). The
answers go to a Parquet table (:data:`ikbench.storage.records.BATCH_SCHEMA`, written atomically),
one row per target; a bad target is a row with status "invalid" and its reason. One summary
line goes to stdout.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np
import pyarrow.parquet as pq

from ikbench.cli.usage import CliError, config_source, load_config
from ikbench.kinematics.robot import DHRobot
from ikbench.solvers import batch
from ikbench.storage import records

__all__ = ["BATCH_SOLVER", "read_targets", "batch_summary", "run_batch", "targets_command"]

BATCH_SOLVER = "LSQ-LM-jit"
ROTATION_VECTOR_COLUMNS = ("x", "y", "z", "rx", "ry", "rz")


def read_targets(path: str | Path) -> np.ndarray:
    """(M, 4, 4) targets of a .npy or .parquet file (module docstring); ValueError naming the
    file for anything else."""
    path = Path(path)
    if not path.is_file():
        raise ValueError(f"targets file not found: {path}")
    if path.suffix == ".npy":
        try:
            array = np.load(path, allow_pickle=False)
        except ValueError as exc:
            raise ValueError(f"{path}: not a numeric .npy array ({exc})") from None
    elif path.suffix == ".parquet":
        table = pq.read_table(path)
        names = set(table.column_names)
        if {"position", "rotation"} <= names:
            position = np.array(table.column("position").to_pylist(), dtype=np.float64)
            rotation = np.array(table.column("rotation").to_pylist(), dtype=np.float64)
            if position.ndim != 2 or position.shape[1:] != (3,) or rotation.shape[1:] != (9,):
                raise ValueError(f"{path}: columns position and rotation must hold 3 and 9 "
                                 "values per row")  # fmt: skip
            array = np.zeros((len(position), 4, 4))
            array[:, :3, :3] = rotation.reshape(-1, 3, 3)
            array[:, :3, 3], array[:, 3, 3] = position, 1.0
        elif set(ROTATION_VECTOR_COLUMNS) <= names:
            array = np.column_stack([table.column(c).to_numpy() for c in ROTATION_VECTOR_COLUMNS])
        else:
            columns = ", ".join(ROTATION_VECTOR_COLUMNS)
            raise ValueError(f"{path}: needs columns position and rotation, or {columns}; "
                             f"has {sorted(names)}")  # fmt: skip
    else:
        raise ValueError(f"{path}: targets must be a .npy or .parquet file")
    try:
        return batch.as_transforms(array)
    except ValueError as exc:
        raise ValueError(f"{path}: {exc}") from None


def batch_summary(result: batch.BatchResult, out: str | Path) -> str:
    """One line: queries, solved, unsolved, invalid, wall time and throughput, the output."""
    counts = {s: int((result.status == s).sum()) for s in batch.STATUS}
    return (f"{len(result)} targets: {counts['solved']} solved, {counts['unsolved']} unsolved, "
            f"{counts['invalid']} invalid, in {result.wall_s:.3f} s on {result.workers} "
            f"worker(s) ({result.throughput:,.0f} queries/s) -> {out}")  # fmt: skip


def run_batch(args: argparse.Namespace, config: dict, master_seed: int) -> str:
    """Solve ``args.targets`` into ``args.out`` (module docstring); the summary line.
    ValueError with a one-line message on bad input (nothing written)."""
    if args.solver not in (None, BATCH_SOLVER):
        raise ValueError(f"--targets solves with {BATCH_SOLVER} (its compiled batch path); "
                         f"got --solver {args.solver}")  # fmt: skip
    if args.out is None or Path(args.out).suffix != ".parquet":
        raise ValueError("--targets needs --out FILE.parquet (the answers' table)")
    targets = read_targets(args.targets)
    robot = DHRobot.from_config(config["robot"])
    batch.warm_up()
    result = batch.solve_batch(
        targets, robot, epsilon=float(config["league"]["epsilon"]), seed=master_seed,
        max_attempts=args.max_attempts, workers=args.workers,
    )  # fmt: skip
    records.write_table(result.to_frame(), args.out, records.BATCH_SCHEMA)
    return batch_summary(result, args.out)


def _master_seed(config, args: argparse.Namespace) -> int:
    return args.seed if args.seed is not None else int(config["protocol"]["master_seed"])


def targets_command(args: argparse.Namespace) -> str:
    """``--targets``: :func:`run_batch` with the config and the master seed (``--seed``, else
    the config's); CliError on bad input."""
    path, _ = config_source(args.config)
    config = load_config(path)
    try:
        return run_batch(args, config, _master_seed(config, args))
    except (ValueError, OSError) as exc:
        raise CliError(str(exc)) from None
