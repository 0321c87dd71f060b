"""What a rule records of the code its job runs: one digest per job, a ``params:`` value, that
changes only when the *behaviour* of one of its files can change.

Snakemake reruns a job when one of its ``params`` values differs from the one recorded with its
outputs (the default ``params`` rerun trigger; ``snakemake --list-changes params`` lists such
outputs). So every rule sets ``params: code=...``, the :func:`job_code` of its job: the SHA-256 of
the sorted (name, behaviour digest) pairs of

* every package file of :func:`ikbench.pipeline.code_inputs.job_files` (the job's import closure,
  its solvers' modules, the templates and data files they declare), named by its path below the
  package directory; a module's behaviour digest is the SHA-256 of its syntax tree with every
  docstring removed (``ast.dump``: comments and formatting never reach the tree), so prose edits
  change nothing; a template's or data file's is the SHA-256 of its bytes (its text is output)
  (:func:`ikbench.pipeline.source_facts.behaviour_digest`, memoised by file content);
* every robot (URDF, xacro) file its spec names (:func:`ikbench.pipeline.code_inputs.robot_files`),
  named location-independently, by its bytes;
* every file of a plugin solver the job runs (:func:`ikbench.pipeline.code_inputs.plugin_files`:
  its module's import closure in its package and its distribution's METADATA, which holds its
  version), named ``plugins/...``, by its behaviour digest.

No name is a machine path, so a checkout moved or copied with its ``.snakemake/`` stays up to
date. Nothing is written to disk and no job lists a code file as an input: the scheduler, which
checks every input of every ready job at each scheduling round, has nothing to check (the files
of the former design, one fingerprint per module, were ~39 inputs per Monte Carlo job).
Hand-written because Snakemake's rerun triggers know nothing of the modules a job imports.
"""

from __future__ import annotations

import functools
import hashlib
from collections.abc import Iterable, Mapping
from pathlib import Path

from ikbench.pipeline.code_inputs import (
    forget_files,
    job_files,
    package_dir,
    plugin_files,
    robot_files,
)
from ikbench.pipeline.source_facts import behaviour_digest

__all__ = ["behaviour_digest", "job_code_files", "job_code", "forget_digests"]

ROBOT_PREFIX = "robots/"  # names of robot files among a job's code files


@functools.cache
def _file_digest(path: str, code: bool) -> str:
    """behaviour_digest of a package file (``code``) or the bytes' SHA-256 of a robot file,
    once per process (the Snakefile asks for every job of the DAG)."""
    if code:
        return behaviour_digest(path)
    return hashlib.sha256(Path(path).read_bytes()).hexdigest()


@functools.cache
def _package_file_digests(job: str, solvers: tuple[str, ...], root: Path) -> tuple:
    """((name, digest), ...) of the package and plugin files of ``job`` running ``solvers``,
    once per process and (job, solvers): the DAG has many jobs of each."""
    plugin = {path.resolve(): name for name, path in plugin_files(solvers, root)}
    found = []
    for path in job_files(job, solvers, root):
        name = plugin.get(path.resolve()) if plugin else None
        found.append((name or path.relative_to(root).as_posix(), _file_digest(str(path), True)))
    return tuple(found)


def job_code_files(job: str, solvers: Iterable[str] = (), spec: Mapping | None = None,
                   root: Path | None = None) -> dict[str, str]:  # fmt: skip
    """{name: digest} of every file ``job`` runs (see the module docstring): package files by
    their path below ``root`` (default the installed package), a plugin's as ``plugins/...``
    (:func:`ikbench.pipeline.code_inputs.plugin_files`), robot files as ``robots/<name>``
    (:func:`ikbench.pipeline.code_inputs.robot_files`)."""
    root = (root or package_dir()).resolve()
    found = dict(_package_file_digests(job, tuple(sorted(set(solvers))), root))
    for name, path in robot_files(spec) if spec is not None else []:
        found[ROBOT_PREFIX + name] = _file_digest(str(path), False)
    return found


def job_code(job: str, solvers: Iterable[str] = (), spec: Mapping | None = None,
             root: Path | None = None) -> str:  # fmt: skip
    """The ``params: code`` value of ``job`` (running ``solvers``, with job spec ``spec``):
    ``"<n> files sha256:<hex>"``, the SHA-256 of the sorted ``name digest`` lines of
    :func:`job_code_files`."""
    files = job_code_files(job, solvers, spec, root)
    lines = "".join(f"{name} {digest}\n" for name, digest in sorted(files.items()))
    return f"{len(files)} files sha256:{hashlib.sha256(lines.encode()).hexdigest()}"


def forget_digests() -> None:
    """Forget the digests, files and closures read in this process, as a new process would (for
    a caller that edits files between two calls: a run reads each file once;
    :func:`ikbench.pipeline.code_inputs.forget_files`)."""
    _file_digest.cache_clear()
    _package_file_digests.cache_clear()
    forget_files()
