"""SHA-256 digests recorded beside the files the workflow writes, and their check.

Each Parquet file the package writes (:func:`ikbench.storage.atomic.write_arrow`) gets a sidecar
``<file>.sha256`` (:func:`digest_path`) holding one line in ``sha256sum`` format
(``<64 hex digits>  <file name>``, :func:`digest_line`), written just before the file itself
is renamed into place. A sidecar per file rather than one manifest per folder: the Monte Carlo
jobs of a study run in parallel (on SLURM, on different nodes of a shared file system) and each
writes its own sidecar, so no two jobs ever write the same file and no lock is needed; Snakemake
rules need no new outputs; a sidecar travels with its file when results are copied; and
``sha256sum -c <file>.sha256`` checks it without this package.

A digest covers every byte, the Parquet footer included (the page checksums of the Parquet
format cover only the pages' data), so any change of a file since it was written is found.
"""

from __future__ import annotations

import hashlib
import os
import re
from pathlib import Path

from ikbench.untrusted import open_regular, os_reason, read_bounded, shown

__all__ = [
    "DIGEST_SUFFIX",
    "digest_path",
    "sha256_hex",
    "file_sha256",
    "digest_line",
    "recorded_digest",
    "digest_problem",
    "MAX_SIDECAR_BYTES",
]

DIGEST_SUFFIX = ".sha256"
_LINE = re.compile(r"([0-9a-f]{64}) [ *](.+)\n?")
# A sidecar is one line: 64 hex digits, two characters and a file name (at most 255 bytes).
MAX_SIDECAR_BYTES = 4096


def digest_path(path: str | os.PathLike) -> Path:
    """The sidecar of ``path``: ``<path>.sha256``."""
    return Path(f"{os.fspath(path)}{DIGEST_SUFFIX}")


def sha256_hex(data: bytes) -> str:
    """SHA-256 of ``data`` as 64 lowercase hex digits."""
    return hashlib.sha256(data).hexdigest()


def file_sha256(path: str | os.PathLike) -> str:
    """SHA-256 of the regular file at ``path`` (64 lowercase hex digits), read in chunks;
    OSError, without blocking, when it is a FIFO, a device or another non-regular file
    (:func:`ikbench.untrusted.open_regular`)."""
    with os.fdopen(open_regular(path), "rb") as handle:
        return hashlib.file_digest(handle, "sha256").hexdigest()


def digest_line(path: str | os.PathLike, digest: str) -> str:
    """The sidecar's text for ``digest`` (hex) of ``path``: one ``sha256sum`` line."""
    return f"{digest}  {Path(path).name}\n"


def recorded_digest(path: str | os.PathLike) -> str | None:
    """The digest recorded for ``path`` (hex), or None when it has no sidecar. ValueError naming
    the sidecar when it is not one ``sha256sum`` line (read with bounds: a regular file of at
    most MAX_SIDECAR_BYTES), or when its line names another file than ``path``'s own name
    (``sha256sum -c`` would open that other path)."""
    sidecar = digest_path(path)
    if not os.path.lexists(sidecar):
        return None
    data = read_bounded(sidecar, MAX_SIDECAR_BYTES, ValueError, "digest record")
    try:
        text = data.decode("ascii")
    except UnicodeDecodeError:
        text = ""
    match = _LINE.fullmatch(text)
    if match is None:
        raise ValueError(f"digest record {sidecar} is not a sha256sum line")
    if match.group(2) != Path(path).name:
        raise ValueError(
            f"digest record {sidecar} names the file {shown(match.group(2))}, not "
            f"{Path(path).name!r} (a sidecar records its own file only)"
        )
    return match.group(1)


def digest_problem(path: str | os.PathLike, data: bytes | None = None) -> str | None:
    """Why the file at ``path`` (its bytes ``data``, read here when None) does not match its
    recorded digest, or None when it does. A missing or malformed sidecar is a problem too:
    the file cannot be shown to be the one written."""
    try:
        recorded = recorded_digest(path)
    except ValueError as exc:
        return str(exc)
    if recorded is None:
        return f"no recorded digest ({digest_path(path).name} is missing)"
    try:
        actual = file_sha256(path) if data is None else sha256_hex(data)
    except OSError as exc:
        return f"unreadable ({os_reason(exc)})"
    if actual != recorded:
        return (
            f"SHA-256 {actual[:12]}... differs from {recorded[:12]}... recorded in "
            f"{digest_path(path).name} when it was written"
        )
    return None
