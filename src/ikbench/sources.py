"""Code inputs of the workflow's jobs: the package files (and report templates) each job runs.

Snakemake does not track imported modules, so every rule lists the package source files its
job imports as inputs: editing one reruns exactly the jobs that run it.
"""

from __future__ import annotations

import os
import re
from pathlib import Path

from ikbench.studies import LM, base_solver, is_hybrid

# Modules whose imports are not followed when collecting a rule's sources: the solver package
# and its registry import every solver, but a job uses only the solver it names (its modules
# are added explicitly by solver_roots).
OPAQUE_MODULES = frozenset({"ikbench.solvers", "ikbench.solvers.registry"})


def package_dir() -> Path:
    """The directory of the installed ikbench package (what the jobs import)."""
    return Path(__file__).resolve().parent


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


def _imports(module: str, path: Path, root: Path) -> set[str]:
    import ast

    tree = ast.parse(path.read_text(encoding="utf-8"), filename=str(path))
    is_package = path.name == "__init__.py"
    package = module if is_package else module.rpartition(".")[0]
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
    return {m for m in found if m == "ikbench" or m.startswith("ikbench.")}


def python_sources(roots, skip=(), opaque=OPAQUE_MODULES, root: Path | None = None) -> list[str]:
    """Files of the ikbench modules ``roots`` import, transitively (static: every import
    statement, function-level ones included, plus the parent packages' __init__ files).
    Modules in ``skip`` are left out; modules in ``opaque`` are included but not followed."""
    root = root or package_dir()
    seen: dict[str, Path] = {}
    stack = list(roots)
    while stack:
        module = stack.pop()
        if module in seen or module in skip:
            continue
        path = _module_file(module, root)
        if path is None:
            continue
        seen[module] = path
        parents = module.split(".")
        stack.extend(".".join(parents[:i]) for i in range(1, len(parents)))
        if module not in opaque:
            stack.extend(_imports(module, path, root))
    return sorted(workdir_path(p) for p in set(seen.values()))


def workdir_path(path: str | os.PathLike) -> str:
    """``path`` relative to the working directory (the workflow's) when it lies below it,
    else absolute. Snakemake records a job's input paths: relative ones survive a moved or
    copied checkout, so its results stay up to date there."""
    path = os.path.abspath(path)
    relative = os.path.relpath(path)
    return path if relative == ".." or relative.startswith(".." + os.sep) else relative


def solver_roots(solver: str) -> list[str]:
    """The modules of one solver: ikbench.solvers.<x> for X (by convention the lower-case
    name, ikbench.solvers.lm for "LM"), plus the hybrid wrapper for "X+LM"."""
    roots = ["ikbench.solvers", "ikbench.solvers.registry", "ikbench.solvers.base"]
    module = f"ikbench.solvers.{base_solver(solver).lower()}"
    if _module_file(module, package_dir()) is None:  # unknown layout: depend on every solver
        return roots + [m for m in _solver_modules()]
    roots.append(module)
    if is_hybrid(solver):
        roots.append("ikbench.solvers.hybrid")
    return roots


def _solver_modules() -> list[str]:
    folder = package_dir() / "solvers"
    return [
        f"ikbench.solvers.{p.stem}" for p in sorted(folder.glob("*.py")) if p.stem != "__init__"
    ]


_NOT_MONTECARLO = ("ikbench.tuning", "ikbench.trajectory", "ikbench.config")


def rule_sources(rule: str, solver: str | None = None) -> list[str]:
    """The package source files a rule's job imports (its code inputs), by rule name:
    compile, poses, montecarlo (per solver), gather, lm, tune (per solver), trajectory (per
    solver), trajectory_gather."""
    if rule == "compile":
        return python_sources(
            ["ikbench.runner", "ikbench.kernels", "ikbench.lm", *_solver_modules()],
            skip=_NOT_MONTECARLO, opaque=(),
        )  # fmt: skip
    if rule == "poses":
        return python_sources(["ikbench.study_poses"])
    if rule == "gather":
        return python_sources(["ikbench.runner"], skip=(*_NOT_MONTECARLO, "ikbench.solvers",
                              "ikbench.lm", "ikbench.objective", "ikbench.analytic"))  # fmt: skip
    if rule == "lm":
        return python_sources(["ikbench.runner"], skip=(*_NOT_MONTECARLO, "ikbench.solvers"))
    if rule == "trajectory_gather":
        return python_sources(["ikbench.trajectory"], skip=("ikbench.solvers",
                              "ikbench.objective", "ikbench.lm"))  # fmt: skip
    if solver is None:
        raise ValueError(f"rule {rule!r} needs a solver")
    uses_lm = solver == LM or is_hybrid(solver)
    lm_skip = () if uses_lm else ("ikbench.lm",)
    if rule == "montecarlo":
        return python_sources(["ikbench.runner", *solver_roots(solver)],
                              skip=(*_NOT_MONTECARLO, *lm_skip))  # fmt: skip
    if rule == "tune":
        return python_sources(["ikbench.tuning", *solver_roots(solver), *solver_roots("PSO")],
                              skip=("ikbench.trajectory", "ikbench.config", *lm_skip))  # fmt: skip
    if rule == "trajectory":
        return python_sources(["ikbench.trajectory", *solver_roots(solver)],
                              skip=("ikbench.tuning", "ikbench.config", *lm_skip))  # fmt: skip
    raise ValueError(f"no sources known for rule {rule!r}")


# ---------------------------------------------------------------------------- report side
REPORT_JOBS = "ikbench.report.jobs"
_TEMPLATE_NAME = re.compile(r"""["']([A-Za-z0-9_.-]+\.j2)["']""")
_TEMPLATE_REFERENCE = re.compile(
    r"""(?:\{%|\(\(\*)-?\s*(?:include|import|extends|from)\s+["']([^"']+\.j2)["']"""
)


def template_sources(python_files, folder: Path | None = None) -> list[str]:
    """The Jinja templates (under ``folder``, default the package's report/templates) that
    ``python_files`` name as string literals (a quoted name ending in .j2), plus every
    template those include, import or extend, transitively."""
    folder = folder or package_dir() / "report" / "templates"
    names = {n for f in python_files for n in _TEMPLATE_NAME.findall(Path(f).read_text("utf-8"))}
    stack, seen = sorted(names), set()
    while stack:
        name = stack.pop()
        path = folder / name
        if name in seen or not path.is_file():
            continue
        seen.add(name)
        stack.extend(_TEMPLATE_REFERENCE.findall(path.read_text(encoding="utf-8")))
    return sorted(workdir_path(folder / name) for name in seen)


def job_sources(entry: str, *modules: str) -> list[str]:
    """Code inputs of one command of a multi-command entry point (``python -m <entry> <cmd>``):
    the entry module itself (not followed: it imports each command's modules inside that
    command's function), ``modules`` (what the command uses) with all they import, and the
    templates those render."""
    python = python_sources([entry, *modules], opaque=OPAQUE_MODULES | {entry})
    return python + template_sources(python)


def report_job_sources(module: str) -> list[str]:
    """Code inputs of a report-side job (``python -m ikbench.report.jobs <command>``)."""
    return job_sources(REPORT_JOBS, module)
