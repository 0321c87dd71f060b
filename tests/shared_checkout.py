"""The end-to-end modules' one shared workflow run (issue 32): a checkout of the workflow on
config/test.yaml in which `all`, then `studies`, then `league` ran, built once per test session.

Under pytest-xdist the first worker that asks for it builds it in the session's shared
temporary directory (``tmp_path_factory.getbasetemp().parent``) holding a file lock
(fcntl.flock); the others wait on the lock and then read it. Without xdist the session's own
temporary directory holds it. A build that failed fails every later request at once, with its
message. The base is read-only by contract: a test that runs, writes or damages anything works
in its own copy (:func:`copy_checkout`: mtimes, results, src/ and the .snakemake records kept,
no recorded path absolute, so the copy is up to date where it lies).

The jobs import a snapshot of the package (src/ikbench copied once per session with its
__pycache__, so numba's cache stays valid: mtimes are kept) first on PYTHONPATH, so that edits
to the working tree during the session make Snakemake rerun nothing. Every snapshot of a session
is a copy of one pristine copy that no job imports: the same code wherever a module runs.

Before the snapshot is taken, every kernel of src/ikbench is compiled into numba's cache once
(:func:`compile_package`), so that no workflow run or test process of the session compiles:
each copy of the package (the snapshot, every checkout's src/) loads the cache.

Between its steps the builder records what "from scratch" tests need (:class:`SharedRun`): each
step's Snakemake output, its .snakemake log and wall time, and the digests of results/ after
`all` and after `studies`. After `all` it also publishes a copy of the checkout as it is then
(:func:`paper_run`): the modules that read the paper DAG alone start from it while the builder
goes on with `studies` and `league` (minutes earlier than the whole run is ready).
"""

from __future__ import annotations

import contextlib
import fcntl
import hashlib
import json
import os
import shutil
import subprocess
import sys
import time
from collections.abc import Callable, Iterator
from dataclasses import dataclass
from pathlib import Path

import pytest

import snakemake_runs

REPO = Path(__file__).resolve().parents[1]
TEST_CONFIG = "config/test.yaml"
# (step name, Snakemake targets) in the order they run; the digest of results/ is recorded
# after each step but the last
STEPS = (("all", ()), ("studies", ("studies",)), ("league", ("league",)))
PAPER_STEP = "all"  # after it the paper DAG is complete: paper_run's copy is taken then
STEP_TIMEOUT_S = 1800


def session_directory(tmp_path_factory) -> Path:
    """The directory every worker of this test session sees: the parent of a worker's basetemp
    under xdist (its workers' basetemps are <session>/popen-gwN), the basetemp without it."""
    basetemp = tmp_path_factory.getbasetemp()
    root = basetemp.parent if os.environ.get("PYTEST_XDIST_WORKER") else basetemp
    return root / "shared"


@contextlib.contextmanager
def _exclusive(lock: Path) -> Iterator[None]:
    """Hold an exclusive flock on the file ``lock`` (made if absent); closing releases it."""
    lock.parent.mkdir(parents=True, exist_ok=True)
    with open(lock, "a") as handle:
        fcntl.flock(handle.fileno(), fcntl.LOCK_EX)
        yield


def _marker(folder: Path, end: str) -> Path:
    """The file beside ``folder`` that says it is being built (``lock``), ``done`` or
    ``failed``."""
    return folder.with_name(f"{folder.name}.{end}")


def built_once(folder: Path, build: Callable[[Path], None]) -> Path:
    """``folder``, made by ``build(folder)`` by the first process of the session that asks
    (the others wait for it); a marker beside it says it is complete, another that it failed
    (then every later caller fails at once with the first one's message)."""
    done, failed = _marker(folder, "done"), _marker(folder, "failed")
    with _exclusive(_marker(folder, "lock")):
        if failed.exists():
            raise AssertionError(
                f"building the shared {folder.name} failed before in this "
                f"session:\n{failed.read_text()}"
            )
        if not done.exists():
            shutil.rmtree(folder, ignore_errors=True)  # a build killed half-way
            folder.mkdir(parents=True)
            try:
                build(folder)
            except Exception as error:
                failed.write_text(f"{type(error).__name__}: {error}"[-8000:])
                raise
            done.touch()
    return folder


