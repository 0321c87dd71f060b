"""``ikbench verify [FOLDER]``: every recorded digest and Parquet page checksum of a results
folder (:mod:`ikbench.storage.verify`); one line per damaged or missing file, exit 1 if there
is any (0 when all is good, 2 when the folder does not exist or holds nothing to check: a
wrong folder must not read as "all good")."""

from __future__ import annotations

import argparse
import sys

from ikbench.cli.usage import CliError
from ikbench.storage import verify as verify_module

__all__ = ["verify_command"]


def verify_command(args: argparse.Namespace, out=None) -> int:
    """Print the verification of ``args.folder``; 0 when all is good, 1 otherwise."""
    out = sys.stdout if out is None else out
    try:
        report = verify_module.verify_folder(args.folder)
    except FileNotFoundError as exc:
        raise CliError(str(exc)) from None
    if report.empty:
        raise CliError(f"{args.folder}: no digest record or Parquet file in it, so nothing to "
                       "verify (a results folder, e.g. results/, holds them)")  # fmt: skip
    for line in verify_module.report_lines(args.folder, report):
        print(line, file=out)
    return 0 if report.ok else 1
