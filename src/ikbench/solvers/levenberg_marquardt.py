"""The paper's Levenberg-Marquardt baseline (Sections 3.6.2, 3.9, 4.1 and 6).

Scheme, exactly as implemented:

* Error vector ``e = [e_p; e_o]`` (6,): ``e_p = p_d - p(q)`` in m and the cross-product
  orientation error of eq. (14), ``e_o = 0.5 (n x n_d + s x s_d + a x a_d)`` (dimensionless,
  ``sin(angle) * axis``), where ``[n, s, a]`` are the columns of R(q) and ``[n_d, s_d, a_d]``
  those of R_d.
* Step: ``dq = (J^T J + mu I)^-1 J^T e`` with the geometric Jacobian J (6, n) at the flange in
  the base frame; candidate ``q + dq``.
* Acceptance: the candidate is accepted iff its eq. (19) cost is strictly lower than the
  current one, ``f_LM = ||e_p|| + ||e_o|| + Omega * [sigma_min(J) < eps]`` (Omega =
  ``singular_penalty``, eps = ``singular_eps``; the penalty uses J at the *candidate*). On
  acceptance ``mu *= mu_decrease`` (0.1), on rejection q stays and ``mu *= mu_increase`` (10).
  A step whose linear system cannot be solved (Cholesky breakdown, non-finite step) counts
  as a rejected step.
* Stop: when ``||e|| = sqrt(||e_p||^2 + ||e_o||^2) < tolerance`` (1e-8; the norm of the
  6-vector, *not* f_LM and not f_pose) at the current iterate, or after ``max_iterations``
  steps (accepted and rejected steps both count as an iteration). Two safeguards end a run
  early and are reported in ``stop_reason``: "stalled" when a step no longer changes q in
  float64 (every later step would be smaller still), and "orientation_flip" when ``||e||`` is
  below tolerance but the orientation is more than 90 degrees off (``e_o`` also vanishes at a
  180-degree error); the latter is *not* converged.

Every call to FK + Jacobian is one evaluation (the seed included). The returned joints are
wrapped into [-pi, pi). The reported objective is the metaheuristics' f_pose =
``sqrt(||e_p||^2 + ||R_d - R||_F^2)`` at the returned q.
"""

from __future__ import annotations

import math
import time
from collections.abc import Mapping
from dataclasses import dataclass, fields

import numpy as np
from numba import njit

from ikbench.kinematics import chain_kernels, linalg_kernels, pose_error
from ikbench.kinematics.angles import prismatic_mask, wrap_angles, wrap_revolute
from ikbench.kinematics.pose import Pose
from ikbench.kinematics.robot import DHRobot
from ikbench.solvers.hyperparameters import Hyperparameter

__all__ = [
    "LM_HYPERPARAMETERS",
    "LM_DEFAULTS",
    "LMSettings",
    "LMSettingsError",
    "LMResult",
    "solve_lm",
    "wrap_angles",
    "warm_up",
]


class LMSettingsError(ValueError):
    """An ``lm`` configuration entry that cannot be used (message names the key)."""


# Keys of the config's lm section that configure the workflow, not the solver.
WORKFLOW_KEYS = ("timing_repeats",)

# The LM settings, declared once: LMSettings' defaults and checks, the config schema's lm
# section (ikbench.solvers.solver_schema), LM's hyperparameters and `ikbench solvers LM` read them.
LM_HYPERPARAMETERS = (
    Hyperparameter("mu0", 1.0e-3, "Initial damping.", exclusive_minimum=0),
    Hyperparameter("mu_decrease", 0.1, "Factor on mu after an accepted step.",
                   exclusive_minimum=0, exclusive_maximum=1),
    Hyperparameter("mu_increase", 10.0, "Factor on mu after a rejected step.", exclusive_minimum=1),
    Hyperparameter("tolerance", 1.0e-8, "Stop when ||e|| (6-vector) is below this.",
                   exclusive_minimum=0),
    Hyperparameter("max_iterations", 100, "Cap on LM steps.", minimum=0),
    Hyperparameter("singular_penalty", 1000.0, "Omega of eq. 19.", minimum=0),
    Hyperparameter("singular_eps", 1.0e-4, "sigma_min threshold of the singular guard.",
                   minimum=0),
)  # fmt: skip
LM_DEFAULTS = {h.name: h.default for h in LM_HYPERPARAMETERS}


