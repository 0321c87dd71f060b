"""The one way a rule reaches its code: :func:`run_rule`, called by the workflow's single
script (workflow/scripts/job.py), runs ``ikbench.jobs.<rule>.run(spec, inputs, outputs)``.

* ``spec``: the rule's ``params.spec``, the job's canonical JSON spec
  (:func:`ikbench.setup.jobspecs.job_spec`), decoded; ``{}`` for a rule without one.
* ``inputs`` / ``outputs``: the rule's *named* input and output files as a plain dict, a name
  -> a path (str) or a list of paths (a job's code is not an input but ``params.code``,
  :mod:`ikbench.setup.code_fingerprints`).
* the job's log file is the rule's first ``log:`` file (stdout, stderr, log lines and the
  traceback of an error go there), ended by the job's wall time.

Settings that only shape a log (``protocol.progress_every``) reach a job whose ``run`` takes a
``progress_every`` keyword from the workflow config, not from its spec: changing them reruns
nothing.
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
from collections.abc import Iterator, Mapping

from ikbench.jobs.joblog import setup_logging

__all__ = ["run_rule", "named_files", "logged_to", "optional_file"]


def named_files(files) -> dict[str, str | list[str]]:
    """The named entries of a Snakemake input/output list as a dict: a name -> its path, or
    its list of paths where the entry holds a list (an input function, a list of outputs)."""
    named: dict[str, str | list[str]] = {}
    for name, value in files.items():
        named[name] = str(value) if isinstance(value, str) else [str(v) for v in value]
    return named


@contextlib.contextmanager
def logged_to(path: str, job: str) -> Iterator[None]:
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
            logging.getLogger(f"ikbench.jobs.{job}").info("done in %.1f s", elapsed)
        except BaseException:
            traceback.print_exc(file=fh)
            raise
        finally:
            fh.flush()
            sys.stdout, sys.stderr = saved
            setup_logging()


def run_job(job: str, spec: Mapping, inputs: Mapping, outputs: Mapping, log: str,
            progress_every: int = 0, threads: int = 1) -> None:  # fmt: skip
    """``ikbench.jobs.<job>.run(spec, inputs, outputs)`` inside :func:`logged_to` ``log`` (an
    error importing the job's module is in the log too); ``progress_every`` and ``threads``
    (the cores Snakemake gave the job) go to a ``run`` that takes them."""
    with logged_to(log, job):
        module = importlib.import_module(f"ikbench.jobs.{job}")
        parameters = inspect.signature(module.run).parameters
        options = {}
        if "progress_every" in parameters:
            options["progress_every"] = int(progress_every)
        if "threads" in parameters:
            options["threads"] = int(threads)
        module.run(dict(spec), dict(inputs), dict(outputs), **options)


def run_rule(smk) -> None:
    """Run the job of the Snakemake ``script:`` object ``smk``: the job module is named after
    ``params.job`` where a rule sets it (two rules sharing one job), else after the rule."""
    params = dict(smk.params.items())
    spec = json.loads(params["spec"]) if "spec" in params else {}
    run_job(
        str(params.get("job", smk.rule)),
        spec,
        named_files(smk.input),
        named_files(smk.output),
        smk.log[0],
        progress_every=smk.config.get("protocol", {}).get("progress_every", 0),
        threads=getattr(smk, "threads", 1),
    )


def optional_file(files) -> str | None:
    """The one path of an input that is a file or nothing (an empty list): the path or None."""
    files = [files] if isinstance(files, str) else list(files)
    if len(files) > 1:
        raise ValueError(f"expected at most one file, got {files}")
    return str(files[0]) if files else None
