"""A :class:`~ikbench.kinematics.chain.Chain` from a URDF (or xacro) file, between two links.

Parsing is yourdfpy's (a maintained, pure-Python URDF reader with a dataclass model of every
element: links, joint types, axes, limits, mimic tags; urdf-parser-py, the alternative, has a
PyPI release years behind its ROS sources). yourdfpy keeps each joint origin only as the matrix
it composed, so the origin's ``xyz``/``rpy`` numbers are read from the same lxml tree and the
transform is built with :func:`~ikbench.kinematics.chain.origin_matrix`, the function the DH
path uses: a DH table and the URDF written from it give bitwise the same chain. A ``.xacro``
file is expanded first with the ``xacro`` package; ``$(find PKG)`` resolves to the nearest
directory named PKG beside the file or beside one of its ancestors (how ROS description
packages lie in a data package such as ``rtb-data``).

``source`` is a file path or a package resource ``MODULE:relative/path`` (e.g.
``rtbdata:xacro/kuka_description/kuka_lbr_iiwa/urdf/lbr_iiwa_14_r820.urdf``, the file inside
the installed module's directory) or ``DISTRIBUTION:relative/path`` for a package that ships
its files outside any importable module (``example-robot-data:cmeel.prefix/share/...``: the file
where that installed distribution put it, ``importlib.metadata``'s ``locate_file``; a name that
is not a Python identifier, such as one with a hyphen, is read as a distribution). The chain
is the path from ``base_link`` down to ``tip_link``: fixed joints fold into the next
transform; revolute, continuous (bounded by ``continuous_range``) and prismatic joints move;
limits come from the file. Mimic joints,
floating and planar joints, closed chains, a tip not below the base, a chain without a movable
joint and a revolute or prismatic joint without lower/upper limits raise
:class:`~ikbench.kinematics.chain.ChainError` in one line naming the file, the element and the
problem.
"""

from __future__ import annotations

import contextlib
import functools
import importlib.metadata
import importlib.util
import io
import math
import os
import re
from collections.abc import Sequence
from pathlib import Path

import numpy as np

from ikbench.kinematics.chain import Chain, ChainError, origin_matrix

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


def resolve_source(source: str) -> Path:
    """The file a ``source`` names: a path, ``MODULE:relative/path`` inside an installed module
    or ``DISTRIBUTION:relative/path`` where an installed distribution put it. ChainError (with
    the install hint) when the module, the distribution or the file is missing."""
    resource = _resource(source)
    if resource is None:
        path = Path(source)
    elif resource[0] == "module":
        _, module, relative = resource
        spec = importlib.util.find_spec(module)
        if spec is None or not spec.submodule_search_locations:
            hint = INSTALL_HINTS.get(module, f"install the package that provides {module!r}")
            raise ChainError(f"{source}: module {module!r} is not installed; {hint}")
        path = Path(next(iter(spec.submodule_search_locations))) / relative
    else:
        _, name, relative = resource
        distribution = _distribution(name)
        if distribution is None:
            hint = INSTALL_HINTS.get(name, f"pip install {name}")
            raise ChainError(f"{source}: distribution {name!r} is not installed; {hint}")
        path = Path(distribution.locate_file(relative))
    if not path.is_file():
        raise ChainError(f"{source}: no such file")
    return path


def _find_package(start: Path, package: str) -> str:
    for folder in [start, *start.parents]:
        for candidate in (folder / package, folder.parent / package):
            if candidate.is_dir():
                return str(candidate)
    raise ChainError(f"{start}: $(find {package}) names no directory beside it or its parents")


@contextlib.contextmanager
def _find_beside(path: Path):
    """xacro's $(find PKG) resolved beside ``path`` (xacro asks ament otherwise, absent here)."""
    import xacro.substitution_args as substitution

    original = substitution._eval_find
    substitution._eval_find = lambda package: _find_package(path.parent, package)
    try:
        yield
    finally:
        substitution._eval_find = original


def read_urdf_text(source: str) -> tuple[Path, str]:
    """(file, URDF document) of ``source``; a .xacro file is expanded with xacro."""
    path = resolve_source(source)
    if not path.name.endswith(".xacro"):
        return path, path.read_text()
    import xacro

    try:
        with _find_beside(path):
            document = xacro.process_file(str(path))
    except ChainError:
        raise
    except Exception as exc:  # xacro raises its own XacroException and XML errors
        raise ChainError(f"{path}: xacro could not expand it: {exc}") from None
    return path, document.toprettyxml(indent="  ")


def source_files(source: str) -> list[Path]:
    """The files the robot ``source`` is read from: the file it names and, for a .xacro file,
    every file the expansion includes (xacro's own record, ``xacro.all_includes``)."""
    path = resolve_source(source)
    if not path.name.endswith(".xacro"):
        return [path]
    import xacro

    del xacro.all_includes[:]
    read_urdf_text(source)
    included = [Path(f).resolve() for f in dict.fromkeys(xacro.all_includes)]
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
        if len(values) != 3:
            raise ChainError(f"{path}: <joint name={joint.get('name')!r}> <origin {key}={text!r}> "
                             "is not three numbers")  # fmt: skip
        numbers.append(values)
    return origin_matrix(*numbers)


