"""The closed-loop IK that Pinocchio's documentation teaches, as a peer: "Pinocchio-CLIK"
(package ``pin``, installed by the test extra; ``pip install pin``).

Pinocchio ships no IK solver; its documentation teaches one (the inverse-kinematics example of
its "Examples" chapter: damped least squares on the SE(3) log error, what its users write). This
is that loop on Pinocchio's compiled kinematics, written here:

    forwardKinematics(q); iMd = oMi[J].actInv(oMdes); err = log6(iMd)
    stop if ||err|| < tolerance
    Jq = -Jlog6(iMd.inverse()) computeJointJacobian(q, J)
    v = -Jq^T (Jq Jq^T + damp I)^-1 err;  q = integrate(q, v dt)

at most ``max_iterations`` times per attempt. J is the chain's last joint and oMdes the target
moved to it (base placement o_M_base, target, then the tip's fixed placement in the joint
undone), so the loop runs on the joint frame as the documentation's does. The model is
Pinocchio's own reading of the document the chain was loaded from (``buildModelFromXML`` of
``robot.urdf_text``: the file's text, or its xacro expansion); every joint off the path from
``base_link`` to ``tip_link`` stays at its neutral value, the step moving the path's joints
only (the Jacobian's columns of the path; Pinocchio's ``buildReducedModel``, which would do
the same, refuses a model with a joint and a link of one name, as the SO-100's "gripper");
continuous joints are Pinocchio's (cos, sin) pairs, converted to and from the chain's angles.
Its FK is checked against the chain's before any query (:func:`~._loading.check_model_fk`); a
document it refuses or a model that differs raises :class:`~._loading.CannotLoadError`.

Settings: ``damp`` 1e-12 (the documentation's value); ``dt`` 1.0, where the documentation's
example takes 0.1 (and eps 1e-4, IT_MAX 1000): with 0.1 the error shrinks by a factor 0.9 per
step near the solution, so the league's 1e-5 needs ~100 more steps than with the full step, whose
convergence is quadratic (docs/league.md gives the measurement); ``tolerance`` 1e-10 on ||err||
(rad and m of the joint frame; the per-axis test at the tip follows once the step is quadratic)
and ``max_iterations`` 50. The doc's loop ignores joint limits, and so does this one: an answer
beyond a limit is moved in by whole turns where it can be and otherwise fails the check and
restarts. The restarts, the success test and the time limit are those of
:mod:`ikbench.solvers.peers._restarts`. Evaluations = forwardKinematics calls.
"""

from __future__ import annotations

import numpy as np

from ikbench.solvers.hyperparameters import Hyperparameter
from ikbench.solvers.peers import _restarts
from ikbench.solvers.peers._loading import (
    CannotLoadError,
    ModelCache,
    check_model_fk,
    optional_module,
    short_reason,
)
from ikbench.solvers.peers._restarts import RESTART_HYPERPARAMETERS, RestartSolver

__all__ = ["PinocchioCLIK", "clik_model", "ClikModel", "INSTALL_HINT"]

INSTALL_HINT = "pip install 'ikbench[test]' (or: pip install pin)"


def _pinocchio(solver: str):
    return optional_module("pinocchio", solver, "pin", INSTALL_HINT)


