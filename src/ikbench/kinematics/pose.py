"""Target poses: a position (m) and a rotation, validated once at construction.

A pose is built from a rotation matrix or from a rotation vector (axis * angle, rad; UR's
p[x, y, z, rx, ry, rz] convention). Rotations go through scipy.spatial.transform.Rotation.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np

__all__ = ["Pose", "PoseError", "poses_from_config", "waypoint_poses"]

ROTATION_TOLERANCE = 1e-6


class PoseError(ValueError):
    """A target pose that is not a valid rigid transform."""


@dataclass(frozen=True)
class Pose:
    """A named target: ``position`` (3,) in m and ``rotation`` (3, 3), a proper rotation."""

    name: str
    position: np.ndarray
    rotation: np.ndarray

    @classmethod
    def from_matrix(
        cls, name: str, position, rotation, tolerance: float = ROTATION_TOLERANCE
    ) -> Pose:
        """Validate R (orthonormal and det +1 within ``tolerance``, max-abs entry of R^T R - I).

        Matrices printed to a few decimals (the paper's trajectory waypoints) pass a looser
        ``tolerance`` and are then replaced by the nearest rotation (SVD projection).
        """
        p = np.asarray(position, dtype=np.float64)
        R = np.asarray(rotation, dtype=np.float64)
        if p.shape != (3,) or not np.all(np.isfinite(p)):
            raise PoseError(f"pose {name!r}: position must be 3 finite numbers, got {p.tolist()}")
        if R.shape != (3, 3) or not np.all(np.isfinite(R)):
            raise PoseError(
                f"pose {name!r}: rotation must be a finite 3x3 matrix, got {R.tolist()}"
            )
        orthonormality = np.abs(R.T @ R - np.eye(3)).max()
        det = np.linalg.det(R)
        if orthonormality > tolerance or abs(det - 1.0) > tolerance:
            raise PoseError(
                f"pose {name!r}: rotation is not a rotation matrix (max |R^T R - I| = "
                f"{orthonormality:.3g}, det = {det:.6g}, tolerance {tolerance:g})"
            )
        if orthonormality > ROTATION_TOLERANCE:
            u, _, vt = np.linalg.svd(R)
            R = u @ vt
        return cls._frozen(name, p, R)

    @classmethod
    def from_rotvec(cls, name: str, position, rotvec) -> Pose:
        """Pose from a rotation vector (axis * angle, rad), as UR controllers state poses."""
        r = np.asarray(rotvec, dtype=np.float64)
        if r.shape != (3,) or not np.all(np.isfinite(r)):
            raise PoseError(f"pose {name!r}: rotation vector must be 3 finite numbers, got {r}")
        from scipy.spatial.transform import Rotation  # on use: scipy.spatial costs a job ~0.2 s

        return cls.from_matrix(name, position, Rotation.from_rotvec(r).as_matrix())

    @classmethod
    def from_transform(cls, name: str, T) -> Pose:
        """Pose from a 4x4 homogeneous transform."""
        T = np.asarray(T, dtype=np.float64)
        return cls.from_matrix(name, T[:3, 3], T[:3, :3])

    @classmethod
    def _frozen(cls, name: str, p: np.ndarray, R: np.ndarray) -> Pose:
        p, R = p.copy(), R.copy()
        p.setflags(write=False)
        R.setflags(write=False)
        return cls(str(name), p, R)

    @property
    def matrix(self) -> np.ndarray:
        """Homogeneous transform T_d, shape (4, 4)."""
        T = np.eye(4)
        T[:3, :3] = self.rotation
        T[:3, 3] = self.position
        return T

    @property
    def rotvec(self) -> np.ndarray:
        """Rotation vector (axis * angle, rad), shape (3,)."""
        from scipy.spatial.transform import Rotation

        return Rotation.from_matrix(self.rotation).as_rotvec()


def poses_from_config(
    poses: Mapping[str, Mapping], tolerance: float = ROTATION_TOLERANCE
) -> dict[str, Pose]:
    """Build ``{name: Pose}`` from config entries ``{position: [...], rotation: [[...]...]}``
    or ``{position, rotvec}``; a missing key raises :class:`PoseError` naming the pose."""
    built = {}
    for name, entry in poses.items():
        if "position" not in entry:
            raise PoseError(f"pose {name!r}: missing key 'position'")
        if "rotation" in entry:
            built[name] = Pose.from_matrix(name, entry["position"], entry["rotation"], tolerance)
        elif "rotvec" in entry:
            built[name] = Pose.from_rotvec(name, entry["position"], entry["rotvec"])
        else:
            raise PoseError(f"pose {name!r}: needs 'rotation' (3x3) or 'rotvec' (rad)")
    return built


def waypoint_poses(spec: Mapping | None) -> list[Pose]:
    """The waypoints of a ``trajectory`` config section as Poses, in order (the one parser the
    task, its tables and its figure share).

    Each waypoint is ``{name, position (m), rotation (3x3)}`` or ``{name, position, rotvec
    (rad)}`` (:func:`poses_from_config`; a printed matrix within
    ``rotation_tolerance`` of SO(3) is projected onto it). No section or no waypoints: [].
    """
    spec = spec or {}
    waypoints = list(spec.get("waypoints") or [])
    for i, w in enumerate(waypoints):
        if "name" not in w:
            raise PoseError(f"trajectory.waypoints[{i}]: missing key 'name'")
    entries = {w["name"]: {k: v for k, v in w.items() if k != "name"} for w in waypoints}
    poses = poses_from_config(entries, tolerance=float(spec.get("rotation_tolerance", 1e-3)))
    return [poses[w["name"]] for w in waypoints]
