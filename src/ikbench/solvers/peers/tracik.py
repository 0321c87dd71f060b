"""TRAC-IK (Beeson & Ames 2015) as a peer solver ("TRAC-IK"), through the optional package
``pytracik`` (``pip install 'ikbench[peers]'``).

The chain is the robot's URDF between its base and tip links: the file of a URDF robot, or what
:func:`ikbench.kinematics.urdf_write.robot_urdf` writes from a DH robot and its joint limits, so any
configured arm works; its joint limits are set to the robot's (those every solver has). One
call of TRAC-IK's ``CartToJnt`` per run, from the seed (``initial_points[0]`` if given, else
``q0``: "home", "nominal" = midpoint of the limits, "random"; see
:mod:`ikbench.solvers.peers._restarts`), with its own random restarts (KDL's Newton and an SQP
run concurrently) until the per-axis twist error is <= ``epsilon`` or the timeout passes:
``budget.time_limit`` if set, else ``timeout`` (s). ``solve_type`` is TRAC-IK's Speed | Distance |
Manip1 | Manip2. stop_reason "tolerance" when TRAC-IK reports a solution, else "time_limit".
TRAC-IK does not report its FK/Jacobian calls: ``evaluations`` is 0 and
``info["evaluations_counted"]`` False. ``search_s`` is the ``ik`` call alone (the target quaternion
is computed before it). Without pytracik, :func:`tracik_module` raises
:class:`OptionalDependencyError` saying how to install it; nothing else needs the package.
"""

from __future__ import annotations

import importlib
import math
import time

import numpy as np
from numba import njit

from ikbench.kinematics.linalg_kernels import kernel_array
from ikbench.solvers.base import Solver, as_generator
from ikbench.solvers.hyperparameters import Hyperparameter
from ikbench.solvers.peers._restarts import RESTART_HYPERPARAMETERS, point_result, start_point

__all__ = ["TracIK", "OptionalDependencyError", "tracik_module", "INSTALL_HINT"]

INSTALL_HINT = "pip install 'ikbench[peers]' (or: pip install pytracik)"
SOLVE_TYPES = ("Speed", "Distance", "Manip1", "Manip2")


class OptionalDependencyError(ImportError):
    """A peer solver's optional package is not installed (the message says how to install it)."""


def tracik_module():
    """The imported ``pytracik`` extension; OptionalDependencyError when it is missing."""
    try:
        return importlib.import_module("pytracik")
    except ImportError as exc:
        raise OptionalDependencyError(
            f"solver TRAC-IK needs the optional package pytracik, which is not installed "
            f"({exc}); install it with: {INSTALL_HINT}"
        ) from None


_CHAINS: dict[tuple, object] = {}
_BY_ROBOT: dict[tuple, tuple[object, object]] = {}


def _chain(robot, timeout: float, epsilon: float, solve_type: str):
    """A cached pytracik.TRAC_IK for (robot, timeout, epsilon, solve type).

    Looked up by the robot object's identity first (no URDF written per call; the entry keeps
    the robot alive, so its id is never reused), then by its URDF text, so equal robots built
    apart share one chain."""
    fast_key = (id(robot), float(timeout), float(epsilon), solve_type)
    entry = _BY_ROBOT.get(fast_key)
    if entry is not None and entry[0] is robot:
        return entry[1]
    module = tracik_module()
    urdf, base, tip = robot.urdf_text, robot.base_link, robot.tip_link
    key = (urdf, base, tip, float(timeout), float(epsilon), solve_type)
    if key not in _CHAINS:
        kind = getattr(module.SolveType, solve_type)
        chain = module.TRAC_IK(base, tip, urdf, timeout, epsilon, kind)
        # the robot's limits, as every other solver has them: pytracik reads a joint with a
        # <safety_controller> (e.g. the Panda's) as limited to [0, 0]
        module.set_joint_limits(chain, [float(v) for v in robot.lower],
                                [float(v) for v in robot.upper])  # fmt: skip
        _CHAINS[key] = chain
    _BY_ROBOT[fast_key] = (robot, _CHAINS[key])
    return _CHAINS[key]