class ClikModel:
    """Pinocchio's model of one robot's file, the path's joints and the maps between the
    chain's angles q (n,) and Pinocchio's configuration (nq,) (off-path joints neutral)."""

    def __init__(self, pin, robot) -> None:
        model = pin.buildModelFromXML(robot.urdf_text)
        names = robot.chain.joint_names
        ids = [model.getJointId(name) for name in names]
        if any(i >= model.njoints for i in ids):  # getJointId's "not found" is njoints
            raise CannotLoadError(f"Pinocchio's model has no joint of {list(names)}")
        base = model.getFrameId(robot.base_link, pin.BODY)
        tip = model.getFrameId(robot.tip_link, pin.BODY)
        if int(model.frames[tip].parentJoint) != ids[-1]:
            raise CannotLoadError(f"Pinocchio's {robot.tip_link!r} does not follow {names[-1]!r}")
        self.pin, self.model, self.data = pin, model, model.createData()
        self.neutral = pin.neutral(model)
        pin.framesForwardKinematics(model, self.data, self.neutral)
        self.base = self.data.oMf[base].copy()  # the path's joints all lie below the base
        self.joint = ids[-1]
        self.tip_in_joint = model.frames[tip].placement.copy()
        joints = [model.joints[i] for i in ids]
        self.index = np.array([j.idx_q for j in joints])
        self.columns = np.array([j.idx_v for j in joints])
        self.pairs = np.array([j.nq == 2 for j in joints])
        self.nq, self.nv = int(model.nq), int(model.nv)

    def configuration(self, q: np.ndarray) -> np.ndarray:
        """Pinocchio's configuration (nq,) of the chain's q (n,): (cos, sin) where continuous."""
        qp = self.neutral.copy()
        qp[self.index] = np.where(self.pairs, np.cos(q), q)
        qp[self.index[self.pairs] + 1] = np.sin(q[self.pairs])
        return qp

    def angles(self, qp: np.ndarray) -> np.ndarray:
        """The chain's q (n,) of Pinocchio's configuration qp (nq,)."""
        q = qp[self.index].copy()
        cos, sin = qp[self.index[self.pairs]], qp[self.index[self.pairs] + 1]
        q[self.pairs] = np.arctan2(sin, cos)
        return q

    def tip_pose(self, q: np.ndarray) -> np.ndarray:
        """FK of the tip in the base frame (4, 4) at the chain's q, through Pinocchio."""
        self.pin.forwardKinematics(self.model, self.data, self.configuration(q))
        pose = self.base.actInv(self.data.oMi[self.joint] * self.tip_in_joint)
        return pose.homogeneous

    def joint_target(self, target: np.ndarray):
        """oMdes of the last joint (pin.SE3) for the tip target (4, 4) in the base frame."""
        return self.base * self.pin.SE3(target) * self.tip_in_joint.inverse()


def _load(solver: str, robot) -> ClikModel:
    pin = _pinocchio(solver)
    try:
        model = ClikModel(pin, robot)
    except CannotLoadError:
        raise
    except Exception as exc:  # Pinocchio raises ValueError / RuntimeError on a bad document
        raise CannotLoadError(short_reason(exc)) from None
    check_model_fk("Pinocchio", robot, model.tip_pose)
    return model


# clik_model(solver, robot): the ClikModel of the robot, built once (CannotLoadError if not)
clik_model = ModelCache(_load, lambda robot: (robot.urdf_text, robot.base_link, robot.tip_link))


class PinocchioCLIK(RestartSolver):
    name = "Pinocchio-CLIK"
    HYPERPARAMETERS = (
        *RESTART_HYPERPARAMETERS,
        Hyperparameter("dt", 1.0, "Step of the integration q <- integrate(q, dt v) (the "
                       "documentation's 0.1 is slower here).", exclusive_minimum=0.0, maximum=1.0),
        Hyperparameter("damp", 1e-12, "Damping of the least squares J^T (J J^T + damp I)^-1.",
                       minimum=0.0),
        Hyperparameter("tolerance", 1e-10, "Stop an attempt when the SE(3) log error's norm is "
                       "below this.", exclusive_minimum=0.0),
        Hyperparameter("max_iterations", 50, "Iterations per attempt.", minimum=1),
    )  # fmt: skip
    requires = ("pinocchio",)
    install_hint = INSTALL_HINT

    def attempt(self, problem, hp):
        clik = clik_model(self.name, problem.robot)
        pin, model, data, joint = clik.pin, clik.model, clik.data, clik.joint
        desired = clik.joint_target(np.asarray(problem.target.matrix, dtype=np.float64))
        dt, tolerance, steps = float(hp["dt"]), float(hp["tolerance"]), int(hp["max_iterations"])
        damping = float(hp["damp"]) * np.eye(6)
        columns, velocity = clik.columns, np.zeros(clik.nv)  # the path's joints move, no other

        def attempt(q0):
            qp = clik.configuration(q0)
            for used in range(1, steps + 1):
                pin.forwardKinematics(model, data, qp)
                iMd = data.oMi[joint].actInv(desired)
                err = pin.log(iMd).vector
                if np.linalg.norm(err) < tolerance or used == steps:
                    break
                J = pin.computeJointJacobian(model, data, qp, joint)[:, columns]
                J = -pin.Jlog6(iMd.inverse()) @ J
                velocity[columns] = -J.T @ np.linalg.solve(J @ J.T + damping, err)
                qp = pin.integrate(model, qp, velocity * dt)
            return clik.angles(qp), used

        return attempt

    @staticmethod
    def warm_up() -> None:
        _restarts.warm_up()
