"""Restart seeds from a library of configurations built once per robot from its model alone.

LSQ-LM-jit's first attempt starts at the league's start; when it misses, its next attempts
start at library configurations whose poses are nearest the target, then (if those miss too)
at uniform draws from the run's generator as before (:mod:`ikbench.solvers.peers._restarts`).

The library (:func:`build_library`): ``size`` configurations of a scrambled Sobol sequence
(``scipy.stats.qmc.Sobol``, fixed seed :data:`SOBOL_SEED`) spread over the joint limits, and
their poses by the chain's FK. Nothing of it comes from the queries, the config or the clock,
so it is a function of the robot model; :func:`library_for` builds it once per chain object and
keeps it (14-23 ms and 2.3-2.7 MiB for 16,384 configurations of the league's 5- to 8-joint
arms; `benchmarks/league_goal.py --queries 0 --library` measures it per robot).

Pose distance. A pose (p, R) is compared by the 12 features [p; W vec(R)] (m), W =
:data:`ORIENTATION_WEIGHT` x the library's reach (the largest |p| of its poses), so a full
orientation mismatch weighs a fraction of the reach. When joint 1 is revolute, the features
are taken modulo its rotation: in joint 1's frame (after its fixed origin O_1, basis B whose
third row is its axis) every pose is turned about the axis by -phi, phi the azimuth of its
position, so that FK(q_1 + d, q_2..n) and FK(q) have the same features and azimuths phi + d,
phi. A library configuration then seeds the target turned by the difference of azimuths, q_1
+ phi_target - phi_i, moved into joint 1's limits by whole turns, or is skipped when it cannot
be (a 5-D search instead of 6-D; on 1,000 UR3, Puma, Panda and Z1 queries whose first attempt
missed, the nearest seed solved 78-92 % with the turn against 72-85 % without, 16,384
configurations).

Lookup (:func:`library_seeds`, compiled). The features' first three (the position; rho, z, 0
with the turn) index a grid of cells about :data:`CELL_OCCUPANCY` configurations each; the
target's cell and its neighbours (more rings while fewer than the pool were found) are scanned,
the ``2 m`` nearest kept, and the seeds taken from them nearest first, a seed dropped when every
joint is within :data:`DIVERSITY` of its range from an earlier seed (the next seed then
explores elsewhere). A compiled lookup because a Python-level ``scipy.spatial.cKDTree`` query
of one point costs 40-150 us here, more than a whole solve; the grid scan costs a few us.
"""

from __future__ import annotations

import math
import time
import weakref
from dataclasses import dataclass, field

import numpy as np
from numba import njit

from ikbench.kinematics import linalg_kernels
from ikbench.kinematics.chain import PRISMATIC
from ikbench.solvers.peers import library_pack

__all__ = [
    "LIBRARY_SIZE", "LIBRARY_SEEDS", "ORIENTATION_WEIGHT", "DIVERSITY", "CELL_OCCUPANCY",
    "SOBOL_SEED", "SeedLibrary", "build_library", "library_for", "pose_features",
    "library_seeds", "warm_up",
]  # fmt: skip

LIBRARY_SIZE = 16384  # configurations (a power of two: a balanced Sobol sample)
LIBRARY_SEEDS = 8  # library restarts after a missed first attempt, before uniform draws
ORIENTATION_WEIGHT = 0.1  # W / reach: the orientation features' weight
DIVERSITY = 0.25  # a seed within this share of every joint's range of an earlier one is dropped
CELL_OCCUPANCY = 2  # configurations per grid cell, on average over the grid's box
SOBOL_SEED = 0x1B5EED  # the scrambling's seed: fixed, so the library is the model's alone
_TURN = 2.0 * math.pi
FEATURES = library_pack.FEATURES  # pose features per configuration


