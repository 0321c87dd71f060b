"""The child process that expands one xacro file, under limits (run by
:mod:`ikbench.kinematics.xacro_expand`, never imported for its effects).

``python -I xacro_child.py FILE TIME_S MEMORY_BYTES MAX_OUTPUT_BYTES ROOT [ROOT ...]`` first
limits its own resources (address space MEMORY_BYTES, CPU time TIME_S, no file written, few
open files), then expands FILE with the ``xacro`` package, with every file access confined:

- ``<xacro:include>`` and ``load_yaml`` open only regular files that resolve (symbolic links
  followed) inside one of the ROOT folders (the robot's package folder) or a package folder
  ``$(find PKG)`` resolved to;
- ``$(find PKG)`` resolves to the nearest directory named PKG beside FILE or beside one of its
  ancestors (how ROS description packages lie in a data package such as ``rtb-data``), and only
  to one inside a ROOT or holding a ``package.xml`` (a ROS package); PKG is a plain name;
- ``$(env NAME)`` is refused and ``$(optenv NAME DEFAULT)`` gives DEFAULT: a robot description
  never depends on the environment (the same config gives the same robot anywhere).

It prints one JSON object on its standard output: ``{"document": URDF text, "includes":
[files read]}`` or ``{"error": one line, "refused": true when the line is this module's own
(a path and the reason, no content)}``; it exits with MEMORY_EXIT when it ran out of memory.
Only the standard library and xacro are imported (the child starts in ~0.1 s).
"""

from __future__ import annotations

import builtins
import json
import os
import resource
import stat
import sys

MEMORY_EXIT = 3
MAX_OPEN_FILES = 64


class Refused(Exception):
    """A file access outside the robot's package folders, or an environment variable."""


def _limit_resources(time_s: float, memory_bytes: int) -> None:
    cpu = max(1, int(time_s + 0.999))
    resource.setrlimit(resource.RLIMIT_CPU, (cpu, cpu + 1))
    resource.setrlimit(resource.RLIMIT_AS, (memory_bytes, memory_bytes))
    resource.setrlimit(resource.RLIMIT_FSIZE, (0, 0))
    resource.setrlimit(resource.RLIMIT_NOFILE, (MAX_OPEN_FILES, MAX_OPEN_FILES))


def _inside(path: str, folders) -> bool:
    real = os.path.realpath(path)
    return any(real == f or real.startswith(f.rstrip(os.sep) + os.sep) for f in folders)


class Confinement:
    """The folders file accesses may reach, and the guarded versions of xacro's accesses."""

    def __init__(self, top: str, roots, max_bytes: int):
        self.top = os.path.realpath(top)
        self.folders = [os.path.realpath(r) for r in roots]
        self.max_bytes = max_bytes

    def open(self, file, mode="r", *args, **kwargs):
        """builtins.open for reading a regular file inside the folders only."""
        name = os.path.normpath(os.fspath(file))
        if any(flag in mode for flag in "wax+"):
            raise Refused(f"{name}: xacro may not write files")
        if not _inside(name, self.folders):
            raise Refused(f"{name}: outside the robot's package folder (not read)")
        fd = os.open(os.path.realpath(name), os.O_RDONLY | os.O_NONBLOCK)
        info = os.fstat(fd)
        if not stat.S_ISREG(info.st_mode):
            os.close(fd)
            raise Refused(f"{name}: not a regular file (not read)")
        if info.st_size > self.max_bytes:
            os.close(fd)
            raise Refused(f"{name}: larger than the limit of {self.max_bytes} bytes")
        os.close(fd)
        return builtins.open(os.path.realpath(name), mode, *args, **kwargs)

    def glob(self, pattern, *args, **kwargs):
        """glob.glob of an include pattern, inside the folders only."""
        import glob

        head = pattern.split("*")[0].split("?")[0].split("[")[0]
        if not _inside(os.path.dirname(head) or ".", self.folders):
            raise Refused(f"include pattern {pattern}: outside the robot's package folder")
        return [f for f in glob.glob(pattern, *args, **kwargs) if _inside(f, self.folders)]

    def find(self, package: str) -> str:
        """$(find PKG): the nearest directory named PKG beside the file or an ancestor, inside
        the folders or a ROS package (it then joins the folders)."""
        if not package or os.sep in package or package in (".", ".."):
            raise Refused(f"$(find {package}): not a package name")
        folder = os.path.dirname(self.top)
        while True:
            for candidate in (os.path.join(folder, package),
                              os.path.join(os.path.dirname(folder), package)):  # fmt: skip
                if os.path.isdir(candidate):
                    if _inside(candidate, self.folders):
                        return candidate
                    if os.path.isfile(os.path.join(candidate, "package.xml")):
                        self.folders.append(os.path.realpath(candidate))
                        return candidate
            parent = os.path.dirname(folder)
            if parent == folder:
                raise Refused(
                    f"$(find {package}): no package folder of that name beside the file or "
                    "its parents inside the robot's package folder"
                )
            folder = parent


def _no_env(name, *args):
    raise Refused(f"$(env {name}): a robot file may not read environment variables")


def _default_env(name, default=""):
    return default


def _confine(xacro, confinement: Confinement) -> None:
    import glob as glob_module
    import types

    import xacro.substitution_args as substitution

    xacro.open = confinement.open
    xacro.glob = types.SimpleNamespace(**{**vars(glob_module), "glob": confinement.glob})
    substitution._eval_find = confinement.find
    substitution._eval_env = _no_env
    substitution._eval_optenv = _default_env
    substitution._eval_dict.update(env=_no_env, optenv=_default_env, find=confinement.find)


def _within(exc: BaseException, kind):
    """The first exception of ``kind`` in the chain of ``exc`` (xacro wraps the exception of an
    expression in its own, as ``exc.exc``), or None."""
    seen = set()
    while exc is not None and id(exc) not in seen:
        if isinstance(exc, kind):
            return exc
        seen.add(id(exc))
        exc = getattr(exc, "exc", None) or exc.__cause__ or exc.__context__
    return None


def _answer(exc: BaseException) -> dict:
    """The error answer: this module's own refusal (a path and the reason), or xacro's message
    (which may quote the document: the parent shows a bounded fragment)."""
    refused = _within(exc, Refused)
    if refused is not None:
        return {"error": " ".join(str(refused).split()), "refused": True}
    text = " ".join(str(exc).split()) or type(exc).__name__
    return {"error": f"{type(exc).__name__}: {text}"}


def main(argv) -> int:
    top, time_s, memory_bytes, max_bytes, *roots = argv
    out = sys.stdout
    sys.stdout = sys.stderr  # xacro's verbose prints never reach the answer
    _limit_resources(float(time_s), int(memory_bytes))
    try:
        import xacro

        confinement = Confinement(top, roots, int(max_bytes))
        _confine(xacro, confinement)
        if not _inside(top, confinement.folders):
            raise Refused(f"{top}: outside the robot's package folder")
        document = xacro.process_file(top).toprettyxml(indent="  ")
        if len(document) > int(max_bytes):
            raise Refused(f"the expanded document is larger than the limit of {max_bytes} bytes")
        answer = {"document": document, "includes": list(dict.fromkeys(xacro.all_includes))}
    except MemoryError:
        os._exit(MEMORY_EXIT)
    except Exception as exc:  # xacro reports malformed input as whatever fails first
        if _within(exc, MemoryError) is not None:
            os._exit(MEMORY_EXIT)
        if _within(exc, RecursionError) is not None:
            answer = {"error": "macros or includes nested too deeply", "refused": True}
        else:
            answer = _answer(exc)
    json.dump(answer, out)
    out.flush()
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
