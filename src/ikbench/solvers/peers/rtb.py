"""The Robotics Toolbox for Python's compiled IK solvers as peers: "RTB-LM", "RTB-GN", "RTB-NR"
(optional package ``roboticstoolbox-python``, ``pip install 'ikbench[peers]'``).

The model is the toolbox's own: its URDF loader (``URDF_read``, which runs xacro on every file)
reads the file the robot was loaded from (``robot.source``; for a DH robot the URDF that
:func:`ikbench.kinematics.urdf_write.robot_urdf` writes, in a temporary file), ``Robot(links)``
builds the tree and ``Robot.ets(start=base_link, end=tip_link)`` the path as an ETS, whose C++ FK
and Jacobian the solvers call. What it needed (and the league does): the directory of every
``package://NAME`` and ``$(find NAME)`` the file names, found beside the file as ikbench's own
loader finds them and registered with ``xacrodoc.packages`` (the toolbox's xacro step resolves
mesh paths even though IK never reads a mesh; a name found nowhere is a "cannot load"); the
toolbox's ``ets(start=...)`` begins with the start link's own transform from its parent, which
is taken off again (a start link whose own joint moves cannot be loaded); the path's joints
renumbered 0..n-1 (on a branch of a tree, Baxter's left arm, the ETS keeps the tree's joint
numbers 10-16, with which its C++ solvers read past the end of the 7 joint values and never
converge, while its Python ``fkine`` is right); and the joint limits
set to the robot's (those every solver has: the file's continuous joints carry whatever limits
the file wrote). Its FK is checked against the chain's (:func:`~._loading.check_model_fk`)
before any query. A file its loader refuses, a package it cannot find or a model that differs
raises :class:`~._loading.CannotLoadError` ("cannot load: <reason>" in the league).

Each attempt is one call of the ETS's ``ik_LM`` / ``ik_GN`` / ``ik_NR`` (C++) from the start with
``ilimit`` iterations (the toolbox's default 30), ``slimit = 1`` search (the restarts, the success
test and the time limit are those of :mod:`ikbench.solvers.peers._restarts`, so every restart is
drawn from the run's generator; the toolbox's own restarts draw from C's unseeded ``rand`` and
know no time limit), ``tol = epsilon^2 / 2`` (its stop test is E = 0.5 ||e||^2 < tol, e = [p_d -
p; rotation vector of R_d R^T], so it stops once ||e|| < epsilon, which implies our per-axis test
on e), ``joint_limits=True`` (the toolbox rejects an answer beyond the limits after moving it by
whole turns) and no mask. RTB-LM's ``method`` is chan (damping ``k * E``, the toolbox's default),
wampler (``k``) or sugihara (``E + k``); ``k`` 0 takes the method's default below (chan the
toolbox's 1.0; wampler and sugihara 1e-4, the small end of the toolbox's guide, 0.01-0.0001 and
0.1-0.0001: larger values failed most random UR3 queries within 30 iterations here). RTB-GN and
RTB-NR take ``pinv`` and ``pinv_damping`` (the toolbox's defaults: pseudo-inverse, no damping).
Evaluations = the toolbox's reported iterations (an FK each, and a Jacobian on all but the last).
"""

from __future__ import annotations

import copy
import os
import re
import tempfile
import warnings
from pathlib import Path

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

__all__ = ["RtbLM", "RtbGN", "RtbNR", "toolbox_chain", "INSTALL_HINT", "LM_METHODS"]

PACKAGE = "roboticstoolbox-python"
INSTALL_HINT = "pip install 'ikbench[peers]' (or: pip install roboticstoolbox-python)"
LM_METHODS = {"chan": 1.0, "wampler": 1e-4, "sugihara": 1e-4}  # method -> its default k
_PACKAGE_NAMES = re.compile(r"package://([^/\"'\s]+)/|\$\(find ([^)\s]+)\)")


def _toolbox(solver: str):
    return optional_module("roboticstoolbox", solver, PACKAGE, INSTALL_HINT)


def _register_packages(path: Path) -> None:
    """Register with xacrodoc the directory of every package the file names that ikbench's own
    xacro expansion finds (:meth:`ikbench.kinematics.xacro_child.Confinement.find`: beside the
    file or an ancestor, inside its package folder or a ROS package); the others are left for
    the toolbox to miss."""
    from xacrodoc import packages

    from ikbench.kinematics.chain import ChainError
    from ikbench.kinematics.urdf_xml import MAX_URDF_BYTES
    from ikbench.kinematics.xacro_child import Confinement, Refused
    from ikbench.kinematics.xacro_expand import package_folder
    from ikbench.untrusted import read_bounded

    text = read_bounded(path, MAX_URDF_BYTES, ChainError, "robot file").decode(errors="replace")
    confinement = Confinement(str(path), [str(package_folder(path))], MAX_URDF_BYTES)
    found = {}
    for match in _PACKAGE_NAMES.finditer(text):
        name = match.group(1) or match.group(2)
        try:
            found[name] = confinement.find(name)
        except Refused:
            continue
    packages.update_package_cache(found)


def _source_file(robot) -> tuple[Path, bool]:
    """(the file the robot was loaded from, whether it is a temporary file written here)."""
    source = getattr(robot, "source", None)
    if source:
        return Path(source), False
    fd, name = tempfile.mkstemp(suffix=".urdf")
    with os.fdopen(fd, "w") as handle:
        handle.write(robot.urdf_text)
    return Path(name), True


