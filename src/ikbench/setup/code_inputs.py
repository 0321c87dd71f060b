"""Code inputs of the workflow's jobs: the package files (templates and data included) each job
runs.

Snakemake does not track imported modules, so every rule lists the files its job runs as
inputs: editing one reruns exactly the jobs that run it. A job's files are

* the static import closure of its entry module ``ikbench.jobs.<job>`` and of
  ``ikbench.jobs.entry`` (which every job's ``main`` or ``script:`` logs through): every
  ``import`` statement, function-level ones included, and the parent packages' ``__init__``;
* the modules of each solver the job looks up by name (``ikbench.solvers.registry`` imports
  a solver's module only when it is asked for; :func:`ikbench.solvers.registry.solver_modules`);
* the Jinja templates its modules name (a quoted name ending in .j2, under
analysis/report/templates,
  with what those include) and the package data files they name (a quoted "data/<file>").

Each module is parsed once per process and each closure computed once (functools.cache): the
Snakefile asks for the same jobs' files many times while it builds the DAG.
"""

from __future__ import annotations

import ast
import functools
import os
import re
from collections.abc import Iterable
from pathlib import Path

from ikbench.solvers.registry import solver_modules

__all__ = ["package_dir", "python_sources", "named_files", "job_sources", "workdir_path"]

JOBS = "ikbench.jobs"
ENTRY = "ikbench.jobs.entry"  # logging of every job: main() of a shell job, a script's log
_TEMPLATE_NAME = re.compile(r"""["']([A-Za-z0-9_.-]+\.j2)["']""")
_TEMPLATE_REFERENCE = re.compile(
    r"""(?:\{%|\(\(\*)-?\s*(?:include|import|extends|from)\s+["']([^"']+\.j2)["']"""
)
_DATA_NAME = re.compile(r"""["']data/([A-Za-z0-9_.-]+)["']""")


def package_dir() -> Path:
    """The directory of the installed ikbench package (what the jobs import)."""
    return Path(__file__).resolve().parent.parent


def _module_file(module: str, root: Path) -> Path | None:
    parts = module.split(".")
    if parts[0] != "ikbench":
        return None
    base = root.joinpath(*parts[1:]) if len(parts) > 1 else root
    if (base / "__init__.py").is_file():
        return base / "__init__.py"
    if base.with_suffix(".py").is_file():
        return base.with_suffix(".py")
    return None


@functools.cache
def _read(path: Path) -> str:
    return path.read_text(encoding="utf-8")


@functools.cache
def _imports(module: str, path: Path, root: Path) -> frozenset[str]:
    """The ikbench modules named by the import statements of ``module`` (file ``path``)."""
    tree = ast.parse(_read(path), filename=str(path))
    package = module if path.name == "__init__.py" else module.rpartition(".")[0]
    found: set[str] = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            found.update(alias.name for alias in node.names)
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                anchor = package.split(".")
                anchor = anchor[: len(anchor) - (node.level - 1)]
                base = ".".join(anchor + ([node.module] if node.module else []))
            else:
                base = node.module or ""
            found.add(base)
            for alias in node.names:  # "from ikbench import kernels" imports a module
                if _module_file(f"{base}.{alias.name}", root) is not None:
                    found.add(f"{base}.{alias.name}")
    return frozenset(m for m in found if m == "ikbench" or m.startswith("ikbench."))


@functools.cache
def _closure(roots: tuple[str, ...], root: Path) -> tuple[Path, ...]:
    seen: dict[str, Path] = {}
    stack = list(roots)
    while stack:
        module = stack.pop()
        if module in seen:
            continue
        path = _module_file(module, root)
        if path is None:
            continue
        seen[module] = path
        parts = module.split(".")
        stack.extend(".".join(parts[:i]) for i in range(1, len(parts)))
        stack.extend(_imports(module, path, root))
    return tuple(sorted(set(seen.values())))


def python_sources(roots: Iterable[str], root: Path | None = None) -> list[str]:
    """Files of the ikbench modules ``roots`` import, transitively (static: every import
    statement, function-level ones included, plus the parent packages' __init__ files).
    ``root``: the package directory (default the installed package's)."""
    files = _closure(tuple(sorted(set(roots))), (root or package_dir()).resolve())
    return [workdir_path(p) for p in files]


@functools.cache
def _named(python_files: tuple[Path, ...], root: Path) -> tuple[Path, ...]:
    templates = root / "analysis" / "report" / "templates"
    texts = [_read(f) for f in python_files]
    stack = sorted({n for text in texts for n in _TEMPLATE_NAME.findall(text)})
    seen: set[str] = set()
    while stack:
        name = stack.pop()
        if name in seen or not (templates / name).is_file():
            continue
        seen.add(name)
        stack.extend(_TEMPLATE_REFERENCE.findall(_read(templates / name)))
    data = {n for text in texts for n in _DATA_NAME.findall(text)}
    files = [templates / n for n in seen] + [root / "data" / n for n in data]
    return tuple(sorted(f for f in files if f.is_file()))


def named_files(python_files: Iterable[str | os.PathLike], root: Path | None = None) -> list[str]:
    """The templates (analysis/report/templates/*.j2, with every template those include, import or
    extend) and package data files (data/<file>) that ``python_files`` name as quoted
    strings."""
    files = tuple(sorted(Path(f).resolve() for f in python_files))
    return [workdir_path(p) for p in _named(files, (root or package_dir()).resolve())]


@functools.cache
def _job_files(job: str, solvers: tuple[str, ...], root: Path) -> tuple[Path, ...]:
    roots = [f"{JOBS}.{job}", ENTRY, *(m for s in solvers for m in solver_modules(s))]
    if _module_file(roots[0], root) is None:
        raise ValueError(f"no entry module {roots[0]} for job {job!r}")
    python = _closure(tuple(sorted(set(roots))), root)
    return python + _named(python, root)


def job_sources(job: str, solvers: Iterable[str] = (), root: Path | None = None) -> list[str]:
    """Code inputs of one job: the files of ``ikbench.jobs.<job>`` (and jobs.entry) and all
    they import, of the modules of each solver in ``solvers`` (the solvers the job looks up by
    name), and the templates and data files those name. ValueError for an unknown job or
    solver."""
    names = tuple(sorted(set(solvers)))
    files = _job_files(job, names, (root or package_dir()).resolve())
    return [workdir_path(p) for p in files]


def workdir_path(path: str | os.PathLike) -> str:
    """``path`` relative to the working directory (the workflow's) when it lies below it,
    else absolute. Snakemake records a job's input paths: relative ones survive a moved or
    copied checkout, so its results stay up to date there."""
    path = os.path.abspath(path)
    relative = os.path.relpath(path)
    return path if relative == ".." or relative.startswith(".." + os.sep) else relative
