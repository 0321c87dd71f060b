"""Arguments for calling compiled kernels directly from a test.

numba compiles one machine-code version per argument type, and a read-only array is a type of
its own: a robot's ``lower``/``upper`` (read-only by design) passed straight to ``compiled_lm``
would compile a second 15-s version of the kernel in the test's process (numba's cache holds
the one the package's own callers use, with writable arrays).
"""

from __future__ import annotations

import numpy as np


def kernel_limits(robot) -> tuple[np.ndarray, np.ndarray]:
    """Writable float64 copies of ``robot``'s joint limits (lower, upper), each (n,)."""
    return np.array(robot.lower, dtype=np.float64), np.array(robot.upper, dtype=np.float64)
