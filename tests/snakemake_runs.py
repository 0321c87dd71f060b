"""Snakemake runs for the tests, each a fork of one process that has Snakemake imported.

:func:`run` does what ``subprocess.run([sys.executable, "-m", "snakemake", *args], cwd=cwd,
env=env, capture_output=True, text=True, timeout=timeout)`` does, for the suite's ~100
Snakemake starts (dry runs, reruns, whole runs). A fresh interpreter spends ~1.7 s of its ~2.5 s
of CPU on a dry run of config/test.yaml importing Snakemake, its plugins (the SLURM executor's
imports pandas) and numba; here each run is a fork of a *server* process (one per test
process, started on first use) that imported them once, so a run pays only the Snakefile, the
DAG and its jobs. What each run sees is what a fresh ``python -m snakemake`` with that ``cwd``
and ``env`` would: the server imports nothing of ikbench or of the workflow, and the forked
child takes the request's working directory, environment, ``sys.path`` (``cwd``, then
``$PYTHONPATH``, then the interpreter's own) and arguments before it runs Snakemake's
``__main__``; it exits as that would (atexit handlers run). Hand-written because neither
``subprocess`` nor ``multiprocessing`` forks from a process prepared this way (multiprocessing's
forkserver preloads modules but runs Python functions, not a module's ``__main__`` with its
exit code, and its children share the server's environment and path).

Jobs the run starts are ordinary processes, as before. Processes a test must signal or watch
while they run (``subprocess.Popen``) and the SLURM tests, whose job steps start Snakemake
anyway, do not use this. ``IKBENCH_TEST_SNAKEMAKE=subprocess`` makes :func:`run` start a fresh
interpreter instead (to rule the fork out when a test fails).

Per-test CPU accounting (benchmarks/suite_cpu.py) counts a forked run under the server's
children, reaped when the server ends (:func:`shutdown`, at the session's end), not under the
test that waited for it.
"""

from __future__ import annotations

import atexit
import json
import os
import select
import signal
import subprocess
import sys
import tempfile
import threading
from pathlib import Path

__all__ = ["run", "shutdown", "OPT_OUT"]

OPT_OUT = "IKBENCH_TEST_SNAKEMAKE"  # "subprocess": a fresh interpreter per run

# The server: imports what every Snakemake start imports, then forks one child per request
# (a JSON line on fd argv[1]) and answers {"pid"} at once and {"returncode"} when it ended (on
# fd argv[2]). It reads nothing else and prints nothing.
_SERVER = r"""
import json, os, sys
requests, replies = int(sys.argv[1]), int(sys.argv[2])
import runpy
import snakemake.cli  # Snakemake, its executor plugins (pandas), its report and logging
import snakemake.workflow
import numba  # what every Snakefile of this workflow imports through ikbench
# What a run imports later, none of it ikbench's or the workflow's: Snakemake's lazy imports
# (its report, profiles, storage) and the libraries they and the Snakefile load (a dry run of
# config/test.yaml: 0.63 s of CPU forked with them, 0.87-0.92 s without)
import importlib
for name in ("snakemake.report.html_reporter", "snakemake.profiles", "snakemake.storage",
             "snakemake.assets", "requests", "smart_open", "nbformat", "jsonschema", "yte",
             "dpath", "pyarrow", "platformdirs", "argparse_dataclass"):
    try:
        importlib.import_module(name)
    except ImportError:  # a run that needs it fails there as a fresh one would
        pass
BASE_PATH = sys.path[1:]  # the interpreter's own entries (sys.path[0] is this -c script's)

def child(request):
    os.chdir(request["cwd"])
    # the one working directory Snakemake reads at import (a class attribute: the log's "Run
    # directory"); everything else it reads when it runs
    snakemake.workflow.Workflow._rundir = os.getcwd()
    os.environ.clear()
    os.environ.update(request["env"])
    extra = [p for p in request["env"].get("PYTHONPATH", "").split(os.pathsep) if p]
    sys.path[:] = [request["cwd"], *extra, *BASE_PATH]
    sys.dont_write_bytecode = bool(request["env"].get("PYTHONDONTWRITEBYTECODE"))
    null = os.open(os.devnull, os.O_RDONLY)
    os.dup2(null, 0)
    for fd, path in ((1, request["out"]), (2, request["err"])):
        target = os.open(path, os.O_WRONLY | os.O_CREAT | os.O_TRUNC, 0o644)
        os.dup2(target, fd)
        os.close(target)
    os.close(null)
    os.close(requests)
    os.close(replies)
    sys.argv = ["snakemake", *request["args"]]
    runpy.run_module("snakemake", run_name="__main__", alter_sys=True)
    sys.exit(0)

reader = os.fdopen(requests, "r", encoding="utf-8")
for line in reader:
    request = json.loads(line)
    pid = os.fork()
    if pid == 0:
        child(request)  # ends the process (SystemExit)
    os.write(replies, (json.dumps({"pid": pid}) + "\n").encode())
    _, status = os.waitpid(pid, 0)
    returncode = os.waitstatus_to_exitcode(status)
    os.write(replies, (json.dumps({"returncode": returncode}) + "\n").encode())
"""


