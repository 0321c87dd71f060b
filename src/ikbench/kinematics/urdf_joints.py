"""What yourdfpy reads from the joints of a URDF chain (:mod:`ikbench.kinematics.urdf_load` hands
it a document of the chain's joints alone): per joint its name, type, axis, limits and mimic
tag, remembered on disk under the SHA-256 of that document's bytes.

Importing yourdfpy imports trimesh (and networkx, scipy.spatial): ~0.7 s in a fresh process,
which every job that loads a URDF robot and every Snakemake start that checks one paid. The
facts depend on the document's bytes and yourdfpy's version alone, so they are memoised by the
bytes (:mod:`ikbench.storage.content_memo`): other bytes, another key; the memo's version names
yourdfpy's version and this module's source, so another reader's entries are ignored.

The memo is ``<package>/__pycache__/urdf-joints.json`` (``IKBENCH_URDF_MEMO`` names another
file; set empty, no memo is used). A document yourdfpy refuses is not remembered: it raises
:class:`~ikbench.kinematics.chain.ChainError` every time.
"""

from __future__ import annotations

import hashlib
import importlib.metadata
import io
import math
import os
from dataclasses import dataclass
from pathlib import Path

from ikbench.kinematics.chain import ChainError
from ikbench.storage.content_memo import code_version, memo_at
from ikbench.untrusted import shown

__all__ = ["JointFacts", "chain_joint_facts", "memo_path"]

MEMO_VARIABLE = "IKBENCH_URDF_MEMO"
MAX_MEMO_BYTES = 4 * 1024 * 1024
MAX_ENTRIES = 512  # chains (documents), each a few joints


@dataclass(frozen=True)
class JointFacts:
    """One joint as yourdfpy read it: axis (3,) as given (not normalised), lower and upper as
    given (None where the <limit> or its attribute is absent), mimic: the joint it mimics."""

    name: str
    type: str
    axis: tuple[float, ...]
    lower: float | None
    upper: float | None
    mimic: str | None

    def encoded(self) -> list:
        return [self.name, self.type, list(self.axis), self.lower, self.upper, self.mimic]

    @classmethod
    def decoded(cls, entry) -> JointFacts:
        """The facts of a memo entry; ValueError (or TypeError) for one of another shape."""
        name, kind, axis, lower, upper, mimic = entry
        if not (isinstance(name, str) and isinstance(kind, str)):
            raise ValueError("name and type")
        if mimic is not None and not isinstance(mimic, str):
            raise ValueError("mimic")
        limits = tuple(None if v is None else float(v) for v in (lower, upper))
        return cls(name, kind, tuple(float(v) for v in axis), *limits, mimic)


def memo_path() -> Path | None:
    """The memo file this process uses (see the module docstring), or None for none."""
    configured = os.environ.get(MEMO_VARIABLE)
    if configured is not None:
        return Path(configured) if configured else None
    return Path(__file__).resolve().parent.parent / "__pycache__" / "urdf-joints.json"


def _version() -> str:
    return code_version(__file__, "yourdfpy", importlib.metadata.version("yourdfpy"))


def _number(value) -> float | None:
    return None if value is None else float(value)


def _parsed(path: Path, document: bytes) -> list[JointFacts]:
    """yourdfpy's model of the joints of ``document`` (no meshes, no scene graph); ChainError
    naming ``path`` when it refuses the document."""
    import yourdfpy

    try:
        model = yourdfpy.URDF.load(
            io.BytesIO(document),
            build_scene_graph=False,
            build_collision_scene_graph=False,
            load_meshes=False,
            load_collision_meshes=False,
        ).robot
    except Exception as exc:  # yourdfpy reports malformed elements as whatever fails first
        raise ChainError(
            f"{path}: the joints of the chain do not parse as URDF: {type(exc).__name__}: "
            f"{shown(str(exc))}"
        ) from None
    facts = []
    for joint in model.joints:
        limit = joint.limit
        axis = [math.nan] * 3 if joint.axis is None else [float(v) for v in joint.axis]
        facts.append(JointFacts(
            joint.name, joint.type, tuple(axis),
            _number(limit.lower) if limit is not None else None,
            _number(limit.upper) if limit is not None else None,
            joint.mimic.joint if joint.mimic is not None else None,
        ))  # fmt: skip
    return facts


def chain_joint_facts(path: Path, document: bytes) -> dict[str, JointFacts]:
    """joint name -> :class:`JointFacts` of every joint of ``document`` (the chain's joints,
    read from the file ``path``, which messages name), from the memo when these bytes were
    read before."""
    where = memo_path()
    if where is None:
        return {j.name: j for j in _parsed(path, document)}
    memo = memo_at(where, _version(), MAX_MEMO_BYTES, MAX_ENTRIES)
    key = hashlib.sha256(document).hexdigest()
    entry = memo.get(key)
    if isinstance(entry, list):
        try:
            return {j.name: j for j in map(JointFacts.decoded, entry)}
        except (TypeError, ValueError):
            pass  # a damaged entry: read afresh and overwrite it
    facts = _parsed(path, document)
    memo.put(key, [j.encoded() for j in facts])
    return {j.name: j for j in facts}