def copy_package(source: Path, dest: Path) -> Path:
    """Copy the package directory ``source`` (ikbench/) into the folder ``dest`` (mtimes kept:
    numba's cache stays valid); ``dest``, the PYTHONPATH entry that imports the copy."""
    shutil.copytree(
        source, dest / "ikbench", copy_function=shutil.copy2, ignore=shutil.ignore_patterns("*.tmp")
    )
    return dest


COMPILE_TIMEOUT_S = 1800


def compile_package(src: Path, record: Path) -> None:
    """Compile every kernel of the package under ``src`` (the folder holding ikbench/) into
    numba's cache beside its sources, in a fresh interpreter
    (ikbench.solvers.compile_groups.compile_everything, two processes), and write its times
    to ``record``. Every copy of the package made afterwards with its mtimes loads them: the
    session's workflow runs and its test processes compile nothing, where each would
    otherwise compile the same kernels (three at once when make test starts)."""
    code = "from ikbench.solvers.compile_groups import compile_everything as c; print(c(2))"
    started = time.perf_counter()
    proc = subprocess.run([sys.executable, "-c", code], env=jobs_environment(src),
                          capture_output=True, text=True, timeout=COMPILE_TIMEOUT_S)  # fmt: skip
    if proc.returncode != 0:
        raise AssertionError(f"compiling the package failed:\n{proc.stderr[-4000:]}")
    record.write_text(f"{time.perf_counter() - started:.1f} s: {proc.stdout.strip()}\n")


def _snapshot(folder: Path) -> None:
    compile_package(REPO / "src", folder / "compile.txt")
    pristine = copy_package(REPO / "src" / "ikbench", folder / "pristine")
    copy_package(pristine / "ikbench", folder / "src")


def package_snapshot(tmp_path_factory) -> Path:
    """The session's importable snapshot of src/ikbench: the folder to put on PYTHONPATH."""
    return built_once(session_directory(tmp_path_factory) / "package", _snapshot) / "src"


def pristine_package(tmp_path_factory) -> Path:
    """The session's copy of src/ikbench that no job imports (ikbench/ inside it): the source
    of every checkout's src/."""
    package = built_once(session_directory(tmp_path_factory) / "package", _snapshot)
    return package / "pristine" / "ikbench"


def jobs_environment(src: Path) -> dict[str, str]:
    """The environment whose jobs import the package under ``src`` first."""
    path = [str(src), *filter(None, [os.environ.get("PYTHONPATH")])]
    return {**os.environ, "PYTHONPATH": os.pathsep.join(path)}


def copy_workflow(path: Path) -> Path:
    """The workflow (Snakefile, workflow/, config/ and the workflow profile) copied into path."""
    path.mkdir(parents=True, exist_ok=True)
    shutil.copy(REPO / "Snakefile", path / "Snakefile")
    for folder in ("workflow", "config", "profiles"):
        shutil.copytree(REPO / folder, path / folder, dirs_exist_ok=True)
    return path


def copy_checkout(workdir: Path, dest: Path) -> tuple[Path, dict]:
    """A copy of a finished checkout (mtimes kept, as cp -a or rsync -a do: results, src/ and
    the .snakemake records) and the environment whose jobs import the copy's src/."""
    shutil.copytree(workdir, dest, symlinks=True)
    return dest, jobs_environment(dest / "src")


def digest_tree(root: Path, skip: str) -> dict[str, tuple]:
    """path -> (mtime_ns, sha256) of every file under root except the subtree ``skip``."""
    out = {}
    for path in sorted(root.rglob("*")):
        if path.is_file() and skip not in path.relative_to(root).parts:
            out[str(path.relative_to(root))] = (
                path.stat().st_mtime_ns,
                hashlib.sha256(path.read_bytes()).hexdigest(),
            )
    return out


@dataclass(frozen=True)
class SharedRun:
    """The built base: ``checkout`` (never to be changed) and what its steps recorded."""

    checkout: Path
    records: Path

    def step(self, name: str) -> dict:
        """{targets, wall_s, log} of step ``name`` (log: its .snakemake/log file,
        relative to the checkout)."""
        return json.loads((self.records / f"{name}.json").read_text())

    def output(self, name: str) -> str:
        """What Snakemake printed in step ``name`` (stdout, then stderr)."""
        return (self.records / f"{name}.out").read_text()

    def log(self, name: str) -> str:
        """Snakemake's own log of step ``name``."""
        return (self.checkout / self.step(name)["log"]).read_text()

    def results_digest(self, name: str) -> dict[str, tuple]:
        """digest_tree(results/, skip="tiny") as it was right after step ``name``."""
        saved = json.loads((self.records / f"{name}.results.json").read_text())
        return {path: tuple(value) for path, value in saved.items()}


