"""Boundary handling for coordinates that leave [lower, upper] (shared by the update kernels).

Modes (the ``boundary`` hyperparameter of PSO and GA):
    "clip"    project onto the box (the MATLAB originals, EvoloPy); a particle's velocity is kept.
    "wrap"    periodic: lower + (x - lower) mod (upper - lower). Exact for revolute joints with a
              full-turn range such as [-pi, pi], whose forward kinematics is 2 pi-periodic.
    "redraw"  replace the offending coordinate by a uniform draw in [lower, upper] (mealpy).
"""

from __future__ import annotations

from numba import njit

from ikbench.solvers._random import uniform

__all__ = ["BOUNDARY_MODES", "boundary_code", "apply_bound"]

BOUNDARY_MODES = ("clip", "wrap", "redraw")
CLIP, WRAP, REDRAW = 0, 1, 2


def boundary_code(mode: str) -> int:
    """The integer code the kernels take for a boundary mode name."""
    return BOUNDARY_MODES.index(mode)


@njit(cache=True, inline="always")
def apply_bound(x, lo, hi, mode, s):
    """Return ``x`` moved into [lo, hi] by ``mode`` (CLIP, WRAP or REDRAW); ``s`` is the stream."""
    if lo <= x <= hi:
        return x
    if mode == WRAP:
        y = lo + (x - lo) % (hi - lo)
        return min(max(y, lo), hi)
    if mode == REDRAW:
        return lo + (hi - lo) * uniform(s)
    return min(max(x, lo), hi)
