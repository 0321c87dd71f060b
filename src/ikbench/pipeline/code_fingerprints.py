"""What a rule lists as its code inputs: one fingerprint file per package file a job runs, whose
content changes only when the file's *behaviour* can change.

Snakemake reruns a job when an input file is newer than its outputs, so listing the package's
``.py`` files themselves (:func:`ikbench.pipeline.code_inputs.job_sources`) reruns a Monte Carlo
study when a docstring or a comment is edited. Instead, each file ``ikbench/<path>`` is
represented by ``.snakemake/ikbench-code/<path>.sha256`` holding the SHA-256 of

* for a module: its syntax tree with every docstring removed (``ast.dump``; comments and
  formatting never reach the tree), so prose edits change nothing;
* for a template or data file: its bytes (a template's text is output).

:func:`job_inputs` (re)writes a fingerprint only when its digest changes, so an unchanged
file keeps its fingerprint's mtime and reruns nothing. The folder lives in the workflow's
``.snakemake/`` (relative paths): a checkout moved or copied with it stays up to date.
Hand-written because Snakemake's rerun triggers compare file times, params, software and the
rule's own code, but know nothing of the modules a job imports.
"""

from __future__ import annotations

import ast
import functools
import hashlib
import os
from collections.abc import Iterable, Mapping
from pathlib import Path

from ikbench.pipeline.code_inputs import job_sources, package_dir, plugin_files, robot_files

__all__ = ["FINGERPRINT_DIR", "behaviour_digest", "fingerprint", "robot_fingerprint", "job_inputs"]

FINGERPRINT_DIR = Path(".snakemake") / "ikbench-code"
ROBOT_DIR = "robots"  # below FINGERPRINT_DIR: the robot (URDF, xacro) files' fingerprints
_DOCUMENTED = (ast.Module, ast.ClassDef, ast.FunctionDef, ast.AsyncFunctionDef)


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


def behaviour_digest(path: str | os.PathLike) -> str:
    """SHA-256 (hex) of what ``path`` contributes to a job's results: a module's syntax tree
    without docstrings, or a template's or data file's bytes."""
    path = Path(path)
    data = path.read_bytes()
    if path.suffix == ".py":
        tree = ast.parse(data, filename=str(path))
        data = ast.dump(_without_docstrings(tree), include_attributes=False).encode()
    return hashlib.sha256(data).hexdigest()


@functools.cache
def fingerprint(path: str, workdir: str, root: str) -> str:
    """The fingerprint file of package file ``path`` (below ``root``, the package directory)
    in ``workdir``, (re)written only when its digest changed; its path relative to
    ``workdir``."""
    return _fingerprint(path, workdir, Path(path).resolve().relative_to(root))


@functools.cache
def robot_fingerprint(path: str, workdir: str, name: str) -> str:
    """The fingerprint file (its bytes' SHA-256) of robot file ``path``, named ``name``
    (:func:`ikbench.pipeline.code_inputs.robot_files`), under ``robots/``; relative to
    ``workdir``."""
    return _fingerprint(path, workdir, Path(ROBOT_DIR) / name)


@functools.cache
def plugin_fingerprint(path: str, workdir: str, name: str) -> str:
    """The fingerprint file of a plugin's file ``path``, named ``name`` (``plugins/...``,
    :func:`ikbench.pipeline.code_inputs.plugin_files`); relative to ``workdir``."""
    return _fingerprint(path, workdir, Path(name))


def _fingerprint(path: str, workdir: str, name: Path) -> str:
    digest = behaviour_digest(path) + "\n"
    relative = FINGERPRINT_DIR / name
    target = Path(workdir) / relative.with_name(relative.name + ".sha256")
    if not target.is_file() or target.read_text(encoding="utf-8") != digest:
        target.parent.mkdir(parents=True, exist_ok=True)
        temporary = target.with_name(f".{target.name}.{os.getpid()}.tmp")
        temporary.write_text(digest, encoding="utf-8")
        os.replace(temporary, target)
    return relative.with_name(relative.name + ".sha256").as_posix()


def job_inputs(job: str, solvers: Iterable[str] = (), spec: Mapping | None = None) -> list[str]:
    """The code inputs a rule lists for ``job`` (running ``solvers``): the fingerprints of the
    files of :func:`ikbench.pipeline.code_inputs.job_sources` (a plugin's named ``plugins/...``),
    and of the robot files its ``spec`` names (:func:`ikbench.pipeline.code_inputs.robot_files`),
    relative to the working
    directory."""
    root, workdir = str(package_dir().resolve()), str(Path.cwd())
    plugin = {str(path): name for name, path in plugin_files(solvers)}
    files = [str(Path(f).resolve()) for f in job_sources(job, solvers)]
    inputs = [plugin_fingerprint(f, workdir, plugin[f]) if f in plugin
              else fingerprint(f, workdir, root) for f in files]  # fmt: skip
    robots = robot_files(spec) if spec is not None else []
    return inputs + [robot_fingerprint(str(path), workdir, name) for name, path in robots]
