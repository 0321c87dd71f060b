"""The k smallest of a small array in numpy's stable sort order, without allocating.

The update kernels need the first k entries of ``np.argsort(values, kind="stable")`` (GA's
elites, JADE's p-best pool, ALO's ants before its merge). numba's argsort allocates its
result and work arrays on every call, which for N = 30 costs more than the sort; this
insertion of each index into a k-slot buffer gives the same indices (ties by index, NaN last:
numpy's and numba's float order) in O(N k) comparisons.
"""

from __future__ import annotations

import math

from numba import njit

__all__ = ["before", "smallest_stable"]


@njit(cache=True, inline="always")
def before(a, b):
    """a sorts strictly before b in numpy's (and numba's) float order, NaN last."""
    return a < b or (math.isnan(b) and not math.isnan(a))


@njit(cache=True)
def smallest_stable(values, order):
    """order (k,) int64 <- np.argsort(values, kind="stable")[:k] for values (m,), k <= m."""
    k = order.shape[0]
    count = 0
    for i in range(values.shape[0]):
        p = count
        while p > 0 and before(values[i], values[order[p - 1]]):
            p -= 1
        if p >= k:
            continue
        for q in range(min(count, k - 1), p, -1):
            order[q] = order[q - 1]
        order[p] = i
        count = min(count + 1, k)
