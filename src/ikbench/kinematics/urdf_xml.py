"""A URDF document from a stranger, read with bounds, and the index of its links and joints.

:func:`read_index` parses the document strictly with lxml (never loading a DTD or anything over
the network, no recovery) after refusing what a robot file has no use for: more than
MAX_URDF_BYTES, an ``<!ENTITY>`` declaration (an external entity would read another file, an
internal one can multiply the document), more than MAX_URDF_ELEMENTS elements in ``<robot>``.
It then indexes the ``<link>`` and ``<joint>`` children of ``<robot>`` by name, refusing a
name given twice (naming both elements by line: two joints of one name would otherwise share
one origin), and maps every link to the joint whose child it is (one XPath query and a dict
of names; a joint needs exactly one ``<child>``, and a link that is the child of two joints
closes a loop). No element object is built per link or joint in Python (XPath and lxml work
in C), so a file of 100,000 links off the chain costs about twice what parsing it costs
(``benchmarks/bench.py --only robot_files``); only the chain's own joints are checked
element by element (:func:`check_chain_joint`) and handed to yourdfpy
(:func:`chain_document`).

Every message is one line naming the file, the element (by name, quoted with
:func:`ikbench.untrusted.shown`, and line) and the problem; no content of the file is quoted
beyond a bounded name.
"""

from __future__ import annotations

import copy
import re
from dataclasses import dataclass
from pathlib import Path

from lxml import etree

from ikbench.kinematics.chain import ChainError
from ikbench.untrusted import shown, size_text

__all__ = [
    "MAX_URDF_BYTES",
    "MAX_URDF_ELEMENTS",
    "UrdfIndex",
    "chain_document",
    "check_chain_joint",
    "check_document_size",
    "element",
    "read_index",
]

# A URDF with 100,000 links and their visuals is ~20 MB; the shipped ones are below 100 KB.
MAX_URDF_BYTES = 64 * 2**20
MAX_URDF_ELEMENTS = 2_000_000

_NAMES = {tag: etree.XPath(f"{tag}/@name", smart_strings=False) for tag in ("link", "joint")}
_FIRST_CHILDREN = etree.XPath("joint/child[1]/@link", smart_strings=False)
_JOINT_AT = etree.XPath("joint[$k]")
_BAD_CHILD = etree.XPath("joint[count(child) != 1 or not(child/@link) or child/@link = ''][1]")
# A chain joint's elements that URDF allows once: a second one would be read by some tools
# and not by others.
ONCE = ("origin", "axis", "limit", "mimic")
_EXTERNAL_ENTITY = re.compile(rb"<!ENTITY\s+(?:%\s+)?\S+\s+(?:SYSTEM|PUBLIC)\b")
_ENTITY = re.compile(rb"<!ENTITY\b")


def element(tag: str, name, line=None) -> str:
    """How a message names an element: ``<joint name='j1'> (line 7)``, the name bounded."""
    where = f" (line {line})" if line is not None else ""
    return f"<{tag} name={shown(name)}>{where}"


@dataclass(frozen=True)
class UrdfIndex:
    """The parsed document of ``path`` and what the chain walk asks of it.

    Attributes:
        path: the file (for messages). root: the ``<robot>`` element (lxml). name: its name
        attribute. links: the set of link names. child_of: link name -> the position (0-based)
        among the <joint> elements of the joint whose child it is.
    """

    path: Path
    root: object
    name: str
    links: frozenset
    child_of: dict

    def parent_joint(self, link: str):
        """The <joint> element whose child is ``link``, or None at the root."""
        k = self.child_of.get(link)
        return None if k is None else _JOINT_AT(self.root, k=k + 1)[0]

    def parent_link(self, joint) -> str:
        """The parent link of a <joint> element; ChainError when it names none."""
        return _end_link(self.path, joint, "parent")


def check_document_size(path: Path, size: int) -> None:
    """ChainError when a document of ``size`` bytes exceeds MAX_URDF_BYTES."""
    if size > MAX_URDF_BYTES:  # read at call time: a caller may change the limit
        raise ChainError(
            f"{path}: the robot description is larger than the limit of "
            f"{size_text(MAX_URDF_BYTES)} (ikbench.kinematics.urdf_xml.MAX_URDF_BYTES)"
        )


def _parse_xml(path: Path, data: bytes):
    check_document_size(path, len(data))
    if _EXTERNAL_ENTITY.search(data):
        raise ChainError(f"{path}: declares an external entity (<!ENTITY ... SYSTEM/PUBLIC>); "
                         "a robot file may not read other files through entities")  # fmt: skip
    if _ENTITY.search(data):
        raise ChainError(f"{path}: declares an entity (<!ENTITY>); entities are not expanded "
                         "in robot files")  # fmt: skip
    parser = etree.XMLParser(
        resolve_entities=False, load_dtd=False, no_network=True, huge_tree=False, recover=False
    )
    try:
        root = etree.fromstring(data, parser)
    except etree.XMLSyntaxError as exc:
        raise ChainError(f"{path}: does not parse as XML: {_first_line(exc)}") from None
    if root.tag != "robot":
        raise ChainError(f"{path}: the root element is <{shown(root.tag)[1:-1]}>, not <robot>")
    return root


