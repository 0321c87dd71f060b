"""The expanded size of a YAML document, bounded before anything walks it whole.

A YAML alias repeats the value of an anchor without copying it, so ten lines can describe a
value of a billion items (an "alias bomb"): the parser and PyYAML's constructor share the
repeated value and stay small, but anything that walks the value whole (a schema check
formatting it into a message, a deep copy, a JSON dump) does not finish. The same holds for
merge keys (``<<: [*a, *a]``, which PyYAML's constructor does copy) and for an alias inside its
own anchor (a recursive value). :func:`size_problem` measures the size the document would have
with every alias written out, visiting each shared node once (so the cost is that of the
document as written), and names the config key whose value exceeds MAX_YAML_VALUES.

It works on either form of a document: the node graph of PyYAML's composer
(:func:`node_children`, before the constructor runs: the merge keys are not yet copied) or the
Python values built from it (:func:`value_children`: dicts, lists, tuples), e.g. a config
Snakemake has parsed. Hand-written because neither PyYAML nor jsonschema bounds it.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable

import yaml

__all__ = [
    "MAX_YAML_BYTES",
    "MAX_YAML_VALUES",
    "node_children",
    "size_problem",
    "value_children",
]

# The paper config is ~20 KB and ~1,100 values.
MAX_YAML_BYTES = 16 * 2**20
MAX_YAML_VALUES = 1_000_000


class _Recursive(Exception):
    """A value that contains itself."""


def node_children(node) -> Iterable[tuple[str, object]]:
    """(label, child) of a PyYAML node: a mapping's keys and values, a sequence's items."""
    if isinstance(node, yaml.MappingNode):
        for key, value in node.value:
            label = str(key.value) if isinstance(key, yaml.ScalarNode) else "<key>"
            yield label, key
            yield label, value
    elif isinstance(node, yaml.SequenceNode):
        yield from ((f"[{i}]", item) for i, item in enumerate(node.value))


def value_children(value) -> Iterable[tuple[str, object]]:
    """(label, child) of a Python value: a dict's keys and values, a list's or tuple's items."""
    if isinstance(value, dict):
        for key, item in value.items():
            yield str(key), key
            yield str(key), item
    elif isinstance(value, (list, tuple)):
        yield from ((f"[{i}]", item) for i, item in enumerate(value))


def _sizes(root, children: Callable, limit: int) -> dict[int, int]:
    """id -> expanded size (values counted with every alias written out, capped at limit + 1)
    of every node reachable from root; each shared node visited once. _Recursive on a cycle."""
    sizes: dict[int, int] = {}
    open_nodes: set[int] = set()
    stack = [(root, False)]
    while stack:
        node, finished = stack.pop()
        key = id(node)
        if finished:
            open_nodes.discard(key)
            total = 1 + sum(sizes[id(child)] for _, child in children(node))
            sizes[key] = min(total, limit + 1)
            continue
        if key in sizes:
            continue
        if key in open_nodes:
            raise _Recursive
        open_nodes.add(key)
        stack.append((node, True))
        for _, child in children(node):
            if id(child) in open_nodes:
                raise _Recursive
            if id(child) not in sizes:
                stack.append((child, False))
    return sizes


def _oversized_key(root, children: Callable, sizes: dict[int, int], limit: int) -> str:
    """The dotted config key (mapping keys only, no list positions) of the innermost mapping
    entry whose value exceeds ``limit``."""
    labels, node = [], root
    while True:
        big = next(((label, child) for label, child in children(node)
                    if not label.startswith("[") and sizes[id(child)] > limit), None)  # fmt: skip
        if big is None:
            break
        labels.append(big[0])
        node = big[1]
    return ".".join(labels) or "<top level>"


def size_problem(root, children: Callable = value_children, limit: int | None = None):
    """Why the document ``root`` is refused, or None: "key K: expands to more than N values
    ..." or "a value contains itself ...". ``children`` is :func:`node_children` for a node
    graph, :func:`value_children` (default) for Python values; ``limit`` MAX_YAML_VALUES."""
    limit = MAX_YAML_VALUES if limit is None else limit
    try:
        sizes = _sizes(root, children, limit)
    except _Recursive:
        return "a value contains itself (an alias inside its own anchor); refused"
    if sizes[id(root)] <= limit:
        return None
    key = _oversized_key(root, children, sizes, limit)
    return (
        f"config key {key}: expands to more than {limit:,} values (YAML aliases repeating a "
        "value?); refused (ikbench.yaml_bounds.MAX_YAML_VALUES)"
    )
