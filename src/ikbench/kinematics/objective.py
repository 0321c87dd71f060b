"""The IK search objective: a target pose, a residual and a singularity penalty (Sections 3.5-3.9).

``PoseProblem.evaluate`` is the solvers' hot path (compiled:
:mod:`ikbench.kinematics.chain_kernels`, :mod:`ikbench.kinematics.dh_kernels` for a DH table);
``PoseProblem.measures`` reports one solution in one compiled call
(:func:`ikbench.kinematics.measure_kernels.pose_measures`, equal to the numpy references of
:mod:`ikbench.kinematics.pose_error` and :meth:`DHRobot.sigma_min` to rounding).

Units: positions m, angles rad (reported rotation errors deg, translations mm). The search
fitness is residual + penalty in squared form (the paper's F_search); the reported objective is
f_pose = sqrt(||e_p||^2 + ||e_R||^2) (what Tables 8, 10 and 12 tabulate).
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import ClassVar, NamedTuple

import numpy as np

from ikbench.kinematics import (
    chain_kernels,
    dh_kernels,
    linalg_kernels,
    measure_kernels,
    pose_error,
)
from ikbench.kinematics.pose import Pose
from ikbench.kinematics.robot import DHRobot

__all__ = ["Penalty", "PoseMeasures", "PoseProblem", "Residual"]


def _positive(key: str, value) -> float:
    """``value`` as a finite float > 0, else ValueError naming the config key."""
    try:
        number = float(value)
    except (TypeError, ValueError):
        raise ValueError(f"{key} must be a positive number, got {value!r}") from None
    if not math.isfinite(number) or number <= 0.0:
        raise ValueError(f"{key} must be a finite number > 0, got {value!r}")
    return number


def _is_kernel_array(arr) -> bool:
    """True for what the kernels are compiled for: a writable C-contiguous float64 ndarray."""
    return (
        type(arr) is np.ndarray
        and arr.dtype == np.float64
        and arr.flags.c_contiguous
        and arr.flags.writeable
    )


def _kind(key: str, value, allowed: tuple[str, ...]) -> str:
    if value not in allowed:
        raise ValueError(f"{key} must be one of {', '.join(allowed)}; got {value!r}")
    return value


@dataclass(frozen=True)
class Penalty:
    """Singularity penalty on sigma_min = smallest singular value of J(q).

    kind: "none"; "barrier" (eq. 15: + eta if sigma_min < eps); "smooth" (eq. 16-17 as printed:
    + eta / (sigma_min + eps)). eta (fitness units) and eps (sigma units) must be > 0.
    """

    kind: str = "barrier"
    eta: float = 1000.0
    eps: float = 1e-4
    KINDS: ClassVar[tuple[str, ...]] = ("none", "barrier", "smooth")
    _CODES: ClassVar[dict[str, int]] = {
        "none": linalg_kernels.PENALTY_NONE,
        "barrier": linalg_kernels.PENALTY_BARRIER,
        "smooth": linalg_kernels.PENALTY_SMOOTH,
    }

    def __post_init__(self) -> None:
        _kind("objective.penalty", self.kind, self.KINDS)
        object.__setattr__(self, "eta", _positive("objective.eta", self.eta))
        object.__setattr__(self, "eps", _positive("objective.eps", self.eps))

    @classmethod
    def from_config(cls, objective: Mapping) -> Penalty:
        """From the config's ``objective`` mapping (keys penalty, eta, eps; defaults above)."""
        default = cls()
        return cls(
            kind=objective.get("penalty", default.kind),
            eta=objective.get("eta", default.eta),
            eps=objective.get("eps", default.eps),
        )

    @property
    def code(self) -> int:
        """Kernel penalty code (linalg_kernels.PENALTY_*)."""
        return self._CODES[self.kind]

    @property
    def needs_sigma_min(self) -> bool:
        return self.kind != "none"

    def value(self, sigma_min) -> np.ndarray:
        """Penalty of sigma_min (...,) (numpy reference of the kernel's branch)."""
        s = np.asarray(sigma_min, dtype=np.float64)
        if self.kind == "barrier":
            return np.where(s < self.eps, self.eta, 0.0)
        if self.kind == "smooth":
            return self.eta / (s + self.eps)
        return np.zeros_like(s)


