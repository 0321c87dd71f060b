"""A monotonic clock that compiled (numba) code can read: ``monotonic_ns()`` in nopython mode.

numba has no clock of its own. This intrinsic calls the C library's ``clock_gettime`` with
``time.CLOCK_MONOTONIC`` (the clock of ``time.perf_counter`` and ``time.monotonic_ns`` on Linux)
by its symbol name, which the JIT resolves in the running process, so a function using it can
still be cached (``cache=True``: no machine address is baked into the cache). POSIX only.
"""

from __future__ import annotations

import time

from llvmlite import ir
from numba import types
from numba.core import cgutils
from numba.extending import intrinsic

__all__ = ["monotonic_ns"]

_CLOCK_ID = int(getattr(time, "CLOCK_MONOTONIC", 1))


@intrinsic
def monotonic_ns(typingctx):
    """Nanoseconds of CLOCK_MONOTONIC, an int64 (inside njit functions only)."""

    def codegen(context, builder, signature, args):
        i32, i64 = ir.IntType(32), ir.IntType(64)
        timespec = ir.ArrayType(i64, 2)  # struct timespec {time_t tv_sec; long tv_nsec} (LP64)
        fnty = ir.FunctionType(i32, [i32, timespec.as_pointer()])
        clock_gettime = cgutils.get_or_insert_function(builder.module, fnty, "clock_gettime")
        spec = cgutils.alloca_once(builder, timespec)
        builder.call(clock_gettime, [ir.Constant(i32, _CLOCK_ID), spec])
        zero = ir.Constant(i32, 0)
        seconds = builder.load(builder.gep(spec, [zero, zero]))
        nanoseconds = builder.load(builder.gep(spec, [zero, ir.Constant(i32, 1)]))
        return builder.add(builder.mul(seconds, ir.Constant(i64, 1_000_000_000)), nanoseconds)

    return types.int64(), codegen
