"""What every job entry point shares: the --spec argument, logging and timing of ``main``, and
the log file of a ``script:`` job."""

from __future__ import annotations

import argparse
import contextlib
import json
import logging
import sys
import time
import traceback
from collections.abc import Callable, Iterator, Sequence

from ikbench.jobs.joblog import setup_logging

__all__ = ["spec_argument", "parser", "run_main", "logged_to", "optional_file"]


def spec_argument(text: str) -> dict:
    """argparse type of --spec: a JSON object."""
    spec = json.loads(text)
    if not isinstance(spec, dict):
        raise argparse.ArgumentTypeError("--spec must be a JSON object")
    return spec


def parser(job: str, description: str | None, spec: bool = True) -> argparse.ArgumentParser:
    """The parser of ``python -m ikbench.jobs.<job>``, with --spec (a JSON object) if ``spec``."""
    result = argparse.ArgumentParser(prog=f"python -m ikbench.jobs.{job}", description=description)
    if spec:
        result.add_argument("--spec", type=spec_argument, required=True, help="the job's spec")
    return result


@contextlib.contextmanager
def _timed(job: str) -> Iterator[None]:
    """Set up the log lines (INFO, to the current stdout) and log the job's wall time at its end."""
    setup_logging()
    started = time.perf_counter()
    yield
    logging.getLogger(f"ikbench.jobs.{job}").info("done in %.1f s", time.perf_counter() - started)


def run_main(job: str, parse: argparse.ArgumentParser, work: Callable[[argparse.Namespace], None],
             argv: Sequence[str] | None = None) -> int:  # fmt: skip
    """Parse ``argv``, log INFO lines to stdout, run ``work(args)`` and log its wall time."""
    args = parse.parse_args(argv)
    with _timed(job):
        work(args)
    return 0


@contextlib.contextmanager
def logged_to(path: str, job: str) -> Iterator[None]:
    """Send stdout, stderr and the log lines of a ``script:`` job to its log file ``path``
    (truncated), with the traceback of an error, and log the job's wall time."""
    with open(path, "w", encoding="utf-8") as fh:
        saved = sys.stdout, sys.stderr
        sys.stdout = sys.stderr = fh
        try:
            with _timed(job):
                yield
        except BaseException:
            traceback.print_exc(file=fh)
            raise
        finally:
            fh.flush()
            sys.stdout, sys.stderr = saved
            setup_logging()


def optional_file(files) -> str | None:
    """The one path of an input that is a file or nothing (an empty list): the path or None."""
    files = [files] if isinstance(files, str) else list(files)
    if len(files) > 1:
        raise ValueError(f"expected at most one file, got {files}")
    return str(files[0]) if files else None
