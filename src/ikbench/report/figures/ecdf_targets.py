"""ECDF targets in physical terms: a position and a rotation tolerance, and the f_pose they imply.

f_pose = sqrt(||e_p||^2 + ||R_d - R||_F^2) (:func:`ikbench.kinematics.pose_error.f_pose`). A pose
off by a translation of d (m) and a rotation by an angle θ has ||e_p|| = d and ||R_d - R||_F =
||I - R_rel||_F = 2 sqrt(2) sin(θ/2), whatever the axes, so the target "within d and θ" is
f_pose <= sqrt(d^2 + 8 sin^2(θ/2)). The same targets hold for every solver and pose.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass

from ikbench.rendering.formatting import format_value

__all__ = ["Target", "f_pose_of_error", "ecdf_targets", "default_target_entries"]


def f_pose_of_error(position_mm: float, rotation_deg: float) -> float:
    """f_pose of a pose off by position_mm (mm) and a rotation by rotation_deg (deg)."""
    d = float(position_mm) / 1000.0
    half = math.radians(float(rotation_deg)) / 2.0
    return math.sqrt(d * d + 8.0 * math.sin(half) ** 2)


@dataclass(frozen=True)
class Target:
    """One ECDF target: tolerances (mm, deg) and the f_pose bound they imply."""

    position_mm: float
    rotation_deg: float
    f_pose: float

    @property
    def label(self) -> str:
        """'10 mm & 1°' (plain text, for figure titles)."""
        mm = format_value(self.position_mm, "g3")
        deg = format_value(self.rotation_deg, "g3")
        return f"{mm} mm & {deg}°"


def default_target_entries() -> list[dict]:
    """The schema's default of report.ecdf_targets (the one place it is written)."""
    from ikbench.config import schema_default

    return schema_default("report", "ecdf_targets")


def ecdf_targets(entries: Sequence[Mapping] | None = None) -> list[Target]:
    """Targets from config report.ecdf_targets ([{position_mm, rotation_deg}, ...]; None: the
    schema default), loosest first. ValueError naming the entry for a bad one."""
    entries = default_target_entries() if entries is None else entries
    targets = []
    for i, entry in enumerate(entries):
        key = f"report.ecdf_targets[{i}]"
        if not isinstance(entry, Mapping) or set(entry) != {"position_mm", "rotation_deg"}:
            raise ValueError(f"{key} must be a mapping with position_mm and rotation_deg, "
                             f"got {entry!r}")  # fmt: skip
        mm, deg = entry["position_mm"], entry["rotation_deg"]
        for name, value in (("position_mm", mm), ("rotation_deg", deg)):
            if isinstance(value, bool) or not isinstance(value, int | float) or not value > 0:
                raise ValueError(f"{key}.{name} must be a number > 0, got {value!r}")
        targets.append(Target(float(mm), float(deg), f_pose_of_error(mm, deg)))
    if not targets:
        raise ValueError("report.ecdf_targets must hold at least one target")
    return sorted(targets, key=lambda t: -t.f_pose)
