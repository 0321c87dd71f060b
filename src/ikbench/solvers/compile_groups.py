"""The compile job's kernels in two groups that share no compiled function, compiled at once in
two processes where two cores are free.

* ``kinematics``: the shared linear algebra and residuals, the chain kernels, the DH fast path
  (both call the shared kernels), the measure kernels and LM's (which call chain kernels): what
  every objective, LM, the hybrids' polish and every solution's measures run.
* ``metaheuristics``: the built-in metaheuristics' own kernels (solvers/ and their private
  helpers); their warm-up searches a plain Python function, so no kinematics kernel is compiled.
  (A metaheuristic registered from elsewhere compiles in its own jobs, like the peers.)

What the workflow's jobs need before they start: each Monte Carlo, tuning and trajectory job
runs one metaheuristic (or LM) on an objective, with kinematics kernels. The league's peers and
``solve_batch`` are not in either group: the league's and the batch-IK study's jobs compile
theirs on first use (under :func:`ikbench.solvers.warmup.warm_up_lock`), so ``make reproduce``
does not wait for them. :func:`compile_everything` (a session that runs every kind of job: the
test suite) compiles them too, after the groups: the peer helpers both call, then
:data:`LEAGUE_GROUPS` (least squares; closed forms), again two disjoint groups at once.

Safety. numba writes each function's cache entry (an index file and one data file per
signature) from the process that compiled it; two processes compiling the same function could
pair one's index entry with the other's data. The groups compile disjoint sets of functions
(:func:`numba_functions` of :func:`group_modules`; tests/test_compile_groups.py checks it), so
the two processes never write the same file, and the caller holds
:func:`~ikbench.solvers.warmup.warm_up_lock` so that no other process compiles meanwhile.
"""

from __future__ import annotations

import contextlib
import logging
import os
import subprocess
import sys
import tempfile
import time
import types
from collections.abc import Callable, Mapping

import numba
import numpy as np

from ikbench.kinematics import chain_kernels, dh_kernels, measure_kernels
from ikbench.solvers.warmup import warm_up_lock
from ikbench.storage.atomic import write_text_atomic

__all__ = ["GROUPS", "LEAGUE_GROUPS", "PEER_HELPERS", "WARM_UPS", "warm_up_kinematics",
           "warm_up_metaheuristics",
           "warm_up_peer_helpers", "warm_up_least_squares", "warm_up_closed_forms",
           "compile_groups", "compile_everything", "run", "numba_functions",
           "group_modules", "league_modules"]  # fmt: skip

log = logging.getLogger(__name__)


def warm_up_kinematics() -> None:
    """Compile (or load) the kinematics group (module docstring)."""
    from ikbench.solvers import levenberg_marquardt

    chain_kernels.warm_up()  # the shared kernels first, then the chain kernels
    dh_kernels.warm_up()
    measure_kernels.warm_up()
    levenberg_marquardt.warm_up()


def warm_up_metaheuristics() -> None:
    """Compile (or load) the built-in metaheuristics' own kernels (module docstring)."""
    from ikbench.solvers.registry import METAHEURISTICS, get_solver

    for name in METAHEURISTICS:
        get_solver(name).warm_up()


def warm_up_peer_helpers() -> None:
    """Compile (or load) the kernels both league groups call (:data:`LEAGUE_GROUPS`): the
    restarts' checks and errors (:mod:`ikbench.solvers.peers._restarts`) and the batch
    targets' check (:mod:`ikbench.solvers.batch_targets`). After the kinematics group (they
    call its kernels), before the league groups."""
    from ikbench.solvers import batch_targets
    from ikbench.solvers.peers import _restarts

    _restarts.warm_up()
    batch_targets.check_targets(np.eye(4)[None])


def warm_up_least_squares() -> None:
    """Compile (or load) LSQ-LM-jit's kernels (with LSQ-LM's, the seed library and the
    restarts' check) and ``solve_batch``'s, which runs them."""
    from ikbench.solvers import batch
    from ikbench.solvers.peers.least_squares import CompiledLeastSquaresLM

    CompiledLeastSquaresLM.warm_up()
    batch.warm_up()


def warm_up_closed_forms() -> None:
    """Compile (or load) the Analytic floor's kernels (the closed form), the batch closed form
    and TRAC-IK's quaternion."""
    from ikbench.solvers import analytic_batch
    from ikbench.solvers.peers.analytic_floor import AnalyticFloor
    from ikbench.solvers.peers.tracik import TracIK

    AnalyticFloor.warm_up()
    analytic_batch.warm_up()
    TracIK.warm_up()


