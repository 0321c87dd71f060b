"""The code of the workflow's jobs: the package files (templates and data included) each job
runs.

Snakemake does not track imported modules, so every rule records a digest of the files its job
runs (``params.code``, :mod:`ikbench.pipeline.code_fingerprints`): editing one reruns exactly
the jobs that run it. A job's files are

* the static import closure of the module its rule's job lives in (the rule table,
  :data:`ikbench.pipeline.rules.RULES`) and of ``ikbench.pipeline.entry`` (through which every
  job runs): every ``import`` statement, function-level ones included, and the parent
  packages' ``__init__``;
* the modules of each solver the job looks up by name (``ikbench.solvers.registry`` imports
  a solver's module only when it is asked for; :func:`ikbench.solvers.registry.solver_modules`);
* for a solver from a plugin (another package's entry point, :mod:`ikbench.solvers.plugins`),
  the plugin's own code: the static import closure of its module within its top-level package
  (found with :func:`importlib.util.find_spec`, nothing imported), the ikbench modules those
  files import, and its distribution's ``METADATA`` file (which holds its version), so editing
  the plugin or installing another version reruns exactly the jobs that run it
  (:func:`plugin_files` names each file location-independently: ``plugins/<package dir>/...``);
* the Jinja templates and package data files its modules *declare*: a module that renders a
  template or reads a data file lists it in a module-level constant, ``TEMPLATES = ("a.j2",
  ...)`` (under rendering/templates; what those include, import or extend follows) or
  ``DATA_FILES = ("paper.yaml",)`` (under data/). The constants are read from the source, so a
  template name built at run time cannot drop out of a job's inputs unseen; a declared file
  that does not exist is an error.

A job that loads a robot from a URDF or xacro file also runs that file: :func:`robot_files`
names the files every robot section of its spec is read from (a package resource
``MODULE:path``, e.g. rtb-data's, by the file it resolves to; a xacro file with the files it
includes), so editing one reruns exactly the jobs whose spec names it.

A module's import statements and declarations are read from its syntax tree once per file
content (:mod:`ikbench.pipeline.source_facts`) and each closure is computed once per process
(functools.cache): the Snakefile asks for the same jobs' files many times while it builds the
DAG.
"""

from __future__ import annotations

import functools
import importlib.util
import os
import re
from collections.abc import Iterable, Mapping
from pathlib import Path

from ikbench.pipeline.rules import RULES
from ikbench.pipeline.source_facts import DECLARED, source_facts
from ikbench.solvers.registry import plugin_for, solver_modules

__all__ = [
    "package_dir",
    "python_sources",
    "declared_files",
    "forget_files",
    "job_files",
    "job_sources",
    "plugin_files",
    "robot_files",
    "workdir_path",
]

ENTRY = "ikbench.pipeline.entry"  # every job runs through it (the rule table, the job's log)
TEMPLATE_DIR = ("rendering", "templates")  # below the package directory
PLUGIN_DIR = "plugins"  # the first part of a plugin file's location-independent name
DECLARATIONS = dict(zip(DECLARED, (TEMPLATE_DIR, ("data",)), strict=True))  # name -> directory
_TEMPLATE_REFERENCE = re.compile(
    r"""(?:\{%|\(\(\*)-?\s*(?:include|import|extends|from)\s+["']([^"']+\.j2)["']"""
)


def package_dir() -> Path:
    """The directory of the installed ikbench package (what the jobs import)."""
    return Path(__file__).resolve().parent.parent


@functools.cache
def _module_file(module: str, root: Path) -> Path | None:
    """The file of ``module`` in the package directory ``root`` (whose name is the package's,
    e.g. .../ikbench), or None for a module of another package or none at all (looked up once
    per process: the closures of a DAG's jobs visit each module many times)."""
    parts = module.split(".")
    if parts[0] != root.name:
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
    """The modules of the package at ``root`` (ikbench's, or a plugin's) named by the import
    statements of ``module`` (file ``path``, of any package)."""
    package = module if path.name == "__init__.py" else module.rpartition(".")[0]
    found: set[str] = set()
    for level, name, names in source_facts(path).imports:
        if level < 0:  # import a, b.c
            found.update(names)
            continue
        if level:
            anchor = package.split(".")
            anchor = anchor[: len(anchor) - (level - 1)]
            base = ".".join(anchor + ([name] if name else []))
        else:
            base = name
        found.add(base)
        for alias in names:  # "from ikbench import kernels" imports a module
            if _module_file(f"{base}.{alias}", root) is not None:
                found.add(f"{base}.{alias}")
    top = root.name
    return frozenset(m for m in found if m == top or m.startswith(f"{top}."))


