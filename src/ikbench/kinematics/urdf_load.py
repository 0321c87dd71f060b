"""A :class:`~ikbench.kinematics.chain.Chain` from a URDF (or xacro) file, between two links.

The document is read with bounds and indexed by :mod:`ikbench.kinematics.urdf_xml` (lxml; size
and element limits, no entities, duplicate link or joint names refused, the child-to-joint map
of every link), the path from ``base_link`` down to ``tip_link`` is walked in that index, and
only the path's joints are parsed by yourdfpy (a maintained, pure-Python URDF reader with a
dataclass model of every element: joint types, axes, limits, mimic tags; urdf-parser-py, the
alternative, has a PyPI release years behind its ROS sources; what it reads is remembered by
the chain document's bytes, :mod:`ikbench.kinematics.urdf_joints`), so links off the chain cost
nothing but an index entry. yourdfpy keeps each joint origin only as the matrix it composed, so
the origin's ``xyz``/``rpy`` numbers are read from the lxml element and the transform is built
with :func:`~ikbench.kinematics.chain.origin_matrix`, the function the DH path uses: a DH table
and the URDF written from it give bitwise the same chain. A ``.xacro`` file is expanded first,
in a child process with a time and a memory limit, its includes, ``load_yaml`` and ``$(find
PKG)`` confined to the robot's package folder (:mod:`ikbench.kinematics.xacro_expand`).

``source`` is a file path or a package resource ``MODULE:relative/path`` (e.g.
``rtbdata:xacro/kuka_description/kuka_lbr_iiwa/urdf/lbr_iiwa_14_r820.urdf``, the file inside
the installed package's folder, which it may not leave) or ``DISTRIBUTION:relative/path``
for a package that ships its files outside any importable module
(``example-robot-data:cmeel.prefix/share/...``: the file where that installed distribution put
it, ``importlib.metadata``'s ``locate_file``; a name that is not a Python identifier, such as
one with a hyphen, is read as a distribution). The chain is the path from ``base_link`` down to
``tip_link``: fixed joints fold into the next transform; revolute, continuous (bounded by
``continuous_range``) and prismatic joints move; limits come from the file. Mimic joints,
floating and planar joints, closed chains, a tip not below the base, a chain without a movable
joint, a revolute or prismatic joint without lower/upper limits, a non-finite or out-of-range
origin or limit (MAX_ORIGIN_M, :data:`~ikbench.kinematics.chain.MAX_JOINT_LIMIT`) raise
:class:`~ikbench.kinematics.chain.ChainError` in one line naming the file, the element and the
problem.
"""

from __future__ import annotations

import functools
import importlib.metadata
import importlib.util
import math
import os
import re
from collections.abc import Sequence
from pathlib import Path

import numpy as np

from ikbench.kinematics import urdf_xml
from ikbench.kinematics.chain import (
    OUT_OF_RANGE,
    Chain,
    ChainError,
    limit_out_of_range,
    origin_matrix,
)
from ikbench.kinematics.urdf_joints import JointFacts, chain_joint_facts
from ikbench.kinematics.urdf_xml import (
    UrdfIndex,
    chain_document,
    check_chain_joint,
    element,
    read_index,
)
from ikbench.untrusted import file_kind, is_within, read_bounded, shown

__all__ = [
    "INSTALL_HINTS", "load_urdf_chain", "read_urdf_text", "resolve_source", "source_files",
    "source_installed",
]  # fmt: skip

# Modules and distributions that ship robot descriptions, and the extra that installs them.
INSTALL_HINTS = {
    "rtbdata": "pip install 'ikbench[robots]' (the rtb-data package)",
    "example-robot-data": "pip install 'ikbench[robots]' (the example-robot-data package)",
}
MOVABLE = ("revolute", "continuous", "prismatic")
# A joint origin farther than this from its parent frame is no arm's (m).
MAX_ORIGIN_M = 1e4
_DISTRIBUTION = re.compile(r"[A-Za-z0-9][A-Za-z0-9._-]*\Z")  # a distribution's name


def _resource(source: str) -> tuple[str, str, str] | None:
    """(kind "module" or "distribution", name, relative path) of a package resource, None for
    a plain path (module docstring)."""
    name, sep, relative = source.partition(":")
    if not sep or Path(source).exists():
        return None
    if name.isidentifier():
        return "module", name, relative
    if _DISTRIBUTION.match(name) and relative:
        return "distribution", name, relative
    return None


def _distribution(name: str):
    try:
        return importlib.metadata.distribution(name)
    except importlib.metadata.PackageNotFoundError:
        return None


def source_installed(source: str) -> bool:
    """Whether the module or distribution a package resource names is installed (always True
    for a plain path: whether that file exists is left to :func:`resolve_source`)."""
    resource = _resource(source)
    if resource is None:
        return True
    kind, name, _ = resource
    if kind == "module":
        return importlib.util.find_spec(name) is not None
    return _distribution(name) is not None


