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
row k = T mod 8. Each 64-step word is summarised on its own (its sum, and its max and min
relative to its start), so the words' dependency chains overlap, and X_t = 2 (number of +1 steps
among the first t) - t is a popcount of the words, so the loop does not test for t. The totals
are exact integers (no floating point). The tables are rows of one int8 array (|Y| <= 8, in
L1; one array so that a kernel passes one reference, not six).
"""

from __future__ import annotations

import numpy as np
from numba import njit

from ikbench.solvers._random import next_u64

__all__ = ["SUM", "MAX", "MIN", "WALK_TABLES", "walk_summaries"]

#: Rows of WALK_TABLES: SUM + k, MAX + k, MIN + k are PREFIX_SUM[k], PREFIX_MAX[k], PREFIX_MIN[k]
#: (k = 0..8; row 8 of each is the whole byte).
SUM, MAX, MIN = 0, 9, 18
_BYTE_SUM, _BYTE_MAX, _BYTE_MIN = SUM + 8, MAX + 8, MIN + 8

_M1 = np.uint64(0x5555555555555555)
_M2 = np.uint64(0x3333333333333333)
_M4 = np.uint64(0x0F0F0F0F0F0F0F0F)
_H01 = np.uint64(0x0101010101010101)


def _tables() -> np.ndarray:
    steps = 2 * ((np.arange(256)[:, None] >> np.arange(8)[None, :]) & 1) - 1  # (256, 8)
    partial = np.cumsum(steps, axis=1)  # Y_1..Y_8, (256, 8)
    tables = np.zeros((27, 256), dtype=np.int8)
    tables[SUM + 1 : SUM + 9] = partial.T
    tables[MAX + 1 : MAX + 9] = np.maximum.accumulate(partial, axis=1).T
    tables[MIN + 1 : MIN + 9] = np.minimum.accumulate(partial, axis=1).T
    tables.setflags(write=False)
    return tables


#: (27, 256) int8: PREFIX_SUM, PREFIX_MAX, PREFIX_MIN (rows SUM, MAX, MIN + k).
WALK_TABLES = _tables()


@njit(cache=True, inline="always")
def _ones_below(word, k):
    """Number of set bits among the k lowest bits of ``word`` (uint64), k clipped to [0, 64]
    (the classic SWAR popcount)."""
    if k <= 0:
        return 0
    x = word if k >= 64 else word & ((np.uint64(1) << np.uint64(k)) - np.uint64(1))
    x = x - ((x >> np.uint64(1)) & _M1)
    x = (x & _M2) + ((x >> np.uint64(2)) & _M2)
    x = (x + (x >> np.uint64(4))) & _M4
    return np.int64((x * _H01) >> np.uint64(56))


@njit(cache=True)
def walk_summaries(s, n_steps, t, tables, out):
    """Draw ``out.shape[0]`` consecutive walks of ``n_steps`` >= 1 steps from stream ``s``; row i
    of ``out`` (m, 3) int64 becomes walk i's (min, max, X_t).

    0 <= t <= n_steps; ``tables`` is :data:`WALK_TABLES`. Consumes m ceil(n_steps / 64) words.
    One call for all the walks of an ant (its coordinates): written out here, not through an
    inlined per-walk helper, whose array arguments would cost reference counting per walk.
    """
    n_words = n_steps >> 6
    rest = n_steps & 63
    for i in range(out.shape[0]):
        x = 0
        lo = 0
        hi = 0
        ones = 0
        for w in range(n_words):
            word = next_u64(s)
            ones += _ones_below(word, t - 64 * w)
            y = 0
            word_hi = 0
            word_lo = 0
            for c in range(8):
                b = np.int64((word >> np.uint64(8 * c)) & np.uint64(0xFF))
                word_hi = max(word_hi, y + tables[_BYTE_MAX, b])
                word_lo = min(word_lo, y + tables[_BYTE_MIN, b])
                y += tables[_BYTE_SUM, b]
            hi = max(hi, x + word_hi)
            lo = min(lo, x + word_lo)
            x += y
        if rest:
            word = next_u64(s)
            ones += _ones_below(word, t - 64 * n_words)
            for c in range(rest >> 3):
                b = np.int64((word >> np.uint64(8 * c)) & np.uint64(0xFF))
                hi = max(hi, x + tables[_BYTE_MAX, b])
                lo = min(lo, x + tables[_BYTE_MIN, b])
                x += tables[_BYTE_SUM, b]
            tail = rest & 7
            if tail:
                b = np.int64((word >> np.uint64(rest & 56)) & np.uint64(0xFF))
                hi = max(hi, x + tables[MAX + tail, b])
                lo = min(lo, x + tables[MIN + tail, b])
        out[i, 0] = lo
        out[i, 1] = hi
        out[i, 2] = 2 * ones - t