def _renumbered(toolbox, ets):
    """The ETS with its joints numbered 0..n-1 along the path (a path cut from a tree keeps the
    tree's joint numbers, with which the C++ solvers index past the end of a length-n q)."""
    elements = [copy.deepcopy(et) for et in ets]
    joints = [et for et in elements if et.isjoint]
    for index, et in enumerate(joints):
        et.jindex = index
    return toolbox.ETS(elements)


def _load_ets(solver: str, robot):
    """The toolbox's ETS of the robot's path (module docstring); CannotLoadError naming why
    not."""
    toolbox = _toolbox(solver)
    from roboticstoolbox.models.URDF.URDFRobot import URDF_read

    path, temporary = _source_file(robot)
    try:
        with warnings.catch_warnings():  # its loader warns about every mesh and deprecation
            warnings.simplefilter("ignore")
            _register_packages(path)
            links, name, _ = URDF_read(str(path))
            model = toolbox.Robot(links, name=name)
            base = model.link_dict[robot.base_link]
            ets = model.ets(start=robot.base_link, end=robot.tip_link)
    except Exception as exc:  # the loader raises its own URDFError, ValueError, KeyError, ...
        raise CannotLoadError(short_reason(exc, str(path))) from None
    finally:
        if temporary:
            path.unlink()
    if base.ets.n > 0:
        raise CannotLoadError(f"base_link {robot.base_link!r} is moved by its own joint")
    if len(base.ets) > 0:
        ets = base.ets.inv() * ets
    ets = _renumbered(toolbox, ets)
    if ets.n != robot.n_joints:
        raise CannotLoadError(f"the toolbox's path has {ets.n} joints, the chain {robot.n_joints}")
    ets.qlim = np.vstack([robot.lower, robot.upper])
    check_model_fk("the toolbox", robot, lambda q: ets.fkine(q).A)
    return ets


def _chain_key(robot) -> tuple:
    return (getattr(robot, "source", None), robot.urdf_text, robot.base_link, robot.tip_link,
            robot.lower.tobytes(), robot.upper.tobytes())  # fmt: skip


# toolbox_chain(solver, robot): the ETS of the robot, built once (CannotLoadError if it cannot)
toolbox_chain = ModelCache(_load_ets, _chain_key)


ILIMIT = Hyperparameter(
    "ilimit",
    30,
    "The toolbox's iterations per attempt (its ilimit; one attempt is one call with slimit 1).",
    minimum=1,
)


class _ToolboxPeer(RestartSolver):
    """One toolbox solver under the shared restarts; subclasses name it and its settings."""

    method_name = ""
    requires = ("roboticstoolbox",)
    install_hint = INSTALL_HINT

    def settings(self, hp: dict) -> dict:
        """The keyword arguments of the toolbox call after the target and start."""
        tol = 0.5 * float(hp["epsilon"]) ** 2
        return {"ilimit": int(hp["ilimit"]), "slimit": 1, "tol": tol, "joint_limits": True}

    def attempt(self, problem, hp):
        call = getattr(toolbox_chain(self.name, problem.robot), self.method_name)
        target = np.array(problem.target.matrix, dtype=np.float64)
        settings = self.settings(hp)

        def attempt(q0):
            solution = call(target, q0=q0, **settings)
            return np.array(solution.q, dtype=np.float64), int(solution.iterations)

        return attempt

    @staticmethod
    def warm_up() -> None:
        _restarts.warm_up()


class RtbLM(_ToolboxPeer):
    name = "RTB-LM"
    method_name = "ik_LM"
    HYPERPARAMETERS = (
        *RESTART_HYPERPARAMETERS,
        ILIMIT,
        Hyperparameter("method", "chan", "The toolbox's damping: chan (k E), wampler (k) or "
                       "sugihara (E + k).", choices=tuple(LM_METHODS)),
        Hyperparameter("k", 0.0, "The damping's gain; 0 takes the method's default (chan 1.0, "
                       "wampler and sugihara 1e-4).", minimum=0.0),
    )  # fmt: skip

    def settings(self, hp):
        k = float(hp["k"]) or LM_METHODS[hp["method"]]
        return {**super().settings(hp), "k": k, "method": hp["method"]}


class _PseudoInversePeer(_ToolboxPeer):
    HYPERPARAMETERS = (
        *RESTART_HYPERPARAMETERS,
        ILIMIT,
        Hyperparameter("pinv", True, "The toolbox's step: the pseudo-inverse of J (true) or its "
                       "transpose."),
        Hyperparameter("pinv_damping", 0.0, "Damping added to the pseudo-inverse (0: none, the "
                       "toolbox's default).", minimum=0.0),
    )  # fmt: skip

    def settings(self, hp):
        extra = {"pinv": bool(hp["pinv"]), "pinv_damping": float(hp["pinv_damping"])}
        return {**super().settings(hp), **extra}


class RtbGN(_PseudoInversePeer):
    name = "RTB-GN"
    method_name = "ik_GN"


class RtbNR(_PseudoInversePeer):
    name = "RTB-NR"
    method_name = "ik_NR"