def _module_folder(source: str) -> Path | None:
    """The folder a package resource lives in and may not leave: the installed package's folder
    for ``MODULE:path``, the distribution's install root for ``DISTRIBUTION:path`` (None for a
    plain path); ChainError with the install hint when it is not installed, or when MODULE is a
    module and not a package folder."""
    resource = _resource(source)
    if resource is None:
        return None
    kind, name, _ = resource
    if kind == "distribution":
        distribution = _distribution(name)
        if distribution is None:
            hint = INSTALL_HINTS.get(name, f"pip install {name}")
            raise ChainError(f"{source}: distribution {name!r} is not installed; {hint}")
        return Path(distribution.locate_file(""))
    spec = importlib.util.find_spec(name)
    if spec is None:
        hint = INSTALL_HINTS.get(name, f"install the package that provides {name!r}")
        raise ChainError(f"{source}: module {name!r} is not installed; {hint}")
    if not spec.submodule_search_locations:
        raise ChainError(
            f"{source}: {name!r} is a module, not a package folder; MODULE:path names a "
            "file inside an installed package's folder (e.g. rtbdata:xacro/...)"
        )
    return Path(next(iter(spec.submodule_search_locations)))


def resolve_source(source: str) -> Path:
    """The file a ``source`` names: a path, ``MODULE:relative/path`` inside an installed
    package's folder or ``DISTRIBUTION:relative/path`` where an installed distribution put it
    (neither may leave its folder). ChainError (with the install hint) when the module, the
    distribution or the file is missing or the file is not a regular file."""
    folder = _module_folder(source)
    if folder is None:
        path = Path(source)
    else:
        path = folder / source.partition(":")[2]
        if not is_within(path, folder):
            raise ChainError(f"{source}: the path leads outside the folder of package "
                             f"{source.partition(':')[0]!r}")  # fmt: skip
    if not path.exists():
        raise ChainError(f"{source}: no such file")
    if not path.is_file():
        raise ChainError(f"{source}: {file_kind(path.stat().st_mode)}, not a robot file")
    return path


def _expansion(source: str):
    """The xacro expansion of ``source`` (:func:`ikbench.kinematics.xacro_expand.expand`)."""
    from ikbench.kinematics.xacro_expand import expand, package_folder

    path = resolve_source(source)
    return path, expand(path, package_folder(path, _module_folder(source)))


def read_urdf_text(source: str) -> tuple[Path, str]:
    """(file, URDF document) of ``source``; a .xacro file is expanded (module docstring). The
    file is read with bounds (MAX_URDF_BYTES, a regular file) and must be UTF-8."""
    path = resolve_source(source)
    if path.name.endswith(".xacro"):
        return path, _expansion(source)[1].document
    data = read_bounded(path, urdf_xml.MAX_URDF_BYTES, ChainError, "robot file")
    try:
        return path, data.decode("utf-8")
    except UnicodeDecodeError as exc:
        raise ChainError(f"{path}: not UTF-8 text (byte {exc.start})") from None


def source_files(source: str) -> list[Path]:
    """The files the robot ``source`` is read from: the file it names and, for a .xacro file,
    every file the expansion includes (xacro's own record, ``xacro.all_includes``)."""
    path = resolve_source(source)
    if not path.name.endswith(".xacro"):
        return [path]
    included = _expansion(source)[1].includes
    return [path, *(f for f in included if f != path.resolve())]


def _origin(path: Path, joint) -> np.ndarray:
    """The transform of a <joint>'s <origin xyz rpy> (absent = identity, as in URDF)."""
    origin = joint.find("origin")
    numbers = []
    for key in ("xyz", "rpy"):
        text = "0 0 0" if origin is None else origin.get(key, "0 0 0")
        try:
            values = [float(v) for v in text.split()]
        except ValueError:
            values = []
        where = f"{path}: {element('joint', joint.get('name'), joint.sourceline)} <origin {key}>"
        if len(values) != 3:
            raise ChainError(f"{where} is not three numbers")
        if not all(math.isfinite(v) for v in values):
            raise ChainError(f"{where} holds a non-finite number")
        if key == "xyz" and not all(abs(v) <= MAX_ORIGIN_M for v in values):
            raise ChainError(f"{where} is farther than {MAX_ORIGIN_M:g} m")
        numbers.append(values)
    return origin_matrix(*numbers)


def _parse(path: Path, text: str) -> UrdfIndex:
    """The index of the document ``text`` (:func:`ikbench.kinematics.urdf_xml.read_index`)."""
    return read_index(path, text.encode())


def _path_joints(path: Path, index: UrdfIndex, base_link: str, tip_link: str) -> list:
    """The <joint> elements from base_link down to tip_link, base first."""
    for role, link in (("base_link", base_link), ("tip_link", tip_link)):
        if link not in index.links:
            raise ChainError(f"{path}: {role} {shown(link)} is not a <link> of robot "
                             f"{shown(index.name)}")  # fmt: skip
    chain, link, seen = [], tip_link, {tip_link}
    while link != base_link:
        joint = index.parent_joint(link)
        if joint is None:
            raise ChainError(
                f"{path}: tip_link {shown(tip_link)} is not below base_link {shown(base_link)} "
                f"(walking up from the tip reached the root {shown(link)})"
            )
        check_chain_joint(path, joint)
        chain.append(joint)
        link = index.parent_link(joint)
        if link in seen:
            raise ChainError(f"{path}: the joints above {shown(tip_link)} form a loop")
        seen.add(link)
    return chain[::-1]