def _first_line(exc) -> str:
    return shown(str(exc).splitlines()[0] if str(exc) else type(exc).__name__)[1:-1]


def _check_names(path: Path, root, tag: str) -> list[str]:
    """The names of the ``tag`` children of root (one XPath query, no Python loop over the
    elements); ChainError on a missing or repeated name, naming both elements."""
    names = _NAMES[tag](root)
    if len(names) != int(root.xpath(f"count({tag})")) or "" in names:
        node = next(n for n in root.iterchildren(tag) if not n.get("name"))
        raise ChainError(f"{path}: a <{tag}> on line {node.sourceline} has no name")
    if len(set(names)) != len(names):
        seen: dict = {}
        for node in root.iterchildren(tag):
            name = node.get("name")
            if name in seen:
                raise ChainError(
                    f"{path}: {element(tag, name, node.sourceline)} repeats the name of the "
                    f"<{tag}> on line {seen[name]}; every {tag} needs its own name"
                )
            seen[name] = node.sourceline
    return names


def _child_map(path: Path, root, joint_names: list[str]) -> dict:
    """child link -> position of its joint among the <joint> elements (one XPath query and a
    dict); ChainError when a joint has not exactly one <child link=...>, or when a link is the
    child of two joints (a closed chain)."""
    children = _FIRST_CHILDREN(root)
    n = len(joint_names)
    if len(children) != n or int(root.xpath("count(joint/child)")) != n or "" in children:
        joint = _BAD_CHILD(root)[0]
        raise ChainError(
            f"{path}: {element('joint', joint.get('name'), joint.sourceline)} needs exactly one "
            f"<child link=...> (has {len(joint.findall('child'))} <child>)"
        )
    where: dict = {}
    for k, link in enumerate(children):
        if link in where:
            raise ChainError(
                f"{path}: {element('joint', joint_names[k])}: link {shown(link)} is already the "
                f"child of joint {shown(joint_names[where[link]])} (a closed chain; only serial "
                "chains are supported)"
            )
        where[link] = k
    return where


def _end_link(path: Path, joint, end: str) -> str:
    node = joint.find(end)
    link = None if node is None else node.get("link")
    if not link:
        raise ChainError(
            f"{path}: {element('joint', joint.get('name'), joint.sourceline)} has no "
            f"<{end} link=...>"
        )
    return link


def read_index(path: Path, data: bytes) -> UrdfIndex:
    """The index of the URDF document ``data`` (bytes) of ``path`` (module docstring);
    ChainError in one line on anything refused."""
    root = _parse_xml(path, data)
    count = len(root)  # the elements below <robot>; their contents are bounded by the size
    if count > MAX_URDF_ELEMENTS:
        raise ChainError(
            f"{path}: {count:,} elements in <robot>, more than the limit of "
            f"{MAX_URDF_ELEMENTS:,} (ikbench.kinematics.urdf_xml.MAX_URDF_ELEMENTS)"
        )
    links = _check_names(path, root, "link")
    joints = _check_names(path, root, "joint")
    child_of = _child_map(path, root, joints)
    return UrdfIndex(path, root, root.get("name") or "robot", frozenset(links), child_of)


def check_chain_joint(path: Path, joint) -> None:
    """ChainError when a joint of the chain has not exactly one <parent> and one <child>, or
    more than one of an element URDF allows once (ONCE)."""
    ends = [len(joint.findall(end)) for end in ("parent", "child")]
    if ends != [1, 1]:
        raise ChainError(
            f"{path}: {element('joint', joint.get('name'), joint.sourceline)} needs exactly one "
            f"<parent> and one <child> (has {ends[0]} and {ends[1]})"
        )
    for tag in ONCE:
        if len(joint.findall(tag)) > 1:
            raise ChainError(
                f"{path}: {element('joint', joint.get('name'), joint.sourceline)} has more than "
                f"one <{tag}>"
            )


def chain_document(index: UrdfIndex, joints) -> bytes:
    """A URDF document (bytes) of only ``joints`` (lxml elements) and their links, bare: what
    yourdfpy needs to read the chain's joint types, axes, limits and mimic tags."""
    robot = etree.Element("robot", name=index.name)
    names = dict.fromkeys(
        link for joint in joints for link in (index.parent_link(joint),
                                              _end_link(index.path, joint, "child"))
    )  # fmt: skip
    for link in names:
        etree.SubElement(robot, "link", name=link)
    for joint in joints:
        robot.append(copy.deepcopy(joint))
    return etree.tostring(robot)