class _Server:
    """One server process and its two pipes (requests in, replies out)."""

    def __init__(self) -> None:
        serve_requests, self._requests = os.pipe()
        self._replies, send_replies = os.pipe()
        env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
        self.process = subprocess.Popen(
            [sys.executable, "-c", _SERVER, str(serve_requests), str(send_replies)],
            pass_fds=(serve_requests, send_replies), env=env, stdin=subprocess.DEVNULL,
            stdout=subprocess.DEVNULL,
        )  # fmt: skip
        os.close(serve_requests)
        os.close(send_replies)
        self._pending = b""

    def send(self, request: dict) -> None:
        os.write(self._requests, (json.dumps(request) + "\n").encode())

    def reply(self, timeout: float | None) -> dict:
        """The next reply line; TimeoutError when none came within ``timeout`` s."""
        while b"\n" not in self._pending:
            ready, _, _ = select.select([self._replies], [], [], timeout)
            if not ready:
                raise TimeoutError
            chunk = os.read(self._replies, 65536)
            if not chunk:
                raise RuntimeError(f"the Snakemake fork server ended ({self.process.wait()})")
            self._pending += chunk
        line, self._pending = self._pending.split(b"\n", 1)
        return json.loads(line)

    def close(self) -> None:
        os.close(self._requests)  # the server's loop ends at end of input
        self.process.wait(timeout=60)
        os.close(self._replies)


_server: _Server | None = None
_lock = threading.Lock()


def _the_server() -> _Server:
    global _server
    if _server is None or _server.process.poll() is not None:
        _server = _Server()
    return _server


@atexit.register
def shutdown() -> None:
    """End this process's server and reap it, so that its CPU and that of the runs it forked
    count in this process's children (tests/conftest.py calls it at the session's end: an
    xdist worker may leave without running atexit)."""
    global _server
    with _lock:
        if _server is not None:
            _server.close()
            _server = None


def run(args, *, cwd, env=None, timeout: float | None = None) -> subprocess.CompletedProcess:
    """``python -m snakemake ARGS`` in ``cwd`` with ``env`` (default this process's), its
    output captured as text: a CompletedProcess (args the command as a fresh interpreter would
    take it), or subprocess.TimeoutExpired after ``timeout`` s (the run killed, as
    subprocess.run does)."""
    cmd = [sys.executable, "-m", "snakemake", *map(str, args)]
    env = dict(os.environ if env is None else env)
    if os.environ.get(OPT_OUT) == "subprocess":
        return subprocess.run(cmd, cwd=cwd, env=env, capture_output=True, text=True,
                              timeout=timeout)  # fmt: skip
    with _lock, tempfile.TemporaryDirectory(prefix="snakemake-run-") as tmp:
        out, err = Path(tmp, "stdout"), Path(tmp, "stderr")
        server = _the_server()
        server.send({"args": cmd[3:], "cwd": str(Path(cwd).resolve()), "env": env,
                     "out": str(out), "err": str(err)})  # fmt: skip
        pid = server.reply(None)["pid"]
        try:
            returncode = server.reply(timeout)["returncode"]
        except TimeoutError:
            os.kill(pid, signal.SIGKILL)
            server.reply(None)
            raise subprocess.TimeoutExpired(cmd, timeout, _text(out), _text(err)) from None
        return subprocess.CompletedProcess(cmd, returncode, _text(out), _text(err))


def _text(path: Path) -> str:
    return path.read_text(encoding="utf-8", errors="replace") if path.exists() else ""
