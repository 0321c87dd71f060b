"""Compiled (numba) closed-form IK of UR-type arms: the league's analytic floor, the batch's
closed form and the Monte Carlo's per-run branch labels.

The same closed form as :mod:`ikbench.kinematics.analytic` (its derivation, degenerate cases,
tolerances, wrapping into the limits, solution order, de-duplication and branch labels, all
taken from there), compiled: all solutions of a pose in ~1.5 us instead of ~160 us in Python
(``benchmarks/bench.py --only analytic``). ``analytic`` stays the readable reference the tests
compare this module against (the same solutions bit for bit, the same labels). Like that
module it returns, per distinct configuration, the one representative ``analytic`` defines:
each joint wrapped into [-pi, pi), then moved by one turn into the limits where the limits do
not contain [-pi, pi); a configuration with a joint that fits no such representative is
dropped.

Kernel conventions (:mod:`ikbench.kinematics.linalg_kernels`): ``@njit(cache=True)``, no
fastmath, writable C-contiguous float64 inputs (through :func:`linalg_kernels.kernel_array`),
one signature per kernel. ``geometry`` (6,) = [d1, a2, a3, d4, d5, d6] (m, :func:`ur_arrays`),
``lower``, ``upper`` (6,) rad the joint limits, a pose T (4, 4) (m). Solutions go to Q (8, 6)
rad, their branch codes to ``codes`` (8,) int64: 4 * right + 2 * down + flip
(:data:`BRANCH_LABELS` spells them as ``analytic`` does).
"""

from __future__ import annotations

import math
from functools import lru_cache

import numpy as np
from numba import njit

from ikbench.kinematics import analytic
from ikbench.kinematics.analytic import (
    AXIS_TOL,
    CLIP_TOL,
    DEDUP_TOL,
    LABEL_TOL,
    MERGE_TOL,
    WRIST_TOL,
)
from ikbench.kinematics.linalg_kernels import kernel_array

__all__ = [
    "BRANCH_LABELS",
    "MAX_SOLUTIONS",
    "ur_arrays",
    "ur_solutions",
    "ur_nearest",
    "branch_columns",
    "warm_up",
]

MAX_SOLUTIONS = 8  # 2 shoulders x 2 wrists x 2 elbows
BRANCH_LABELS = tuple(
    f"shoulder={s},elbow={e},wrist={w}"
    for s in ("left", "right")
    for e in ("up", "down")
    for w in ("noflip", "flip")
)  # index = branch code

_PI = math.pi
_TAU = 2.0 * math.pi
_STANDARD_TOP = math.pi - 1e-15  # analytic._check_structure's test of "standard" limits


