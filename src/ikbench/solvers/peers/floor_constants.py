"""The per-robot constants of the Analytic floor's compiled call, packed into one array.

numba's dispatch checks and unboxes every argument of a call (~45 ns each on this project's
machine, benchmarks/bench.py --only analytic): the floor's call passed the closed form's
geometry and limits and the chain's four arrays, seven arrays that never change for a robot.
:func:`floor_constants` builds them once per robot as one float64 array, and
:func:`robot_arrays` gives the seven back, inside the compiled call, as views of it (no
copies; the same values, types and layouts the kernels took before, so the same bits).

Layout of ``constants`` (:data:`CONSTANTS_SIZE` = 133,) for a 6-joint UR-type arm:
geometry (6,) = [d1, a2, a3, d4, d5, d6] m (:func:`analytic_kernels.ur_arrays`), lower (6,),
upper (6,) rad, then :func:`chain_kernels.chain_arrays`' codes (6,), axes (6, 3) row-major,
origins (6, 13) row-major and tip (13,).
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np
from numba import njit

from ikbench.kinematics.analytic_kernels import ur_arrays
from ikbench.kinematics.chain_kernels import chain_arrays

__all__ = ["CONSTANTS_SIZE", "floor_constants", "pack_constants", "robot_arrays"]

_N = 6  # joints of a UR-type arm
# (start, stop) of each piece in the packed array
_GEOMETRY = (0, 6)
_LOWER = (6, 12)
_UPPER = (12, 18)
_CODES = (18, 24)
_AXES = (24, 24 + 3 * _N)
_ORIGINS = (_AXES[1], _AXES[1] + 13 * _N)
_TIP = (_ORIGINS[1], _ORIGINS[1] + 13)
CONSTANTS_SIZE = _TIP[1]


def pack_constants(geometry, lower, upper, codes, axes, origins, tip) -> np.ndarray:
    """The seven arrays (shapes in the module docstring) as one fresh (133,) float64 array."""
    pieces = (geometry, lower, upper, codes, axes, origins, tip)
    sizes = (6, _N, _N, _N, 3 * _N, 13 * _N, 13)
    flat = [np.asarray(p, dtype=np.float64).ravel() for p in pieces]
    if tuple(f.shape[0] for f in flat) != sizes:
        raise ValueError(f"floor constants need pieces of sizes {sizes}, got "
                         f"{tuple(f.shape[0] for f in flat)}")  # fmt: skip
    return np.ascontiguousarray(np.concatenate(flat))


@lru_cache(maxsize=64)
def floor_constants(robot) -> np.ndarray:
    """The packed constants (module docstring) of a UR-type robot, built once per robot object
    (memoised; do not modify). Raises
    :class:`ikbench.kinematics.analytic.NotAnalyticError` for any other arm."""
    return pack_constants(*ur_arrays(robot), *chain_arrays(robot))


@njit(cache=True, inline="always")
def robot_arrays(constants):
    """(geometry (6,), lower (6,), upper (6,), codes (6,), axes (6, 3), origins (6, 13),
    tip (13,)): views of the packed ``constants`` (133,)."""
    return (
        constants[_GEOMETRY[0] : _GEOMETRY[1]],
        constants[_LOWER[0] : _LOWER[1]],
        constants[_UPPER[0] : _UPPER[1]],
        constants[_CODES[0] : _CODES[1]],
        constants[_AXES[0] : _AXES[1]].reshape((_N, 3)),
        constants[_ORIGINS[0] : _ORIGINS[1]].reshape((_N, 13)),
        constants[_TIP[0] : _TIP[1]],
    )