# The league's peers' and the batch solvers' kernels: no group of GROUPS holds them (the
# league's and the batch-IK study's jobs compile theirs on first use, so make reproduce does
# not wait for them). They call the kinematics group's kernels and the peer helpers', so they
# compile after those; they share no other compiled function (tests/test_compile_groups.py).
LEAGUE_GROUPS: dict[str, Callable[[], None]] = {
    "least squares": warm_up_least_squares,
    "closed forms": warm_up_closed_forms,
}


GROUPS: dict[str, Callable[[], None]] = {
    "kinematics": warm_up_kinematics,
    "metaheuristics": warm_up_metaheuristics,
}
PEER_HELPERS = "peer helpers"
# Every warm-up in the order compile_everything runs them (the pairs of a group dict at once).
WARM_UPS: dict[str, Callable[[], None]] = {
    **GROUPS,
    PEER_HELPERS: warm_up_peer_helpers,
    **LEAGUE_GROUPS,
}


def _timed(warm_up: Callable[[], None]) -> float:
    """Seconds ``warm_up()`` takes, in this process."""
    started = time.perf_counter()
    warm_up()
    return time.perf_counter() - started


_CHILD = (
    "import importlib, sys, time\n"
    "module, name = sys.argv[1].split(':')\n"
    "warm_up = getattr(importlib.import_module(module), name)\n"
    "started = time.perf_counter()\n"
    "warm_up()\n"
    "print(time.perf_counter() - started)\n"
)


def compile_groups(workers: int = 1, groups: dict[str, Callable[[], None]] | None = None
                   ) -> dict[str, float]:  # fmt: skip
    """Compile (or load) every group of ``groups`` (default :data:`GROUPS`): with ``workers``
    >= 2 the first here and each other one at once in its own Python process (a fresh
    interpreter on this one's sys.path running the module-level warm-up function; not
    multiprocessing, whose spawned children would rerun a Snakemake script's main module),
    else one after the other here. {group: seconds}; RuntimeError with the child's error if a
    child fails. The caller holds the warm-up lock."""
    groups = dict(GROUPS if groups is None else groups)
    (first, here), others = next(iter(groups.items())), list(groups.items())[1:]
    if workers < 2 or not others:
        return {name: _timed(warm_up) for name, warm_up in groups.items()}
    env = {**os.environ, "PYTHONPATH": os.pathsep.join(p for p in sys.path if p)}
    with contextlib.ExitStack() as stack:
        children = {}
        for name, warm_up in others:
            out, err = (stack.enter_context(tempfile.TemporaryFile("w+")) for _ in range(2))
            target = f"{warm_up.__module__}:{warm_up.__qualname__}"
            child = subprocess.Popen([sys.executable, "-c", _CHILD, target], env=env,
                                     stdout=out, stderr=err, text=True)  # fmt: skip
            stack.callback(child.kill)  # a no-op once it has ended; ends it if we fail
            children[name] = (child, out, err)
        seconds = {first: _timed(here)}
        for name, (child, out, err) in children.items():
            child.wait()
            out.seek(0), err.seek(0)
            if child.returncode != 0:
                raise RuntimeError(f"compiling group {name} failed:\n{err.read()[-4000:]}")
            seconds[name] = float(out.read().strip().splitlines()[-1])
    return seconds


def compile_everything(workers: int = 1) -> dict[str, float]:
    """Compile (or load) every kernel of the package into numba's cache, holding the warm-up
    lock: the groups (:func:`compile_groups` with ``workers``), the peer helpers, then the
    league groups (:data:`LEAGUE_GROUPS`, the same way). {part: seconds}. What a session that
    runs every kind of job calls once before it starts them (the test suite:
    tests/shared_checkout.py), so that no two processes compile one kernel; the workflow's
    compile rule compiles the groups only."""
    with warm_up_lock():
        seconds = compile_groups(workers)
        seconds[PEER_HELPERS] = _timed(warm_up_peer_helpers)
        seconds.update(compile_groups(workers, LEAGUE_GROUPS))
    return seconds


def _code_names(code) -> set[str]:
    """Every name a code object and the code objects nested in it load."""
    names = set(code.co_names)
    for const in code.co_consts:
        if hasattr(const, "co_names"):
            names |= _code_names(const)
    return names


