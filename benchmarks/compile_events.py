"""Which numba functions a cold compile spends its time on, per compile group.

    python benchmarks/compile_events.py                      # every group, in compile order
    python benchmarks/compile_events.py --groups "chain population" --top 8

One fresh process with an empty numba cache of its own (``NUMBA_CACHE_DIR``: a new temporary
directory, so the checkout's cache is neither used nor touched) runs the warm-ups of
``ikbench.solvers.compile_groups`` in the order ``compile_everything`` runs them (its
``WARM_UPS``), one after the other. For each group it prints the group's wall time and, from
numba's own compile events (``numba.core.event``, "numba:compile"), each function's
*exclusive* compile time (its compile minus the compiles of the functions it called that were
compiled inside it) and how many
signatures were compiled: a count above 1 is a second version of one function (a read-only or
literal argument), the usual waste. The times are of one process on one core; the machine's
load moves them (quote it).
"""

from __future__ import annotations

import argparse
import collections
import json
import os
import subprocess
import sys
import tempfile

from ikbench.solvers.compile_groups import WARM_UPS  # importing compiles nothing

ORDER = tuple(WARM_UPS)

_CHILD = r"""
import json, sys, time
from numba.core import event
from ikbench.solvers import compile_groups as cg
out = {}
for group in sys.argv[1:]:
    started = time.perf_counter()
    with event.install_recorder("numba:compile") as recorder:
        cg.WARM_UPS[group]()
    wall = time.perf_counter() - started
    stack, exclusive = [], {}
    for stamp, ev in recorder.buffer:
        func = ev.data["dispatcher"].py_func
        name = f"{func.__module__.removeprefix('ikbench.')}.{func.__qualname__}"
        if ev.is_start:
            stack.append([name, stamp, 0.0])
            continue
        name, began, inner = stack.pop()
        if stack:
            stack[-1][2] += stamp - began
        seconds, count = exclusive.get(name, (0.0, 0))
        exclusive[name] = (seconds + stamp - began - inner, count + 1)
    out[group] = {"wall_s": wall, "functions": exclusive}
print(json.dumps(out))
"""


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--groups", nargs="+", choices=ORDER, default=list(ORDER),
                        help="groups to time (the ones before them in compile order are "
                             "compiled first, untimed)")  # fmt: skip
    parser.add_argument("--top", type=int, default=10, help="functions shown per group")
    args = parser.parse_args(argv)
    last = max(ORDER.index(group) for group in args.groups)
    load = os.getloadavg()[0]
    with tempfile.TemporaryDirectory() as cache:
        env = {**os.environ, "NUMBA_CACHE_DIR": cache}
        proc = subprocess.run([sys.executable, "-c", _CHILD, *ORDER[: last + 1]], env=env,
                              capture_output=True, text=True, check=False)  # fmt: skip
    if proc.returncode != 0:
        sys.exit(f"the compile failed:\n{proc.stderr[-3000:]}")
    found = json.loads(proc.stdout.strip().splitlines()[-1])
    print(f"load average at the start: {load:.2f}")
    for group in args.groups:
        numbers = found[group]
        functions = collections.Counter({n: s for n, (s, _) in numbers["functions"].items()})
        print(f"{group}: {numbers['wall_s']:.1f} s wall, {len(functions)} functions compiled")
        for name, seconds in functions.most_common(args.top):
            count = numbers["functions"][name][1]
            print(f"  {seconds:6.2f} s  x{count}  {name}")


if __name__ == "__main__":
    main()