@njit(cache=True)
def pose_features(p, R, A, b, symmetric, weight, out):
    """The 12 features of the pose (p (3,) m, R (9,) row-major) into ``out``; A (3, 3) and
    b (3,) map base coordinates into joint 1's frame in its axis basis: x = A p + b (m), M = A R.
    Without ``symmetric``: [x; weight vec(M)] (M row by row). With it, M'' = Rz(-phi) M and x'' =
    Rz(-phi) x = (rho, 0, z), phi = atan2(x_1, x_0): [rho, z, weight M''_22, weight times the
    other 8 entries of M'' row by row, 0]. The first three index the grid. Returns phi (rad),
    0 without ``symmetric``. Both orders are permutations of [x''; weight vec(M'')], so the
    distance of two feature vectors is that of the two poses turned to one azimuth."""
    x = np.empty(3)
    M = np.empty((3, 3))
    for i in range(3):
        x[i] = b[i] + A[i, 0] * p[0] + A[i, 1] * p[1] + A[i, 2] * p[2]
        for j in range(3):
            M[i, j] = A[i, 0] * R[j] + A[i, 1] * R[3 + j] + A[i, 2] * R[6 + j]
    phi = 0.0
    if symmetric:
        phi = math.atan2(x[1], x[0])
        c, s = math.cos(phi), math.sin(phi)
        x0 = c * x[0] + s * x[1]
        x[0], x[1] = x0, 0.0  # (rho, 0, z)
        for j in range(3):  # Rz(-phi) M
            m0, m1 = M[0, j], M[1, j]
            M[0, j] = c * m0 + s * m1
            M[1, j] = c * m1 - s * m0
        out[0], out[1], out[2] = x[0], x[2], weight * M[2, 2]  # the grid's axes
        for j in range(8):  # the other entries of M, row by row, then the zero of y
            out[3 + j] = weight * M[j // 3, j % 3]
        out[11] = 0.0
        return phi
    for i in range(3):
        out[i] = x[i]
        for j in range(3):
            out[3 + 3 * i + j] = weight * M[i, j]
    return phi


@njit(cache=True)
def _all_features(P, R, A, b, symmetric, weight, features, angles):
    """:func:`pose_features` of K poses: P (K, 3), R (K, 9) into features (K, 12), angles (K,)."""
    for k in range(P.shape[0]):
        angles[k] = pose_features(P[k], R[k], A, b, symmetric, weight, features[k])


@njit(cache=True)
def _cell(f, low, step, shape):
    """The grid cell (i0, i1, i2) of the features f (first three), clamped into the grid."""
    i0 = min(max(int((f[0] - low[0]) / step[0]), 0), shape[0] - 1)
    i1 = min(max(int((f[1] - low[1]) / step[1]), 0), shape[1] - 1)
    i2 = min(max(int((f[2] - low[2]) / step[2]), 0), shape[2] - 1)
    return i0, i1, i2


@njit(cache=True)
def _cell_ids(features, low, step, shape, ids):
    for k in range(features.shape[0]):
        i0, i1, i2 = _cell(features[k], low, step, shape)
        ids[k] = (i0 * shape[1] + i1) * shape[2] + i2


@njit(cache=True)
def _insert(best_d, best_i, count, d, i):
    """Keep the ``best_d.shape[0]`` smallest distances (sorted) with their indices; returns
    the new count."""
    cap = best_d.shape[0]
    if count == cap and d >= best_d[cap - 1]:
        return count
    j = count if count < cap else cap - 1
    while j > 0 and best_d[j - 1] > d:
        if j < cap:
            best_d[j], best_i[j] = best_d[j - 1], best_i[j - 1]
        j -= 1
    best_d[j], best_i[j] = d, i
    return min(count + 1, cap)


@njit(cache=True)
def _turned(q1, phi, angle, lower, upper):
    """Joint 1's seed value q1 + phi - angle moved into [lower, upper] by whole turns, or NaN
    when no whole turn brings it there."""
    shifted = lower + (q1 + phi - angle - lower) % _TURN
    return shifted if shifted <= upper else np.nan


@njit(cache=True)
def library_seeds(
    p_target, R_target, configs, features, angles, A, b, symmetric, weight, low, step, shape,
    cell_start, lower, upper, diversity, seeds,
):  # fmt: skip
    """Up to ``seeds.shape[0]`` (m) restart seeds for the target (p (3,) m, R (9,)) into
    ``seeds`` (m, n), nearest first (module docstring); returns how many were written.

    The candidates: the configurations of the target's grid cell and the 26 around it (more
    rings while fewer than 2 m are found), those whose joint 1 cannot take the turn left out;
    the 2 m nearest of them by the feature distance, nearest first (ties: the first found)."""
    m, n = seeds.shape
    target = np.empty(FEATURES)
    phi = pose_features(p_target, R_target, A, b, symmetric, weight, target)
    c0, c1, c2 = _cell(target, low, step, shape)
    pool = 2 * m
    best_d, best_i = np.empty(pool), np.empty(pool, dtype=np.int64)
    count, ring = 0, 1
    widest = max(shape[0], shape[1], shape[2])
    while True:
        for i0 in range(max(c0 - ring, 0), min(c0 + ring, shape[0] - 1) + 1):
            for i1 in range(max(c1 - ring, 0), min(c1 + ring, shape[1] - 1) + 1):
                for i2 in range(max(c2 - ring, 0), min(c2 + ring, shape[2] - 1) + 1):
                    if ring > 1 and max(abs(i0 - c0), abs(i1 - c1), abs(i2 - c2)) < ring:
                        continue  # scanned in an earlier ring
                    cell = (i0 * shape[1] + i1) * shape[2] + i2
                    for k in range(cell_start[cell], cell_start[cell + 1]):
                        worst = best_d[pool - 1] if count == pool else np.inf
                        d = 0.0
                        for j in range(FEATURES):  # the position first: most rows stop early
                            e = features[k, j] - target[j]
                            d += e * e
                            if d >= worst:
                                break
                        if d < worst and not (
                            symmetric
                            and math.isnan(
                                _turned(configs[k, 0], phi, angles[k], lower[0], upper[0])
                            )
                        ):
                            count = _insert(best_d, best_i, count, d, k)  # fmt: skip
        if count == pool or ring >= widest:
            break
        ring += 1
    written = 0
    for r in range(count):
        k = best_i[r]
        for i in range(n):
            seeds[written, i] = configs[k, i]
        if symmetric:
            seeds[written, 0] = _turned(configs[k, 0], phi, angles[k], lower[0], upper[0])
        close = False
        for w in range(written):
            near = True
            for i in range(n):
                if abs(seeds[written, i] - seeds[w, i]) >= diversity * (upper[i] - lower[i]):
                    near = False
                    break
            if near:
                close = True
                break
        if close:
            continue
        written += 1
        if written == m:
            break
    return written


@dataclass(frozen=True, eq=False)
class SeedLibrary:
    """A robot's seed library (module docstring).

    Attributes:
        configs: (K, n) configurations, rad (m for prismatic joints).
        features: (K, 12) their poses' features; angles: (K,) their azimuths (rad).
        frame: (A (3, 3), b (3,)) base coordinates -> joint 1's frame in its axis basis.
        symmetric: whether the features are taken modulo joint 1's rotation.
        weight: W (m), the orientation features' weight.
        grid: (low (3,), step (3,), shape (3,) int64, cell_start (C + 1,) int64): the
            configurations are stored cell by cell, cell c's at rows cell_start[c] to
            cell_start[c + 1] (a cell's rows are read together: one pass over memory).
        build_s: the seconds its construction took.
        lookup_args: :func:`library_seeds`'s arguments between the target and the limits.
        packed: (floats, ints), ``lookup_args`` packed for a compiled call
            (:mod:`ikbench.solvers.peers.library_pack`); configs, features and angles are
            views of its floats.
    """

    configs: np.ndarray
    features: np.ndarray
    angles: np.ndarray
    frame: tuple
    symmetric: bool
    weight: float
    grid: tuple
    build_s: float
    lookup_args: tuple = field(init=False, repr=False)
    packed: tuple = field(init=False, repr=False)

    def __post_init__(self) -> None:
        packed = library_pack.pack(self.configs, self.features, self.angles, *self.frame,
                                   self.symmetric, self.weight, *self.grid)  # fmt: skip
        object.__setattr__(self, "packed", packed)
        for name, view in zip(("configs", "features", "angles"), library_pack.unpacked(*packed),
                              strict=True):  # fmt: skip
            object.__setattr__(self, name, view)
        object.__setattr__(self, "lookup_args", (
            self.configs, self.features, self.angles, *self.frame, self.symmetric, self.weight,
            *self.grid))  # fmt: skip

    def seeds(self, p_target, R_target, lower, upper, m: int = LIBRARY_SEEDS,
              diversity: float = DIVERSITY) -> np.ndarray:  # fmt: skip
        """The restart seeds (k <= m, n) of the target (p (3,) m, R (9,) row-major) in the
        limits ``lower``, ``upper`` (n,)."""
        out = np.empty((m, self.configs.shape[1]))
        p, R, lo, hi = (
            linalg_kernels.kernel_input(x, shape)
            for x, shape in ((p_target, (3,)), (R_target, (9,)), (lower, None), (upper, None))
        )
        k = library_seeds(p, R, *self.lookup_args, lo, hi, float(diversity), out)
        return out[:k]


def _axis_frame(chain) -> tuple[np.ndarray, np.ndarray, bool]:
    """(A, b, symmetric): x' = A x + b maps base coordinates into joint 1's frame (after its
    fixed origin O_1) written in a basis whose third vector is joint 1's axis; symmetric when
    joint 1 is revolute."""
    axis = np.asarray(chain.axes[0], dtype=np.float64)
    helper = np.array([1.0, 0.0, 0.0]) if abs(axis[0]) < 0.9 else np.array([0.0, 1.0, 0.0])
    u = np.cross(axis, helper)
    u /= np.linalg.norm(u)
    B = np.array([u, np.cross(axis, u), axis])
    O1 = np.asarray(chain.origins[0], dtype=np.float64)
    A = B @ O1[:3, :3].T
    return (
        linalg_kernels.kernel_array(A),
        linalg_kernels.kernel_array(-A @ O1[:3, 3]),
        chain.codes[0] != PRISMATIC,
    )


def _grid(features: np.ndarray, occupancy: float) -> tuple:
    """A grid over the first three features of cells about ``occupancy`` configurations each
    over its box: ((low, step, shape, cell_start), order), ``order`` the rows sorted by cell."""
    K = features.shape[0]
    cells = max(1, round((K / occupancy) ** (1.0 / 3.0)))
    low = features[:, :3].min(axis=0)
    span = features[:, :3].max(axis=0) - low
    shape = np.array([cells if span[d] > 0 else 1 for d in range(3)], np.int64)
    step = np.where(span > 0, span / shape, 1.0) * (1.0 + 1e-12)
    ids = np.empty(K, dtype=np.int64)
    _cell_ids(
        features, linalg_kernels.kernel_array(low), linalg_kernels.kernel_array(step), shape, ids
    )
    order = np.argsort(ids, kind="stable").astype(np.int64)
    cell_start = np.searchsorted(ids[order], np.arange(int(shape.prod()) + 1)).astype(np.int64)
    return (
        linalg_kernels.kernel_array(low),
        linalg_kernels.kernel_array(step),
        shape,
        cell_start,
    ), order


def build_library(
    robot, size: int = LIBRARY_SIZE, occupancy: float = CELL_OCCUPANCY
) -> SeedLibrary:
    """The seed library of ``robot`` (a Chain or DHRobot) with ``size`` configurations, its
    grid cells holding about ``occupancy`` each (>= size: one cell, an exhaustive lookup)."""
    from scipy.stats import qmc  # here: scipy.stats costs ~0.3 s at every Snakemake start

    started = time.perf_counter()
    chain = robot.chain
    lower, upper = np.asarray(chain.lower), np.asarray(chain.upper)
    n = len(lower)
    sample = qmc.Sobol(n, scramble=True, seed=SOBOL_SEED).random(size)
    configs = linalg_kernels.kernel_array(lower + (upper - lower) * sample)
    T = chain.fk(configs)
    P = linalg_kernels.kernel_array(T[:, :3, 3])
    R = linalg_kernels.kernel_array(T[:, :3, :3].reshape(size, 9))
    A, b, symmetric = _axis_frame(chain)
    weight = ORIENTATION_WEIGHT * float(np.linalg.norm(P, axis=1).max())
    features, angles = np.empty((size, FEATURES)), np.empty(size)
    _all_features(P, R, A, b, bool(symmetric), weight, features, angles)
    grid, order = _grid(features, occupancy)
    configs, features, angles = (
        linalg_kernels.kernel_array(x[order]) for x in (configs, features, angles)
    )
    return SeedLibrary(configs, features, angles, (A, b), bool(symmetric), weight, grid,
                       time.perf_counter() - started)  # fmt: skip


_LIBRARIES: weakref.WeakKeyDictionary = weakref.WeakKeyDictionary()


def library_for(robot) -> SeedLibrary:
    """The seed library of ``robot``'s chain, built on the first call for that chain object
    and kept while the chain lives."""
    chain = robot.chain
    library = _LIBRARIES.get(chain)
    if library is None:
        library = _LIBRARIES[chain] = build_library(chain)
    return library


def warm_up() -> None:
    """Compile (or load) the library's kernels outside any timing."""
    from ikbench.kinematics.robot import DHRobot

    robot = DHRobot(a=[0.3, 0.2], alpha=[0.0, 0.0], d=[0.1, 0.0], lower=[-3.0] * 2,
                    upper=[3.0] * 2, home=[0.1, 0.2], name="warm-up")  # fmt: skip
    library = build_library(robot, 64)
    library.seeds(np.array([0.3, 0.1, 0.1]), np.eye(3).ravel(), robot.lower, robot.upper)
