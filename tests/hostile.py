"""Helpers of the hostile-input tests: a deadline for code that could block, a child process
with a small memory limit for code that could blow up, and files with a planted secret."""

from __future__ import annotations

import contextlib
import os
import resource
import signal
import subprocess
import sys
import textwrap
from collections.abc import Iterator
from pathlib import Path

SECRET = "TOPSECRET-7f3a9c"  # planted in files outside a robot's or results folder


@contextlib.contextmanager
def deadline(seconds: float) -> Iterator[None]:
    """Raise TimeoutError in the block after ``seconds`` of wall time (a blocking open of a
    FIFO is interrupted: the handler raises, so the system call is not retried)."""

    def expire(*_):
        raise TimeoutError(f"still running after {seconds} s")

    previous = signal.signal(signal.SIGALRM, expire)
    signal.setitimer(signal.ITIMER_REAL, seconds)
    try:
        yield
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0)
        signal.signal(signal.SIGALRM, previous)


def run_limited(code: str, memory_mb: int = 256, timeout: float = 120.0, cwd=None):
    """Run Python ``code`` in a child process whose address space is limited to ``memory_mb``
    MiB (resource.setrlimit), with a wall-time limit; the CompletedProcess (text output)."""
    limit = memory_mb * 2**20

    def limit_memory():
        resource.setrlimit(resource.RLIMIT_AS, (limit, limit))

    return subprocess.run(
        [sys.executable, "-c", textwrap.dedent(code)],
        capture_output=True,
        text=True,
        timeout=timeout,
        preexec_fn=limit_memory,
        cwd=cwd,
        check=False,
    )


def fifo(path: Path) -> Path:
    """A FIFO at ``path`` (opening it for reading would block until a writer comes)."""
    os.mkfifo(path)
    return path


def one_line(message: str, *fragments: str) -> str:
    """``message``, checked to be one line holding every fragment and never the SECRET."""
    assert "\n" not in message.strip(), message
    assert SECRET not in message, message
    for fragment in fragments:
        assert fragment in message, (fragment, message)
    return message


def reference_fk(text: str, base: str, tip: str, q):
    """Tip pose (4, 4) of a URDF document at the movable joints' values ``q`` (base first),
    read from scratch: xml.etree for the elements, scipy.spatial.transform for the rotations
    (rpy fixed axes = extrinsic "xyz"; a revolute joint turns by q about its unit axis, a
    prismatic one slides q along it). Independent of ikbench's reader, for the tests."""
    import xml.etree.ElementTree as ET

    import numpy as np
    from scipy.spatial.transform import Rotation

    root = ET.fromstring(text)
    by_child = {j.find("child").get("link"): j for j in root.findall("joint")}
    path, link = [], tip
    while link != base:
        joint = by_child[link]
        path.append(joint)
        link = joint.find("parent").get("link")
    T, values = np.eye(4), iter(q)
    for joint in reversed(path):
        origin = joint.find("origin")
        attrs = {} if origin is None else origin.attrib
        xyz, rpy = ([float(v) for v in attrs.get(k, "0 0 0").split()] for k in ("xyz", "rpy"))
        O = np.eye(4)
        O[:3, :3], O[:3, 3] = Rotation.from_euler("xyz", rpy).as_matrix(), xyz
        T = T @ O
        kind = joint.get("type")
        if kind == "fixed":
            continue
        axis_node = joint.find("axis")
        axis = np.array([1.0, 0, 0] if axis_node is None else
                        [float(v) for v in axis_node.get("xyz").split()])  # fmt: skip
        axis = axis / np.max(np.abs(axis))  # scaled first: a component of 1e308 is a direction
        axis = axis / np.linalg.norm(axis)
        M, value = np.eye(4), next(values)
        if kind == "prismatic":
            M[:3, 3] = value * axis
        else:
            M[:3, :3] = Rotation.from_rotvec(value * axis).as_matrix()
        T = T @ M
    return T
