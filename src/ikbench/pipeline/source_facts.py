"""What the code digests read from a Python source file: its behaviour digest, its import
statements and its file declarations, computed once per file *content* and remembered on disk.

Parsing the ~140 files the jobs run and dumping their syntax trees costs ~1.4 s at every
Snakemake start (the test suite starts Snakemake ~80 times, and every SLURM job once more). A
file's facts depend on its bytes alone, so they are memoised by the SHA-256 of those bytes
(reading and hashing every file takes ~10 ms): an edited file has other bytes and so gets its
facts afresh, whatever its size or modification time; no entry can go stale.

The memo is one JSON file, ``<package>/__pycache__/source-facts.<cache tag>.json`` beside the
interpreter's own bytecode cache (``IKBENCH_SOURCE_MEMO`` names another file; set empty, no memo
is used). Its header holds the SHA-256 of this module's source and the interpreter's cache tag
(``ast.dump`` differs between Python versions): a memo written by other extraction code is
ignored. A memo that is missing, larger than :data:`MAX_MEMO_BYTES`, unreadable or malformed
is ignored; one that cannot be written (a read-only installation) is not written. New entries
are written once, when the process exits, atomically (:mod:`ikbench.storage.content_memo`).
"""

from __future__ import annotations

import ast
import dataclasses
import hashlib
import os
import sys
from pathlib import Path

from ikbench.storage.content_memo import code_version, memo_at

__all__ = ["DECLARED", "SourceFacts", "source_facts", "behaviour_digest", "memo_path"]

DECLARED = ("TEMPLATES", "DATA_FILES")  # module-level constants naming the files a module uses
MEMO_VARIABLE = "IKBENCH_SOURCE_MEMO"
MAX_MEMO_BYTES = 8 * 1024 * 1024  # ~40,000 entries; a larger file is not ours or not sane
MAX_ENTRIES = 4096  # beyond this, a write keeps only the entries this process used
_DOCUMENTED = (ast.Module, ast.ClassDef, ast.FunctionDef, ast.AsyncFunctionDef)


@dataclasses.dataclass(frozen=True)
class SourceFacts:
    """behaviour: SHA-256 (hex) of the syntax tree without docstrings; imports: one
    (level, module, names) per import statement, level -1 for ``import a, b.c`` (names then
    the imported modules, module ""); declarations: {name in DECLARED: the literal tuple of
    strings it is bound to, or None when it is bound to anything else} for the module-level
    assignments."""

    behaviour: str
    imports: tuple[tuple[int, str, tuple[str, ...]], ...]
    declarations: dict[str, tuple[str, ...] | None]

    def encoded(self) -> list:
        return [self.behaviour, [list(i) for i in self.imports], self.declarations]

    @classmethod
    def decoded(cls, entry) -> SourceFacts:
        """The facts of a memo entry; ValueError (or TypeError) for one of another shape."""
        behaviour, imports, declarations = entry
        if not (isinstance(behaviour, str) and len(behaviour) == 64):
            raise ValueError("behaviour digest")
        imports = tuple((int(level), str(module), tuple(map(str, names)))
                        for level, module, names in imports)  # fmt: skip
        if not isinstance(declarations, dict) or set(declarations) - set(DECLARED):
            raise ValueError("declarations")
        declarations = {k: None if v is None else tuple(map(str, v))
                        for k, v in declarations.items()}  # fmt: skip
        return cls(behaviour, imports, declarations)


def _without_docstrings(tree: ast.Module) -> ast.Module:
    """``tree`` with the docstring of every module, class and function removed (in place)."""
    for node in ast.walk(tree):
        body = getattr(node, "body", None)
        if (
            isinstance(node, _DOCUMENTED)
            and body
            and isinstance(body[0], ast.Expr)
            and isinstance(body[0].value, ast.Constant)
            and isinstance(body[0].value.value, str)
        ):
            node.body = body[1:] or [ast.Pass()]
    return tree


def _declaration(node: ast.expr) -> tuple[str, ...] | None:
    try:
        names = ast.literal_eval(node)
    except ValueError:
        return None
    if isinstance(names, tuple) and all(isinstance(n, str) for n in names):
        return names
    return None


def _extracted(data: bytes, filename: str) -> SourceFacts:
    """The facts of the source ``data`` (SyntaxError naming ``filename`` if it does not parse)."""
    tree = ast.parse(data, filename=filename)
    imports = []
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            imports.append((-1, "", tuple(alias.name for alias in node.names)))
        elif isinstance(node, ast.ImportFrom):
            imports.append((node.level, node.module or "", tuple(a.name for a in node.names)))
    declarations = {}
    for node in tree.body:
        for target in node.targets if isinstance(node, ast.Assign) else []:
            if isinstance(target, ast.Name) and target.id in DECLARED:
                declarations[target.id] = _declaration(node.value)
    dumped = ast.dump(_without_docstrings(tree), include_attributes=False).encode()
    return SourceFacts(hashlib.sha256(dumped).hexdigest(), tuple(imports), declarations)


def memo_path() -> Path | None:
    """The memo file this process uses (see the module docstring), or None for none."""
    configured = os.environ.get(MEMO_VARIABLE)
    if configured is not None:
        return Path(configured) if configured else None
    tag = sys.implementation.cache_tag or "python"
    return Path(__file__).resolve().parent.parent / "__pycache__" / f"source-facts.{tag}.json"


def _version() -> str:
    """What a memo must have been written by: this module's source and the interpreter."""
    return code_version(__file__, sys.implementation.cache_tag)


def source_facts(path: str | os.PathLike) -> SourceFacts:
    """The facts of the Python source file ``path``, from the memo when its bytes are known."""
    data = Path(path).read_bytes()
    where = memo_path()
    if where is None:
        return _extracted(data, str(path))
    memo = memo_at(where, _version(), MAX_MEMO_BYTES, MAX_ENTRIES)
    key = hashlib.sha256(data).hexdigest()
    entry = memo.get(key)
    if entry is not None:
        try:
            return SourceFacts.decoded(entry)
        except (TypeError, ValueError):
            pass  # a damaged entry: extract afresh and overwrite it
    facts = _extracted(data, str(path))
    memo.put(key, facts.encoded())
    return facts


def behaviour_digest(path: str | os.PathLike) -> str:
    """SHA-256 (hex) of what ``path`` contributes to a job's results: a module's syntax tree
    without docstrings (``.py``), or a template's or data file's bytes."""
    path = Path(path)
    if path.suffix == ".py":
        return source_facts(path).behaviour
    return hashlib.sha256(path.read_bytes()).hexdigest()