@lru_cache(maxsize=64)
def ur_arrays(robot) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(geometry (6,) = [d1, a2, a3, d4, d5, d6] m, lower (6,), upper (6,) rad) of a UR-type
    robot as kernel arrays (memoised per robot object; do not modify). Raises
    :class:`ikbench.kinematics.analytic.NotAnalyticError` for any other arm."""
    g = analytic.ur_geometry(robot)
    geometry = kernel_array([g.d1, g.a2, g.a3, g.d4, g.d5, g.d6])
    return geometry, kernel_array(g.lower), kernel_array(g.upper)


# ---------------------------------------------------------------------------- angle helpers
@njit(cache=True, inline="always")
def _mod_tau(y):
    """Python's ``y % (2 pi)``, same bits, without the C library's fmod for 0 < |y| < 4 pi:
    fmod is exact, so on (0, 2 pi) it is y, on [2 pi, 4 pi) y - 2 pi (exact by Sterbenz's
    lemma), and on (-2 pi, 0) fmod gives y and Python's sign rule adds 2 pi, i.e. y + 2 pi
    rounded (y = +-0 and the rest: Python's modulo)."""
    if 0.0 < y < _TAU:
        return y
    if _TAU <= y < 2.0 * _TAU:
        return y - _TAU
    if -_TAU < y < 0.0:
        return y + _TAU
    return y % _TAU


@njit(cache=True, inline="always")
def _wrap(x):
    """x (rad) into [-pi, pi): :func:`ikbench.kinematics.angles.wrap_angles`, same bits."""
    w = _mod_tau(x + _PI) - _PI
    return -_PI if w >= _PI else w


@njit(cache=True, inline="always")
def _wrap_closed_top(x):
    """x (rad) into (-pi, pi] (the labels')."""
    return _PI - _mod_tau(_PI - x)


_SPLIT = 134217729.0  # 2**27 + 1, Veltkamp's splitting constant
_DBL_MIN = 2.2250738585072014e-308


@njit(cache=True, inline="always")
def _two_product(x, y):
    """(x * y, its exact rounding error) by Dekker's product (Veltkamp split; no overflow for
    |x|, |y| < 1)."""
    z = x * y
    tx, ty = _SPLIT * x, _SPLIT * y
    xh, yh = tx - (tx - x), ty - (ty - y)
    xl, yl = x - xh, y - yh
    return z, xh * yh - z + xh * yl + xl * yh + xl * yl


@njit(cache=True)
def py_hypot(x, y):
    """math.hypot(x, y) as CPython computes it (its ``vector_norm``: scaled, compensated,
    one differential correction), bit for bit where max(|x|, |y|) is not subnormal (there it
    is correctly rounded by scaling, CPython 3.11 rounds otherwise). Written out because numba's
    math.hypot calls the C library's hypot, which differs from CPython's in the last bit for
    ~0.5 % of arguments, and the closed form is to give the Python reference's numbers
    exactly."""
    x, y = abs(x), abs(y)
    if math.isinf(x) or math.isinf(y):
        return math.inf
    if math.isnan(x) or math.isnan(y):
        return math.nan
    top = max(x, y)
    if top == 0.0:
        return top
    unscale = 1.0
    if math.frexp(top)[1] < -1023:  # subnormal: ldexp(1, -e) would overflow; make it normal
        x, y, top, unscale = x / _DBL_MIN, y / _DBL_MIN, top / _DBL_MIN, _DBL_MIN
    scale = math.ldexp(1.0, -math.frexp(top)[1])
    csum, frac1, frac2 = 1.0, 0.0, 0.0
    for v in (x * scale, y * scale):
        hi, lo = _two_product(v, v)
        total = csum + hi
        frac2 += (csum - total) + hi
        csum = total
        frac1 += lo
    h = math.sqrt(csum - 1.0 + (frac1 + frac2))
    hi, lo = _two_product(-h, h)
    total = csum + hi
    frac2 += (csum - total) + hi
    csum = total
    frac1 += lo
    h += (csum - 1.0 + (frac1 + frac2)) / (2.0 * h)
    return unscale * (h / scale)


@njit(cache=True, inline="always")
def _acos_branches(c):
    """analytic._acos_branches as (how many: 0, 1 or 2, the first angle t); the second is -t."""
    ac = abs(c)
    if ac > 1.0 + CLIP_TOL:
        return 0, 0.0
    if ac >= 1.0 - MERGE_TOL:
        return 1, (0.0 if c > 0.0 else _PI)
    return 2, math.acos(c)


@njit(cache=True, inline="always")
def _standard_limits(lower, upper):
    """Whether every joint's limits contain [-pi, pi) (wrapping alone then fits them)."""
    for i in range(6):
        if not (lower[i] <= -_PI and upper[i] >= _STANDARD_TOP):
            return False
    return True


@njit(cache=True, inline="always")
def _into_limits(q, lower, upper, standard):
    """analytic._into_limits of q (6,) in place; False if some joint fits no representative."""
    for i in range(6):
        x = _wrap(q[i])
        if not standard:
            if x < lower[i]:
                x += _TAU
            elif x > upper[i]:
                x -= _TAU
            if not lower[i] <= x <= upper[i]:
                return False
        q[i] = x
    return True


_FAR = 1e-8  # rad: a joint difference this far from a whole turn keeps two rows distinct


@njit(cache=True, inline="always")
def _distinct(qa, qb):
    """Whether two (6,) rows are at least DEDUP_TOL apart in wrapped distance (the decision of
    :func:`_wrapped_distance`, exactly): a joint whose difference d has _FAR < |d| < 2 pi -
    _FAR alone puts them more than _FAR > DEDUP_TOL apart; otherwise the distance decides."""
    for i in range(6):
        d = abs(qa[i] - qb[i])
        if _FAR < d < _TAU - _FAR:
            return True
    return _wrapped_distance(qa, qb, True) >= DEDUP_TOL


@njit(cache=True, inline="always")
def _wrapped_distance(qa, qb, as_python):
    """The wrapped joint distance (rad) of two (6,) rows: sqrt of the sum of the squared per-joint
    differences wrapped into [-pi, pi), summed in joint order. With ``as_python`` the bits of
    analytic._wrapped_distance, whose ``w ** 2`` is the C library's pow(w, 2.0) (it differs
    from w * w in the last bit for ~0.1 % of w; LLVM turns a constant exponent into w * w, so
    the exponent 2.0 is made from the data, 2.0 + 0.0 * qa[0] for a finite qa[0]); else w * w
    (numpy's norm), faster."""
    two = 2.0 + 0.0 * qa[0]
    s = 0.0
    for i in range(6):
        w = _wrap(qa[i] - qb[i])
        s += w**two if as_python else w * w
    return math.sqrt(s)


@njit(cache=True)
def _branch_code(geometry, q):
    """The branch code of q (6,) rad (analytic._label)."""
    a2, a3, d5 = geometry[1], geometry[2], geometry[4]
    q2, q3 = q[1], q[2]
    q23 = q2 + q3
    h = a2 * math.cos(q2) + a3 * math.cos(q23) + d5 * math.sin(q23 + q[3])
    left = h >= -LABEL_TOL
    sigma = 1.0 if left else -1.0
    if a2 * a3 < 0.0:
        sigma = -sigma
    up = sigma * _wrap_closed_top(q3) <= 0.0
    noflip = _wrap_closed_top(q[4]) >= 0.0
    return (0 if left else 4) + (0 if up else 2) + (0 if noflip else 1)


# ---------------------------------------------------------------------------- the closed form
@njit(cache=True)
def _candidates(geometry, lower, upper, T, Q):
    """Every closed-form solution of T (4, 4) that fits the limits, into Q (8, 6) in
    analytic._solve's order (before de-duplication); returns how many."""
    d1, a2, a3, d4, d5, d6 = (geometry[0], geometry[1], geometry[2], geometry[3], geometry[4],
                              geometry[5])  # fmt: skip
    r00, r01, r02, px = T[0, 0], T[0, 1], T[0, 2], T[0, 3]
    r10, r11, r12, py = T[1, 0], T[1, 1], T[1, 2], T[1, 3]
    r20, r21, r22, pz = T[2, 0], T[2, 1], T[2, 2], T[2, 3]
    p5x, p5y, p5z = px - d6 * r02, py - d6 * r12, pz - d6 * r22
    two_a2a3 = 2.0 * a2 * a3
    reach0 = a2 * a2 + a3 * a3
    standard = _standard_limits(lower, upper)
    # step 2: q1 = base - phi for the shoulder branches phi (left first)
    r = py_hypot(p5x, p5y)
    if r <= AXIS_TOL:
        n_shoulders, base, phi1 = (1 if abs(d4) <= AXIS_TOL else 0), 0.0, 0.0
    else:
        base = math.atan2(p5y, p5x) + 0.5 * _PI
        n_shoulders, phi1 = _acos_branches(d4 / r)
    count = 0
    for s in range(n_shoulders):
        q1 = (base - phi1 if s == 0 else base + phi1) if r > AXIS_TOL else 0.0
        c1, s1 = math.cos(q1), math.sin(q1)
        c5 = s1 * r02 - c1 * r12  # step 3
        s5abs = py_hypot(c1 * r02 + s1 * r12, r22)
        singular = s5abs <= WRIST_TOL  # one wrist, q6 := 0
        if not singular:  # step 4
            t5 = math.atan2(s5abs, c5)
            zx6, zy6 = s1 * r00 - c1 * r10, s1 * r01 - c1 * r11
        for w in range(1 if singular else 2):
            if singular:
                q5, s5, q6 = math.atan2(0.0, c5), 0.0, 0.0
            elif w == 0:
                q5, s5, q6 = t5, s5abs, math.atan2(-zy6, zx6)
            else:
                q5, s5, q6 = -t5, -s5abs, math.atan2(zy6, -zx6)
            c6, s6 = math.cos(q6), math.sin(q6)
            x4x = c5 * (c6 * r00 - s6 * r01) - s5 * r02  # step 6
            x4y = c5 * (c6 * r10 - s6 * r11) - s5 * r12
            x4z = c5 * (c6 * r20 - s6 * r21) - s5 * r22
            q234 = math.atan2(x4z, c1 * x4x + s1 * x4y)
            o4x = p5x + d5 * (s6 * r00 + c6 * r01)  # step 5
            o4y = p5y + d5 * (s6 * r10 + c6 * r11)
            u = c1 * o4x + s1 * o4y
            v = p5z + d5 * (s6 * r20 + c6 * r21) - d1
            phi = math.atan2(v, u)
            n_elbows, t3 = _acos_branches((u * u + v * v - reach0) / two_a2a3)
            for e in range(n_elbows):
                q3 = t3 if e == 0 else -t3
                q2 = phi - math.atan2(a3 * math.sin(q3), a2 + a3 * math.cos(q3))
                row = Q[count]
                row[0], row[1], row[2] = q1, q2, q3
                row[3], row[4], row[5] = q234 - q2 - q3, q5, q6
                if _into_limits(row, lower, upper, standard):
                    count += 1
    return count


@njit(cache=True)
def _unique_solutions(geometry, lower, upper, T, Q):
    """The solutions of :func:`ur_solutions` into Q (8, 6) without their labels; how many."""
    k = _candidates(geometry, lower, upper, T, Q)
    unique = 0
    for i in range(k):
        distinct = True
        for j in range(unique):
            if not _distinct(Q[i], Q[j]):
                distinct = False
                break
        if distinct:
            if unique != i:
                Q[unique, :] = Q[i]
            unique += 1
    return unique


@njit(cache=True)
def ur_solutions(geometry, lower, upper, T, Q, codes):
    """All exact solutions of T (4, 4) within the limits (analytic.analytic_solutions: distinct
    to DEDUP_TOL, the first of a close pair kept) into Q (8, 6) rad and their branch codes into
    codes (8,); returns how many (0: unreachable). The pose is not checked here."""
    count = _unique_solutions(geometry, lower, upper, T, Q)
    for i in range(count):
        codes[i] = _branch_code(geometry, Q[i])
    return count


@njit(cache=True, inline="always")
def _nearest_row(Q, k, q, as_python):
    """(index, wrapped distance rad) of the first row of Q[:k] nearest to q (6,) (distance:
    :func:`_wrapped_distance` with ``as_python``); (-1, inf) if k = 0."""
    best, distance = -1, math.inf
    for i in range(k):
        d = _wrapped_distance(Q[i], q, as_python)
        if d < distance:
            best, distance = i, d
    return best, distance


@njit(cache=True)
def ur_nearest(geometry, lower, upper, T, q, q_out):
    """analytic.nearest_solution of T (4, 4) and q (6,) rad: the candidate nearest to q (all
    candidates in the limits, before de-duplication, the first of equals) into q_out (6,);
    returns (branch code, distance rad), (-1, inf) if T is unreachable, (-2, nan) if T or q
    holds a NaN or inf (nothing computed)."""
    for i in range(4):
        for j in range(4):
            if not math.isfinite(T[i, j]):
                return -2, math.nan
    for i in range(6):
        if not math.isfinite(q[i]):
            return -2, math.nan
    Q = np.empty((MAX_SOLUTIONS, 6))
    best, distance = _nearest_row(Q, _candidates(geometry, lower, upper, T, Q), q, True)
    if best < 0:
        return -1, distance
    q_out[:] = Q[best]
    return _branch_code(geometry, q_out), distance


def branch_columns(robot, T, q) -> tuple[str, float]:
    """The run tables' (branch, ik_distance_rad) columns of q (6,) rad for the pose T (4, 4):
    :func:`ikbench.kinematics.analytic.branch_columns` compiled (the same label, the distance to
    rounding); ("", NaN) when the arm has no closed form or T is unreachable. ValueError for
    a malformed T or q, as there."""
    try:
        geometry, lower, upper = ur_arrays(robot)
    except analytic.NotAnalyticError:
        return "", math.nan
    T = kernel_array(T)
    q = kernel_array(q)
    if T.shape != (4, 4) or q.shape != (6,):
        raise ValueError(f"branch columns need a (4, 4) pose and a (6,) q, got {T.shape} and "
                         f"{q.shape}")  # fmt: skip
    code, distance = ur_nearest(geometry, lower, upper, T, q, np.empty(6))
    if code == -2:
        raise ValueError("branch columns: the pose or q contains NaN or inf")
    return ("", math.nan) if code < 0 else (BRANCH_LABELS[code], float(distance))


def warm_up() -> None:
    """Compile (or load from the cache) this module's kernels outside any timing."""
    geometry = kernel_array([0.15, -0.24, -0.21, 0.11, 0.085, 0.08])
    lower, upper, T = np.full(6, -_PI), np.full(6, _PI), np.eye(4)
    ur_solutions(geometry, lower, upper, T, np.empty((MAX_SOLUTIONS, 6)),
                 np.empty(MAX_SOLUTIONS, dtype=np.int64))  # fmt: skip
    ur_nearest(geometry, lower, upper, T, np.zeros(6), np.empty(6))