@njit(cache=True)
def quaternion_xyzw(R):
    """Unit quaternion (x, y, z, w), w >= 0, of a rotation matrix R (3, 3) (Shepperd 1978: the
    largest of 4 w^2, 4 x^2, 4 y^2, 4 z^2 picks the stable branch).

    Hand-written because ``scipy.spatial.transform.Rotation.from_matrix(R).as_quat()`` (what
    this replaces; the tests compare them) costs ~100 us per call, more than a quarter of a
    TRAC-IK solve; R is taken as orthonormal (a target's rotation), not re-orthogonalised."""
    trace = R[0, 0] + R[1, 1] + R[2, 2]
    if trace >= R[0, 0] and trace >= R[1, 1] and trace >= R[2, 2]:
        w = 0.5 * math.sqrt(max(0.0, 1.0 + trace))
        s = 0.25 / w
        x, y, z = (R[2, 1] - R[1, 2]) * s, (R[0, 2] - R[2, 0]) * s, (R[1, 0] - R[0, 1]) * s
    elif R[0, 0] >= R[1, 1] and R[0, 0] >= R[2, 2]:
        x = 0.5 * math.sqrt(max(0.0, 1.0 + R[0, 0] - R[1, 1] - R[2, 2]))
        s = 0.25 / x
        w, y, z = (R[2, 1] - R[1, 2]) * s, (R[0, 1] + R[1, 0]) * s, (R[0, 2] + R[2, 0]) * s
    elif R[1, 1] >= R[2, 2]:
        y = 0.5 * math.sqrt(max(0.0, 1.0 - R[0, 0] + R[1, 1] - R[2, 2]))
        s = 0.25 / y
        w, x, z = (R[0, 2] - R[2, 0]) * s, (R[0, 1] + R[1, 0]) * s, (R[1, 2] + R[2, 1]) * s
    else:
        z = 0.5 * math.sqrt(max(0.0, 1.0 - R[0, 0] - R[1, 1] + R[2, 2]))
        s = 0.25 / z
        w, x, y = (R[1, 0] - R[0, 1]) * s, (R[0, 2] + R[2, 0]) * s, (R[1, 2] + R[2, 1]) * s
    if w < 0.0:
        x, y, z, w = -x, -y, -z, -w
    return x, y, z, w


class TracIK(Solver):
    name = "TRAC-IK"
    requires = ("pytracik",)  # the league leaves the solver out without it
    install_hint = INSTALL_HINT
    HYPERPARAMETERS = (
        RESTART_HYPERPARAMETERS[0],  # q0
        Hyperparameter("solve_type", "Speed", "TRAC-IK's solve type.", choices=SOLVE_TYPES),
        Hyperparameter("epsilon", 1e-5, "TRAC-IK's per-axis tolerance (m, rad).",
                       exclusive_minimum=0.0),
        Hyperparameter("timeout", 0.005, "TRAC-IK's time limit per query (s) where the budget "
                       "sets none.", exclusive_minimum=0.0),
    )  # fmt: skip

    @staticmethod
    def warm_up() -> None:
        """Compile (or load) the quaternion kernel outside any timing."""
        quaternion_xyzw(np.eye(3))

    def solve(self, problem, hyperparameters=None, budget=None, rng=None, *, initial_points=None):
        hp = self.resolve(hyperparameters)
        limit = None if budget is None else budget.time_limit
        timeout = hp["timeout"] if limit is None else limit
        chain = _chain(problem.robot, timeout, hp["epsilon"], hp["solve_type"])
        module = tracik_module()
        q0 = start_point(hp["q0"], problem, as_generator(rng), initial_points, budget)
        x, y, z, w = quaternion_xyzw(kernel_array(problem.target.rotation))
        px, py, pz = (float(v) for v in problem.target.position)
        started = time.perf_counter()
        answer = module.ik(chain, q0, px, py, pz, x, y, z, w)
        elapsed = time.perf_counter() - started
        found = bool(answer[0] >= 0)
        q = np.array(answer[1:], dtype=np.float64) if found else q0.copy()
        stop_reason = "tolerance" if found else "time_limit"
        info = {"found": found, "evaluations_counted": False, "timeout_s": float(timeout)}
        return point_result(self.name, problem, q, stop_reason, elapsed, 0, info)