@functools.cache
def _closure(roots: tuple[str, ...], root: Path) -> tuple[Path, ...]:
    return tuple(sorted(set(_closure_modules(roots, root).values())))


@functools.cache
def _closure_modules(roots: tuple[str, ...], root: Path) -> dict[str, Path]:
    """module -> file of the static import closure of ``roots`` within the package at root."""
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
    return seen


def python_sources(roots: Iterable[str], root: Path | None = None) -> list[str]:
    """Files of the ikbench modules ``roots`` import, transitively (static: every import
    statement, function-level ones included, plus the parent packages' __init__ files).
    ``root``: the package directory (default the installed package's)."""
    files = _closure(tuple(sorted(set(roots))), (root or package_dir()).resolve())
    return [workdir_path(p) for p in files]


@functools.cache
def declared_files(path: Path) -> dict[str, tuple[str, ...]]:
    """The module-level declarations of a module file: {"TEMPLATES": names, "DATA_FILES":
    names} (empty tuples where absent). ValueError naming the file for a declaration that is
    not a literal tuple of strings."""
    found = dict.fromkeys(DECLARATIONS, ())
    for name, names in source_facts(path).declarations.items():
        if names is None:
            raise ValueError(f"{path}: {name} must be a literal tuple of file names")
        found[name] = names
    return found


@functools.cache
def _named(python_files: tuple[Path, ...], root: Path) -> tuple[Path, ...]:
    templates = root.joinpath(*TEMPLATE_DIR)
    declared = {kind: set() for kind in DECLARATIONS}
    for path in python_files:
        for kind, names in declared_files(path).items():
            missing = [n for n in names if not root.joinpath(*DECLARATIONS[kind], n).is_file()]
            if missing:
                raise ValueError(f"{path}: {kind} names files that do not exist: {missing}")
            declared[kind].update(names)
    stack = sorted(declared["TEMPLATES"])
    seen: set[str] = set()
    while stack:
        name = stack.pop()
        if name in seen or not (templates / name).is_file():
            continue
        seen.add(name)
        stack.extend(_TEMPLATE_REFERENCE.findall(_read(templates / name)))
    files = [templates / n for n in seen] + [root / "data" / n for n in declared["DATA_FILES"]]
    return tuple(sorted(files))


@functools.cache
def _plugin_code(name: str, root: Path) -> tuple[tuple[tuple[str, Path], ...], frozenset[str]]:
    """((location-independent name, file), ...) of the code of the plugin behind solver
    ``name``, and the modules of the package at ``root`` (ikbench's) that code imports."""
    plugin = plugin_for(name)
    top = plugin.module.split(".")[0]
    spec = importlib.util.find_spec(top)
    if spec is None or spec.origin is None:
        raise ValueError(f"solver plugin {name!r}: module {top} is not installed")
    if spec.submodule_search_locations:
        package = Path(next(iter(spec.submodule_search_locations))).resolve()
        modules = _closure_modules((plugin.module,), package)
        files = [(f"{PLUGIN_DIR}/{top}/{p.relative_to(package).as_posix()}", p)
                 for p in modules.values()]  # fmt: skip
    else:  # a single-file module
        path = Path(spec.origin).resolve()
        modules, files = {top: path}, [(f"{PLUGIN_DIR}/{path.name}", path)]
    imported = frozenset(
        m for module, path in modules.items() for m in _imports(module, path, root)
    )
    return tuple(sorted(files)) + _version_file(plugin), imported


def _version_file(plugin) -> tuple[tuple[str, Path], ...]:
    """(name, path) of the METADATA (or PKG-INFO) file of the plugin's distribution, which
    states its version; none where the installer recorded no file list."""
    from importlib import metadata

    try:
        listed = metadata.distribution(plugin.package).files or []
    except metadata.PackageNotFoundError:
        return ()
    for entry in listed:
        if entry.name in ("METADATA", "PKG-INFO") and entry.parent.name.endswith(
            (".dist-info", ".egg-info")
        ):
            return ((f"{PLUGIN_DIR}/{entry.as_posix()}", Path(entry.locate()).resolve()),)
    return ()


def _plugin_names(solvers: Iterable[str]) -> list[str]:
    return [s for s in dict.fromkeys(solvers) if plugin_for(s) is not None]


@functools.cache
def _job_files(job: str, solvers: tuple[str, ...], root: Path) -> tuple[Path, ...]:
    if job not in RULES:
        raise ValueError(f"rule {job!r} is not in the rule table ikbench.pipeline.rules.RULES")
    module = RULES[job].job.partition(":")[0]
    roots = [module, ENTRY, *(m for s in solvers for m in solver_modules(s))]
    if _module_file(module, root) is None:
        raise ValueError(f"no module {module} for rule {job!r}")
    plugins = [_plugin_code(s, root) for s in _plugin_names(solvers)]
    roots += [m for _, imported in plugins for m in imported]
    python = _closure(tuple(sorted(set(roots))), root)
    own = tuple(sorted({path for files, _ in plugins for _, path in files}))
    return python + _named(python, root) + own


