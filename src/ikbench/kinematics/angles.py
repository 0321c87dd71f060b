"""Joint-angle wrapping, the one helper every module uses to compare or return angles.

A chain may also have prismatic joints (m), which are never wrapped: :func:`wrap_revolute`
wraps the revolute joints of a joint vector or difference and keeps the slides as they are.

``wrap_angles`` maps radians into [-pi, pi) as ``(q + pi) mod 2 pi - pi``. Rounding can make
that expression return exactly +pi for an angle a hair below pi (or below -pi); such a result is
replaced by -pi, the same angle, so the interval is half-open as documented.
"""

from __future__ import annotations

import math

import numpy as np

__all__ = ["wrap_angles", "wrap_revolute", "prismatic_mask"]

TAU = 2.0 * math.pi


def wrap_angles(q):
    """Angles (rad) wrapped into [-pi, pi): a float gives a float (the scalar path of the
    analytic solver, no numpy overhead); anything else an ndarray of the same shape."""
    if isinstance(q, float):
        w = (q + math.pi) % TAU - math.pi
        return -math.pi if w >= math.pi else w
    w = np.mod(np.asarray(q, dtype=np.float64) + np.pi, TAU) - np.pi
    return np.where(w >= np.pi, -np.pi, w)


def prismatic_mask(robot) -> np.ndarray | None:
    """The (n,) bool mask of ``robot``'s prismatic joints (``robot.chain.prismatic``), or None
    when it has none (or no chain: a plain function problem)."""
    flags = getattr(getattr(robot, "chain", None), "prismatic", None)
    if flags is None or not any(flags):
        return None
    return np.asarray(flags, dtype=bool)


def wrap_revolute(q, prismatic: np.ndarray | None):
    """q (..., n): the revolute joints wrapped into [-pi, pi) (:func:`wrap_angles`), the
    prismatic ones (``prismatic`` (n,) bool, True = a slide, m) unchanged; None: all revolute."""
    wrapped = wrap_angles(q)
    if prismatic is None:
        return wrapped
    return np.where(prismatic, np.asarray(q, dtype=np.float64), wrapped)