def _parse(path: Path, text: str):
    """(yourdfpy's model of ``text`` (no meshes, no scene graph), joint name -> origin (4, 4));
    ChainError if it does not parse (checked strictly with lxml first: yourdfpy would
    otherwise try to recover)."""
    import yourdfpy
    from lxml import etree

    try:
        root = etree.fromstring(text.encode())
    except etree.XMLSyntaxError as exc:
        raise ChainError(f"{path}: does not parse as XML: {exc}") from None
    if root.tag != "robot":
        raise ChainError(f"{path}: the root element is <{root.tag}>, not <robot>")
    origins = {element.get("name"): _origin(path, element) for element in root.findall("joint")}
    try:
        model = yourdfpy.URDF.load(
            io.BytesIO(text.encode()),
            build_scene_graph=False,
            build_collision_scene_graph=False,
            load_meshes=False,
            load_collision_meshes=False,
        ).robot
    except Exception as exc:  # yourdfpy reports malformed elements as whatever fails first
        raise ChainError(f"{path}: does not parse as URDF: {type(exc).__name__}: {exc}") from None
    return model, origins


def _path_joints(path: Path, robot, base_link: str, tip_link: str) -> list:
    """The joints from base_link down to tip_link, base first."""
    links = {link.name for link in robot.links}
    for role, link in (("base_link", base_link), ("tip_link", tip_link)):
        if link not in links:
            raise ChainError(f"{path}: {role} {link!r} is not a <link> of robot {robot.name!r}")
    parent_joint: dict[str, object] = {}
    for joint in robot.joints:
        if joint.child in parent_joint:
            other = parent_joint[joint.child].name
            raise ChainError(
                f"{path}: <joint name={joint.name!r}>: link {joint.child!r} is already the child "
                f"of joint {other!r} (a closed chain; only serial chains are supported)"
            )
        parent_joint[joint.child] = joint
    chain, link = [], tip_link
    while link != base_link:
        joint = parent_joint.get(link)
        if joint is None:
            raise ChainError(
                f"{path}: tip_link {tip_link!r} is not below base_link {base_link!r} "
                f"(walking up from the tip reached the root {link!r})"
            )
        chain.append(joint)
        link = joint.parent
        if len(chain) > len(robot.joints):
            raise ChainError(f"{path}: the joints above {tip_link!r} form a loop")
    return chain[::-1]


def _limits(path: Path, joint, continuous_range: Sequence[float]) -> tuple[float, float]:
    where = f"{path}: <joint name={joint.name!r} type={joint.type!r}>"
    if joint.type == "continuous":
        return float(continuous_range[0]), float(continuous_range[1])
    limit = joint.limit
    if limit is None or limit.lower is None or limit.upper is None:
        raise ChainError(f"{where}: <limit> needs lower and upper (none given)")
    lower, upper = float(limit.lower), float(limit.upper)
    if not lower < upper:
        raise ChainError(f"{where}: <limit> lower {lower} is not below upper {upper}")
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


@functools.lru_cache(maxsize=64)
def _load(source, mtime_ns, base_link, tip_link, name, continuous_range) -> Chain:
    path, text = read_urdf_text(source)
    robot, joint_origins = _parse(path, text)
    names, prismatic, axes, origins, lower, upper = [], [], [], [], [], []
    accumulated = None
    joints = _path_joints(path, robot, base_link, tip_link)
    for joint in joints:
        where = f"{path}: <joint name={joint.name!r} type={joint.type!r}>"
        origin = joint_origins[joint.name]
        if joint.type == "fixed":
            accumulated = _compose(accumulated, origin)
            continue
        if joint.type not in MOVABLE:
            raise ChainError(
                f"{where}: unsupported joint type (revolute, continuous, prismatic and fixed only)"
            )
        if joint.mimic is not None:
            raise ChainError(
                f"{where}: mimics joint {joint.mimic.joint!r}; mimic joints are not supported "
                "(end the chain before it)"
            )
        axis = np.asarray(joint.axis, dtype=float)
        norm = float(np.linalg.norm(axis))
        if not norm > 0.0 or not np.all(np.isfinite(axis)):
            raise ChainError(f"{where}: <axis xyz> {axis.tolist()} is not a direction")
        lo, hi = _limits(path, joint, continuous_range)
        names.append(joint.name)
        prismatic.append(joint.type == "prismatic")
        axes.append(axis if norm == 1.0 else axis / norm)
        origins.append(_compose(accumulated, origin))
        lower.append(lo)
        upper.append(hi)
        accumulated = None
    if not names:
        raise ChainError(
            f"{path}: the chain from {base_link!r} to {tip_link!r} has no movable joint"
        )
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
        name=name or robot.name,
        source=os.fspath(path),
        urdf_text=text,
        base_link=base_link,
        tip_link=tip_link,
        path=(base_link, *(x for joint in joints for x in (joint.name, joint.child))),
    )
