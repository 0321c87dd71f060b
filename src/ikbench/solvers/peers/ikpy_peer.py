"""ikpy (a popular pure-Python IK library) as a peer solver ("ikpy"), through the optional
package ``ikpy`` (``pip install 'ikbench[peers]'``).

ikpy reads the robot's URDF itself (``ikpy.chain.Chain.from_urdf_file``, numeric, not symbolic),
following the robot's ``path`` of links and joints from the base link; the chain is cut at the
tip link, and only the movable joints are active. So it is also an independent check of our
URDF import (tests compare its FK with ours). Each attempt is one
``Chain.inverse_kinematics_frame`` (scipy least squares on position and full orientation,
``orientation_mode="all"``, at most ``optimizer_budget`` residual evaluations) from a start;
the restarts, the success test (per-axis error <= ``epsilon``) and the time limit are those of
:mod:`ikbench.solvers.peers._restarts`. ikpy reports no FK count: ``evaluations`` counts only
the restart loop's own checks. Without ikpy, solving raises
:class:`~ikbench.solvers.peers.tracik.OptionalDependencyError` saying how to install it.
"""

from __future__ import annotations

import importlib
import os
import tempfile
import warnings

import numpy as np

from ikbench.solvers.hyperparameters import Hyperparameter
from ikbench.solvers.peers import _restarts
from ikbench.solvers.peers._restarts import RESTART_HYPERPARAMETERS, RestartSolver
from ikbench.solvers.peers.tracik import OptionalDependencyError

__all__ = ["IKPy", "ikpy_chain"]

INSTALL_HINT = "pip install 'ikbench[peers]'"
_CHAINS: dict[tuple, tuple] = {}


def _ikpy():
    try:
        return importlib.import_module("ikpy.chain")
    except ImportError as exc:
        raise OptionalDependencyError(
            f"solver ikpy needs the optional package ikpy, which is not installed ({exc}); "
            f"install it with: {INSTALL_HINT}"
        ) from None


def ikpy_chain(robot):
    """(ikpy Chain from the robot's base to its tip link, active mask (links,)), cached per
    URDF and path. ValueError if ikpy's links do not follow the robot's path."""
    key = (robot.urdf_text, tuple(robot.chain.path))
    if key in _CHAINS:
        return _CHAINS[key]
    module = _ikpy()
    path = robot.chain.path
    fd, name = tempfile.mkstemp(suffix=".urdf")
    try:
        with os.fdopen(fd, "w") as handle:
            handle.write(robot.urdf_text)
        with warnings.catch_warnings():  # ikpy warns about every fixed link it makes inactive
            warnings.simplefilter("ignore")
            full = module.Chain.from_urdf_file(name, base_elements=list(path), symbolic=False)
    finally:
        os.unlink(name)
    joints = list(path[1::2])
    names = [link.name for link in full.links[1 : 1 + len(joints)]]
    if names != joints:
        raise ValueError(f"ikpy's chain of {robot.name} follows {names}, not the path {joints}")
    links = full.links[: 1 + len(joints)]
    movable = set(robot.chain.joint_names)
    mask = np.array([link.name in movable for link in links])
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        chain = module.Chain(links, active_links_mask=mask, name=robot.name)
    _CHAINS[key] = (chain, mask)
    return chain, mask


class IKPy(RestartSolver):
    name = "ikpy"
    requires = ("ikpy",)  # the league leaves the solver out without it
    install_hint = INSTALL_HINT
    HYPERPARAMETERS = (
        *RESTART_HYPERPARAMETERS,
        Hyperparameter("optimizer_budget", 200, "Residual evaluations of ikpy's optimizer per "
                       "attempt.", minimum=1),
    )  # fmt: skip

    def attempt(self, problem, hp):
        chain, mask = ikpy_chain(problem.robot)
        target = np.array(problem.target.matrix, dtype=np.float64)
        full = np.zeros(mask.shape[0])
        budget = int(hp["optimizer_budget"])

        def attempt(q0):
            full[mask] = q0
            answer = chain.inverse_kinematics_frame(
                target, initial_position=full, orientation_mode="all", optimizer_budget=budget
            )
            return np.asarray(answer, dtype=np.float64)[mask], 0

        return attempt

    @staticmethod
    def warm_up() -> None:
        _restarts.warm_up()