def _referenced(names: set[str], namespace: dict) -> list:
    """The numba functions ``names`` can reach in ``namespace``: a name bound to one, or an
    attribute named in ``names`` of a module bound to a name."""
    from numba.core.registry import CPUDispatcher

    found = []
    for name in names:
        value = namespace.get(name)
        if isinstance(value, CPUDispatcher):
            found.append(value)
        elif isinstance(value, types.ModuleType):
            found.extend(a for a in (vars(value).get(n) for n in names)
                         if isinstance(a, CPUDispatcher))  # fmt: skip
    return found


def _module_roots(module) -> list:
    """The numba functions a module's namespace holds or its own Python code can call."""
    from numba.core.registry import CPUDispatcher

    roots, codes = [], []
    for value in vars(module).values():
        if isinstance(value, CPUDispatcher):
            roots.append(value)
        elif isinstance(value, types.FunctionType) and value.__module__ == module.__name__:
            codes.append(value.__code__)
        elif isinstance(value, type) and value.__module__ == module.__name__:
            codes += [f.__code__ for f in vars(value).values() if isinstance(f, types.FunctionType)]
    for code in codes:
        roots += _referenced(_code_names(code), vars(module))
    return roots


def numba_functions(modules) -> set[str]:
    """'module.qualname' of every numba function that code of ``modules`` (module names) can
    compile: those their namespaces hold or their Python functions and methods name, and every
    numba function those can call, transitively (by a global name, or an attribute named in
    the code of a module it names). An over-approximation: every name counts, called or not."""
    import importlib

    stack = [d for name in modules for d in _module_roots(importlib.import_module(name))]
    seen: set[str] = set()
    while stack:
        dispatcher = stack.pop()
        func = dispatcher.py_func
        key = f"{func.__module__}.{func.__qualname__}"
        if key not in seen:
            seen.add(key)
            stack += _referenced(_code_names(func.__code__), func.__globals__)
    return seen


def group_modules() -> dict[str, tuple[str, ...]]:
    """{group: the modules whose numba functions its warm-up compiles}."""
    from ikbench.solvers.registry import METAHEURISTICS, solver_modules

    meta = {m for name in METAHEURISTICS for m in solver_modules(name)}
    return {
        "kinematics": ("ikbench.kinematics.linalg_kernels", "ikbench.kinematics.chain_kernels",
                       "ikbench.kinematics.dh_kernels", "ikbench.kinematics.measure_kernels",
                       "ikbench.solvers.levenberg_marquardt"),
        "metaheuristics": ("ikbench.solvers.base", *sorted(meta)),
    }  # fmt: skip


def league_modules() -> dict[str, tuple[str, ...]]:
    """{"peer helpers" or a league group: the modules whose numba functions its warm-up
    compiles} (batch_targets in each: its kernel is reached through its Python code)."""
    targets = "ikbench.solvers.batch_targets"
    return {
        PEER_HELPERS: ("ikbench.solvers.peers._restarts", targets),
        "least squares": ("ikbench.solvers.peers.least_squares",
                          "ikbench.solvers.peers.seed_library", "ikbench.solvers.batch", targets),
        "closed forms": ("ikbench.solvers.peers.analytic_floor", "ikbench.solvers.analytic_batch",
                         "ikbench.solvers.peers.tracik", "ikbench.kinematics.analytic_kernels",
                         targets),
    }  # fmt: skip


def run(spec: Mapping, inputs: Mapping, outputs: Mapping, threads: int = 1) -> None:
    """Rule compile: compile (or load from numba's on-disk cache) the kinematics kernels, LM's
    and every built-in metaheuristic's in ``threads`` (1 or 2) processes
    (:func:`compile_groups`), holding :func:`warm_up_lock`, so
    that jobs started in parallel afterwards only read the cache; outputs["flag"]: a small text
    file with the numba version and the groups' times, written when done."""
    started = time.perf_counter()
    with warm_up_lock():
        seconds = compile_groups(workers=int(threads))
    parts = ", ".join(f"{name} {s:.2f} s" for name, s in seconds.items())
    text = f"numba {numba.__version__}; warm-up {time.perf_counter() - started:.2f} s ({parts}; "
    text += f"{min(int(threads), 2)} processes)\n"
    log.info(text.strip())
    write_text_atomic(text, outputs["flag"])
