"""The kernels' warm-ups as units that one process each compiles, in an order that follows the
kernels' calls, as many at once as cores are free.

The compile job's units (:data:`GROUPS`: what its jobs need before they start; each Monte Carlo,
tuning and trajectory job runs one metaheuristic or LM on an objective, with kinematics kernels):

* ``shared kernels``: the linear algebra and residuals both population kernels call, the
  chain's argument checks and the DH population kernel (which compiles that linear algebra);
* ``chain kernels`` (after them): the chain's FK and Jacobians, the measures and LM's kernels;
* ``chain population`` (after the shared kernels, beside the chain kernels): the chain's
  population fitness, the largest single kernel;
* ``metaheuristics``: the built-in metaheuristics' own kernels (solvers/ and their private
  helpers); their warm-up searches a plain Python function, so no kinematics kernel is compiled.
  (A metaheuristic registered from elsewhere compiles in its own jobs, like the peers.)

The league's peers and ``solve_batch`` are not among them: the league's and the batch-IK study's
jobs compile theirs on first use (under :func:`ikbench.solvers.warmup.warm_up_lock`), so ``make
reproduce`` does not wait for them. :func:`compile_everything` (a session that runs every kind
of job: the test suite) compiles them too (:data:`LEAGUE_GROUPS`: the peer helpers both league
groups call, then least squares beside the closed forms), in the same schedule.

The schedule (:func:`compile_groups`). A unit starts once the units it calls (``after``) have
finished and a worker is free, in :data:`UNITS` order; each runs in a fresh Python process.

Safety. numba writes each function's cache entry (an index file and one data file per
signature) from the process that compiled it; two processes compiling the same function could
pair one's index entry with the other's data. Units that may run at once compile disjoint sets
of functions beyond what their ``after`` units compiled before them (:func:`numba_functions` of
their ``roots``; tests/test_compile_groups.py checks every such pair), and a unit that calls a
kernel of another names it in ``after``, so it loads that kernel from the cache instead of
compiling it. Each process also reports the cached functions it did compile, and
:func:`compile_groups` fails naming any function that two units running at the same time both
compiled. The caller holds :func:`~ikbench.solvers.warmup.warm_up_lock` so that no other process
compiles meanwhile.
"""

from __future__ import annotations

import contextlib
import json
import logging
import os
import subprocess
import sys
import tempfile
import time
import types
from collections.abc import Callable, Mapping
from dataclasses import dataclass

import numba
import numpy as np

from ikbench.kinematics import chain_kernels, dh_kernels, linalg_kernels, measure_kernels
from ikbench.solvers.warmup import warm_up_lock
from ikbench.storage.atomic import write_text_atomic

__all__ = ["Unit", "UNITS", "GROUPS", "LEAGUE_GROUPS", "PEER_HELPERS", "WARM_UPS",
           "warm_up_shared_kernels", "warm_up_chain_kernels", "warm_up_chain_population",
           "warm_up_metaheuristics", "warm_up_peer_helpers", "warm_up_least_squares",
           "warm_up_closed_forms", "compile_groups", "compile_everything", "run",
           "numba_functions", "unit_functions", "METAHEURISTIC_MODULES"]  # fmt: skip

log = logging.getLogger(__name__)


def warm_up_shared_kernels() -> None:
    """Compile (or load) the ``shared kernels`` unit (module docstring)."""
    linalg_kernels.warm_up()
    chain_kernels.warm_up_checks()
    dh_kernels.warm_up()


def warm_up_chain_kernels() -> None:
    """Compile (or load) the ``chain kernels`` unit: FK, Jacobians, measures, LM."""
    from ikbench.solvers import levenberg_marquardt

    chain_kernels.warm_up_fk()
    measure_kernels.warm_up()
    levenberg_marquardt.warm_up()


def warm_up_chain_population() -> None:
    """Compile (or load) the chain's population fitness."""
    chain_kernels.warm_up_population_kernel()


