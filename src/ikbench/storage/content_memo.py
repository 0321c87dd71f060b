"""A memo on disk of facts computed from file contents, keyed by the SHA-256 of those contents.

Facts that depend on bytes alone (a source file's syntax-tree digest and imports,
:mod:`ikbench.pipeline.source_facts`; what yourdfpy reads from a URDF chain's joints,
:mod:`ikbench.kinematics.urdf_load`) are remembered under the SHA-256 of the bytes: other bytes
have another key, so no entry can go stale, whatever a file's size or modification time.

One memo is one JSON file ``{"version": ..., "entries": {key: entry}}``, read once per process
(at most ``max_bytes``; a larger, unreadable or malformed file, or one of another ``version``,
is ignored: the version names the code that computed the entries) and written once, at exit,
atomically (a temporary file renamed over it) when an entry is new; one that cannot be written
(a read-only installation) is not written. Beyond ``max_entries``, a write keeps only the
entries this process used. Entries are plain JSON values; the caller decodes and checks them
(a damaged entry is recomputed and overwritten).

Hand-written: functools.cache and joblib's Memory key by argument, not by file content, and one
small JSON file read once serves a whole Snakemake start.
"""

from __future__ import annotations

import atexit
import functools
import hashlib
import json
import os
import tempfile
from pathlib import Path

__all__ = ["ContentMemo", "memo_at", "code_version"]


class ContentMemo:
    """The entries of one memo file: loaded on first use, new ones written at exit."""

    def __init__(self, path: Path, version: str, max_bytes: int, max_entries: int):
        self.path, self.version, self.max_entries = path, version, max_entries
        self.entries: dict[str, object] = {}
        self.used: set[str] = set()
        self.dirty = False
        try:
            with path.open("rb") as stream:
                data = stream.read(max_bytes + 1)
            stored = json.loads(data) if len(data) <= max_bytes else None
        except (OSError, ValueError):
            stored = None
        if isinstance(stored, dict) and stored.get("version") == version:
            entries = stored.get("entries")
            self.entries = entries if isinstance(entries, dict) else {}
        atexit.register(self.write)

    def get(self, key: str):
        """The stored entry of ``key`` (a JSON value), or None."""
        self.used.add(key)
        return self.entries.get(key)

    def put(self, key: str, entry) -> None:
        """Remember ``entry`` (a JSON value) under ``key``, written at exit."""
        self.used.add(key)
        self.entries[key] = entry
        self.dirty = True

    def write(self) -> None:
        """Write the entries (only those used, when there are too many) if any is new."""
        if not self.dirty:
            return
        entries = self.entries
        if len(entries) > self.max_entries:
            entries = {k: v for k, v in entries.items() if k in self.used}
        try:
            self.path.parent.mkdir(parents=True, exist_ok=True)
            fd, temporary = tempfile.mkstemp(dir=self.path.parent, suffix=".tmp")
            os.chmod(temporary, 0o644)  # readable like the bytecode beside it
            with os.fdopen(fd, "w", encoding="utf-8") as out:
                json.dump({"version": self.version, "entries": entries}, out)
            os.replace(temporary, self.path)
            self.dirty = False
        except OSError:
            pass  # not writable here: the next process computes again


_MEMOS: dict[Path, ContentMemo] = {}


def memo_at(path: Path, version: str, max_bytes: int, max_entries: int) -> ContentMemo:
    """The process's one memo of the file ``path`` (created, and read, on first use)."""
    memo = _MEMOS.get(path)
    if memo is None:
        memo = _MEMOS[path] = ContentMemo(path, version, max_bytes, max_entries)
    return memo


@functools.cache
def code_version(module_file: str, *extra: str) -> str:
    """A memo's version: the SHA-256 of the source of the module that computes its entries and
    ``extra`` (e.g. the interpreter's cache tag, a library's version), once per process."""
    own = hashlib.sha256(Path(module_file).read_bytes()).hexdigest()
    return " ".join((own, *extra))