@dataclass(frozen=True)
class LMSettings:
    """Parameters of the LM baseline (the ``lm`` section of config.yaml; defaults, bounds and
    meanings: :data:`LM_HYPERPARAMETERS`).

    Attributes:
        mu0: initial damping (> 0), added to the diagonal of J^T J.
        mu_decrease: factor applied to mu after an accepted step, in (0, 1).
        mu_increase: factor applied to mu after a rejected step, > 1.
        tolerance: stop when ||e|| (6-vector norm) falls below this, > 0.
        max_iterations: cap on steps (accepted + rejected), integer >= 0.
        singular_penalty: Omega of eq. (19), added to the cost when sigma_min(J) < singular_eps.
        singular_eps: threshold on sigma_min(J), >= 0.
    """

    mu0: float = LM_DEFAULTS["mu0"]
    mu_decrease: float = LM_DEFAULTS["mu_decrease"]
    mu_increase: float = LM_DEFAULTS["mu_increase"]
    tolerance: float = LM_DEFAULTS["tolerance"]
    max_iterations: int = LM_DEFAULTS["max_iterations"]
    singular_penalty: float = LM_DEFAULTS["singular_penalty"]
    singular_eps: float = LM_DEFAULTS["singular_eps"]

    def __post_init__(self) -> None:
        for declaration in LM_HYPERPARAMETERS:
            key = f"lm.{declaration.name}"
            try:
                value = declaration.check("lm", getattr(self, declaration.name), where=key)
            except ValueError as exc:
                raise LMSettingsError(str(exc)) from None
            object.__setattr__(self, declaration.name, value)

    @classmethod
    def from_config(cls, section: Mapping | None) -> LMSettings:
        """Build from the ``lm`` mapping of config.yaml; missing keys take the defaults, keys
        of the workflow (:data:`WORKFLOW_KEYS`) are skipped, other unknown keys raise
        :class:`LMSettingsError` naming them."""
        if section is None:
            return cls()
        if not isinstance(section, Mapping):
            raise LMSettingsError(f"lm must be a mapping of settings, got {type(section).__name__}")
        known = {f.name for f in fields(cls)}
        unknown = sorted(set(section) - known - set(WORKFLOW_KEYS))
        if unknown:
            raise LMSettingsError(f"lm: unknown key(s) {unknown}; expected some of {sorted(known)}")
        return cls(**{key: value for key, value in section.items() if key in known})


@dataclass(frozen=True)
class LMResult:
    """Outcome of one LM solve.

    Attributes:
        q: final joints (n,), rad, wrapped into [-pi, pi).
        iterations: steps taken (accepted + rejected).
        residual: final ||e|| (6-vector [e_p (m); e_o]).
        converged: ||e|| < tolerance with an orientation error below 90 degrees.
        time_s: wall time of the solve (seed evaluation included), s.
        evaluations: FK + Jacobian evaluations (seed included).
        f_pose: sqrt(||e_p||^2 + ||R_d - R||_F^2) at q (the metaheuristics' reported objective).
        history: ||e|| of the current iterate after each iteration, (iterations + 1,).
        stop_reason: "tolerance", "max_iterations", "stalled" or "orientation_flip".
        sigma_min: smallest singular value of J at q.
        mu: damping after the last iteration.
    """

    q: np.ndarray
    iterations: int
    residual: float
    converged: bool
    time_s: float
    evaluations: int
    f_pose: float
    history: np.ndarray
    stop_reason: str = "tolerance"
    sigma_min: float = float("nan")
    mu: float = float("nan")


# ---------------------------------------------------------------------------- compiled backend
class _Kinematics:
    """Compiled FK + Jacobian + eq. (14) error of one target
    (:mod:`ikbench.kinematics.chain_kernels`).

    Calling it with q (n,) rad fills T (4, 4), J (6, n) and e (6,) in place and returns
    sigma_min(J) (one-sided Jacobi, :func:`ikbench.kinematics.linalg_kernels.sigma_min`).
    """

    def __init__(self, robot: DHRobot, target: Pose) -> None:
        # Writable copies: numba types read-only arrays (DHRobot's, Pose's) as a different
        # signature, which would mean a second compilation next to the warmed-up one.
        arrays = (*chain_kernels.chain_arrays(robot), target.position, target.rotation.reshape(9))
        self.args = tuple(np.array(x, dtype=np.float64, order="C") for x in arrays)

    def __call__(self, q: np.ndarray, T: np.ndarray, J: np.ndarray, e: np.ndarray) -> float:
        chain_kernels.pose_error_jacobian(q, *self.args, T, J, e)
        return linalg_kernels.sigma_min(J)