def warm_up_metaheuristics() -> None:
    """Compile (or load) the built-in metaheuristics' own kernels (module docstring)."""
    from ikbench.solvers.registry import METAHEURISTICS, get_solver

    for name in METAHEURISTICS:
        get_solver(name).warm_up()


def warm_up_peer_helpers() -> None:
    """Compile (or load) the kernels both league groups call (:data:`LEAGUE_GROUPS`): the
    restarts' checks and errors (:mod:`ikbench.solvers.peers._restarts`) and the batch
    targets' check (:mod:`ikbench.solvers.batch_targets`)."""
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


@dataclass(frozen=True)
class Unit:
    """One process's part of the compile: ``warm_up`` (a module-level function), ``roots`` (the
    modules, or ``module:name`` functions, whose numba functions it compiles: the safety
    check's call graph starts there) and ``after`` (the units whose kernels it calls, which
    finish first)."""

    warm_up: Callable[[], None]
    roots: tuple[str, ...] = ()
    after: tuple[str, ...] = ()


def _metaheuristic_roots() -> tuple[str, ...]:
    from ikbench.solvers.registry import METAHEURISTICS, solver_modules

    return ("ikbench.solvers.base",
            *sorted({m for name in METAHEURISTICS for m in solver_modules(name)}))  # fmt: skip


_KIN, _SOLVERS, _PEERS = "ikbench.kinematics", "ikbench.solvers", "ikbench.solvers.peers"
# A root that stands for the built-in metaheuristics' modules (the registry's, at check time).
METAHEURISTIC_MODULES = "<metaheuristics>"
_TARGETS = f"{_SOLVERS}.batch_targets"  # its kernel is reached through its Python code
PEER_HELPERS = "peer helpers"
# Every unit, in the order the schedule starts them (each after the units it names).
UNITS: dict[str, Unit] = {
    "shared kernels": Unit(warm_up_shared_kernels,
                           (f"{_KIN}.linalg_kernels", f"{_KIN}.chain_kernels:fk_batch",
                            f"{_KIN}.dh_kernels")),
    "metaheuristics": Unit(warm_up_metaheuristics, (METAHEURISTIC_MODULES,)),
    "chain population": Unit(warm_up_chain_population,
                             (f"{_KIN}.chain_kernels:evaluate_population",),
                             ("shared kernels",)),
    "chain kernels": Unit(warm_up_chain_kernels,
                          (*(f"{_KIN}.chain_kernels:{name}" for name in
                             ("fk_jacobian", "check_fk_jacobian", "pose_error_jacobian",
                              "jacobian_batch")),
                           f"{_KIN}.measure_kernels", f"{_SOLVERS}.levenberg_marquardt"),
                          ("shared kernels",)),
    PEER_HELPERS: Unit(warm_up_peer_helpers, (f"{_PEERS}._restarts", _TARGETS),
                       ("chain kernels",)),
    "closed forms": Unit(warm_up_closed_forms,
                         (f"{_PEERS}.analytic_floor", f"{_SOLVERS}.analytic_batch",
                          f"{_PEERS}.tracik", f"{_KIN}.analytic_kernels", _TARGETS),
                         (PEER_HELPERS,)),
    "least squares": Unit(warm_up_least_squares,
                          (f"{_PEERS}.least_squares", f"{_PEERS}.seed_library",
                           f"{_SOLVERS}.batch", _TARGETS),
                          (PEER_HELPERS, "chain population", "metaheuristics")),
}  # fmt: skip
# The compile job's units; the league's, which compile_everything adds.
GROUPS = ("shared kernels", "metaheuristics", "chain population", "chain kernels")
LEAGUE_GROUPS = (PEER_HELPERS, "closed forms", "least squares")
# Every warm-up by name, in UNITS order (benchmarks/compile_events.py times them one by one).
WARM_UPS: dict[str, Callable[[], None]] = {name: unit.warm_up for name, unit in UNITS.items()}


