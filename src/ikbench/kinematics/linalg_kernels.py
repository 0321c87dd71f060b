"""Compiled (numba) linear algebra and residuals shared by every kinematics kernel.

What the chain kernels (:mod:`ikbench.kinematics.chain_kernels`), the DH fast path
(:mod:`ikbench.kinematics.dh_kernels`), the measure kernels, LM and the league's compiled peers
have in common: the kernels' array type (:func:`kernel_array`) and work buffer
(:func:`workspace_size`), the smallest singular value (pivoted MGS, then one-sided Jacobi:
:func:`sigma_min_rows_inplace`, :func:`sigma_min`), the Cholesky certificates that prove
sigma_min above or below a threshold without it, the pose residuals (squared errors, geodesic
angle) with the penalty and residual codes (``PENALTY_*``, ``RESIDUAL_*``), the per-row fitness
(:func:`row_fitness`, :func:`settled_barrier`) and LM's error vector (:func:`pose_error_vector`).
Flange poses T are (4, 4), Jacobians J (6, n), target positions (3,) m and row-major rotations
(9,); lengths in m, angles in rad.

All kernels are ``@njit(cache=True)``, without fastmath (bitwise-reproducible IEEE arithmetic)
and without ``parallel`` (the workflow runs one job per core).

Compilation cache. numba stores compiled kernels next to this file (``__pycache__``) or under
``$NUMBA_CACHE_DIR`` when that variable is set before numba is imported (use it when the package
directory is read-only, or to give each machine its own cache). Several processes may start at
once. What this relies on: (1) numba writes every index (.nbi) and data (.nbc) file to a
uuid-named temporary file and then ``os.replace``-s it, which is atomic on a POSIX file system,
so a reader sees either the old or the new complete file, and a data file missing behind an
index entry is a cache miss (recompile), not an error; (2) two processes that compile the same
signature write identical entries under the same name. The one unsafe interleaving, two
processes on a cold cache compiling DIFFERENT signatures of one function at the same moment
(both may pick data file number 1), is avoided by keeping every kernel at a single signature:
inputs go through :func:`kernel_array` (writable, C-contiguous float64; read-only arrays are a
distinct numba type) and internal calls never pass literals (LM's ``_Kinematics`` hands
``pose_error_jacobian`` writable copies of a Pose's target arrays). Call the warm-ups once (the
workflow's compile job does) before starting parallel jobs on a fresh cache.

What numba does not notice: a cached kernel is keyed by the content of the file that defines
it, and the compiled kernels it calls are compiled into it, so a kernel that calls one of
another file (a chain kernel calling this file's, the floor calling ``robot_arrays``) keeps the
old machine code of its callee when only the callee's file is edited. The workflow's code
digests do rerun the jobs; their kernels would come from the stale cache. After editing a
kernel that others call, delete the package's numba cache (``find src -name '*.nbi' -delete``,
or a fresh ``NUMBA_CACHE_DIR``) before running anything.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

__all__ = [
    "PENALTY_BARRIER",
    "PENALTY_NONE",
    "PENALTY_SMOOTH",
    "RESIDUAL_MATRIX",
    "RESIDUAL_PHYSICAL",
    "jacobi_scratch_size",
    "kernel_array",
    "population_fitness",
    "pose_error_vector",
    "row_fitness",
    "settled_barrier",
    "sigma_min",
    "sigma_min_rows_inplace",
    "warm_up",
    "workspace_size",
]

PENALTY_NONE = 0
PENALTY_BARRIER = 1
PENALTY_SMOOTH = 2
RESIDUAL_MATRIX = 0
RESIDUAL_PHYSICAL = 1

_MAX_SWEEPS = 40
_DBL_EPS = 2.220446049250313e-16
_SCRATCH = 51  # jacobi_scratch_size(6): at most 6 Jacobi vectors in the population kernel


def kernel_array(values, shape: tuple[int, ...] | None = None) -> np.ndarray:
    """A private, writable, C-contiguous float64 copy of ``values`` (optionally reshaped).

    numba compiles one signature per array type and read-only arrays (such as DHRobot's and
    Pose's) are a different type, so kernel inputs go through this to keep one signature.
    """
    arr = np.array(values, dtype=np.float64, order="C", copy=True)
    return arr if shape is None else arr.reshape(shape)


def kernel_input(values, shape: tuple[int, ...] | None = None) -> np.ndarray:
    """``values`` itself when it is a writable C-contiguous float64 array (of ``shape``), else
    :func:`kernel_array` of it: a kernel input copied only when its type would give the kernel a
    second signature (a caller's own buffers are passed without a copy)."""
    if (type(values) is np.ndarray and values.dtype == np.float64 and values.flags.c_contiguous
            and values.flags.writeable and (shape is None or values.shape == shape)):  # fmt: skip
        return values
    return kernel_array(values, shape)


def workspace_size(n: int) -> int:
    """Length of the flat float64 ``work`` buffer :func:`evaluate_population` needs for n joints."""
    return 16 + 6 * n + 36 + _SCRATCH + 36


@njit(cache=True)
def _split_work(work, n):
    """Views T (4, 4), J (6, n), W (36,), scratch (51,), G (6, 6) into ``work``."""
    if work.shape[0] < 16 + 6 * n + 36 + _SCRATCH + 36:
        raise ValueError("work buffer too small: use linalg_kernels.workspace_size(n)")
    T = work[:16].reshape((4, 4))
    start = 16
    J = work[start : start + 6 * n].reshape((6, n))
    start += 6 * n
    W = work[start : start + 36]
    start += 36
    scratch = work[start : start + _SCRATCH]
    G = work[start + _SCRATCH : start + _SCRATCH + 36].reshape((6, 6))
    return T, J, W, scratch, G


# --------------------------------------------------------------------------- frames
@njit(cache=True, inline="always")
def plane_rotation(c, s, u0, u1, u2, v0, v1, v2):
    """(u', v') = (c u + s v, c v - s u), each (3,) as three floats: two axes of a frame turned
    by the angle whose cosine and sine are c, s about the third (for R Rz: u = x, v = y; for
    R Rx: u = y, v = z; for R Ry: u = z, v = x). The rotation step of the DH and chain FK."""
    return (c * u0 + s * v0, c * u1 + s * v1, c * u2 + s * v2,
            c * v0 - s * u0, c * v1 - s * u1, c * v2 - s * u2)  # fmt: skip


@njit(cache=True, inline="always")
def record_joint(J, k, p0, p1, p2, w0, w1, w2):
    """J[:, k] = [o; w]: joint k's origin o and world axis w, recorded during the FK (the cross
    product of a revolute column follows once the tip is known: :func:`revolute_column`)."""
    J[0, k] = p0
    J[1, k] = p1
    J[2, k] = p2
    J[3, k] = w0
    J[4, k] = w1
    J[5, k] = w2


@njit(cache=True, inline="always")
def store_pose(T, x0, x1, x2, y0, y1, y2, z0, z1, z2, p0, p1, p2):
    """T (4, 4) = [[x y z p]; [0 0 0 1]]: the last step of the DH and the chain FK."""
    T[0, 0], T[1, 0], T[2, 0], T[3, 0] = x0, x1, x2, 0.0
    T[0, 1], T[1, 1], T[2, 1], T[3, 1] = y0, y1, y2, 0.0
    T[0, 2], T[1, 2], T[2, 2], T[3, 2] = z0, z1, z2, 0.0
    T[0, 3], T[1, 3], T[2, 3], T[3, 3] = p0, p1, p2, 1.0


@njit(cache=True, inline="always")
def revolute_column(J, k, p0, p1, p2):
    """Column k of the geometric Jacobian J (6, n) of a revolute joint, from the joint's origin
    o (J[0:3, k]) and world axis w (J[3:6, k]) recorded during the FK and the tip p:
    J[0:3, k] = w x (p - o)."""
    r0, r1, r2 = p0 - J[0, k], p1 - J[1, k], p2 - J[2, k]
    w0, w1, w2 = J[3, k], J[4, k], J[5, k]
    J[0, k] = w1 * r2 - w2 * r1
    J[1, k] = w2 * r0 - w0 * r2
    J[2, k] = w0 * r1 - w1 * r0


# --------------------------------------------------------------------------- singular values
def jacobi_scratch_size(m: int) -> int:
    """Length of the float64 scratch :func:`sigma_min_rows_inplace` needs for m rows."""
    return m * m + m + 3 * ((m + 1) // 2)


@njit(cache=True, inline="always")
def _pair(r, k, players):
    """Pair k of round r of the circle-method round robin over ``players`` (even): (i < j)."""
    if k == 0:
        return r, players - 1
    i = r + k
    j = r - k
    if i >= players - 1:
        i -= players - 1
    if j < 0:
        j += players - 1
    return min(i, j), max(i, j)


@njit(cache=True)
def _row_norms2(V, norms2):
    """norms2[i] = ||V[i]||^2 for every row of V."""
    for i in range(V.shape[0]):
        acc = 0.0
        for k in range(V.shape[1]):
            acc += V[i, k] * V[i, k]
        norms2[i] = acc


@njit(cache=True)
def _triangularise_rows(V, R, norms2):
    """Pivoted modified Gram-Schmidt: V (m, L) = R^T Q with R (m, m) upper triangular.

    Row k of R holds the coefficients of the k-th orthonormal direction (rows picked by largest
    remaining norm), so sigma(V) = sigma(R). This is QR with column pivoting of J = V^T, the
    preconditioner that makes one-sided Jacobi on the rows of R converge in fewer sweeps; the R
    of MGS is backward stable (Bjorck). V is overwritten by Q; norms2 (m,) is scratch.
    """
    m, L = V.shape
    _row_norms2(V, norms2)
    for i in range(m):
        for j in range(m):
            R[i, j] = 0.0
    for k in range(m):
        p = k
        for i in range(k + 1, m):
            if norms2[i] > norms2[p]:
                p = i
        if p != k:  # swapping vectors = permuting columns of J: singular values unchanged
            for c in range(L):
                V[k, c], V[p, c] = V[p, c], V[k, c]
            for i in range(k):
                R[i, k], R[i, p] = R[i, p], R[i, k]
            norms2[k], norms2[p] = norms2[p], norms2[k]
        acc = 0.0
        for c in range(L):
            acc += V[k, c] * V[k, c]
        rkk = math.sqrt(acc)
        R[k, k] = rkk
        if rkk == 0.0:
            continue
        inverse = 1.0 / rkk
        for c in range(L):
            V[k, c] *= inverse
        for i in range(k + 1, m):
            r = 0.0
            for c in range(L):
                r += V[k, c] * V[i, c]
            R[k, i] = r
            for c in range(L):
                V[i, c] -= r * V[k, c]
            norms2[i] -= r * r


@njit(cache=True, inline="always")
def _rotation(alpha, beta, gamma):
    """(c, s) of the Hestenes rotation v_i <- c v_i - s v_j, v_j <- s v_i + c v_j that makes
    rows with squared norms alpha, beta and inner product gamma != 0 orthogonal.

    t = s / c is the smaller root of t^2 + 2 zeta t - 1 = 0, zeta = (beta - alpha) / (2 gamma),
    written without zeta as t = sign(tau) g / u, u = |tau| + hypot(tau, g), tau = beta - alpha,
    g = 2 gamma; then c = u / hypot(u, g): two square roots and one division.
    """
    tau = beta - alpha
    g = 2.0 * gamma
    u = abs(tau) + math.sqrt(tau * tau + g * g)
    inverse = 1.0 / math.sqrt(u * u + g * g)
    return u * inverse, (g if tau >= 0.0 else -g) * inverse


@njit(cache=True)
def _jacobi_rows(V, norms2, pairs):
    """One-sided Jacobi on the rows of V (m, L) until every |<v_i, v_j>| <= L eps ||v_i|| ||v_j||.

    Round-robin ("parallel") ordering: each round rotates disjoint pairs in three phases (all
    inner products, all angles, all updates), so the CPU overlaps their sqrt/div latencies;
    pairs (>= players // 2, 3) holds (gamma, c, s), c == 0 meaning "not rotated". Exact squared
    norms are recomputed every sweep (the running updates only steer the angles) and are left
    in norms2 (m,).
    """
    m, L = V.shape
    players = m + (m % 2)
    half = players // 2
    tol2 = (L * _DBL_EPS) ** 2
    for _ in range(_MAX_SWEEPS):
        _row_norms2(V, norms2)
        rotated = False
        for r in range(players - 1):
            for k in range(half):
                i, j = _pair(r, k, players)
                gamma = 0.0
                if j < m:  # j == m is the dummy player when m is odd
                    for col in range(L):
                        gamma += V[i, col] * V[j, col]
                pairs[k, 0] = gamma
            for k in range(half):
                i, j = _pair(r, k, players)
                pairs[k, 1] = 0.0
                if j >= m:
                    continue
                gamma = pairs[k, 0]
                alpha = norms2[i]
                beta = norms2[j]
                if gamma * gamma <= tol2 * alpha * beta:
                    continue
                c, s = _rotation(alpha, beta, gamma)
                pairs[k, 1] = c
                pairs[k, 2] = s
                cross = 2.0 * c * s * gamma
                norms2[i] = c * c * alpha - cross + s * s * beta
                norms2[j] = s * s * alpha + cross + c * c * beta
                rotated = True
            for k in range(half):
                c = pairs[k, 1]
                if c == 0.0:
                    continue
                s = pairs[k, 2]
                i, j = _pair(r, k, players)
                for col in range(L):
                    vi = V[i, col]
                    vj = V[j, col]
                    V[i, col] = c * vi - s * vj
                    V[j, col] = s * vi + c * vj
        if not rotated:
            break
    _row_norms2(V, norms2)


@njit(cache=True)
def _max_abs(V):
    largest = 0.0
    for i in range(V.shape[0]):
        for k in range(V.shape[1]):
            largest = max(largest, abs(V[i, k]))
    return largest


@njit(cache=True)
def sigma_min_rows_inplace(V, scratch):
    """Smallest singular value of V (m, L), m <= L: pivoted MGS to a triangular R, then
    one-sided (Hestenes) Jacobi on the rows of R (their final norms are the singular values).

    V is overwritten; scratch is float64 of length >= jacobi_scratch_size(m). Absolute error:
    a few eps * ||V|| (like LAPACK). Entries far from 1 are rescaled first (no over/underflow).
    """
    m = V.shape[0]
    R = scratch[: m * m].reshape((m, m))
    norms2 = scratch[m * m : m * m + m]
    pairs = scratch[m * m + m : m * m + m + 3 * ((m + 1) // 2)].reshape(((m + 1) // 2, 3))
    largest = _max_abs(V)
    if largest == 0.0:
        return 0.0
    scale = 1.0 if 1e-60 < largest < 1e60 else largest
    if scale != 1.0:
        for i in range(m):
            for k in range(V.shape[1]):
                V[i, k] /= scale
    _triangularise_rows(V, R, norms2)
    _jacobi_rows(R, norms2, pairs)
    smallest = np.inf
    for i in range(m):
        smallest = min(smallest, norms2[i])
    return scale * math.sqrt(smallest)


@njit(cache=True)
def _jacobi_vectors(J, W):
    """The min(n, 6) vectors (rows) whose Gram matrix is the smaller of J^T J and J J^T.

    J (6, n): for n > 6 its rows are used in place; for n <= 6 its columns are copied into the
    rows of W (>= 6 n,) viewed as (n, 6).
    """
    n = J.shape[1]
    if n > 6:
        return J
    V = W[: 6 * n].reshape((n, 6))
    for k in range(n):
        for i in range(6):
            V[k, i] = J[i, k]
    return V


@njit(cache=True)
def _gram_lower(J, G):
    """Lower triangle of the smaller Gram matrix of J (6, n) into G: J^T J (n <= 6) or J J^T.

    Returns (m, L, trace): the Gram order m = min(n, 6), the vector length L = max(n, 6) and
    the trace (= ||J||_F^2).
    """
    rows, cols = J.shape
    if cols <= rows:
        return cols, rows, _lower_gram(J, G)
    return rows, cols, _lower_gram(J.T, G)


@njit(cache=True)
def _lower_gram(A, G):
    """Lower triangle of A^T A (A (L, m)) into G[:m, :m]; returns its trace."""
    return _gram_into(A, G, A.shape[1], A.shape[0])


@njit(cache=True, inline="always")
def _gram_into(A, G, m, L):
    """:func:`_lower_gram` for A (L, m) with m and L given (literals in the 6 x 6 case, so
    that the loops are unrolled and the 21 sums kept in registers)."""
    trace = 0.0
    for i in range(m):
        for j in range(i + 1):
            acc = 0.0
            for k in range(L):
                acc += A[k, i] * A[k, j]
            G[i, j] = acc
        trace += G[i, i]
    return trace


@njit(cache=True)
def _sigma_min_exceeds(J, G, threshold):
    """True only if sigma_min(J) > threshold is certain (J (6, n); G (6, 6) scratch).

    Cholesky of the Gram matrix minus (threshold^2 + margin) I, margin = 4 (m + 1)(m + L) eps
    tr(Gram), which bounds the rounding errors of forming the Gram matrix and of factorising it
    (so success proves lambda_min > threshold^2, i.e. sigma_min > threshold). False means "not
    proven" (sigma_min <= threshold within about 1e-12 relative): compute sigma_min instead.
    """
    if J.shape[0] == 6 and J.shape[1] == 6:  # six joints: the same steps with literal sizes
        return _cholesky_certifies(G, 6, 6, _gram_into(J, G, 6, 6), threshold)
    m, L, trace = _gram_lower(J, G)
    return _cholesky_certifies(G, m, L, trace, threshold)


@njit(cache=True, inline="always")
def _cholesky_certifies(G, m, L, trace, threshold):
    """The Cholesky test of :func:`_sigma_min_exceeds` on the Gram matrix in G[:m, :m]."""
    shift = threshold * threshold + 4.0 * (m + 1) * (m + L) * _DBL_EPS * trace
    for j in range(m):
        pivot = G[j, j] - shift
        for k in range(j):
            pivot -= G[j, k] * G[j, k]
        if not pivot > 0.0:
            return False
        inverse_root = 1.0 / math.sqrt(pivot)
        for i in range(j + 1, m):
            acc = G[i, j]
            for k in range(j):
                acc -= G[i, k] * G[j, k]
            G[i, j] = acc * inverse_root
    return True


@njit(cache=True)
def _sigma_min_below_certain(J, G, w, threshold):
    """True only if a Jacobi sigma_min of J (6, n), n <= 6, is certain to be < threshold, by a
    vector v with ||J v|| <= (threshold / 2) ||v|| (so sigma_min <= threshold / 2); G (6, 6) and
    w (>= 6,) scratch. False means "not proven" (compute sigma_min instead).

    v comes from the breakdown of the Cholesky factorisation of J^T J - (threshold / 2)^2 I at
    column j: v = [-L^-T l; 1; 0] (L the factor so far, l row j of it), for which v^T (J^T J -
    s I) v is the non-positive pivot; but nothing rests on that: the bound is checked directly
    on J v, with the rounding error of J v (16 u sum |J| |v|) and the Jacobi SVD's own absolute
    error (taken as 1000 u ||J||_F, :func:`sigma_min_rows_inplace` gives a few u ||J||) each
    required below threshold / 4. Exactly singular candidates (sigma_min ~ 1e-17, most of the
    rows the barrier's certificate cannot settle) are settled this way, without the SVD.
    """
    rows, n = J.shape
    if n > rows:
        return False
    trace = _lower_gram(J, G)
    quarter = 0.25 * threshold
    if not 1000.0 * _DBL_EPS * math.sqrt(trace) <= quarter:
        return False
    shift = 4.0 * quarter * quarter
    broken = -1
    # The factorisation of _cholesky_certifies, but kept apart: this one stores the pivots'
    # roots (its solve below needs them) and divides by them where that one multiplies by the
    # inverse root, so one shared loop would change the bits of one certificate or the other.
    for j in range(n):
        pivot = G[j, j] - shift
        for k in range(j):
            pivot -= G[j, k] * G[j, k]
        if not pivot > 0.0:
            broken = j
            break
        root = math.sqrt(pivot)
        G[j, j] = root
        for i in range(j + 1, n):
            acc = G[i, j]
            for k in range(j):
                acc -= G[i, k] * G[j, k]
            G[i, j] = acc / root
    if broken < 0:
        return False
    j = broken
    for k in range(j - 1, -1, -1):  # L^T w = l: v = [-w; 1]
        acc = G[j, k]
        for i in range(k + 1, j):
            acc -= G[i, k] * w[i]
        w[k] = acc / G[k, k]
    vv = 1.0
    for k in range(j):
        vv += w[k] * w[k]
    rr = 0.0
    aa = 0.0
    for i in range(rows):
        r = J[i, j]
        a = abs(J[i, j])
        for k in range(j):
            r -= J[i, k] * w[k]
            a += abs(J[i, k] * w[k])
        rr += r * r
        aa += a * a
    if not (math.isfinite(rr) and math.isfinite(aa) and math.isfinite(vv)):
        return False
    norm_v = math.sqrt(vv)
    return math.sqrt(rr) <= 2.0 * quarter * norm_v and 16.0 * _DBL_EPS * math.sqrt(aa) <= (
        quarter * norm_v
    )


@njit(cache=True)
def _sigma_min_copy(J):
    rows, cols = J.shape
    V = J.T.copy() if cols <= rows else J.copy()  # always a private C-contiguous copy
    m = V.shape[0]
    return sigma_min_rows_inplace(V, np.empty(m * m + m + 3 * ((m + 1) // 2)))


def sigma_min(J) -> float:
    """Smallest singular value of a (6, n) Jacobian (any n; copies J, not for the hot path)."""
    J = np.ascontiguousarray(J, dtype=np.float64)
    if J.ndim != 2:
        raise ValueError(f"sigma_min expects a 2-D matrix, got shape {J.shape}")
    return float(_sigma_min_copy(J))


# --------------------------------------------------------------------------- residuals
@njit(cache=True, inline="always")
def _squared_errors(T, p_target, R_target):
    """(||e_p||^2, ||e_R||^2) of flange T (4, 4) vs the target (p_target (3,), R_target (9,))."""
    ep2 = 0.0
    for i in range(3):
        e = p_target[i] - T[i, 3]
        ep2 += e * e
    eR2 = 0.0
    for i in range(3):
        for j in range(3):
            e = R_target[3 * i + j] - T[i, j]
            eR2 += e * e
    return ep2, eR2


@njit(cache=True, inline="always")
def _geodesic_angle(T, R_target):
    """Geodesic angle (rad) between R_d (R_target (9,)) and the rotation of T (4, 4): the angle
    of M = R_d^T R is atan2(||vee(M - M^T)|| / 2, (tr M - 1) / 2)."""
    trace = 0.0
    for i in range(3):
        for j in range(3):
            trace += R_target[3 * i + j] * T[i, j]
    m21 = m12 = m02 = m20 = m10 = m01 = 0.0
    for k in range(3):
        m21 += R_target[3 * k + 2] * T[k, 1]
        m12 += R_target[3 * k + 1] * T[k, 2]
        m02 += R_target[3 * k + 0] * T[k, 2]
        m20 += R_target[3 * k + 2] * T[k, 0]
        m10 += R_target[3 * k + 1] * T[k, 0]
        m01 += R_target[3 * k + 0] * T[k, 1]
    sin_part = 0.5 * math.sqrt((m21 - m12) ** 2 + (m02 - m20) ** 2 + (m10 - m01) ** 2)
    return math.atan2(sin_part, 0.5 * (trace - 1.0))


@njit(cache=True)
def _pose_residuals(T, p_target, R_target):
    """(||e_p||^2, ||e_R||^2, geodesic angle in rad) of flange T (4, 4) vs the target."""
    ep2, eR2 = _squared_errors(T, p_target, R_target)
    return ep2, eR2, _geodesic_angle(T, R_target)


@njit(cache=True)
def _penalty(J, W, scratch, G, penalty_code, eta, eps):
    """Penalty of the Jacobian J (6, n) (W, scratch, G: work views).

    Barrier: a Cholesky certificate proves sigma_min > eps cheaply in the common case; only
    when it cannot, sigma_min is computed (Jacobi) and compared with eps.
    """
    if penalty_code == PENALTY_BARRIER:
        if _sigma_min_exceeds(J, G, eps):
            return 0.0
        return eta if sigma_min_rows_inplace(_jacobi_vectors(J, W), scratch) < eps else 0.0
    if penalty_code == PENALTY_SMOOTH:
        return eta / (sigma_min_rows_inplace(_jacobi_vectors(J, W), scratch) + eps)
    return 0.0


@njit(cache=True, inline="always")
def _residual(T, p_target, R_target, residual_code, length_scale):
    """(residual, f_pose) of flange pose T (4, 4): the matrix residual ||e_p||^2 + ||e_R||^2
    or the physical ||e_p||^2 + (length_scale angle)^2 (the angle's atan2 only for this one),
    and f_pose = sqrt(||e_p||^2 + ||e_R||^2)."""
    ep2, eR2 = _squared_errors(T, p_target, R_target)
    if residual_code == RESIDUAL_PHYSICAL:
        residual = ep2 + (length_scale * _geodesic_angle(T, R_target)) ** 2
    else:
        residual = ep2 + eR2
    return residual, math.sqrt(ep2 + eR2)


@njit(cache=True, inline="always")
def row_fitness(T, J, W, scratch, G, p_target, R_target, penalty_code, eta, eps, residual_code,
                length_scale, need_jacobian):  # fmt: skip
    """(search fitness, f_pose) of one candidate from its flange pose T (4, 4) and Jacobian J
    (6, n) (read only when ``need_jacobian``; W, scratch, G: the penalty's scratch): the
    residual (matrix ||e_p||^2 + ||e_R||^2, or physical ||e_p||^2 + (length_scale angle)^2)
    plus the penalty, and sqrt(||e_p||^2 + ||e_R||^2). The per-row step of the chain
    population kernel and of the DH kernel's smooth penalty."""
    fitness, f_pose = _residual(T, p_target, R_target, residual_code, length_scale)
    if need_jacobian:
        fitness += _penalty(J, W, scratch, G, penalty_code, eta, eps)
    return fitness, f_pose


@njit(cache=True)
def settled_barrier(J, G, W, scratch, eta, eps):
    """The barrier penalty (eta or 0.0) of a Jacobian J (6, n) whose Cholesky certificate
    failed: eta where sigma_min (Jacobi) < eps, as :func:`row_fitness` decides; a J proven far
    below eps (:func:`_sigma_min_below_certain`) gets eta without the SVD (the same outcome).
    The second pass of both population kernels (DH and chain)."""
    if _sigma_min_below_certain(J, G, W, eps):
        return eta
    return eta if sigma_min_rows_inplace(_jacobi_vectors(J, W), scratch) < eps else 0.0


@njit(cache=True)
def _check_rows(pop, p_target, R_target, fitness_out, f_pose_out):
    """The population kernels' checks that do not depend on the robot: target and output
    shapes, finite joint values."""
    if p_target.shape[0] != 3 or R_target.shape[0] != 9:
        raise ValueError("p_target must have shape (3,) and R_target (9,)")
    if fitness_out.shape[0] != pop.shape[0] or f_pose_out.shape[0] != pop.shape[0]:
        raise ValueError("fitness_out and f_pose_out must have shape (N,)")
    for r in range(pop.shape[0]):
        for k in range(pop.shape[1]):
            if not math.isfinite(pop[r, k]):
                raise ValueError("population contains NaN or inf joint values")


@njit(cache=True, inline="always")
def population_fitness(frames, pop, c0, c1, c2, c3, p_target, R_target, penalty_code, eta, eps,
                       residual_code, length_scale, fitness_out, f_pose_out, work):  # fmt: skip
    """The population loop of the DH and the chain kernels (arguments: theirs, after the FK
    ``frames(q, c0, c1, c2, c3, T, J, want_jacobian)`` of their four robot arrays): fitness_out
    (N,) and f_pose_out (N,) of every row of pop (N, n), every bit that of the row-by-row
    :func:`row_fitness`. Inlined into both (numba IR), so each compiles its own FK into the loop
    and keeps its single signature."""
    _check_rows(pop, p_target, R_target, fitness_out, f_pose_out)
    T, J, W, scratch, G = _split_work(work, pop.shape[1])
    if penalty_code == PENALTY_SMOOTH:  # sigma_min of every row
        for r in range(pop.shape[0]):
            frames(pop[r], c0, c1, c2, c3, T, J, True)
            fitness_out[r], f_pose_out[r] = row_fitness(T, J, W, scratch, G, p_target, R_target,
                                                        penalty_code, eta, eps, residual_code,
                                                        length_scale, True)  # fmt: skip
        return
    # Barrier (or none): the loop keeps only the Cholesky certificate; a row it cannot settle
    # is marked by a negative f_pose (f_pose >= 0, -0.0 included) and settled after the loop,
    # keeping the rare Jacobi SVD out of the hot loop. A settled row's fitness is the residual
    # (+ 0.0 would not change it: the residual is >= +0.0), an unsettled one gets + eta or
    # + 0.0 there, so every bit equals the row-by-row row_fitness.
    barrier = penalty_code == PENALTY_BARRIER
    unsettled = False
    for r in range(pop.shape[0]):
        frames(pop[r], c0, c1, c2, c3, T, J, barrier)
        fitness, f_pose = _residual(T, p_target, R_target, residual_code, length_scale)
        if barrier and not _sigma_min_exceeds(J, G, eps):
            f_pose = -f_pose
            unsettled = True
        fitness_out[r] = fitness
        f_pose_out[r] = f_pose
    if unsettled:  # unmark f_pose, recompute J (the same bits), add the settled barrier
        for r in range(pop.shape[0]):
            if math.copysign(1.0, f_pose_out[r]) < 0.0:
                f_pose_out[r] = -f_pose_out[r]
                frames(pop[r], c0, c1, c2, c3, T, J, True)
                fitness_out[r] += settled_barrier(J, G, W, scratch, eta, eps)


@njit(cache=True, inline="always")
def pose_error_vector(T, p_target, R_target, e):
    """e (6,) = [e_p; e_o] of flange pose T (4, 4) against the target (eq. 14): e_p = p_d - p
    in m, e_o = 0.5 (n x n_d + s x s_d + a x a_d). The one error step of the DH and the chain
    LM kernels."""
    for i in range(3):
        e[i] = p_target[i] - T[i, 3]
        e[3 + i] = 0.0
    for j in range(3):  # column j of R(q) crossed with column j of R_d
        c0, c1, c2 = T[0, j], T[1, j], T[2, j]
        d0, d1, d2 = R_target[j], R_target[3 + j], R_target[6 + j]
        e[3] += 0.5 * (c1 * d2 - c2 * d1)
        e[4] += 0.5 * (c2 * d0 - c0 * d2)
        e[5] += 0.5 * (c0 * d1 - c1 * d0)


# --------------------------------------------------------------------------- warm-up
def warm_up_population(kernel, pop, robot_arrays) -> None:
    """Compile (or load) a population kernel (DH or chain) for its one signature, calling it on
    pop (N, n) with its four robot arrays under every penalty and residual code."""
    p_target, R_target = np.zeros(3), np.eye(3).ravel()
    N = pop.shape[0]
    fitness, f_pose, work = np.empty(N), np.empty(N), np.empty(workspace_size(pop.shape[1]))
    for penalty in (PENALTY_NONE, PENALTY_BARRIER, PENALTY_SMOOTH):
        for residual in (RESIDUAL_MATRIX, RESIDUAL_PHYSICAL):
            kernel(pop, *robot_arrays, p_target, R_target, penalty, 1000.0, 1e-4, residual, 0.25,
                   fitness, f_pose, work)  # fmt: skip


def warm_up() -> None:
    """Compile (or load from the cache) the kernels Python calls directly (:func:`sigma_min`);
    the others compile inside their callers."""
    sigma_min(np.random.default_rng(0).uniform(-1.0, 1.0, (6, 6)))
