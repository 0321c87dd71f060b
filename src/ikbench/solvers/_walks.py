"""Exact +-1 random walks for ALO, summarised through per-byte prefix tables.

ALO needs, for each walk X_0 = 0, X_k = X_{k-1} + step_k (k = 1..T, steps +-1 with probability
1/2), only three numbers: min_k X_k, max_k X_k (over the whole walk, X_0 included) and X_t. A
walk's steps are the bits of ceil(T / 64) fresh 64-bit words of the stream (bit = 1 -> +1,
least significant bit first), which is exactly the walk ALO.m draws with
``2 * (rand(T, 1) > 0.5) - 1``. Eight steps (one byte b) are summarised by tables of the partial
walk Y_k(b) = sum of the first k steps, k = 1..8:

    PREFIX_SUM[k, b] = Y_k(b) (k = 0..8),
    PREFIX_MAX[k, b] = max(Y_1..Y_k),   PREFIX_MIN[k, b] = min(Y_1..Y_k)   (k = 1..8),

so a walk of T steps costs ceil(T / 8) lookups instead of T additions; a partial last byte uses
row k = T mod 8. The totals are exact integers (no floating point). Tables are int8 (|Y| <= 8)
to stay in L1; row 8 is also kept as three flat (256,) tables for the main loop.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from ikbench.solvers._random import next_u64

__all__ = ["WALK_TABLES", "walk_summary"]


def _tables() -> tuple[np.ndarray, ...]:
    steps = 2 * ((np.arange(256)[:, None] >> np.arange(8)[None, :]) & 1) - 1  # (256, 8)
    partial = np.cumsum(steps, axis=1)  # Y_1..Y_8, (256, 8)
    prefix_sum = np.zeros((9, 256), dtype=np.int8)
    prefix_max = np.zeros((9, 256), dtype=np.int8)
    prefix_min = np.zeros((9, 256), dtype=np.int8)
    prefix_sum[1:] = partial.T
    prefix_max[1:] = np.maximum.accumulate(partial, axis=1).T
    prefix_min[1:] = np.minimum.accumulate(partial, axis=1).T
    tables = (
        prefix_sum[8].copy(),
        prefix_max[8].copy(),
        prefix_min[8].copy(),
        prefix_sum,
        prefix_max,
        prefix_min,
    )
    for table in tables:
        table.setflags(write=False)
    return tables


#: (byte_sum, byte_max, byte_min (256,), prefix_sum, prefix_max, prefix_min (9, 256)), int8.
WALK_TABLES = _tables()


@njit(cache=True, inline="always")
def walk_summary(s, n_steps, t, byte_sum, byte_max, byte_min, prefix_sum, prefix_max, prefix_min):
    """Draw one walk of ``n_steps`` >= 1 steps from stream ``s``; return (min, max, X_t).

    0 <= t <= n_steps; the tables are :data:`WALK_TABLES`. Consumes ceil(n_steps / 64) words.
    """
    n_full = n_steps >> 3
    t_byte = t >> 3
    x = 0
    lo = 0
    hi = 0
    xt = 0
    word = np.uint64(0)
    for m in range(n_full):
        if (m & 7) == 0:
            word = next_u64(s)
        b = np.int64((word >> np.uint64((m & 7) * 8)) & np.uint64(0xFF))
        if m == t_byte:
            xt = x + prefix_sum[t & 7, b]
        hi = max(hi, x + byte_max[b])
        lo = min(lo, x + byte_min[b])
        x += byte_sum[b]
    rest = n_steps & 7
    if rest:
        if (n_full & 7) == 0:
            word = next_u64(s)
        b = np.int64((word >> np.uint64((n_full & 7) * 8)) & np.uint64(0xFF))
        if n_full == t_byte:
            xt = x + prefix_sum[t & 7, b]
        hi = max(hi, x + prefix_max[rest, b])
        lo = min(lo, x + prefix_min[rest, b])
        x += prefix_sum[rest, b]
    if t == n_steps:
        xt = x
    return lo, hi, xt
