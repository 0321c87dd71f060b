"""Joint-angle wrapping, the one helper every module uses to compare or return angles.

``wrap_angles`` maps radians into [-pi, pi) as ``(q + pi) mod 2 pi - pi``. Rounding can make
that expression return exactly +pi for an angle a hair below pi (or below -pi); such a result is
replaced by -pi, the same angle, so the interval is half-open as documented.
"""

from __future__ import annotations

import math

import numpy as np

__all__ = ["wrap_angles"]

TAU = 2.0 * math.pi


def wrap_angles(q):
    """Angles (rad) wrapped into [-pi, pi): a float gives a float (the scalar path of the
    analytic solver, no numpy overhead); anything else an ndarray of the same shape."""
    if isinstance(q, float):
        w = (q + math.pi) % TAU - math.pi
        return -math.pi if w >= math.pi else w
    w = np.mod(np.asarray(q, dtype=np.float64) + np.pi, TAU) - np.pi
    return np.where(w >= np.pi, -np.pi, w)
