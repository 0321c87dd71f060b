"""Each joint's unit, from its kind: the one place joint values get their units.

The model holds a joint's value in SI units: rad for a revolute joint, m for a prismatic one
(``Chain.prismatic`` says which; every solver, run table and batch table). What people read is
in degrees and millimetres: ``ikbench solve`` (:mod:`ikbench.cli.joint_units`) and the report's
joint tables (:mod:`ikbench.report.tables.joints`). A config gives a robot's home either in
degrees (``home_deg``, a chain of revolute joints only: a prismatic joint has no degrees) or in
the model's own units (``home``, rad or m per joint): :func:`configured_home`.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import numpy as np

from ikbench.kinematics.chain import ChainError
from ikbench.untrusted import shown

__all__ = ["SI_UNITS", "DISPLAY_UNITS", "si_units", "display_units", "norm_unit", "to_display",
           "configured_home"]  # fmt: skip

SI_UNITS = {False: "rad", True: "m"}  # a joint's unit in the model, by its prismatic flag
DISPLAY_UNITS = {False: "deg", True: "mm"}  # ... and where people read it
MM_PER_M = 1e3


def si_units(prismatic: Sequence[bool]) -> tuple[str, ...]:
    """The model's unit of each joint ("rad" or "m"), chain order."""
    return tuple(SI_UNITS[bool(p)] for p in prismatic)


def display_units(prismatic: Sequence[bool]) -> tuple[str, ...]:
    """The printed unit of each joint ("deg" or "mm"), chain order."""
    return tuple(DISPLAY_UNITS[bool(p)] for p in prismatic)


def norm_unit(prismatic: Sequence[bool]) -> str:
    """The unit of a norm over the joints (``||q - home||``): "rad", "m" or "rad and m"."""
    kinds = set(map(bool, prismatic))
    return " and ".join(SI_UNITS[p] for p in (False, True) if p in kinds)


def to_display(prismatic: Sequence[bool], q) -> np.ndarray:
    """Joint values q (..., n), rad or m, as printed: revolute joints in degrees (np.degrees,
    so an all-revolute chain gives exactly the numbers it always did), prismatic ones in mm."""
    q = np.asarray(q, dtype=np.float64)
    mask = np.asarray(prismatic, dtype=bool)
    return np.where(mask, q * MM_PER_M, np.degrees(q))


def configured_home(section: Mapping, chain) -> np.ndarray | None:
    """The home (n,) of a robot section in the model's units, for ``chain`` (its joint names,
    kinds and limits), or None when the section gives neither ``home`` (rad or m per joint,
    chain order) nor ``home_deg`` (degrees; revolute chains only). ChainError, one line naming
    the key and the joint, on both keys, a prismatic joint under ``home_deg``, a wrong length,
    a non-finite value or a value outside the joint's limits."""
    given = [key for key in ("home", "home_deg") if section.get(key) is not None]
    if not given:
        return None
    if len(given) == 2:
        raise ChainError("robot.home and robot.home_deg are both given; give one (home in rad "
                         "or m per joint, home_deg in degrees)")  # fmt: skip
    key, n = given[0], chain.n_joints
    try:
        values = np.asarray(section[key], dtype=np.float64)
    except (TypeError, ValueError):
        values = np.empty((0, 0))
    if values.ndim != 1:
        raise ChainError(f"robot.{key} must be a flat list of numbers")
    if values.shape[0] != n:
        raise ChainError(f"robot.{key} has {values.size} entries; the chain has {n} joints")
    if key == "home_deg":
        slides = [k for k, p in enumerate(chain.prismatic) if p]
        if slides:
            k = slides[0]
            raise ChainError(
                f"robot.home_deg[{k}]: joint {shown(chain.joint_names[k])} is prismatic, which "
                "has no degrees; give robot.home instead (rad for a revolute joint, m for a "
                "prismatic one, chain order)"
            )
        home, units, scale = np.radians(values), ("deg",) * n, np.degrees(1.0)
    else:
        home, units, scale = values, si_units(chain.prismatic), 1.0
    for k in range(n):
        if not np.isfinite(values[k]):
            raise ChainError(f"robot.{key}[{k}] is not a finite number")
        if not chain.lower[k] <= home[k] <= chain.upper[k]:
            lo, hi = float(chain.lower[k]) * scale, float(chain.upper[k]) * scale
            raise ChainError(
                f"robot.{key}[{k}] = {values[k]:g} {units[k]} is outside the limits "
                f"[{lo:g}, {hi:g}] {units[k]} of joint {shown(chain.joint_names[k])}"
            )
    return home