def _timed(warm_up: Callable[[], None]) -> float:
    """Seconds ``warm_up()`` takes, in this process."""
    started = time.perf_counter()
    warm_up()
    return time.perf_counter() - started


# A unit's process: runs the warm-up, then prints {seconds, the cached functions it compiled}.
_CHILD = (
    "import importlib, json, sys, time\n"
    "from numba.core import event\n"
    "compiled = set()\n"
    "class Compiles(event.Listener):\n"
    "    def on_start(self, ev):\n"
    "        d = ev.data['dispatcher']\n"
    "        if type(getattr(d, '_cache', None)).__name__ != 'NullCache':\n"
    "            compiled.add(f'{d.py_func.__module__}.{d.py_func.__qualname__}')\n"
    "    def on_end(self, ev):\n"
    "        pass\n"
    "event.register('numba:compile', Compiles())\n"
    "module, name = sys.argv[1].split(':')\n"
    "warm_up = getattr(importlib.import_module(module), name)\n"
    "started = time.perf_counter()\n"
    "warm_up()\n"
    "print(json.dumps({'seconds': time.perf_counter() - started, 'compiled': sorted(compiled)}))\n"
)


@dataclass
class _Running:
    process: subprocess.Popen
    out: object
    err: object
    started: float


def _start(unit: Unit, env: dict, stack: contextlib.ExitStack) -> _Running:
    out, err = (stack.enter_context(tempfile.TemporaryFile("w+")) for _ in range(2))
    target = f"{unit.warm_up.__module__}:{unit.warm_up.__qualname__}"
    child = subprocess.Popen([sys.executable, "-c", _CHILD, target], env=env, stdout=out,
                             stderr=err, text=True)  # fmt: skip
    stack.callback(child.kill)  # a no-op once it has ended; ends it if we fail
    return _Running(child, out, err, time.monotonic())


def _check_overlaps(spans: dict[str, tuple[float, float, set[str]]]) -> None:
    """RuntimeError naming the functions two units that ran at the same time both compiled."""
    names = list(spans)
    for k, a in enumerate(names):
        for b in names[k + 1 :]:
            (a0, a1, fa), (b0, b1, fb) = spans[a], spans[b]
            both = fa & fb
            if a0 < b1 and b0 < a1 and both:
                raise RuntimeError(f"units {a!r} and {b!r} both compiled {sorted(both)} at "
                                   "once: name one in the other's `after`")  # fmt: skip


def compile_groups(workers: int = 1, units: Mapping[str, Unit] | None = None) -> dict[str, float]:
    """Compile (or load) every unit of ``units`` (default :data:`GROUPS` of :data:`UNITS`; an
    ``after`` outside them counts as done): with ``workers`` >= 2 each in a fresh Python process
    on this one's sys.path (not multiprocessing, whose spawned children would rerun a Snakemake
    script's main module), up to ``workers`` at once, each as soon as its ``after`` units have
    finished, in order; else one after the other here. {unit: seconds}, in the order they
    finished; RuntimeError with the child's error if one fails, or naming a function two units
    compiled at once (module docstring). The caller holds the warm-up lock."""
    units = dict({name: UNITS[name] for name in GROUPS} if units is None else units)
    if workers < 2 or len(units) < 2:
        return {name: _timed(unit.warm_up) for name, unit in units.items()}
    env = {**os.environ, "PYTHONPATH": os.pathsep.join(p for p in sys.path if p)}
    pending, running, seconds, spans = list(units), {}, {}, {}
    with contextlib.ExitStack() as stack:
        while pending or running:
            for name in list(pending):
                ready = all(a in seconds or a not in units for a in units[name].after)
                if ready and len(running) < workers:
                    running[name] = _start(units[name], env, stack)
                    pending.remove(name)
            if not running:
                raise RuntimeError(f"units {pending} wait for each other")
            time.sleep(0.02)
            for name, job in list(running.items()):
                if job.process.poll() is None:
                    continue
                del running[name]
                job.out.seek(0), job.err.seek(0)
                if job.process.returncode != 0:
                    raise RuntimeError(f"compiling group {name} failed:\n{job.err.read()[-4000:]}")
                report = json.loads(job.out.read().strip().splitlines()[-1])
                seconds[name] = float(report["seconds"])
                spans[name] = (job.started, time.monotonic(), set(report["compiled"]))
    _check_overlaps({name: spans[name] for name in units})
    return seconds


