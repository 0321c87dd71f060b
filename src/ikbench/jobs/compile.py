"""Rule compile: the kernels the workflow's jobs need into numba's on-disk cache, before the
parallel jobs (ikbench.runs.compile_groups: two groups, two processes where two cores are free)."""

from __future__ import annotations

import logging
import time
from collections.abc import Mapping

import numba

from ikbench.runs.atomic import write_text_atomic
from ikbench.runs.compile_groups import compile_groups
from ikbench.runs.warmup import warm_up_lock

__all__ = ["run"]

log = logging.getLogger("ikbench.jobs.compile")


def run(spec: Mapping, inputs: Mapping, outputs: Mapping, threads: int = 1) -> None:
    """Compile (or load from numba's on-disk cache) the kinematics kernels, LM's and every
    metaheuristic's, in ``threads`` (1 or 2) processes, holding the warm-up lock, so that jobs
    started in parallel afterwards only read the cache; outputs["flag"]: a small text file with
    the numba version, written when done."""
    started = time.perf_counter()
    with warm_up_lock():
        seconds = compile_groups(workers=int(threads))
    parts = ", ".join(f"{name} {s:.2f} s" for name, s in seconds.items())
    text = f"numba {numba.__version__}; warm-up {time.perf_counter() - started:.2f} s ({parts}; "
    text += f"{min(int(threads), 2)} processes)\n"
    log.info(text.strip())
    write_text_atomic(text, outputs["flag"])
