"""Rule compile: every numba kernel into the on-disk cache once, before the parallel jobs."""

from __future__ import annotations

import logging
import time
from collections.abc import Mapping

import numba

from ikbench.solvers.warmup import warm_up_all
from ikbench.storage.atomic import write_text_atomic

__all__ = ["run"]

log = logging.getLogger("ikbench.jobs.compile")


def run(spec: Mapping, inputs: Mapping, outputs: Mapping) -> None:
    """Compile (or load from numba's on-disk cache) every kernel of the objective, LM and the
    solvers in this one process, so that jobs started in parallel afterwards only read the
    cache; outputs["flag"]: a small text file with the numba version, written when done."""
    started = time.perf_counter()
    warm_up_all()
    text = f"numba {numba.__version__}; warm-up {time.perf_counter() - started:.2f} s\n"
    log.info(text.strip())
    write_text_atomic(text, outputs["flag"])