# ---------------------------------------------------------------------------- solver
class _Iterate:
    """Buffers describing one q: T (4, 4), J (6, n), e (6,), sigma_min, ||e|| and f_LM cost."""

    __slots__ = ("q", "T", "J", "e", "sigma_min", "norm", "cost")

    def __init__(self, n: int) -> None:
        self.q = np.empty(n)
        self.T = np.empty((4, 4))
        self.J = np.empty((6, n))
        self.e = np.empty(6)
        self.sigma_min = self.norm = self.cost = math.nan

    def evaluate(self, kinematics: _Kinematics, settings: LMSettings) -> None:
        """Fill T, J, e, sigma_min, ||e|| and the eq. (19) cost at ``self.q``."""
        self.sigma_min = kinematics(self.q, self.T, self.J, self.e)
        e = self.e
        ep = math.sqrt(e[0] * e[0] + e[1] * e[1] + e[2] * e[2])
        eo = math.sqrt(e[3] * e[3] + e[4] * e[4] + e[5] * e[5])
        self.norm = math.hypot(ep, eo)
        penalty = settings.singular_penalty if self.sigma_min < settings.singular_eps else 0.0
        self.cost = ep + eo + penalty
        if not math.isfinite(self.cost):
            self.cost = math.inf


_STEP_TAKEN, _STEP_FAILED, _STEP_NULL = 0, 1, 2


@njit(cache=True)
def solve_damped(J, e, mu, L, g):
    """g <- (J^T J + mu I)^-1 J^T e by a row-by-row Cholesky factorisation, in place.

    J (m, n), e (m,), mu > 0; L (n, n) is scratch, g (n,) the output. Returns False when the
    factorisation breaks down (a non-positive pivot). Shared by the paper's LM (m = 6) and the
    least-squares peer (m = 12); numpy.linalg would allocate per call in the hot loop. The
    sums (:func:`normal_equations`, into L and g) and the factorisation of the damped matrix
    (:func:`solve_normal_inplace`) are apart, so that a caller re-solving the same J and e with
    another mu (an LM step after a rejected one) keeps the sums: the same bits.
    """
    normal_equations(J, e, L, g)
    return solve_normal_inplace(L, g, mu)


@njit(cache=True, inline="always")
def normal_equations(J, e, G, b):
    """The lower triangle of J^T J into G (n, n) and J^T e into b (n,): each entry one sum over
    the rows r = 0..m-1 of J (m, n) and e (m,), from 0.0."""
    m, n = J.shape
    for i in range(n):
        s = 0.0
        for r in range(m):
            s += J[r, i] * e[r]
        b[i] = s
        for j in range(i + 1):
            s = 0.0
            for r in range(m):
                s += J[r, i] * J[r, j]
            G[i, j] = s


@njit(cache=True, inline="always")
def solve_from_sums(G, b, mu, L, g):
    """g <- (G + mu I)^-1 b from sums kept by :func:`normal_equations` (G (n, n), lower
    triangle, and b (n,) are left as they are; L (n, n) is scratch): what :func:`solve_damped`
    computes, for a caller re-solving one J and e at another mu. False at a non-positive
    pivot."""
    n = b.shape[0]
    for i in range(n):
        g[i] = b[i]
        for j in range(i + 1):
            L[i, j] = G[i, j]
    return solve_normal_inplace(L, g, mu)


@njit(cache=True, inline="always")
def solve_normal_inplace(L, g, mu):
    """g <- (G + mu I)^-1 g, G the lower triangle of L (n, n) (:func:`normal_equations`),
    which becomes the Cholesky factor of G + mu I (row by row, in place: entry (i, j) is read
    before it is overwritten); False at a non-positive pivot (L and g are then partly
    overwritten)."""
    n = g.shape[0]
    for i in range(n):
        for j in range(i + 1):
            s = L[i, j]
            if i == j:
                s += mu
            for k in range(j):  # L[i, j] of A = L L^T
                s -= L[i, k] * L[j, k]
            if i == j:
                if not s > 0.0:
                    return False
                L[i, i] = math.sqrt(s)
            else:
                L[i, j] = s / L[j, j]
    for i in range(n):  # L y = g
        for k in range(i):
            g[i] -= L[i, k] * g[k]
        g[i] /= L[i, i]
    for i in range(n - 1, -1, -1):  # L^T dq = y
        for k in range(i + 1, n):
            g[i] -= L[k, i] * g[k]
        g[i] /= L[i, i]
    return True


