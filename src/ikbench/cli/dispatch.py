"""The command line ``ikbench`` (also ``python -m ikbench``): the parser and the dispatch.

Subcommands: ``solve`` (one solver on one pose, :mod:`ikbench.cli.solve`; many targets in one
batch call with ``--targets``, :mod:`ikbench.cli.targets`) and ``verify`` (every recorded digest
and Parquet page checksum of a results folder, :mod:`ikbench.cli.verify_command`). Examples::

    ikbench solve --pose home --solver LM
    ikbench solve --pose-vector 0.2954 -0.1104 0.3131 2.2214 -2.2214 0 --solver LM --json
    ikbench solve --pose near_singular --solver PSO --runs 5 --seed 1
    ikbench solve --targets poses.npy --out answers.parquet    # many targets, every core
    ikbench verify results/

A user error is one line on stderr and exit status 2 (argparse's convention); Ctrl-C during
``solve`` exits 130 with every run printed so far kept.
"""

from __future__ import annotations

import argparse
import math
import sys
from collections.abc import Sequence

from ikbench.cli.bounds import population_argument, seed_argument
from ikbench.cli.usage import DEFAULT_CONFIG, CliError
from ikbench.kinematics.objective import Penalty

__all__ = ["build_parser", "main"]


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
        type=seed_argument,
        help="master seed (default: the config's protocol.master_seed)",
    )
    solve.add_argument("--runs", type=_positive_int, default=1, help="runs 0..N-1 (default 1)")
    solve.add_argument("--population", type=population_argument, help="population size override")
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


# ---------------------------------------------------------------------------- dispatch
def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of ``ikbench``; returns the exit status (2 on usage errors, via SystemExit;
    130 after Ctrl-C, with every run printed so far kept)."""
    from ikbench.cli import solve, solvers_command, targets, verify_command

    parser = build_parser()
    argv = sys.argv[1:] if argv is None else argv
    args = parser.parse_args(_shield_negative_numbers(argv))
    try:
        if args.command == "verify":
            return verify_command.verify_command(args)
        if args.command == "solvers":
            text, status = solvers_command.solvers_text(args.names)
            print(text)
            return status
        if args.targets is not None:
            print(targets.targets_command(args))
            return 0
        return solve.solve_command(args)
    except CliError as exc:
        args.subparser.error(str(exc))
