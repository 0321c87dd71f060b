"""Files and values from strangers: read with bounds, quoted in messages with bounds.

A robot file, a config, a targets array or a results folder may come from anyone, so a reader
never opens what is not a regular file (a FIFO would block, ``/dev/zero`` never ends), never
reads more than a stated number of bytes, and a message never quotes more than a few dozen
characters of what it read (:func:`shown`): it names the file, the key or the element and the
problem, not the content. The limits are the callers' (docs/input-limits.md lists them).

Hand-written because the standard library has the pieces (``os.open`` with ``O_NONBLOCK`` and
``O_NOFOLLOW``, ``os.fstat``, :mod:`reprlib`) but no reader that refuses a non-regular file
without opening it first and checking what was opened (checking the path, then opening it,
would let the file change in between).
"""

from __future__ import annotations

import os
import reprlib
import stat
from pathlib import Path

__all__ = [
    "SHOWN_CHARS",
    "NotRegularFile",
    "clipped",
    "file_kind",
    "is_within",
    "open_regular",
    "os_reason",
    "read_bounded",
    "shown",
    "size_text",
]

SHOWN_CHARS = 60

_REPR = reprlib.Repr()
_REPR.maxstring = SHOWN_CHARS
_REPR.maxother = SHOWN_CHARS
_REPR.maxlist = _REPR.maxtuple = _REPR.maxdict = _REPR.maxset = 4
_REPR.maxlevel = 2


def shown(value) -> str:
    """``repr(value)`` cut to about SHOWN_CHARS characters (nested containers to two levels,
    four items each), on one line: what a message may quote of a value read from a file."""
    text = _REPR.repr(value)
    return text.replace("\n", "\\n").replace("\r", "\\r")


def clipped(text: str, limit: int = 2 * SHOWN_CHARS) -> str:
    """``text`` on one line (runs of white space made one space), cut to ``limit`` characters
    with "..." : what a message may quote of another program's message about a file."""
    text = " ".join(str(text).split())
    return text if len(text) <= limit else text[: limit - 3] + "..."


def file_kind(mode: int) -> str:
    """What a non-regular file is, in words ("a directory", "a FIFO", ...)."""
    kinds = (
        (stat.S_ISDIR, "a directory"),
        (stat.S_ISFIFO, "a FIFO (named pipe)"),
        (stat.S_ISCHR, "a character device"),
        (stat.S_ISBLK, "a block device"),
        (stat.S_ISSOCK, "a socket"),
        (stat.S_ISLNK, "a symbolic link"),
    )
    return next((name for test, name in kinds if test(mode)), "not a regular file")


class NotRegularFile(OSError):
    """A path that is a directory, FIFO, device, socket or (not followed) symbolic link;
    ``kind`` says which, in words."""

    def __init__(self, path: str | os.PathLike, kind: str):
        super().__init__(f"{os.fspath(path)}: {kind}, not a regular file")
        self.kind = kind


def open_regular(path: str | os.PathLike, *, follow_symlinks: bool = True) -> int:
    """A read-only file descriptor of ``path`` after checking, on the opened file itself, that
    it is a regular file; :class:`NotRegularFile` otherwise (OSError, e.g. FileNotFoundError,
    when it cannot be opened). Opened without blocking (a FIFO opens at once and is refused)
    and, with ``follow_symlinks=False``, refusing a symbolic link as the last component."""
    flags = os.O_RDONLY | os.O_NONBLOCK | getattr(os, "O_CLOEXEC", 0)
    if not follow_symlinks:
        flags |= os.O_NOFOLLOW
    try:
        fd = os.open(path, flags)
    except OSError:
        if not follow_symlinks and os.path.islink(path):
            raise NotRegularFile(path, "a symbolic link (not followed)") from None
        if os.path.isdir(path):
            raise NotRegularFile(path, "a directory") from None
        raise
    mode = os.fstat(fd).st_mode
    if not stat.S_ISREG(mode):
        os.close(fd)
        raise NotRegularFile(path, file_kind(mode))
    return fd


def os_reason(exc: OSError) -> str:
    """Why an OSError happened, in a few words and without the path: "a FIFO (named pipe),
    not a regular file", "Permission denied"."""
    if isinstance(exc, NotRegularFile):
        return f"{exc.kind}, not a regular file"
    return exc.strerror or type(exc).__name__


def read_bounded(path: str | os.PathLike, limit: int, error=ValueError, what: str = "file",
                 *, name: str | None = None, follow_symlinks: bool = True) -> bytes:  # fmt: skip
    """The bytes of the regular file at ``path``, at most ``limit`` of them; ``error`` (an
    exception class) with one line naming the file (``name``, default the path) otherwise:
    absent, a directory, a FIFO or device, unreadable, or larger than ``limit`` bytes
    (``what`` names the kind of file)."""
    name = os.fspath(path) if name is None else name
    try:
        fd = open_regular(path, follow_symlinks=follow_symlinks)
    except FileNotFoundError:
        raise error(f"{name}: no such {what}") from None
    except NotRegularFile as exc:
        raise error(f"{name}: {exc.kind}, not a {what}") from None
    except OSError as exc:
        raise error(f"{name}: cannot read this {what} ({os_reason(exc)})") from None
    with os.fdopen(fd, "rb") as handle:
        data = handle.read(limit + 1)
    if len(data) > limit:
        raise error(f"{name}: the {what} is larger than the limit of {size_text(limit)}")
    return data


def size_text(n: int) -> str:
    """A byte count as people write it: "64 MiB", "1 GiB", "100 bytes"."""
    for unit, scale in (("GiB", 2**30), ("MiB", 2**20), ("KiB", 2**10)):
        if n >= scale and n % scale == 0:
            return f"{n // scale} {unit}"
    return f"{n} bytes"


def is_within(path: str | os.PathLike, folder: str | os.PathLike) -> bool:
    """Whether ``path`` resolves (symbolic links followed) to ``folder`` or below it."""
    return Path(os.path.realpath(path)).is_relative_to(os.path.realpath(folder))
