"""What a peer from another library needs to load a robot, and how it says it cannot.

* :func:`optional_module`: the peer's optional package, imported on first use; without it an
  :class:`~ikbench.solvers.peers.tracik.OptionalDependencyError` names the package and the
  install command (the league leaves such a solver out, ``setup.league_spec``).
* :class:`CannotLoadError`: the library cannot build its model of this robot (its URDF loader
  refuses the file, or the model it builds is not the chain). The league reports it for that
  robot as "cannot load: <reason>" instead of any success rate (``runs.league_shard``).
* :func:`check_model_fk`: the library's FK of its model against the chain's own FK at a few
  seeded configurations; a model that differs is refused (:class:`CannotLoadError`) rather than
  timed against targets it does not reach.
* :func:`short_reason`: a library's error as one short line, without the file's folder (the
  page shows the reason, never a machine path or the file's contents).
* :class:`ModelCache`: a library's model of each robot, built once per process (a refusal
  too).
"""

from __future__ import annotations

import importlib
import re
from collections.abc import Callable, Hashable
from pathlib import Path

import numpy as np

from ikbench.solvers.peers.tracik import OptionalDependencyError

__all__ = [
    "CannotLoadError", "ModelCache", "optional_module", "check_model_fk", "short_reason",
    "FK_TOLERANCE",
]  # fmt: skip

FK_TOLERANCE = 1e-9  # largest |T_library(q) - T_chain(q)| entry (m; rotation entries 1)
_CHECKED_CONFIGURATIONS = 5
_REASON_CHARS = 160


class CannotLoadError(ValueError):
    """A peer's library cannot load this robot; the message is the reason (one line)."""


def optional_module(module: str, solver: str, package: str, hint: str):
    """The imported ``module`` of ``solver``'s optional ``package``; OptionalDependencyError
    (with the install command ``hint``) when it is not installed."""
    try:
        return importlib.import_module(module)
    except ImportError as exc:
        raise OptionalDependencyError(
            f"solver {solver} needs the optional package {package}, which is not installed "
            f"({exc}); install it with: {hint}"
        ) from None


def short_reason(exc: BaseException, path: str | None = None) -> str:
    """``exc``'s first sentence as one line of at most 160 characters, the folder of ``path``
    left out."""
    text = " ".join(str(exc).split()) or type(exc).__name__
    if path:
        text = text.replace(str(Path(path).parent) + "/", "")
    text = re.split(r"(?<=\.) (?=[A-Z])", text, maxsplit=1)[0]
    text = f"{type(exc).__name__}: {text}"
    return text if len(text) <= _REASON_CHARS else text[: _REASON_CHARS - 3] + "..."


def check_model_fk(library: str, robot, fk: Callable[[np.ndarray], np.ndarray]) -> None:
    """CannotLoadError unless ``fk(q)`` (4, 4), the library's model, equals ``robot.fk(q)``
    within :data:`FK_TOLERANCE` at 5 configurations drawn uniformly in the limits (seed 0)."""
    rng = np.random.default_rng(0)
    worst = 0.0
    for q in rng.uniform(robot.lower, robot.upper, (_CHECKED_CONFIGURATIONS, robot.n_joints)):
        worst = max(worst, float(np.max(np.abs(np.asarray(fk(q)) - robot.fk(q)))))
    if not worst <= FK_TOLERANCE:
        raise CannotLoadError(
            f"{library}'s model of the file is not the chain from {robot.base_link!r} to "
            f"{robot.tip_link!r} (FK differs by {worst:.2g})"
        )


class ModelCache:
    """``build(solver, robot)`` once per robot: looked up by the robot object first (no key
    computed per call; the entry keeps the robot alive, so its id is never reused), then by
    ``key(robot)``, what the model depends on, so equal robots built apart share one model. A
    :class:`CannotLoadError` is the cached outcome too, raised again on every call."""

    def __init__(self, build: Callable, key: Callable[[object], Hashable]) -> None:
        self.build, self.key = build, key
        self.models: dict = {}
        self.by_robot: dict[int, tuple[object, object]] = {}

    def __call__(self, solver: str, robot):
        entry = self.by_robot.get(id(robot))
        if entry is None or entry[0] is not robot:
            key = self.key(robot)
            if key not in self.models:
                try:
                    self.models[key] = self.build(solver, robot)
                except CannotLoadError as exc:
                    self.models[key] = exc
            entry = self.by_robot[id(robot)] = (robot, self.models[key])
        if isinstance(entry[1], CannotLoadError):
            raise entry[1]
        return entry[1]
