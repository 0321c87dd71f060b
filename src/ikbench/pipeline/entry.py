"""The one way a rule reaches its code: :func:`run_rule`, called by the workflow's single
script (workflow/scripts/job.py), looks the rule up in the rule table
(:data:`ikbench.pipeline.rules.RULES`) and calls its job ``function(spec, inputs, outputs)``.

* ``spec``: the rule's ``params.spec``, the job's canonical JSON spec
  (:func:`ikbench.pipeline.rule_specs.job_spec`), decoded; ``{}`` for a rule without one.
* ``inputs`` / ``outputs``: the rule's *named* input and output files as a plain dict, a name
  -> a path (str), a list of paths, or None where an input function gave no file (a job's
  code is not an input but ``params.code``, :mod:`ikbench.pipeline.code_fingerprints`).
* the job's log file is the rule's first ``log:`` file (stdout, stderr, log lines and the
  traceback of an error go there), ended by the job's wall time.

Settings that only shape a log (``protocol.progress_every``) reach a job whose function takes
a ``progress_every`` keyword from the workflow config, not from its spec: changing them reruns
nothing. A function that takes ``threads`` gets the cores Snakemake gave the job.
"""

from __future__ import annotations

import contextlib
import importlib
import inspect
import json
import logging
import sys
import time
import traceback
from collections.abc import Callable, Iterator, Mapping

from ikbench.pipeline.rules import RULES

__all__ = ["run_rule", "run_job", "job_function", "named_files", "logged_to", "setup_logging"]

LOG_FORMAT = "%(asctime)s %(name)s %(levelname)s %(message)s"


def setup_logging() -> None:
    """Log INFO lines with a timestamp and the logger's name to stdout (the rules redirect it
    into the job's log file); replaces any handler set up before."""
    logging.basicConfig(level=logging.INFO, format=LOG_FORMAT, stream=sys.stdout, force=True)


def job_function(rule: str) -> Callable:
    """The job function the rule table names for ``rule`` (``"module:function"``)."""
    if rule not in RULES:
        raise ValueError(f"rule {rule!r} is not in the rule table ikbench.pipeline.rules.RULES")
    module, _, function = RULES[rule].job.partition(":")
    return getattr(importlib.import_module(module), function)


def named_files(files) -> dict[str, str | list[str] | None]:
    """The named entries of a Snakemake input/output list as a dict: a name -> its path, its
    list of paths where the entry holds a list (an input function, a list of outputs), or None
    where an input function returned no file (an empty list)."""
    named: dict[str, str | list[str] | None] = {}
    for name, value in files.items():
        if isinstance(value, str):
            named[name] = str(value)
        else:
            named[name] = [str(v) for v in value] or None
    return named


@contextlib.contextmanager
def logged_to(path: str, rule: str) -> Iterator[None]:
    """Send stdout, stderr and the log lines of a job to its log file ``path`` (truncated),
    with the traceback of an error, and log the job's wall time at its end."""
    with open(path, "w", encoding="utf-8") as fh:
        saved = sys.stdout, sys.stderr
        sys.stdout = sys.stderr = fh
        try:
            setup_logging()
            started = time.perf_counter()
            yield
            elapsed = time.perf_counter() - started
            logging.getLogger(f"ikbench.pipeline.{rule}").info("done in %.1f s", elapsed)
        except BaseException:
            traceback.print_exc(file=fh)
            raise
        finally:
            fh.flush()
            sys.stdout, sys.stderr = saved
            setup_logging()


def run_job(rule: str, spec: Mapping, inputs: Mapping, outputs: Mapping, log: str,
            progress_every: int = 0, threads: int = 1) -> None:  # fmt: skip
    """The job of ``rule`` (:func:`job_function`) on ``spec``, ``inputs`` and ``outputs``
    inside :func:`logged_to` ``log`` (an error importing the job's module is in the log too);
    ``progress_every`` and ``threads`` go to a function that takes them."""
    with logged_to(log, rule):
        function = job_function(rule)
        parameters = inspect.signature(function).parameters
        options = {}
        if "progress_every" in parameters:
            options["progress_every"] = int(progress_every)
        if "threads" in parameters:
            options["threads"] = int(threads)
        function(dict(spec), dict(inputs), dict(outputs), **options)


def run_rule(smk) -> None:
    """Run the job of the Snakemake ``script:`` object ``smk`` (its rule, params.spec, named
    files and first log file)."""
    params = dict(smk.params.items())
    spec = json.loads(params["spec"]) if "spec" in params else {}
    run_job(
        str(smk.rule),
        spec,
        named_files(smk.input),
        named_files(smk.output),
        smk.log[0],
        progress_every=smk.config.get("protocol", {}).get("progress_every", 0),
        threads=getattr(smk, "threads", 1),
    )