def _run_step(checkout: Path, records: Path, name: str, targets: tuple[str, ...]) -> None:
    logs = checkout / ".snakemake" / "log"
    known = set(logs.glob("*.log")) if logs.is_dir() else set()
    options = ["--configfile", TEST_CONFIG, "--scheduler", "greedy", "-c2", *targets]
    started = time.perf_counter()
    env = jobs_environment(checkout / "src")
    proc = snakemake_runs.run(options, cwd=checkout, env=env, timeout=STEP_TIMEOUT_S)
    wall = time.perf_counter() - started
    (records / f"{name}.out").write_text(proc.stdout + proc.stderr)
    if proc.returncode != 0:
        raise AssertionError(
            f"shared run, step {name} (snakemake {' '.join(targets)}) failed "
            f"({proc.returncode}):\n{proc.stdout[-3000:]}\n{proc.stderr[-4000:]}"
        )
    (log,) = set(logs.glob("*.log")) - known
    record = {
        "targets": list(targets),
        "wall_s": round(wall, 1),
        "log": str(log.relative_to(checkout)),
    }
    (records / f"{name}.json").write_text(json.dumps(record, indent=1))


def _build(folder: Path, pristine: Path) -> None:
    checkout, records = copy_workflow(folder / "ikbench"), folder / "records"
    records.mkdir()
    copy_package(pristine, checkout / "src")
    for k, (name, targets) in enumerate(STEPS):
        _run_step(checkout, records, name, targets)
        if k < len(STEPS) - 1:
            digest = digest_tree(checkout / "results", skip="tiny")
            (records / f"{name}.results.json").write_text(json.dumps(digest))
        if name == PAPER_STEP:
            _publish_paper(checkout, folder.with_name("paper"))


@pytest.fixture(scope="module", name="complete")
def complete_after_all(paper_complete):
    """``complete`` for a module that imports this: its copy of the shared run after the
    `all` step (conftest's ``paper_complete``: no `studies`, no `league`)."""
    return paper_complete


def _publish_paper(checkout: Path, paper: Path) -> None:
    """Copy ``checkout`` to ``paper``/ikbench, then mark it done; once per session (a rebuild
    after a killed build keeps the copy a reader may already hold)."""
    done = _marker(paper, "done")
    if done.exists():
        return
    shutil.rmtree(paper, ignore_errors=True)  # a copy killed half-way
    copy_checkout(checkout, paper / "ikbench")
    done.touch()


def _held(lock: Path) -> bool:
    """Whether another open file holds an flock on ``lock`` (a build is under way)."""
    if not lock.exists():
        return False
    with open(lock, "a") as handle:
        try:
            fcntl.flock(handle.fileno(), fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            return True
        fcntl.flock(handle.fileno(), fcntl.LOCK_UN)
    return False


def paper_run(tmp_path_factory, poll_s: float = 1.0) -> Path:
    """The shared run's checkout as it was after its `all` step (the paper DAG complete, no
    `studies` or `league`), never to be changed: waits while a process of the session builds
    the shared run (or compiles the package before it), builds it here when none does, and
    fails at once with the builder's message if its build failed before the copy."""
    session = session_directory(tmp_path_factory)
    done, failed = _marker(session / "paper", "done"), _marker(session / "base", "failed")
    deadline = time.monotonic() + COMPILE_TIMEOUT_S + len(STEPS) * STEP_TIMEOUT_S
    while not done.exists():
        if failed.exists():
            raise AssertionError(f"building the shared base failed:\n{failed.read_text()}")
        if not any(_held(_marker(session / name, "lock")) for name in ("package", "base")):
            shared_run(tmp_path_factory)  # nobody builds it: build it (or find it built)
            if not done.exists():
                raise AssertionError("the shared run was built without its paper copy")
        elif time.monotonic() > deadline:
            raise AssertionError("timed out waiting for the shared run's `all` step")
        else:
            time.sleep(poll_s)
    return session / "paper" / "ikbench"


def shared_run(tmp_path_factory) -> SharedRun:
    """The session's base (built here if no process of the session has built it yet)."""
    pristine = pristine_package(tmp_path_factory)
    folder = built_once(
        session_directory(tmp_path_factory) / "base", lambda folder: _build(folder, pristine)
    )
    return SharedRun(checkout=folder / "ikbench", records=folder / "records")
