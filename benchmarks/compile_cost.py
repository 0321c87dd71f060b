"""What the compile job compiles, and what a cold compile costs.

    python benchmarks/compile_cost.py               # the pieces, then the old and new job, once
    python benchmarks/compile_cost.py --rounds 2    # the jobs twice each, alternating
    python benchmarks/bench.py --only compile       # the same, as a bench section

The pieces. One fresh process with an empty numba cache (``NUMBA_CACHE_DIR``: a new temporary
directory, so the checkout's own cache is neither used nor touched) compiles, in warm_up_all's
order, the chain kernels (with the shared linear algebra), the DH kernels, the measure kernels,
each registered solver's kernels (the metaheuristics, LM, the league's peers), then
``solve_batch``'s, and times each (wall and process CPU). A second fresh process with the cache
now full loads the same pieces: what a job pays when the cache is warm.

The job, cold. ``all, one process``: ``warm_up_all()``, what the compile job ran before (every
registered solver, the peers included, in one process); ``groups, two processes``:
``compile_groups(2)`` (runs/compile_groups.py, the job now). Each in a fresh process with its own
empty cache, alternating over ``--rounds``; wall and CPU of the process tree (process_cpu.py).
Compare the two in one run: the machine's load moves both.
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

from process_cpu import run_measured  # noqa: E402

REPO = Path(__file__).resolve().parents[1]

_PIECES_CHILD = r"""
import json, time
from ikbench.kinematics import chain_kernels, dh_kernels, measure_kernels
from ikbench.solvers import batch
from ikbench.solvers.registry import get_solver, solver_names
pieces = [("chain kernels", chain_kernels.warm_up), ("DH kernels", dh_kernels.warm_up),
          ("measure kernels", measure_kernels.warm_up)]
pieces += [(name, get_solver(name).warm_up) for name in solver_names(hybrids=False)
           if hasattr(get_solver(name), "warm_up")]
pieces.append(("solve_batch", batch.warm_up))
found = {}
for name, warm_up in pieces:
    wall, cpu = time.perf_counter(), time.process_time()
    warm_up()
    found[name] = [time.perf_counter() - wall, time.process_time() - cpu]
print(json.dumps(found))
"""

JOBS = {
    "all, one process": "from ikbench.solvers.warmup import warm_up_all; warm_up_all()",
    "groups, two processes": "from ikbench.solvers.compile_groups import compile_groups; "
    "compile_groups(2)",
}


def _env(cache: Path) -> dict:
    return {**os.environ, "NUMBA_CACHE_DIR": str(cache), "PYTHONPATH": str(REPO / "src")}


def pieces() -> dict:
    """{"cold": {piece: [wall, cpu]}, "warm": {...}}: one cache, filled then loaded."""
    found = {}
    with tempfile.TemporaryDirectory(prefix="ikbench-numba-") as cache:
        for label in ("cold", "warm"):
            proc = subprocess.run([sys.executable, "-c", _PIECES_CHILD], env=_env(Path(cache)),
                                  check=True, capture_output=True, text=True)  # fmt: skip
            found[label] = json.loads(proc.stdout.strip().splitlines()[-1])
    return found


def jobs(rounds: int = 1) -> dict[str, list[list[float]]]:
    """{job: [[wall, cpu], ...]}: each job cold, in its own empty cache, alternating."""
    found: dict[str, list[list[float]]] = {name: [] for name in JOBS}
    for _ in range(rounds):
        for name, code in JOBS.items():
            with tempfile.TemporaryDirectory(prefix="ikbench-numba-") as cache:
                m = run_measured([sys.executable, "-c", code], env=_env(Path(cache)),
                                 stdout=subprocess.DEVNULL)  # fmt: skip
                if m.returncode != 0:
                    raise RuntimeError(f"{name}: exit {m.returncode}")
                found[name].append([m.wall_s, m.cpu_s])
    return found


def report(found_pieces: dict, found_jobs: dict) -> str:
    lines = [
        f"pieces, one process, in order (load {os.getloadavg()[0]:.2f}):",
        f"  {'piece':18} {'cold wall':>9} {'cold CPU':>9} {'warm wall':>9} {'warm CPU':>9}",
    ]
    for name, (wall, cpu) in found_pieces["cold"].items():
        warm_wall, warm_cpu = found_pieces["warm"][name]
        lines.append(f"  {name:18} {wall:9.2f} {cpu:9.2f} {warm_wall:9.2f} {warm_cpu:9.2f}")
    cold = [sum(v[k] for v in found_pieces["cold"].values()) for k in (0, 1)]
    warm = [sum(v[k] for v in found_pieces["warm"].values()) for k in (0, 1)]
    lines.append(f"  {'total':18} {cold[0]:9.2f} {cold[1]:9.2f} {warm[0]:9.2f} {warm[1]:9.2f}")
    lines.append("the compile job's work, cold (medians over rounds; wall s, CPU s):")
    for name, rows in found_jobs.items():
        wall, cpu = (statistics.median(r[k] for r in rows) for k in (0, 1))
        lines.append(f"  {name:24} {wall:8.2f} {cpu:8.2f}  ({len(rows)} rounds)")
    return "\n".join(lines)


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--rounds", type=int, default=1)
    parser.add_argument("--json", type=Path, help="also write the numbers here")
    args = parser.parse_args(argv)
    found_pieces, found_jobs = pieces(), jobs(args.rounds)
    print(report(found_pieces, found_jobs))
    if args.json:
        args.json.write_text(json.dumps({"pieces": found_pieces, "jobs": found_jobs}, indent=2))
    return 0


if __name__ == "__main__":
    sys.exit(main())