def _where(path: Path, joint: JointFacts) -> str:
    """How a message names a joint: ``file: <joint name='j1' type='revolute'>``."""
    return f"{path}: <joint name={shown(joint.name)} type={shown(joint.type)}>"


def _limits(path: Path, joint: JointFacts,
            continuous_range: Sequence[float]) -> tuple[float, float]:  # fmt: skip
    where = _where(path, joint)
    if joint.type == "continuous":
        return float(continuous_range[0]), float(continuous_range[1])
    if joint.lower is None or joint.upper is None:
        raise ChainError(f"{where}: <limit> needs lower and upper (none given)")
    lower, upper = joint.lower, joint.upper
    for key, value in (("lower", lower), ("upper", upper)):
        if not math.isfinite(value):
            raise ChainError(f"{where}: <limit {key}> is not a finite number ({value})")
    if not lower < upper:
        raise ChainError(f"{where}: <limit> lower {lower} is not below upper {upper}")
    beyond = limit_out_of_range(lower, upper)
    if beyond:
        raise ChainError(f"{where}: <limit {beyond[0]}> {beyond[1]:g} {OUT_OF_RANGE}")
    return lower, upper


def _compose(accumulated, transform):
    """accumulated @ transform, or transform itself when nothing was folded (exact)."""
    return transform if accumulated is None else accumulated @ transform


def load_urdf_chain(
    source: str,
    base_link: str,
    tip_link: str,
    *,
    name: str | None = None,
    continuous_range: Sequence[float] = (-math.pi, math.pi),
) -> Chain:
    """The chain of ``source`` from ``base_link`` to ``tip_link`` (module docstring); its home
    is 0 clipped into each joint's limits. Loaded once per process for the same file (path and
    modification time) and arguments (a Chain is immutable)."""
    path = resolve_source(source)
    range_ = (float(continuous_range[0]), float(continuous_range[1]))
    return _load(source, path.stat().st_mtime_ns, base_link, tip_link, name, range_)


def _axis(path: Path, joint: JointFacts) -> np.ndarray:
    """The joint's unit axis; ChainError when its <axis xyz> is not a direction."""
    axis = np.asarray(joint.axis, dtype=float)
    norm = math.hypot(*axis) if axis.shape == (3,) else math.nan  # no overflow for 1e308
    if not (0.0 < norm < math.inf) or not np.all(np.isfinite(axis)):
        raise ChainError(f"{_where(path, joint)}: <axis xyz> {axis.tolist()} is not a direction")
    return axis if norm == 1.0 else axis / norm


@functools.lru_cache(maxsize=64)
def _load(source, mtime_ns, base_link, tip_link, name, continuous_range) -> Chain:
    path, text = read_urdf_text(source)
    index = _parse(path, text)
    elements = _path_joints(path, index, base_link, tip_link)
    joint_origins = [_origin(path, node) for node in elements]  # checked before yourdfpy
    parsed = chain_joint_facts(path, chain_document(index, elements))
    names, prismatic, axes, origins, lower, upper = [], [], [], [], [], []
    accumulated = None
    for node, origin in zip(elements, joint_origins, strict=True):
        joint = parsed[node.get("name")]
        if joint.type == "fixed":
            accumulated = _compose(accumulated, origin)
            continue
        if joint.type not in MOVABLE:
            raise ChainError(f"{_where(path, joint)}: unsupported joint type (revolute, "
                             "continuous, prismatic and fixed only)")  # fmt: skip
        if joint.mimic is not None:
            raise ChainError(
                f"{_where(path, joint)}: mimics joint {shown(joint.mimic)}; mimic joints "
                "are not supported (end the chain before it)"
            )
        axis = _axis(path, joint)
        lo, hi = _limits(path, joint, continuous_range)
        names.append(joint.name)
        prismatic.append(joint.type == "prismatic")
        axes.append(axis)
        origins.append(_compose(accumulated, origin))
        lower.append(lo)
        upper.append(hi)
        accumulated = None
    if not names:
        raise ChainError(f"{path}: the chain from {shown(base_link)} to {shown(tip_link)} has no "
                         "movable joint")  # fmt: skip
    lower_arr, upper_arr = np.array(lower), np.array(upper)
    home_arr = np.clip(np.zeros(len(names)), lower_arr, upper_arr)
    return Chain(
        joint_names=tuple(names),
        prismatic=tuple(prismatic),
        axes=np.array(axes),
        origins=np.array(origins),
        tip=np.eye(4) if accumulated is None else accumulated,
        lower=lower_arr,
        upper=upper_arr,
        home=home_arr,
        name=name or index.name,
        source=os.fspath(path),
        urdf_text=text,
        base_link=base_link,
        tip_link=tip_link,
        path=(base_link, *(x for node in elements
                           for x in (node.get("name"), node.find("child").get("link")))),
    )  # fmt: skip
