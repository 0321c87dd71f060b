"""Closed-form inverse kinematics of Universal-Robots-type arms (ground truth for the benchmark).

The arm must have the UR structure in standard DH (checked by :func:`ur_geometry`)::

    alpha = [pi/2, 0, 0, pi/2, -pi/2, 0],  a = [0, a2, a3, 0, 0, 0],  d = [d1, 0, 0, d4, d5, d6]

which every UR model (UR3, UR5, UR10, e-series) shares; only a2, a3, d1, d4, d5, d6 differ.
Lengths in m, angles in rad. Frames follow :mod:`ikbench.kinematics.robot`: x_k, y_k, z_k and o_k
are the axes and origin of frame k in the base frame, T = T_06 is the flange pose.

Derivation (written from the geometry; every step is used literally in :func:`_solve`):

1. Wrist centre. z5 = z6 and o6 = o5 + d6 z6, so p5 = o5 = p - d6 z6.
2. Shoulder q1. Joints 2-4 rotate about z1 = (sin q1, -cos q1, 0), and o5 lies d4 along z1 from
   the plane through the base axis spanned by x1 = (cos q1, sin q1, 0) and z0, hence
   z1 . p5 = d4, i.e. r sin(q1 - psi) = d4 with r = |p5_xy|, psi = atan2(p5y, p5x):
   q1 = psi + pi/2 + s * acos(d4 / r), s = -1 / +1. No solution if r < |d4|.
3. Wrist q5. y4 = z1 and z6 = -sin q5 x4 + cos q5 y4 with x4 _|_ z1, hence
   cos q5 = z1 . z6 and |sin q5| = |z6 - (z1 . z6) z1| = hypot(x1 . z6, z6z);
   q5 = +/- atan2(|sin q5|, cos q5) (atan2 rather than acos: accurate near q5 = 0, pi).
4. Flange q6. z1 . x6 = sin q5 cos q6 and z1 . y6 = -sin q5 sin q6, hence
   q6 = atan2(-(z1 . y6) / sin q5, (z1 . x6) / sin q5).
5. Planar 2R. y5 = sin q6 x6 + cos q6 y6 = -z4, so o4 = p5 + d5 y5; in frame 1 the point o4 is
   (u, v) = (x1 . o4, o4z - d1) = (a2 cos q2 + a3 cos q23, a2 sin q2 + a3 sin q23), hence
   cos q3 = (u^2 + v^2 - a2^2 - a3^2) / (2 a2 a3), q3 = +/- acos(cos q3),
   q2 = atan2(v, u) - atan2(a3 sin q3, a2 + a3 cos q3).
6. q4. x4 = cos q5 x5 - sin q5 z6 with x5 = cos q6 x6 - sin q6 y6 lies in the arm plane at the
   angle q234 = q2 + q3 + q4 = atan2(x4z, x1 . x4) from x1, hence q4 = q234 - q2 - q3.

Degenerate cases (all deterministic):

* Unreachable: d4 / r > 1 + CLIP_TOL (wrist centre inside the cylinder of radius |d4| about the
  base axis) or |cos q3| > 1 + CLIP_TOL (wrist centre out of the elbow's reach or too close):
  that branch does not exist; no branch at all -> empty list (see :func:`is_reachable`).
* acos arguments in (1, 1 + CLIP_TOL] are clipped to +-1 (rounding, not a new solution).
* Shoulder singularity (projected wrist centre p5 - d4 z1 on the base axis: d4 / r = +-1
  within MERGE_TOL): the two shoulder branches coincide, one q1 = psi + pi/2 (or psi - pi/2 for
  d4 < 0) is returned. If the wrist centre itself is on the base axis (r <= AXIS_TOL, reachable
  only when |d4| <= AXIS_TOL, i.e. not for a real UR) q1 is free: q1 = 0 is picked.
* Fully stretched / folded elbow (|cos q3| within MERGE_TOL of 1, i.e. the position of o4
  moves by < ~1e-12 m when it is snapped): the two elbow branches coincide, one solution with
  q3 = 0 (stretched) or pi (folded) is returned.
* Wrist singularity (|sin q5| <= WRIST_TOL, q5 = 0 or pi): joints 4 and 6 are parallel and only
  q4 +- q6 is determined; q6 = 0 is picked, q4 absorbs the rest, the two wrist branches
  coincide and one q5 (0 or pi) is returned.
* Solutions whose wrapped joint distance is below DEDUP_TOL are merged (the first is kept).

Branch labels: "shoulder=<left|right>,elbow=<up|down>,wrist=<noflip|flip>", a function of the
configuration q alone (:func:`branch_of`), so every solution's label equals branch_of(its q):

* shoulder: sign of h = x1 . p5 = a2 cos q2 + a3 cos q23 + d5 sin q234 (the wrist centre's
  coordinate along x1 = (cos q1, sin q1, 0)). "left" if h >= -LABEL_TOL (includes the tie),
  "right" otherwise. In step 2, s = -1 gives h = +sqrt(r^2 - d4^2) (left), s = +1 gives
  h = -sqrt(r^2 - d4^2) (right). For d4 > 0 (all URs) "left" means: seen from above, looking
  from the base towards the wrist centre, the arm plane lies to the left of the wrist centre.
* elbow: "up" if sigma * sign(a2 a3) * q3 <= 0, "down" otherwise, with sigma = +1 for
  shoulder=left, -1 for right, and q3 wrapped into (-pi, pi]. When the wrist centre is in
  front of the shoulder in the arm plane this puts the elbow above the shoulder-wrist line (the
  config home [0, -90, -90, -90, 90, 0] deg is shoulder=left, elbow=up).
* wrist: "noflip" if q5 wrapped into (-pi, pi] lies in [0, pi] (sin q5 >= 0), "flip" otherwise.

Generic poses have 8 solutions with 8 distinct labels; solutions are returned in the order
shoulder (left, right) x wrist (noflip, flip) x elbow (q3 >= 0 first).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ikbench.kinematics.angles import wrap_angles
from ikbench.kinematics.robot import DHRobot

__all__ = [
    "AnalyticSolution",
    "NotAnalyticError",
    "URGeometry",
    "analytic_solutions",
    "branch_columns",
    "branch_if_any",
    "branch_of",
    "is_reachable",
    "nearest_branch",
    "nearest_solution",
    "ur_geometry",
]

STRUCTURE_TOL = 1e-9  # |alpha_i - UR alpha_i| and |zero DH entries| (rad, m)
CLIP_TOL = 1e-9  # acos arguments up to 1 + CLIP_TOL are rounding, beyond: no branch
MERGE_TOL = 1e-12  # 1 - |acos argument| below this: the +- branches coincide
WRIST_TOL = 1e-12  # |sin q5| below this: wrist singular, q6 := 0
AXIS_TOL = 1e-12  # m, wrist centre this close to the base axis: q1 free
DEDUP_TOL = 1e-9  # rad, wrapped joint distance below which two solutions are one
LABEL_TOL = 1e-10  # m, |x1 . p5| below this counts as the shoulder tie (label "left")

_PI = math.pi
_TAU = 2.0 * math.pi
_UR_ALPHA = (0.5 * _PI, 0.0, 0.0, 0.5 * _PI, -0.5 * _PI, 0.0)


class NotAnalyticError(ValueError):
    """The arm does not have the UR kinematic structure, so no closed form applies."""


@dataclass(frozen=True)
class URGeometry:
    """The six DH lengths (m) that define a UR-type arm, plus its joint limits (rad, (6,))."""

    d1: float
    a2: float
    a3: float
    d4: float
    d5: float
    d6: float
    lower: tuple[float, ...]
    upper: tuple[float, ...]
    standard_limits: bool  # limits contain [-pi, pi): wrapping into [-pi, pi) suffices


@dataclass(frozen=True)
class AnalyticSolution:
    """One exact IK solution.

    Attributes:
        q: joint angles, shape (6,), rad, wrapped into the robot's limits (into [-pi, pi) when
            the limits allow it).
        branch: label "shoulder=..,elbow=..,wrist=.." (see the module docstring).
        residual: max_ij |FK(q)_ij - T_ij| over the 4x4 matrices (m and unitless mixed).
    """

    q: np.ndarray
    branch: str
    residual: float


# ---------------------------------------------------------------------------- structure check
_GEOMETRY_CACHE: dict[int, tuple[DHRobot, URGeometry]] = {}


def ur_geometry(robot: DHRobot) -> URGeometry:
    """Verify the UR structure of ``robot``'s DH table and return its lengths.

    Raises:
        NotAnalyticError: naming every entry that differs (joint count, alpha_i, a1, a4, a5,
            a6, d2, d3 must match within STRUCTURE_TOL; a2, a3 must be non-zero).
    """
    cached = _GEOMETRY_CACHE.get(id(robot))
    if cached is not None and cached[0] is robot:
        return cached[1]
    geometry = _check_structure(robot)
    if len(_GEOMETRY_CACHE) > 64:
        _GEOMETRY_CACHE.clear()
    _GEOMETRY_CACHE[id(robot)] = (robot, geometry)
    return geometry


def _check_structure(robot: DHRobot) -> URGeometry:
    name = getattr(robot, "name", "robot")
    if not isinstance(robot, DHRobot):
        raise NotAnalyticError(f"{name}: the UR closed form needs a DH table, not a URDF chain")
    n = robot.n_joints
    if n != 6:
        raise NotAnalyticError(f"{name}: the UR closed form needs 6 joints, the DH table has {n}")
    a = [float(v) for v in robot.a]
    alpha = [float(v) for v in robot.alpha]
    d = [float(v) for v in robot.d]
    problems = [
        f"alpha{i + 1} = {alpha[i]!r} (UR: {_UR_ALPHA[i]!r})"
        for i in range(6)
        if abs(alpha[i] - _UR_ALPHA[i]) > STRUCTURE_TOL
    ]
    problems += [f"a{i + 1} = {a[i]!r} (UR: 0)" for i in (0, 3, 4, 5) if abs(a[i]) > STRUCTURE_TOL]
    problems += [f"d{i + 1} = {d[i]!r} (UR: 0)" for i in (1, 2) if abs(d[i]) > STRUCTURE_TOL]
    problems += [
        f"a{i + 1} = {a[i]!r} (UR: non-zero link length)"
        for i in (1, 2)
        if abs(a[i]) <= STRUCTURE_TOL
    ]
    if problems:
        raise NotAnalyticError(
            f"{name} does not have the UR structure, no closed-form IK: " + "; ".join(problems)
        )
    lower = tuple(float(v) for v in robot.lower)
    upper = tuple(float(v) for v in robot.upper)
    standard = all(lo <= -_PI and hi >= _PI - 1e-15 for lo, hi in zip(lower, upper, strict=True))
    return URGeometry(d[0], a[1], a[2], d[3], d[4], d[5], lower, upper, standard)


# ---------------------------------------------------------------------------- angle helpers
def _acos_branches(c: float) -> tuple[float, ...]:
    """acos(c) with the +- branches: () if |c| > 1 + CLIP_TOL, one angle (0 or pi) if the
    branches coincide (|c| >= 1 - MERGE_TOL, clipped), else (acos c, -acos c)."""
    ac = abs(c)
    if ac > 1.0 + CLIP_TOL:
        return ()
    if ac >= 1.0 - MERGE_TOL:
        return (0.0,) if c > 0.0 else (_PI,)
    t = math.acos(c)
    return (t, -t)


def _wrap_closed_top(x: float) -> float:
    """Angle (rad) into (-pi, pi] (used by the labels, so that q = -pi counts as +pi)."""
    return _PI - (_PI - x) % _TAU


def _into_limits(q: list[float], g: URGeometry) -> list[float] | None:
    """Wrap q (6 floats, rad) into [-pi, pi), then shift by 2 pi into [lower, upper] if needed;
    None if some joint has no representative inside its limits."""
    out = [wrap_angles(x) for x in q]
    if g.standard_limits:
        return out
    for i, x in enumerate(out):
        if x < g.lower[i]:
            x += _TAU
        elif x > g.upper[i]:
            x -= _TAU
        if not g.lower[i] <= x <= g.upper[i]:
            return None
        out[i] = x
    return out


# ---------------------------------------------------------------------------- labels
def _label(g: URGeometry, q: list[float]) -> str:
    """Branch label of configuration q (6 floats, rad); definition in the module docstring."""
    q2, q3 = q[1], q[2]
    q23 = q2 + q3
    h = g.a2 * math.cos(q2) + g.a3 * math.cos(q23) + g.d5 * math.sin(q23 + q[3])
    left = h >= -LABEL_TOL
    sigma = 1.0 if left else -1.0
    if g.a2 * g.a3 < 0.0:
        sigma = -sigma
    up = sigma * _wrap_closed_top(q3) <= 0.0
    noflip = _wrap_closed_top(q[4]) >= 0.0
    return (
        ("shoulder=left," if left else "shoulder=right,")
        + ("elbow=up," if up else "elbow=down,")
        + ("wrist=noflip" if noflip else "wrist=flip")
    )


def branch_of(robot: DHRobot, q) -> str:
    """Branch label of the configuration q (shape (6,), rad) itself, computed from q's geometry
    (see the module docstring); equals the label analytic_solutions gives the solution q."""
    g = ur_geometry(robot)
    q = robot.check_joints(q)
    if q.shape != (6,):
        raise ValueError(f"branch_of needs one configuration of shape (6,), got {q.shape}")
    return _label(g, q.tolist())


# ---------------------------------------------------------------------------- the closed form
def _pose_rows(T) -> list[list[float]]:
    """T (4, 4) as nested float lists, validated."""
    T = np.asarray(T, dtype=np.float64)
    if T.shape != (4, 4):
        raise ValueError(f"pose must be a (4, 4) homogeneous transform, got shape {T.shape}")
    if not np.all(np.isfinite(T)):
        raise ValueError("pose contains NaN or inf")
    return T.tolist()


def _shoulder_angles(g: URGeometry, p5x: float, p5y: float) -> tuple[float, ...]:
    """q1 candidates (rad) in label order (left first); () if unreachable (step 2)."""
    r = math.hypot(p5x, p5y)
    if r <= AXIS_TOL:
        return (0.0,) if abs(g.d4) <= AXIS_TOL else ()
    base = math.atan2(p5y, p5x) + 0.5 * _PI
    return tuple(base - phi for phi in _acos_branches(g.d4 / r))


def _solve(g: URGeometry, M: list[list[float]]) -> list[list[float]]:
    """All closed-form solutions (unwrapped, 6 floats each, rad) of the pose rows M (4x4)."""
    (r00, r01, r02, px), (r10, r11, r12, py), (r20, r21, r22, pz) = M[0], M[1], M[2]
    p5x, p5y, p5z = px - g.d6 * r02, py - g.d6 * r12, pz - g.d6 * r22
    two_a2a3 = 2.0 * g.a2 * g.a3
    reach0 = g.a2 * g.a2 + g.a3 * g.a3
    out: list[list[float]] = []
    for q1 in _shoulder_angles(g, p5x, p5y):
        c1, s1 = math.cos(q1), math.sin(q1)
        c5 = s1 * r02 - c1 * r12  # z1 . z6
        s5abs = math.hypot(c1 * r02 + s1 * r12, r22)
        if s5abs <= WRIST_TOL:
            wrists = ((math.atan2(0.0, c5), 0.0, 0.0),)  # singular: q6 := 0
        else:
            t5 = math.atan2(s5abs, c5)
            zx6, zy6 = s1 * r00 - c1 * r10, s1 * r01 - c1 * r11  # z1 . x6, z1 . y6
            wrists = ((t5, s5abs, math.atan2(-zy6, zx6)), (-t5, -s5abs, math.atan2(zy6, -zx6)))
        for q5, s5, q6 in wrists:
            c6, s6 = math.cos(q6), math.sin(q6)
            # x4 = c5 (c6 x6 - s6 y6) - s5 z6;  o4 = p5 + d5 (s6 x6 + c6 y6)
            x4x = c5 * (c6 * r00 - s6 * r01) - s5 * r02
            x4y = c5 * (c6 * r10 - s6 * r11) - s5 * r12
            x4z = c5 * (c6 * r20 - s6 * r21) - s5 * r22
            q234 = math.atan2(x4z, c1 * x4x + s1 * x4y)
            o4x = p5x + g.d5 * (s6 * r00 + c6 * r01)
            o4y = p5y + g.d5 * (s6 * r10 + c6 * r11)
            u = c1 * o4x + s1 * o4y
            v = p5z + g.d5 * (s6 * r20 + c6 * r21) - g.d1
            phi = math.atan2(v, u)
            for q3 in _acos_branches((u * u + v * v - reach0) / two_a2a3):
                q2 = phi - math.atan2(g.a3 * math.sin(q3), g.a2 + g.a3 * math.cos(q3))
                out.append([q1, q2, q3, q234 - q2 - q3, q5, q6])
    return out


def _wrapped_distance(qa: list[float], qb: list[float]) -> float:
    """Euclidean norm (rad) of the difference qa - qb wrapped per joint into [-pi, pi)."""
    return math.sqrt(sum(wrap_angles(x - y) ** 2 for x, y in zip(qa, qb, strict=True)))


def _candidates(robot: DHRobot, T) -> tuple[URGeometry, list[list[float]], np.ndarray]:
    """Structure check, solve and wrap into the limits; returns (geometry, q lists, T array)."""
    g = ur_geometry(robot)
    M = _pose_rows(T)
    sols = []
    for q in _solve(g, M):
        w = _into_limits(q, g)
        if w is not None:
            sols.append(w)
    return g, sols, np.asarray(M)


def _residuals(robot: DHRobot, qs: list[list[float]], T: np.ndarray) -> np.ndarray:
    """max |FK(q) - T| for every row of qs (k, 6) -> (k,) via the reference robot.fk."""
    return np.abs(robot.fk(np.asarray(qs)) - T).max(axis=(-2, -1))


def analytic_solutions(robot: DHRobot, T) -> list[AnalyticSolution]:
    """All exact IK solutions of the flange pose T (4, 4; m) for a UR-type ``robot``.

    Returns up to 8 :class:`AnalyticSolution` (q (6,) rad in the limits, branch, residual),
    distinct to DEDUP_TOL in wrapped joint distance, in the order given in the module
    docstring; [] if the pose is unreachable. Raises NotAnalyticError for a non-UR arm and
    ValueError for a malformed T. Degenerate cases: see the module docstring.
    """
    g, sols, Tm = _candidates(robot, T)
    unique: list[list[float]] = []
    for q in sols:
        if all(_wrapped_distance(q, k) >= DEDUP_TOL for k in unique):
            unique.append(q)
    if not unique:
        return []
    res = _residuals(robot, unique, Tm)
    return [
        AnalyticSolution(np.array(q), _label(g, q), float(e))
        for q, e in zip(unique, res, strict=True)
    ]


def is_reachable(robot: DHRobot, T) -> bool:
    """True if the flange pose T (4, 4) has at least one exact solution within the limits."""
    return bool(_candidates(robot, T)[1])


def nearest_solution(robot: DHRobot, T, q) -> tuple[str | None, float, AnalyticSolution | None]:
    """The exact solution of T (4, 4) closest to the configuration q (6,) rad.

    Distance = Euclidean norm (rad) of the per-joint difference wrapped into [-pi, pi).
    Returns (branch of that solution, distance_rad, the AnalyticSolution with its residual);
    (None, inf, None) if T is unreachable. Raises NotAnalyticError for a non-UR arm.
    """
    g, sols, Tm = _candidates(robot, T)
    q = robot.check_joints(q)
    if q.shape != (6,):
        raise ValueError(f"q must have shape (6,), got {q.shape}")
    if not sols:
        return None, math.inf, None
    ql = q.tolist()
    dists = [_wrapped_distance(s, ql) for s in sols]
    best = min(range(len(sols)), key=dists.__getitem__)
    qb = sols[best]
    label = _label(g, qb)
    residual = float(_residuals(robot, [qb], Tm)[0])
    return label, dists[best], AnalyticSolution(np.array(qb), label, residual)


def nearest_branch(robot: DHRobot, T, q) -> tuple[str | None, float]:
    """(branch, distance_rad) of :func:`nearest_solution` (what the run table's branch columns
    hold)."""
    label, dist, _ = nearest_solution(robot, T, q)
    return label, dist


def branch_if_any(robot: DHRobot, T, q) -> tuple[str | None, float | None]:
    """(branch, distance_rad) of :func:`nearest_branch`, or (None, None) when the arm has no
    closed form (NotAnalyticError) or T (4, 4) is unreachable. q: (6,) rad."""
    try:
        label, dist = nearest_branch(robot, T, q)
    except NotAnalyticError:
        return None, None
    return (label, dist) if label is not None else (None, None)


def branch_columns(robot: DHRobot, T, q) -> tuple[str, float]:
    """The run tables' (branch, ik_distance_rad) columns of q: :func:`branch_if_any` with ""
    and NaN where there is no branch."""
    branch, distance = branch_if_any(robot, T, q)
    return (branch or ""), (float(distance) if branch is not None else math.nan)