def plugin_files(solvers: Iterable[str], root: Path | None = None) -> list[tuple[str, Path]]:
    """(name, file) of the plugin code among the code inputs of a job running ``solvers``
    (for a plugin solver or its X+LM; none for a built-in one): name is location-independent,
    ``plugins/<top-level package>/<path>`` or ``plugins/<dist-info>/METADATA``."""
    root = (root or package_dir()).resolve()
    found = {name: path for s in _plugin_names(solvers) for name, path in _plugin_code(s, root)[0]}
    return sorted(found.items())


def job_files(job: str, solvers: Iterable[str] = (), root: Path | None = None) -> tuple[Path, ...]:
    """Code inputs of one job of rule ``job``, as absolute paths: the files of the module of its
    job (the rule table) and of ikbench.pipeline.entry and all they import, of the modules of
    each solver in ``solvers`` (the solvers the job looks up by name; a plugin's own files and
    version, :func:`plugin_files`), and the templates and data files those name. ValueError
    for an unknown rule or solver."""
    return _job_files(job, tuple(sorted(set(solvers))), (root or package_dir()).resolve())


def job_sources(job: str, solvers: Iterable[str] = (), root: Path | None = None) -> list[str]:
    """:func:`job_files` relative to the working directory where they lie below it
    (:func:`workdir_path`)."""
    return [workdir_path(p) for p in job_files(job, solvers, root)]


def workdir_path(path: str | os.PathLike) -> str:
    """``path`` relative to the working directory (the workflow's) when it lies below it,
    else absolute. Snakemake records a job's input paths: relative ones survive a moved or
    copied checkout, so its results stay up to date there."""
    path = os.path.abspath(path)
    relative = os.path.relpath(path)
    return path if relative == ".." or relative.startswith(".." + os.sep) else relative


def _robot_sources(spec) -> list[str]:
    """The ``urdf`` value of every robot section (a mapping with that key) anywhere in spec."""
    if isinstance(spec, Mapping):
        found = [str(spec["urdf"])] if isinstance(spec.get("urdf"), str) else []
        return found + [s for value in spec.values() for s in _robot_sources(value)]
    if isinstance(spec, list | tuple):
        return [s for value in spec for s in _robot_sources(value)]
    return []


def _fingerprint_name(source: str, path: Path) -> str:
    """A location-independent name of a robot file: its path below the working directory, or
    below the installed module a ``MODULE:path`` source names ('MODULE/...'), else absolute."""
    path = path.resolve()
    roots = [(Path.cwd().resolve(), "")]
    module, sep, _ = source.partition(":")
    if sep and module.isidentifier():
        spec = importlib.util.find_spec(module)
        if spec is not None and spec.submodule_search_locations:
            roots.insert(0, (Path(next(iter(spec.submodule_search_locations))).resolve(), module))
    for root, prefix in roots:
        if path.is_relative_to(root):
            return str(Path(prefix) / path.relative_to(root))
    return str(path).lstrip(os.sep)


@functools.cache
def _files_of(source: str) -> tuple[tuple[str, Path], ...]:
    """(name, file) of each file of one robot source, found once per process (a xacro file is
    expanded to find its includes; the Snakefile asks for every job of the DAG)."""
    from ikbench.kinematics.chain import ChainError
    from ikbench.kinematics.urdf_load import source_files

    try:
        files = source_files(source)
    except ChainError:
        return ()
    return tuple((_fingerprint_name(source, path), path) for path in files)


def robot_files(spec: Mapping) -> list[tuple[str, Path]]:
    """(name, file) of every file the robots of a job spec are read from
    (:func:`ikbench.kinematics.urdf_load.source_files`; name: see :func:`_fingerprint_name`).
    A source that does not resolve (a module not installed) names none: its job fails with
    the install hint."""
    found: dict[str, Path] = {}
    for source in dict.fromkeys(_robot_sources(spec)):
        for name, path in _files_of(source):
            found.setdefault(name, path)
    return sorted(found.items())


def forget_files() -> None:
    """Forget every file, import and closure read in this process, as a new process would (for
    a caller that edits or adds files between two calls: a run reads each once)."""
    for value in list(globals().values()):
        if callable(getattr(value, "cache_clear", None)) and value.__module__ == __name__:
            value.cache_clear()  # every functools.cache of this module, a new one included
