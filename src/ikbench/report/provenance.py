"""Provenance of a report: git commit, config hash, package versions (the solver plugins the
config names among them, each with its solver name), wall time per rule."""

from __future__ import annotations

import hashlib
import json
import os
import platform
import subprocess
from importlib import metadata
from pathlib import Path

import pandas as pd

__all__ = [
    "git_commit",
    "config_hash",
    "package_versions",
    "plugin_versions",
    "rule_times",
    "provenance",
]

PACKAGES = ("ikbench", "numpy", "scipy", "pandas", "pyarrow", "numba", "matplotlib",
            "statsmodels", "jinja2", "snakemake", "pyyaml")  # fmt: skip


def git_commit(directory: str | os.PathLike = ".") -> dict:
    """{'commit': sha or '', 'dirty': bool or None} of the repository holding `directory`."""
    try:
        sha = subprocess.run(
            ["git", "rev-parse", "HEAD"], cwd=directory, capture_output=True, text=True,
            timeout=10, check=True,
        ).stdout.strip()  # fmt: skip
        status = subprocess.run(
            ["git", "status", "--porcelain", "--untracked-files=no"], cwd=directory,
            capture_output=True, text=True, timeout=10, check=True,
        ).stdout.strip()  # fmt: skip
        return {"commit": sha, "dirty": bool(status)}
    except (OSError, subprocess.SubprocessError):
        return {"commit": "", "dirty": None}


def config_hash(config: dict) -> str:
    """SHA-256 of the config as canonical JSON (sorted keys)."""
    text = json.dumps(config, sort_keys=True, default=str, separators=(",", ":"))
    return hashlib.sha256(text.encode("utf-8")).hexdigest()


def package_versions(packages=PACKAGES) -> list[dict]:
    """[{'package', 'version'}] for the packages installed ('' if not installed)."""
    rows = [{"package": "python", "version": platform.python_version()}]
    for name in packages:
        try:
            version = metadata.version(name)
        except metadata.PackageNotFoundError:
            version = ""
        rows.append({"package": name, "version": version})
    return rows


def plugin_versions(config: dict) -> list[dict]:
    """[{'package': '<package> (solver plugin <name>, entry point <module:Class>)', 'version'}]
    of every solver plugin the config names (ikbench.solvers.solver_schema.named_solvers), in
    the config's order."""
    from ikbench.solvers.registry import plugin_for
    from ikbench.solvers.solver_schema import named_solvers

    found = {}
    for _, name in named_solvers(config):
        plugin = plugin_for(name)
        if plugin is not None:
            found.setdefault(plugin, None)
    return [{"package": f"{p.package} (solver plugin {p.name}, entry point {p.value})",
             "version": p.version} for p in found]  # fmt: skip


def rule_times(paths, root: str | os.PathLike) -> pd.DataFrame:
    """Wall time per rule from Snakemake benchmark files under `root`.

    The rule is the first path component below root (results/benchmarks/<rule>/...tsv). Returns
    columns rule, jobs, wall_s (sum over jobs), max_s (slowest job), max_rss_mb.
    """
    root = Path(root)
    records = []
    for path in paths:
        path = Path(path)
        try:
            frame = pd.read_csv(path, sep="\t")
        except (OSError, pd.errors.ParserError, pd.errors.EmptyDataError):
            continue
        if frame.empty or "s" not in frame:
            continue
        try:
            rule = path.relative_to(root).parts[0]
        except ValueError:
            rule = path.parent.name
        rule = rule.removesuffix(".tsv")
        rss = pd.to_numeric(frame.get("max_rss", pd.Series(dtype=float)), errors="coerce")
        peak = float(rss.max()) if rss.notna().any() else float("nan")
        records.append({"rule": rule, "s": float(pd.to_numeric(frame["s"]).mean()), "rss": peak})
    if not records:
        return pd.DataFrame(columns=["rule", "jobs", "wall_s", "max_s", "max_rss_mb"])
    frame = pd.DataFrame(records)
    out = frame.groupby("rule", sort=True).agg(
        jobs=("s", "size"), wall_s=("s", "sum"), max_s=("s", "max"), max_rss_mb=("rss", "max")
    )
    return out.reset_index().sort_values("wall_s", ascending=False).reset_index(drop=True)


def provenance(config: dict, benchmarks=(), benchmark_root="results/benchmarks", repo=".") -> dict:
    """Everything the provenance section shows."""
    times = rule_times(benchmarks, benchmark_root)
    return {
        "git": git_commit(repo),
        "config_hash": config_hash(config),
        "packages": package_versions() + plugin_versions(config),
        "rule_times": times.to_dict("records"),
        "total_wall_s": float(times["wall_s"].sum()) if len(times) else float("nan"),
        "platform": f"{platform.system()} {platform.machine()}, {os.cpu_count()} CPUs",
    }
