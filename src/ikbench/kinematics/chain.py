"""The general serial chain: the one robot model every solver, objective and kernel reads.

A chain of n movable joints is ``T(q) = O_1 M_1(q_1) O_2 M_2(q_2) ... O_n M_n(q_n) E``: O_k is
the fixed transform from the previous joint's frame (the base for k = 1) to joint k's frame (a
URDF joint origin, with the fixed joints before it folded in), M_k the joint's motion about or
along its unit axis w_k (in joint k's frame) and E the fixed transform from the last joint to
the tip link. A standard DH table is one way of writing such a chain (:func:`dh_chain`): O_1 =
I, O_{k+1} = E_k = Tz(d_k) Tx(a_k) Rx(alpha_k), w_k = z; a URDF file is another
(:mod:`ikbench.kinematics.urdf_load`). Both build every fixed transform with
:func:`origin_matrix` from an (xyz, rpy) pair, so a DH table and the URDF written from it
(:mod:`ikbench.kinematics.urdf_write`, which writes exactly those pairs with exact float repr) give
bitwise the same chain, hence the same runs.

Lengths in m, angles in rad. ``fk`` and ``jacobian`` (any leading batch axes) run the compiled
kernels of :mod:`ikbench.kinematics.chain_kernels`, the hot path every solver uses, so a
target computed here and a solver's FK are the same numbers; ``joint_frames`` and
``reference_fk`` / ``reference_jacobian`` are the plain numpy reference. Both are tested against
Pinocchio.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ikbench.kinematics import chain_kernels, linalg_kernels

__all__ = [
    "AXIS_GENERAL",
    "AXIS_X",
    "AXIS_Y",
    "AXIS_Z",
    "PRISMATIC",
    "Chain",
    "MAX_JOINT_LIMIT",
    "ChainError",
    "axis_code",
    "OUT_OF_RANGE",
    "limit_out_of_range",
    "dh_chain",
    "origin_matrix",
]

# Joint codes of the compiled kernels (stored as float64 in Chain.codes): a revolute joint about
# its local +x, +y, +z or a general unit axis, or a prismatic joint along its axis.
AXIS_Z = 0.0
AXIS_X = 1.0
AXIS_Y = 2.0
AXIS_GENERAL = 3.0
PRISMATIC = 4.0


# Joint limits beyond this (rad or m) are no arm's, and the search's arithmetic on them (a
# uniform draw between -1e308 and 1e308) overflows.
MAX_JOINT_LIMIT = 1e4


class ChainError(ValueError):
    """A robot description (DH table, URDF chain, limits, home) that cannot be used."""


def limit_out_of_range(lower: float, upper: float) -> tuple[str, float] | None:
    """("lower" or "upper", the value) of one joint's limit (rad or m) beyond
    +-MAX_JOINT_LIMIT (or not a number), or None; messages add OUT_OF_RANGE."""
    for key, value in (("lower", lower), ("upper", upper)):
        if not abs(value) <= MAX_JOINT_LIMIT:
            return key, value
    return None


OUT_OF_RANGE = (
    f"is beyond +-{MAX_JOINT_LIMIT:g} (rad or m; ikbench.kinematics.chain.MAX_JOINT_LIMIT)"
)


def origin_matrix(xyz, rpy) -> np.ndarray:
    """The 4x4 transform of a URDF ``<origin xyz rpy>``: translation xyz (m), rotation
    R = Rz(yaw) Ry(pitch) Rx(roll) (rpy in rad, fixed axes), written out entry by entry.

    The one place a fixed transform is built, for the DH path and the URDF path alike, so the
    same numbers give bitwise the same chain (numpy's cos/sin, as dh_kernels.dh_arrays uses).
    """
    x, y, z = (float(v) for v in xyz)
    roll, pitch, yaw = (float(v) for v in rpy)
    cr, sr = float(np.cos(roll)), float(np.sin(roll))
    cp, sp = float(np.cos(pitch)), float(np.sin(pitch))
    cy, sy = float(np.cos(yaw)), float(np.sin(yaw))
    return np.array(
        [
            [cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr, x],
            [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr, y],
            [-sp, cp * sr, cp * cr, z],
            [0.0, 0.0, 0.0, 1.0],
        ]
    )


def axis_code(axis, prismatic: bool) -> float:
    """Kernel code of a joint with unit ``axis`` (3,): PRISMATIC, or AXIS_X/Y/Z for exactly +x,
    +y, +z (the fast paths), else AXIS_GENERAL."""
    if prismatic:
        return PRISMATIC
    units = {(0.0, 0.0, 1.0): AXIS_Z, (1.0, 0.0, 0.0): AXIS_X, (0.0, 1.0, 0.0): AXIS_Y}
    return units.get(tuple(float(v) for v in axis), AXIS_GENERAL)
    return AXIS_GENERAL


def _frozen(values, shape, what: str) -> np.ndarray:
    arr = np.array(values, dtype=np.float64)
    if arr.shape != shape:
        raise ChainError(f"{what} must have shape {shape}, got {arr.shape}")
    if not np.all(np.isfinite(arr)):
        raise ChainError(f"{what} contains a non-finite value")
    arr.setflags(write=False)
    return arr


@dataclass(frozen=True, eq=False)
class Chain:
    """A serial chain of n movable joints (module docstring).

    Attributes:
        joint_names: n names (the URDF's, or joint_1..joint_n for DH).
        prismatic: n flags (False = revolute).
        axes: (n, 3) unit joint axes in their joint frames.
        origins: (n, 4, 4) fixed transforms O_k. tip: (4, 4) fixed transform E.
        lower, upper: (n,) joint limits, rad or m. home: (n,) a configuration inside them.
        name: label used in reports. source: where it was read from (a file or "dh").
        urdf_text: a URDF document of the chain's robot (for peers that read URDF), and
        base_link / tip_link: the chain's end links in it; path: the URDF elements from the
        base to the tip, link, joint, link, ..., joint, link (fixed joints included).
    """

    joint_names: tuple[str, ...]
    prismatic: tuple[bool, ...]
    axes: np.ndarray
    origins: np.ndarray
    tip: np.ndarray
    lower: np.ndarray
    upper: np.ndarray
    home: np.ndarray
    name: str = "robot"
    source: str = "dh"
    urdf_text: str | None = field(default=None, repr=False)
    base_link: str = "base_link"
    tip_link: str = "flange"
    path: tuple[str, ...] = ()
    codes: np.ndarray = field(init=False, repr=False)
    _arrays: tuple = field(init=False, repr=False)

    def __post_init__(self) -> None:
        n = len(self.joint_names)
        if n == 0:
            raise ChainError(f"{self.source}: the chain has no movable joint")
        if len(self.prismatic) != n:
            raise ChainError(f"{self.source}: {len(self.prismatic)} joint kinds for {n} joints")
        set_ = object.__setattr__
        axes = _frozen(self.axes, (n, 3), "axes")
        if not np.allclose(np.linalg.norm(axes, axis=1), 1.0, rtol=0.0, atol=1e-9):
            raise ChainError(f"{self.source}: every joint axis must be a unit vector")
        set_(self, "axes", axes)
        set_(self, "origins", _frozen(self.origins, (n, 4, 4), f"{self.source}: origins"))
        set_(self, "tip", _frozen(self.tip, (4, 4), f"{self.source}: tip"))
        for key in ("lower", "upper", "home"):
            set_(self, key, _frozen(getattr(self, key), (n,), f"{self.source}: {key}"))
        if np.any(self.lower >= self.upper):
            bad = [self.joint_names[i] for i in np.flatnonzero(self.lower >= self.upper)]
            raise ChainError(f"{self.source}: lower >= upper limit on joint(s) {bad}")
        for name, lo, hi in zip(self.joint_names, self.lower, self.upper, strict=True):
            beyond = limit_out_of_range(float(lo), float(hi))
            if beyond:
                raise ChainError(f"{self.source}: joint {name!r}: {beyond[0]} limit "
                                 f"{beyond[1]:g} {OUT_OF_RANGE}")  # fmt: skip
        set_(self, "joint_names", tuple(str(j) for j in self.joint_names))
        set_(self, "prismatic", tuple(bool(p) for p in self.prismatic))
        codes = np.array([axis_code(w, p) for w, p in zip(axes, self.prismatic, strict=True)])
        codes.setflags(write=False)
        set_(self, "codes", codes)
        set_(self, "_arrays", chain_kernels.chain_arrays(self))

    @property
    def chain(self) -> Chain:
        """The chain itself (a DHRobot's ``chain`` is the chain of its table)."""
        return self

    @property
    def n_joints(self) -> int:
        return len(self.joint_names)

    @property
    def is_redundant(self) -> bool:
        """More movable joints than the six of a pose."""
        return self.n_joints > 6

    def check_joints(self, q) -> np.ndarray:
        """q as float64 (..., n); ValueError on a wrong last axis or a non-finite value."""
        q = np.asarray(q, dtype=np.float64)
        if q.ndim == 0 or q.shape[-1] != self.n_joints:
            raise ValueError(
                f"joint array must have shape (..., {self.n_joints}) for {self.name}, got {q.shape}"
            )
        if not np.all(np.isfinite(q)):
            raise ValueError(f"joint array contains NaN or inf: {q.tolist()}")
        return q

    def _motion(self, k: int, qk: np.ndarray) -> np.ndarray:
        """M_k(q_k): (..., 4, 4) rotation about (Rodrigues) or translation along axis k."""
        w = self.axes[k]
        M = np.zeros(qk.shape + (4, 4))
        M[..., 3, 3] = 1.0
        if self.prismatic[k]:
            M[..., 0, 0] = M[..., 1, 1] = M[..., 2, 2] = 1.0
            M[..., :3, 3] = qk[..., None] * w
            return M
        c, s = np.cos(qk)[..., None, None], np.sin(qk)[..., None, None]
        cross = np.array([[0.0, -w[2], w[1]], [w[2], 0.0, -w[0]], [-w[1], w[0], 0.0]])
        M[..., :3, :3] = c * np.eye(3) + s * cross + (1.0 - c) * np.outer(w, w)
        return M

    def joint_frames(self, q) -> np.ndarray:
        """Frame of every joint k (after O_k, before M_k) and the tip: (..., n + 1, 4, 4)."""
        q = self.check_joints(q)
        batch = q.shape[:-1]
        frames = np.empty(batch + (self.n_joints + 1, 4, 4))
        T = np.broadcast_to(np.eye(4), batch + (4, 4))
        for k in range(self.n_joints):
            T = T @ self.origins[k]
            frames[..., k, :, :] = T
            T = T @ self._motion(k, q[..., k])
        frames[..., -1, :, :] = T @ self.tip
        return frames

    def fk(self, q) -> np.ndarray:
        """Tip pose T(q): q (..., n) -> (..., 4, 4), translation in m (compiled)."""
        q = self.check_joints(q)
        rows = linalg_kernels.kernel_input(q.reshape(-1, self.n_joints))
        out = np.empty((rows.shape[0], 4, 4))
        chain_kernels.fk_batch(rows, *self._arrays, out)
        return out.reshape(q.shape[:-1] + (4, 4))

    def jacobian(self, q) -> np.ndarray:
        """Geometric Jacobian at the tip in the base frame: q (..., n) -> (..., 6, n) (compiled;
        columns as :meth:`reference_jacobian`)."""
        q = self.check_joints(q)
        rows = linalg_kernels.kernel_input(q.reshape(-1, self.n_joints))
        out = np.empty((rows.shape[0], 6, self.n_joints))
        chain_kernels.jacobian_batch(rows, *self._arrays, out)
        return out.reshape(q.shape[:-1] + (6, self.n_joints))

    def reference_fk(self, q) -> np.ndarray:
        """Tip pose T(q) in plain numpy: q (..., n) -> (..., 4, 4)."""
        return self.joint_frames(q)[..., -1, :, :]

    def reference_jacobian(self, q) -> np.ndarray:
        """Geometric Jacobian at the tip in the base frame in plain numpy: (..., n) -> (..., 6, n).

        Revolute column [w x (o_tip - o_k); w], prismatic [w; 0], w the joint's world axis.
        """
        frames = self.joint_frames(q)
        world_axes = np.einsum("...kij,kj->...ki", frames[..., :-1, :3, :3], self.axes)
        lever = frames[..., -1:, :3, 3] - frames[..., :-1, :3, 3]
        prismatic = np.array(self.prismatic)[:, None]
        linear = np.where(prismatic, world_axes, np.cross(world_axes, lever))
        angular = np.where(prismatic, 0.0, world_axes)
        return np.concatenate([linear, angular], axis=-1).swapaxes(-1, -2)

    def sigma_min(self, q) -> np.ndarray:
        """Smallest singular value of J(q): q (..., n) -> (...,) (numpy SVD; reference path)."""
        return np.linalg.svd(self.jacobian(q), compute_uv=False)[..., -1]

    def shoulder_distance(self, position) -> float:
        """Distance (m) of ``position`` (3,) from the first joint's origin (on its axis, so
        invariant under that joint's motion)."""
        return float(np.linalg.norm(np.asarray(position, float) - self.origins[0][:3, 3]))

    def reach(self) -> float:
        """An upper bound (m) of the tip's distance from the first joint's origin over all q in
        the limits: the length of every later fixed offset plus every prismatic stroke."""
        offsets = [np.linalg.norm(o[:3, 3]) for o in self.origins[1:]] + [
            np.linalg.norm(self.tip[:3, 3])
        ]
        strokes = [
            max(abs(lo), abs(hi))
            for lo, hi, p in zip(self.lower, self.upper, self.prismatic, strict=True)
            if p
        ]
        return float(sum(offsets) + sum(strokes))


def dh_chain(a, alpha, d, lower, upper, home, name: str = "robot", urdf_text=None) -> Chain:
    """The chain of a standard DH table (a, alpha, d (n,) in m, rad): O_1 = I, O_{k+1} =
    origin (a_k, 0, d_k), rpy (alpha_k, 0, 0) (= Tz(d_k) Tx(a_k) Rx(alpha_k)), E = that of the
    last link, every axis z; the same (xyz, rpy) pairs
    :func:`ikbench.kinematics.urdf_write.robot_urdf` writes."""
    n = len(a)
    fixed = [origin_matrix((a[k], 0.0, d[k]), (alpha[k], 0.0, 0.0)) for k in range(n)]
    origins = [origin_matrix((0.0, 0.0, 0.0), (0.0, 0.0, 0.0)), *fixed[:-1]]
    return Chain(
        joint_names=tuple(f"joint_{k + 1}" for k in range(n)),
        prismatic=(False,) * n,
        axes=np.tile([0.0, 0.0, 1.0], (n, 1)),
        origins=np.array(origins),
        tip=fixed[-1],
        lower=lower,
        upper=upper,
        home=home,
        name=name,
        source="dh",
        urdf_text=urdf_text,
        path=(
            "base_link",
            *(x for k in range(n) for x in (f"joint_{k + 1}", f"link_{k + 1}")),
            "flange_fixed",
            "flange",
        ),
    )
