"""Rule compile: every numba kernel into the on-disk cache once, before the parallel jobs.

python -m ikbench.jobs.compile --out results/compile/numba.txt
"""

from __future__ import annotations

import logging
import os
import time

import numba

from ikbench.jobs.entry import parser, run_main
from ikbench.runs.atomic import write_text_atomic
from ikbench.runs.warmup import warm_up_all

__all__ = ["compile_kernels", "main"]

log = logging.getLogger("ikbench.jobs.compile")


def compile_kernels(flag: str | os.PathLike | None = None) -> None:
    """Compile (or load from numba's on-disk cache) every kernel of the objective, LM and the
    solvers in this one process, so that jobs started in parallel afterwards only read the
    cache. Writes ``flag`` (a small text file with the numba version) when done."""
    started = time.perf_counter()
    warm_up_all()
    text = f"numba {numba.__version__}; warm-up {time.perf_counter() - started:.2f} s\n"
    log.info(text.strip())
    if flag is not None:
        write_text_atomic(text, flag)


def main(argv=None) -> int:
    parse = parser("compile", __doc__, spec=False)
    parse.add_argument("--out", required=True, help="the flag file written when done")
    return run_main("compile", parse, lambda args: compile_kernels(args.out), argv)


if __name__ == "__main__":
    raise SystemExit(main())