@njit(cache=True)
def _damped_step(q, J, e, mu, L, g, q_out):
    """Candidate q_out = q + (J^T J + mu I)^-1 J^T e, all (n,), in place (:func:`solve_damped`).

    J (6, n), e (6,); L (n, n) and g (n,) are scratch. Returns _STEP_TAKEN, _STEP_FAILED (the
    factorisation broke down or the step is not finite) or _STEP_NULL (q_out == q in float64).
    """
    if not solve_damped(J, e, mu, L, g):
        return _STEP_FAILED
    n = q.shape[0]
    moved = False
    for i in range(n):
        if not math.isfinite(g[i]):
            return _STEP_FAILED
        q_out[i] = q[i] + g[i]
        moved = moved or q_out[i] != q[i]
    return _STEP_TAKEN if moved else _STEP_NULL


def solve_lm(
    robot: DHRobot,
    target: Pose,
    q0=None,
    settings: LMSettings | None = None,
) -> LMResult:
    """Solve the IK of ``target`` by the paper's damped least squares from ``q0`` (n,) rad
    (default ``robot.home``). See the module docstring for the exact scheme."""
    settings = LMSettings() if settings is None else settings
    start = time.perf_counter()
    kinematics = _Kinematics(robot, target)
    n = robot.n_joints
    current, candidate = _Iterate(n), _Iterate(n)
    current.q[:] = robot.check_joints(robot.home if q0 is None else q0)
    current.evaluate(kinematics, settings)
    L, g = np.empty((n, n)), np.empty(n)
    history = np.empty(settings.max_iterations + 1)
    history[0] = current.norm
    mu, iterations, evaluations = settings.mu0, 0, 1
    stop_reason = "max_iterations"
    while True:
        if current.norm < settings.tolerance:
            flipped = pose_error.geodesic_angle(target.rotation, current.T[:3, :3]) > 0.5 * np.pi
            stop_reason = "orientation_flip" if flipped else "tolerance"
            break
        if iterations >= settings.max_iterations:
            break
        iterations += 1
        status = _damped_step(current.q, current.J, current.e, mu, L, g, candidate.q)
        if status == _STEP_NULL:
            history[iterations] = current.norm
            stop_reason = "stalled"
            break
        accepted = False
        if status == _STEP_TAKEN:
            candidate.evaluate(kinematics, settings)
            evaluations += 1
            accepted = candidate.cost < current.cost
        if accepted:
            current, candidate = candidate, current
            mu *= settings.mu_decrease
        else:
            mu *= settings.mu_increase
        history[iterations] = current.norm
    elapsed = time.perf_counter() - start
    return LMResult(
        q=wrap_revolute(current.q, prismatic_mask(robot)),
        iterations=iterations,
        residual=current.norm,
        converged=stop_reason == "tolerance",
        time_s=elapsed,
        evaluations=evaluations,
        f_pose=float(pose_error.f_pose(target.matrix, current.T)),
        history=history[: iterations + 1].copy(),
        stop_reason=stop_reason,
        sigma_min=current.sigma_min,
        mu=mu,
    )


def warm_up() -> None:
    """Compile (or load from numba's cache) everything a solve runs, by one solve of a small
    3-joint arm; call it before timing. (Not the chain's population kernel, which LM does not
    run: the compile job compiles it beside this.)"""
    linalg_kernels.warm_up()
    chain_kernels.warm_up_fk()
    arm = DHRobot(
        a=[0.3, 0.2, 0.0],
        alpha=[0.5 * np.pi, 0.0, 0.0],
        d=[0.1, 0.0, 0.05],
        lower=[-np.pi] * 3,
        upper=[np.pi] * 3,
        home=[0.1, 0.2, 0.3],
        name="warm_up",
    )
    solve_lm(arm, Pose.from_transform("warm_up", arm.fk([0.2, 0.3, 0.1])))