@dataclass(frozen=True)
class Residual:
    """Pose residual of the search fitness.

    kind "matrix": ||e_p||^2 + ||R_d - R||_F^2 (the paper; m^2 plus unitless);
    kind "physical": ||e_p||^2 + (length_scale * geodesic angle)^2 (m^2; length_scale m/rad > 0).
    form "squared": the residual as above (eq. 18 as printed); "root": its square root, i.e.
    f_pose itself for kind "matrix" (what Tables 8/10/12 tabulate), the penalty added unchanged.
    """

    kind: str = "matrix"
    length_scale: float = 0.25
    form: str = "squared"
    KINDS: ClassVar[tuple[str, ...]] = ("matrix", "physical")
    FORMS: ClassVar[tuple[str, ...]] = ("squared", "root")
    _CODES: ClassVar[dict[str, int]] = {
        "matrix": linalg_kernels.RESIDUAL_MATRIX,
        "physical": linalg_kernels.RESIDUAL_PHYSICAL,
    }

    def __post_init__(self) -> None:
        _kind("objective.residual.kind", self.kind, self.KINDS)
        scale = _positive("objective.residual.length_scale", self.length_scale)
        object.__setattr__(self, "length_scale", scale)
        _kind("objective.residual.form", self.form, self.FORMS)
        if self.form == "root" and self.kind != "matrix":
            raise ValueError("objective.residual.form 'root' needs objective.residual.kind matrix")

    @classmethod
    def from_config(cls, objective: Mapping) -> Residual:
        """From ``objective.residual`` (a mapping with kind, length_scale, or just the kind)."""
        entry = objective.get("residual", {})
        if isinstance(entry, str):
            entry = {"kind": entry}
        if not isinstance(entry, Mapping):
            raise ValueError(f"objective.residual must be a mapping or a kind, got {entry!r}")
        default = cls()
        return cls(
            kind=entry.get("kind", default.kind),
            length_scale=entry.get("length_scale", default.length_scale),
            form=entry.get("form", default.form),
        )

    @property
    def code(self) -> int:
        """Kernel residual code (linalg_kernels.RESIDUAL_*)."""
        return self._CODES[self.kind]

    def value(self, T_d, T) -> np.ndarray:
        """Residual of transforms T (..., 4, 4) against T_d (numpy reference)."""
        T_d, T = np.asarray(T_d, dtype=np.float64), np.asarray(T, dtype=np.float64)
        ep2 = np.sum(pose_error.position_error(T_d[..., :3, 3], T[..., :3, 3]) ** 2, axis=-1)
        if self.kind == "physical":
            angle = pose_error.geodesic_angle(T_d[..., :3, :3], T[..., :3, :3])
            return ep2 + (self.length_scale * angle) ** 2
        eR = pose_error.rotation_error_matrix(T_d[..., :3, :3], T[..., :3, :3])
        squared = ep2 + np.sum(eR**2, axis=-1)
        return np.sqrt(squared) if self.form == "root" else squared


class PoseMeasures(NamedTuple):
    """How good one joint vector is for its target (a named tuple: immutable, and built in a
    fraction of a frozen dataclass's time, which a fast solver's call pays once).

    f_pose: sqrt(||e_p||^2 + ||e_R||^2); fitness: residual + penalty (search objective);
    position_mm: ||e_p|| in mm; rotation_deg: geodesic angle in deg; mse: eq. (27);
    sigma_min: smallest singular value of J(q).
    """

    f_pose: float
    fitness: float
    position_mm: float
    rotation_deg: float
    mse: float
    sigma_min: float

    def as_dict(self) -> dict[str, float]:
        return self._asdict()


