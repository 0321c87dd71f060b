"""Serial revolute arms described by a standard Denavit-Hartenberg table.

Convention (standard DH): A_i(q_i) = Rz(q_i) Tz(d_i) Tx(a_i) Rx(alpha_i), T_0n = A_1 ... A_n.
Lengths in metres, angles in radians. A DH table is one way of writing a general serial chain:
``DHRobot.chain`` is its :class:`~ikbench.kinematics.chain.Chain`, and ``fk``, ``jacobian``
and ``sigma_min`` are the chain's (so a DH table and the URDF written from it give bitwise the
same numbers); ``link_transforms`` (the DH frames T_0k, for drawing) is computed from the
table. Every function here is vectorised over any leading batch shape and works in float64;
the population hot path lives in :mod:`ikbench.kinematics.dh_kernels` (a DH table) and
:mod:`ikbench.kinematics.chain_kernels`.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from functools import cached_property

import numpy as np

from ikbench.kinematics.chain import OUT_OF_RANGE, Chain, ChainError, dh_chain, limit_out_of_range
from ikbench.kinematics.units import configured_home

__all__ = ["DHRobot", "RobotConfigError"]


RobotConfigError = ChainError  # a robot description (DH table, URDF, limits, home) unusable


def _as_vector(name: str, values, n: int | None = None) -> np.ndarray:
    arr = np.asarray(values, dtype=np.float64)
    if arr.ndim != 1:
        raise RobotConfigError(
            f"robot.{name} must be a flat list of numbers, got shape {arr.shape}"
        )
    if n is not None and arr.shape[0] != n:
        raise RobotConfigError(
            f"robot.{name} has {arr.shape[0]} entries but the DH table has {n} joints"
        )
    if not np.all(np.isfinite(arr)):
        raise RobotConfigError(f"robot.{name} contains a non-finite value: {arr.tolist()}")
    return arr


@dataclass(frozen=True, eq=False)
class DHRobot:
    """A serial arm of ``n`` revolute joints.

    Attributes:
        a, alpha, d: DH parameters, each shape (n,); a, d in m, alpha in rad.
        lower, upper: joint limits, shape (n,), rad.
        home: a well-conditioned configuration, shape (n,), rad.
        name: label used in reports.
    """

    a: np.ndarray
    alpha: np.ndarray
    d: np.ndarray
    lower: np.ndarray
    upper: np.ndarray
    home: np.ndarray
    name: str = "robot"
    _cos_alpha: np.ndarray = field(init=False, repr=False, compare=False)
    _sin_alpha: np.ndarray = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        a = _as_vector("dh.a", self.a)
        n = a.shape[0]
        if n == 0:
            raise RobotConfigError("robot.dh.a is empty: a robot needs at least one joint")
        values = {
            "a": a,
            "alpha": _as_vector("dh.alpha", self.alpha, n),
            "d": _as_vector("dh.d", self.d, n),
            "lower": _as_vector("joint_limits.lower", self.lower, n),
            "upper": _as_vector("joint_limits.upper", self.upper, n),
            "home": _as_vector("home", self.home, n),
        }
        if np.any(values["lower"] >= values["upper"]):
            bad = np.flatnonzero(values["lower"] >= values["upper"]).tolist()
            raise RobotConfigError(f"robot.joint_limits: lower >= upper for joint(s) {bad}")
        for k, (lo, hi) in enumerate(zip(values["lower"], values["upper"], strict=True)):
            beyond = limit_out_of_range(float(lo), float(hi))
            if beyond:
                raise RobotConfigError(f"robot.joint_limits.{beyond[0]}[{k}]: {beyond[1]:g} "
                                       f"{OUT_OF_RANGE}")  # fmt: skip
        for key, arr in values.items():
            arr.setflags(write=False)
            object.__setattr__(self, key, arr)
        object.__setattr__(self, "_cos_alpha", np.cos(values["alpha"]))
        object.__setattr__(self, "_sin_alpha", np.sin(values["alpha"]))

    # ------------------------------------------------------------------ construction
    @classmethod
    def from_config(cls, robot: Mapping) -> DHRobot:
        """Build from the ``robot`` mapping of config.yaml (keys dh.a/alpha/d, joint_limits,
        home_deg or home (:func:`ikbench.kinematics.units.configured_home`; default all zeros),
        name). Missing keys raise :class:`RobotConfigError` naming them."""
        try:
            dh = robot["dh"]
            a, alpha, d = dh["a"], dh["alpha"], dh["d"]
        except (KeyError, TypeError) as exc:
            raise RobotConfigError(f"robot.dh needs keys a, alpha and d (missing {exc})") from None
        n = len(a)
        limits = robot.get("joint_limits", {})
        lower = limits.get("lower", [-np.pi] * n)
        upper = limits.get("upper", [np.pi] * n)
        built = cls(a=a, alpha=alpha, d=d, lower=lower, upper=upper, home=np.zeros(len(a)),
                    name=str(robot.get("name", "robot")))  # fmt: skip
        home = configured_home(robot, built.chain)
        return built if home is None else dataclasses.replace(built, home=home)

    @property
    def n_joints(self) -> int:
        return int(self.a.shape[0])

    @property
    def is_redundant(self) -> bool:
        return self.n_joints > 6

    @cached_property
    def chain(self) -> Chain:
        """The general chain of this table (:func:`ikbench.kinematics.chain.dh_chain`)."""
        from ikbench.kinematics.urdf_write import robot_urdf

        return dh_chain(
            self.a, self.alpha, self.d, self.lower, self.upper, self.home, self.name,
            urdf_text=robot_urdf(self),
        )  # fmt: skip

    @property
    def urdf_text(self) -> str:
        return self.chain.urdf_text

    @property
    def base_link(self) -> str:
        return self.chain.base_link

    @property
    def tip_link(self) -> str:
        return self.chain.tip_link

    def shoulder_distance(self, position) -> float:
        """Distance (m) of ``position`` (3,) from the shoulder, the point d1 above the base."""
        x, y, z = (float(v) for v in position)
        return math.hypot(x, y, z - float(self.d[0]))  # no overflow for huge coordinates

    def reach(self) -> float:
        """An upper bound (m) of the flange's distance from the shoulder over all q: |a1| plus
        the length sqrt(a_i^2 + d_i^2) of every later link."""
        a, d = np.abs(self.a), np.abs(self.d)
        return float(a[0] + np.sum(np.hypot(a[1:], d[1:])))

    # ------------------------------------------------------------------ kinematics
    def check_joints(self, q) -> np.ndarray:
        """Return q as float64 of shape (..., n); raise ValueError on a wrong last axis or NaN
        (the chain's check: :meth:`ikbench.kinematics.chain.Chain.check_joints`)."""
        return self.chain.check_joints(q)

    def link_transforms(self, q) -> np.ndarray:
        """Cumulative frames T_0k for k = 0..n: shape (..., n + 1, 4, 4); T_00 = identity."""
        q = self.check_joints(q)
        batch = q.shape[:-1]
        ct, st = np.cos(q), np.sin(q)
        ca, sa = self._cos_alpha, self._sin_alpha
        A = np.zeros(batch + (self.n_joints, 4, 4))
        A[..., 0, 0] = ct
        A[..., 0, 1] = -st * ca
        A[..., 0, 2] = st * sa
        A[..., 0, 3] = self.a * ct
        A[..., 1, 0] = st
        A[..., 1, 1] = ct * ca
        A[..., 1, 2] = -ct * sa
        A[..., 1, 3] = self.a * st
        A[..., 2, 1] = sa
        A[..., 2, 2] = ca
        A[..., 2, 3] = self.d
        A[..., 3, 3] = 1.0
        frames = np.empty(batch + (self.n_joints + 1, 4, 4))
        frames[..., 0, :, :] = np.eye(4)
        for k in range(self.n_joints):
            frames[..., k + 1, :, :] = frames[..., k, :, :] @ A[..., k, :, :]
        return frames

    def fk(self, q) -> np.ndarray:
        """Flange pose T_0n(q): q (..., n) rad -> (..., 4, 4), translation in m (the chain's)."""
        return self.chain.fk(self.check_joints(q))

    def jacobian(self, q) -> np.ndarray:
        """Geometric Jacobian at the flange in the base frame: q (..., n) -> J (..., 6, n).

        Column k = [z_{k-1} x (o_n - o_{k-1}); z_{k-1}]; rows 0-2 in m/rad, rows 3-5 in rad/rad.
        """
        return self.chain.jacobian(self.check_joints(q))

    def sigma_min(self, q) -> np.ndarray:
        """Smallest singular value of J(q): q (..., n) -> (...,) (numpy SVD; reference path)."""
        return self.chain.sigma_min(self.check_joints(q))
