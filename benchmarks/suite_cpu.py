"""Where the test suite's CPU goes: per test module, its wall and the CPU of its tests and of
every process they waited for.

    IKBENCH_SUITE_CPU=/tmp/suite-cpu PYTHONPATH=benchmarks \\
        .venv/bin/pytest -q -p suite_cpu -n 3 --dist loadfile --no-loadscope-reorder
    python benchmarks/suite_cpu.py /tmp/suite-cpu          # the table, heaviest module first

As a pytest plugin (``-p suite_cpu``, this folder on ``PYTHONPATH``) it appends one JSON line
per test to ``$IKBENCH_SUITE_CPU/<xdist worker>.jsonl``: the test's wall (setup, call and
teardown), the CPU of the worker process itself (``RUSAGE_SELF``) and of the child processes it
reaped meanwhile (``RUSAGE_CHILDREN``: a Snakemake run and all its jobs, once it has ended).
A module-scoped fixture's work counts for the module's first test. Work done by processes the
test did not start and wait for (the SLURM daemons and their jobs, another worker's shared
run that this one waits on) is not in it.
"""

from __future__ import annotations

import collections
import json
import os
import resource
import sys
import time
from pathlib import Path

import pytest

OUT_VARIABLE = "IKBENCH_SUITE_CPU"


def _cpu_s() -> tuple[float, float]:
    """(this process's CPU, its reaped children's CPU), user + system, s."""
    own = resource.getrusage(resource.RUSAGE_SELF)
    children = resource.getrusage(resource.RUSAGE_CHILDREN)
    return own.ru_utime + own.ru_stime, children.ru_utime + children.ru_stime


@pytest.hookimpl(hookwrapper=True)
def pytest_runtest_protocol(item, nextitem):
    started, (own, children) = time.perf_counter(), _cpu_s()
    yield
    own_after, children_after = _cpu_s()
    folder = Path(os.environ.get(OUT_VARIABLE, "suite-cpu"))
    folder.mkdir(parents=True, exist_ok=True)
    worker = os.environ.get("PYTEST_XDIST_WORKER", "main")
    record = {"test": item.nodeid, "wall_s": time.perf_counter() - started,
              "own_cpu_s": own_after - own, "child_cpu_s": children_after - children,
              "ended": time.time()}  # fmt: skip
    with open(folder / f"{worker}.jsonl", "a", encoding="utf-8") as out:
        out.write(json.dumps(record) + "\n")


def summary(folder: Path) -> str:
    """The per-module table of the records in ``folder`` (module docstring): tests, wall s, own
    CPU s, children's CPU s per module, heaviest first, under a row of their sums."""
    modules: dict[str, list[float]] = collections.defaultdict(lambda: [0, 0.0, 0.0, 0.0])
    for path in sorted(folder.glob("*.jsonl")):
        for line in path.read_text(encoding="utf-8").splitlines():
            record = json.loads(line)
            row = modules[record["test"].split("::")[0]]
            for k, value in enumerate((1, record["wall_s"], record["own_cpu_s"],
                                       record["child_cpu_s"])):  # fmt: skip
                row[k] += value
    rows = sorted(modules.items(), key=lambda item: -(item[1][2] + item[1][3]))
    rows.insert(0, ("all", [sum(row[k] for row in modules.values()) for k in range(4)]))
    lines = [f"{'module':<44} {'tests':>5} {'wall s':>8} {'own CPU s':>9} {'children s':>10}"]
    for name, (count, wall, own, children) in rows:
        lines.append(f"{name:<44} {count:>5.0f} {wall:>8.1f} {own:>9.1f} {children:>10.1f}")
    return "\n".join(lines)


if __name__ == "__main__":
    if len(sys.argv) != 2 or not Path(sys.argv[1]).is_dir():
        sys.exit("usage: python benchmarks/suite_cpu.py FOLDER (the plugin's $IKBENCH_SUITE_CPU)")
    print(summary(Path(sys.argv[1])))
