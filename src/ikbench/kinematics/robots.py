"""The robot of a config section, in either form: a DH table or a URDF chain.

``{dh: {a, alpha, d}, joint_limits, home_deg or home, name}`` gives a
:class:`~ikbench.kinematics.robot.DHRobot`; ``{urdf: PATH or MODULE:path, base_link,
tip_link, continuous_limits, joint_limits, home_deg or home, name}`` a
:class:`~ikbench.kinematics.chain.Chain` (:mod:`ikbench.kinematics.urdf_load`); the home in
either unit is read by :func:`ikbench.kinematics.units.configured_home`. Both expose
the same model (``chain``, ``n_joints``, ``lower``, ``upper``, ``home``, ``fk``, ``jacobian``,
``sigma_min``, ``urdf_text``, ``base_link``, ``tip_link``), so every objective, solver and
run takes either. The config's ``robots:`` registry names robots in the same forms.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Mapping

import numpy as np

from ikbench.kinematics.chain import Chain, ChainError
from ikbench.kinematics.robot import DHRobot
from ikbench.kinematics.units import configured_home

__all__ = ["load_robot", "registry_robot"]


def _urdf_robot(section: Mapping) -> Chain:
    from ikbench.kinematics.urdf_load import load_urdf_chain

    for key in ("base_link", "tip_link"):
        if key not in section:
            raise ChainError(f"robot.{key} is required with robot.urdf")
    continuous = section.get("continuous_limits", [-math.pi, math.pi])
    chain = load_urdf_chain(
        str(section["urdf"]),
        str(section["base_link"]),
        str(section["tip_link"]),
        name=section.get("name"),
        continuous_range=continuous,
    )
    limits = section.get("joint_limits") or {}
    if limits:
        n = chain.n_joints
        lower = np.asarray(limits.get("lower", chain.lower), dtype=float)
        upper = np.asarray(limits.get("upper", chain.upper), dtype=float)
        for key, values in (("joint_limits.lower", lower), ("joint_limits.upper", upper)):
            if values.shape != (n,):
                raise ChainError(f"robot.{key} has {values.size} entries; the chain has {n} "
                                 "joints")  # fmt: skip
        home = np.clip(np.zeros(n), lower, upper)  # the file's default, in these limits
        chain = dataclasses.replace(chain, lower=lower, upper=upper, home=home)
    home = configured_home(section, chain)
    return chain if home is None else dataclasses.replace(chain, home=home)


def load_robot(section: Mapping) -> DHRobot | Chain:
    """The robot of one ``robot`` (or ``robots.<name>``) section; RobotConfigError (a
    ChainError) naming the key, file or element that is wrong."""
    if "urdf" in section:
        return _urdf_robot(section)
    return DHRobot.from_config(section)


def registry_robot(cfg: Mapping, name: str) -> DHRobot | Chain:
    """The robot ``name`` of the config's ``robots:`` registry (its name is the key)."""
    robots = cfg.get("robots") or {}
    if name not in robots:
        raise ChainError(f"robots.{name} is not in the robots registry ({sorted(robots)})")
    return load_robot({**robots[name], "name": name})