def compile_everything(workers: int = 1) -> dict[str, float]:
    """Compile (or load) every kernel of the package into numba's cache, holding the warm-up
    lock: every unit of :data:`UNITS` (:func:`compile_groups` with ``workers``: the compile
    job's and the league's in one schedule). {unit: seconds}. What a session that runs every
    kind of job calls once before it starts them (the test suite: tests/shared_checkout.py),
    so that no two processes compile one kernel; the workflow's compile rule compiles
    :data:`GROUPS` only."""
    with warm_up_lock():
        return compile_groups(workers, UNITS)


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


def _roots(name: str) -> list:
    """The numba functions a root names: every one a module's code can reach (``module``), or
    ``module:name``'s own (a numba function, or those a Python function's code names)."""
    import importlib

    from numba.core.registry import CPUDispatcher

    module_name, _, attribute = name.partition(":")
    module = importlib.import_module(module_name)
    if not attribute:
        return _module_roots(module)
    value = getattr(module, attribute)
    if isinstance(value, CPUDispatcher):
        return [value]
    return _referenced(_code_names(value.__code__), vars(module))


def numba_functions(roots) -> set[str]:
    """'module.qualname' of every numba function that ``roots`` (module names, or
    ``module:name`` for one function of a module) can compile: for a module, those its
    namespace holds or its Python functions and methods name; for a function, itself or those
    its code names; and every numba function those can call, transitively (by a global name,
    or an attribute named in the code of a module it names). An over-approximation: every name
    counts, called or not."""
    stack = [d for name in roots for d in _roots(name)]
    seen: set[str] = set()
    while stack:
        dispatcher = stack.pop()
        func = dispatcher.py_func
        key = f"{func.__module__}.{func.__qualname__}"
        if key not in seen:
            seen.add(key)
            stack += _referenced(_code_names(func.__code__), func.__globals__)
    return seen


def unit_functions(name: str) -> set[str]:
    """'module.qualname' of every numba function unit ``name`` of :data:`UNITS` can compile:
    :func:`numba_functions` of its roots (:data:`METAHEURISTIC_MODULES` stands for
    ``ikbench.solvers.base`` and the built-in metaheuristics' modules)."""
    roots = []
    for root in UNITS[name].roots:
        roots += _metaheuristic_roots() if root == METAHEURISTIC_MODULES else [root]
    return numba_functions(roots)


def run(spec: Mapping, inputs: Mapping, outputs: Mapping, threads: int = 1) -> None:
    """Rule compile: compile (or load from numba's on-disk cache) the kinematics kernels, LM's
    and every built-in metaheuristic's (the units of :data:`GROUPS`), ``threads`` processes
    at once (:func:`compile_groups`), holding :func:`warm_up_lock`, so that jobs started in
    parallel afterwards only read the cache; outputs["flag"]: a small text file with the numba
    version and the units' times, written when done."""
    started = time.perf_counter()
    with warm_up_lock():
        seconds = compile_groups(workers=int(threads))
    parts = ", ".join(f"{name} {s:.2f} s" for name, s in seconds.items())
    text = f"numba {numba.__version__}; warm-up {time.perf_counter() - started:.2f} s ({parts}; "
    text += f"{max(1, int(threads))} at once)\n"
    log.info(text.strip())
    write_text_atomic(text, outputs["flag"])