@dataclass(frozen=True, eq=False)
class PoseProblem:
    """Reach ``target`` with ``robot``: a Problem for the solvers (box ``lower``/``upper``, rad).

    The robot's chain (a DH table's or a URDF's), target and penalty/residual parameters are
    converted once to contiguous float64 arrays and kernel codes; ``evaluate`` then calls the
    compiled kernel directly. Not thread-safe (one scratch buffer per problem).
    """

    robot: DHRobot
    target: Pose
    penalty: Penalty = field(default_factory=Penalty)
    residual: Residual = field(default_factory=Residual)
    lower: np.ndarray = field(init=False, repr=False)
    upper: np.ndarray = field(init=False, repr=False)
    n_dims: int = field(init=False)
    _args: tuple = field(init=False, repr=False)
    _params: tuple = field(init=False, repr=False)
    _run_args: tuple = field(init=False, repr=False)
    _work: np.ndarray = field(init=False, repr=False)
    _population_kernel: tuple = field(init=False, repr=False)

    def __post_init__(self) -> None:
        if not isinstance(self.penalty, Penalty) or not isinstance(self.residual, Residual):
            raise TypeError("penalty must be a Penalty and residual a Residual")
        n = self.robot.n_joints
        set_ = object.__setattr__
        set_(self, "lower", np.array(self.robot.lower, dtype=np.float64))
        set_(self, "upper", np.array(self.robot.upper, dtype=np.float64))
        set_(self, "n_dims", n)
        p_target = linalg_kernels.kernel_array(self.target.position, (3,))
        R_target = linalg_kernels.kernel_array(self.target.rotation, (9,))
        set_(self, "_args", (*chain_kernels.chain_arrays(self.robot), p_target, R_target))
        set_(
            self,
            "_params",
            (
                int(self.penalty.code),
                float(self.penalty.eta),
                float(self.penalty.eps),
                int(self.residual.code),
                float(self.residual.length_scale),
            ),
        )
        root = self.residual.form == "root"
        set_(self, "_run_args", (self.lower, self.upper, *self._args, *self._params, root))
        set_(self, "_work", np.empty(linalg_kernels.workspace_size(n)))
        set_(self, "_population_kernel", self._choose_population_kernel())

    def _choose_population_kernel(self) -> tuple:
        """(kernel, its arguments between the population and the outputs): the DH kernel on a
        DH table's arrays for a :class:`DHRobot`, else the general chain kernel. On a DH chain
        the two give the same bits (tests/test_urdf_chain.py); the DH kernel skips the chain
        kernel's products with the DH link's exact zeros and ones (the chain kernel takes 1.10x
        its time, docs/costs.md)."""
        targets_and_params = (*self._args[4:], *self._params)
        if isinstance(self.robot, DHRobot):
            return dh_kernels.evaluate_population, (*dh_kernels.dh_arrays(self.robot),
                                                 *targets_and_params)  # fmt: skip
        return chain_kernels.evaluate_population, (*self._args[:4], *targets_and_params)

    @classmethod
    def from_config(cls, robot: DHRobot, target: Pose, objective: Mapping) -> PoseProblem:
        """Problem with Penalty and Residual read from the config's ``objective`` mapping."""
        return cls(robot, target, Penalty.from_config(objective), Residual.from_config(objective))

    def evaluate(self, population, fitness_out, f_pose_out) -> None:
        """Write fitness (N,) and f_pose (N,) of population (N, n) rad into the given buffers.

        ``population`` that is not a writable C-contiguous float64 array is copied first; the
        outputs must be writable C-contiguous float64 arrays (TypeError otherwise). Raises
        ValueError for a wrong shape or a NaN/inf joint value.
        """
        if not _is_kernel_array(population):
            population = linalg_kernels.kernel_array(population)
        if population.ndim != 2:
            raise ValueError(
                f"population must have shape (N, {self.n_dims}), got {population.shape}"
            )
        if not (_is_kernel_array(fitness_out) and _is_kernel_array(f_pose_out)):
            raise TypeError(
                "fitness_out and f_pose_out must be writable C-contiguous float64 arrays"
            )
        self.evaluate_buffers(population, fitness_out, f_pose_out)

    def evaluate_buffers(self, population, fitness_out, f_pose_out) -> None:
        """:meth:`evaluate` without its Python checks, for a caller whose three arrays are
        writable C-contiguous float64 of shapes (N, n), (N,), (N,) (the solvers' shared loop
        owns such buffers); the kernel still checks shapes and NaN/inf joint values."""
        kernel, args = self._population_kernel
        kernel(population, *args, fitness_out, f_pose_out, self._work)
        if self.residual.form == "root":  # matrix residual = f_pose^2: swap it for f_pose
            fitness_out += f_pose_out - f_pose_out * f_pose_out

    @property
    def kernel_args(self) -> tuple:
        """The chain kernels' arguments after q: ``(codes (n,), axes (n, 3), origins (n, 13),
        tip (13,), p_target (3,), R_target (9,))`` (:mod:`ikbench.kinematics.chain_kernels`;
        converted once; do not modify)."""
        return self._args

    @property
    def kernel_params(self) -> tuple:
        """The objective's kernel parameters ``(penalty_code, eta, eps, residual_code,
        length_scale)`` (:func:`ikbench.kinematics.chain_kernels.evaluate_population`)."""
        return self._params

    @property
    def run_args(self) -> tuple:
        """A compiled run's arguments: ``(lower (n,), upper (n,), *kernel_args, *kernel_params,
        root_form)`` (the box in rad, the chain and target, the objective's parameters and
        whether the residual is in root form), built once (do not modify)."""
        return self._run_args

    def measures(self, q) -> PoseMeasures:
        """Report joint vector q (n,) rad (one compiled call, module docstring); ValueError for
        another shape or a NaN/inf value."""
        q = np.array(q, dtype=np.float64)
        if q.shape != (self.n_dims,):
            self.robot.check_joints(q)
            raise ValueError(f"measures expects one joint vector (n,), got shape {q.shape}")
        out = np.empty(6)
        root = self.residual.form == "root"
        if not measure_kernels.pose_measures(q, *self._args, *self._params, root, out):
            self.robot.check_joints(q)
        f_pose, fitness, position_mm, rotation_deg, mse, sigma_min = out.tolist()
        return PoseMeasures(f_pose, fitness, position_mm, rotation_deg, mse, sigma_min)
