"""A xacro file expanded in a child process with a time and a memory limit, its file accesses
confined to the robot's package folder.

xacro evaluates Python expressions (``${9**9**9}`` never finishes, ``${'a'*10**10}`` asks for
10 GB) and reads the files a document names (``<xacro:include>``, ``load_yaml``), so
:func:`expand` runs it in a child (:mod:`ikbench.kinematics.xacro_child`, a fresh interpreter,
``python -I``) that limits its own address space to XACRO_MEMORY_BYTES and its CPU time to
XACRO_TIME_S, writes no file and reads only regular files inside the package folder
(:func:`package_folder`) or a package folder ``$(find PKG)`` resolved to; the parent waits
XACRO_TIME_S of wall time at most, then kills it. Every failure is a
:class:`~ikbench.kinematics.chain.ChainError` in one line naming the file and the limit or the
problem, never quoting a file's content beyond a bounded fragment of xacro's message.

An expansion is done once per process for the same file (path, size, modification time).
"""

from __future__ import annotations

import functools
import json
import os
import signal
import subprocess
import sys
from dataclasses import dataclass
from pathlib import Path

from ikbench.kinematics import urdf_xml, xacro_child
from ikbench.kinematics.chain import ChainError
from ikbench.kinematics.urdf_xml import check_document_size
from ikbench.untrusted import clipped, size_text

__all__ = ["XACRO_MEMORY_BYTES", "XACRO_TIME_S", "Expansion", "expand", "package_folder"]

# The shipped Panda expands in well under a second with ~110 MB resident.
XACRO_TIME_S = 30.0
XACRO_MEMORY_BYTES = 1 * 2**30
_ANSWER_SLACK = 2**20  # JSON quoting around the document
# xacro's own messages may quote the document: a fragment is shown. The child's refusals hold
# a path and the reason only.
XACRO_MESSAGE_CHARS = 160
REFUSAL_CHARS = 600


@dataclass(frozen=True)
class Expansion:
    """The URDF ``document`` (str) of a xacro file and the files it ``includes`` (resolved)."""

    document: str
    includes: tuple[Path, ...]


def package_folder(path: Path, module_folder: Path | None = None) -> Path:
    """The folder a robot file's includes must stay in: the installed module's folder for a
    ``MODULE:path`` source, else the nearest folder above the file holding a ``package.xml``
    (a ROS package), else the file's own folder."""
    if module_folder is not None:
        return Path(os.path.realpath(module_folder))
    folder = Path(os.path.realpath(path)).parent
    for candidate in (folder, *folder.parents):
        if (candidate / "package.xml").is_file():
            return candidate
    return folder


def expand(path: Path, folder: Path) -> Expansion:
    """The expansion of the xacro file ``path`` with its accesses confined to ``folder``
    (module docstring); ChainError naming the file and the limit or the problem."""
    info = path.stat()
    return _expand(os.fspath(path), info.st_size, info.st_mtime_ns, os.fspath(folder))


@functools.lru_cache(maxsize=64)
def _expand(path: str, size: int, mtime_ns: int, folder: str) -> Expansion:
    check_document_size(Path(path), size)
    command = [sys.executable, "-I", xacro_child.__file__, path, repr(XACRO_TIME_S),
               str(XACRO_MEMORY_BYTES), str(urdf_xml.MAX_URDF_BYTES), folder]  # fmt: skip
    try:
        done = subprocess.run(
            command, stdin=subprocess.DEVNULL, stdout=subprocess.PIPE,
            stderr=subprocess.DEVNULL, timeout=XACRO_TIME_S, check=False,
        )  # fmt: skip
    except subprocess.TimeoutExpired:
        raise ChainError(_time_message(path)) from None
    if done.returncode == xacro_child.MEMORY_EXIT:
        raise ChainError(
            f"{path}: xacro expansion stopped at its memory limit of "
            f"{size_text(XACRO_MEMORY_BYTES)} (ikbench.kinematics.xacro_expand."
            "XACRO_MEMORY_BYTES)"
        )
    if done.returncode < 0:
        raise ChainError(_signal_message(path, -done.returncode))
    if len(done.stdout) > urdf_xml.MAX_URDF_BYTES + _ANSWER_SLACK:
        raise ChainError(f"{path}: xacro's answer is larger than the document limit")
    try:
        answer = json.loads(done.stdout)
    except ValueError:
        raise ChainError(f"{path}: xacro stopped without an answer (exit status "
                         f"{done.returncode})") from None  # fmt: skip
    if "error" in answer:
        limit = REFUSAL_CHARS if answer.get("refused") else XACRO_MESSAGE_CHARS
        raise ChainError(f"{path}: xacro could not expand it: {clipped(answer['error'], limit)}")
    includes = tuple(Path(f).resolve() for f in answer["includes"])
    return Expansion(answer["document"], includes)


def _signal_message(path: str, number: int) -> str:
    if number in (signal.SIGXCPU, signal.SIGKILL):
        return _time_message(path)
    return f"{path}: xacro expansion was stopped by signal {signal.Signals(number).name}"


def _time_message(path: str) -> str:
    return (
        f"{path}: xacro expansion stopped at its time limit of {XACRO_TIME_S:g} s "
        "(ikbench.kinematics.xacro_expand.XACRO_TIME_S; an expression that does not finish?)"
    )
