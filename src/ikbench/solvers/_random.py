"""A small random stream that numba kernels draw from without Python overhead.

A ``numpy.random.Generator`` passed into a numba function is unboxed on every call, which costs
more than the update it feeds (docs/measurements.md). Each run therefore seeds one xoshiro256**
stream (Blackman and Vigna 2018; 256-bit state, period 2^256 - 1, passes BigCrush) from the
run's numpy Generator, right after the initial population has been drawn, and every update
kernel draws from it. The state is a ``uint64`` array of shape (4,) that the kernels advance in
place, so a run is a deterministic function of (master seed, pose, run): the same seed gives
bit-identical results.

Draws:
    next_u64(s)          64 raw bits.
    uniform(s)           [0, 1), 53-bit resolution: (bits >> 11) * 2^-53.
    below(s, n)          an integer in [0, n), exactly uniform (Lemire's method with rejection),
                         for 1 <= n < 2^32.
    normal(s)            N(0, 1) by Box-Muller (one variate per call; u1 in (0, 1]).
    cauchy(s, loc, sc)   loc + sc * tan(pi * (u - 1/2)).
"""

from __future__ import annotations

import numpy as np
from numba import njit

__all__ = ["new_stream", "next_u64", "uniform", "below", "normal", "cauchy"]

_MASK32 = np.uint64(0xFFFFFFFF)
_U64_MAX = int(np.iinfo(np.uint64).max)
_TWO_POW_32 = np.uint64(1) << np.uint64(32)


def new_stream(rng: np.random.Generator) -> np.ndarray:
    """Seed a stream from ``rng`` (consumes 4 draws of 64 bits): state, uint64 shape (4,)."""
    state = rng.integers(0, _U64_MAX, size=4, dtype=np.uint64, endpoint=True)
    if not state.any():  # the one forbidden state (probability 2^-256)
        state[0] = 1
    return state


@njit(cache=True, inline="always")
def _rotl(x, k):
    return (x << np.uint64(k)) | (x >> np.uint64(64 - k))


@njit(cache=True, inline="always")
def next_u64(s):
    """Advance the xoshiro256** state ``s`` (uint64 (4,)) and return 64 random bits."""
    result = _rotl(s[1] * np.uint64(5), 7) * np.uint64(9)
    t = s[1] << np.uint64(17)
    s[2] ^= s[0]
    s[3] ^= s[1]
    s[1] ^= s[2]
    s[0] ^= s[3]
    s[2] ^= t
    s[3] = _rotl(s[3], 45)
    return result


@njit(cache=True, inline="always")
def uniform(s):
    """A float64 in [0, 1) with 53 random bits."""
    return float(next_u64(s) >> np.uint64(11)) * (1.0 / 9007199254740992.0)


@njit(cache=True)
def below(s, n):
    """An exactly uniform integer in [0, n), 1 <= n < 2^32 (Lemire 2019, 32-bit variant)."""
    nn = np.uint64(n)
    m = (next_u64(s) >> np.uint64(32)) * nn
    low = m & _MASK32
    if low < nn:
        threshold = (_TWO_POW_32 - nn) % nn
        while low < threshold:
            m = (next_u64(s) >> np.uint64(32)) * nn
            low = m & _MASK32
    return np.int64(m >> np.uint64(32))


@njit(cache=True)
def normal(s):
    """A standard normal variate (Box-Muller, cosine branch)."""
    u1 = 1.0 - uniform(s)
    u2 = uniform(s)
    return np.sqrt(-2.0 * np.log(u1)) * np.cos(2.0 * np.pi * u2)


@njit(cache=True)
def cauchy(s, loc, scale):
    """A Cauchy variate with location ``loc`` and scale ``scale``."""
    return loc + scale * np.tan(np.pi * (uniform(s) - 0.5))
