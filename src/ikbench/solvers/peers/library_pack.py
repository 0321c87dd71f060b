"""A seed library's lookup arrays packed into two arrays, for compiled calls that take them.

numba's dispatch checks and unboxes every argument of a call (~45 ns each here): the seed
library's lookup (:func:`ikbench.solvers.peers.seed_library.library_seeds`) takes eleven
per-robot arguments. :func:`pack` stores them once per library as one float64 and one int64
array, and :func:`lookup_args` gives the eleven back inside a compiled call as views of them
(no copies; the same values, dtypes and C layouts, so the same bits). The library's own arrays
are views of the packed ones (:class:`~ikbench.solvers.peers.seed_library.SeedLibrary`), so
the library is stored once.

Layout for K configurations of n joints and a grid of C cells: ``floats`` = [weight, A (3, 3)
row-major, b (3,), low (3,), step (3,), angles (K,), configs (K, n) row-major, features (K, 12)
row-major]; ``ints`` = [K, n, C, symmetric (0/1), shape (3,), cell_start (C + 1,)].
"""

from __future__ import annotations

import numpy as np
from numba import njit

__all__ = ["pack", "lookup_args"]

FEATURES = 12  # pose features per configuration (seed_library.FEATURES)
_HEAD = 19  # floats before the angles: weight, A, b, low, step


def pack(configs, features, angles, A, b, symmetric, weight, low, step, shape, cell_start):
    """(floats, ints): the lookup's eleven arguments packed (module docstring)."""
    K, n = configs.shape
    floats = np.concatenate([
        [float(weight)], np.ravel(A), b, low, step, angles, np.ravel(configs), np.ravel(features)
    ]).astype(np.float64)  # fmt: skip
    ints = np.concatenate([[K, n, len(cell_start) - 1, int(bool(symmetric))], shape,
                           cell_start]).astype(np.int64)  # fmt: skip
    return floats, ints


def unpacked(floats: np.ndarray, ints: np.ndarray) -> tuple:
    """(configs, features, angles): the library's arrays as views of ``floats``."""
    K, n = int(ints[0]), int(ints[1])
    angles = floats[_HEAD : _HEAD + K]
    configs = floats[_HEAD + K : _HEAD + K + K * n].reshape(K, n)
    features = floats[_HEAD + K + K * n :].reshape(K, FEATURES)
    return configs, features, angles


@njit(cache=True, inline="always")
def lookup_args(floats, ints):
    """The lookup's eleven arguments (configs, features, angles, A, b, symmetric, weight, low,
    step, shape, cell_start) as views of the packed ``floats`` and ``ints``."""
    K, n, cells = ints[0], ints[1], ints[2]
    o = _HEAD + K
    return (
        floats[o : o + K * n].reshape((K, n)),
        floats[o + K * n : o + K * n + K * FEATURES].reshape((K, FEATURES)),
        floats[_HEAD:o],
        floats[1:10].reshape((3, 3)),
        floats[10:13],
        ints[3] != 0,
        floats[0],
        floats[13:16],
        floats[16:19],
        ints[4:7],
        ints[7 : 7 + cells + 1],
    )
