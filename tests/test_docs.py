"""The documents are true of the code: every path and ikbench module that README.md and docs/*.md
name exists, and their cheap commands run (the Python snippets, `ikbench solve` commands, and
each snakemake command as a dry run)."""

from __future__ import annotations

import importlib
import os
import re
import shlex
import subprocess
import sys
from pathlib import Path

import pytest

import snakemake_runs

REPO = Path(__file__).resolve().parents[1]
PACKAGE = REPO / "src" / "ikbench"
DOCUMENTS = [REPO / "README.md", *sorted((REPO / "docs").glob("*.md"))]
BIN = Path(sys.executable).parent
FENCE = re.compile(r"^```(\w*)\n(.*?)^```", re.S | re.M)
HEREDOC = re.compile(r"python - <<'EOF'\n(.*?)^EOF$", re.S | re.M)
# a repository path, or a path below src/ikbench/ written from a package folder
REPO_PATH = re.compile(
    r"(?<![\w./-])((?:src|workflow|config|docs|benchmarks|tests|profiles|examples|\.ci)/"
    r"[\w./-]*[\w/])"
)
PACKAGE_DIRS = sorted(p.name for p in PACKAGE.iterdir() if p.is_dir() and p.name != "__pycache__")
PACKAGE_PATH = re.compile(
    r"(?<![\w./-])((?:" + "|".join(map(re.escape, PACKAGE_DIRS)) + r")/[\w./-]*\.(?:py|j2|yaml))"
)
DOTTED = re.compile(r"\bikbench(?:\.[A-Za-z_]\w*)+")


def _text(path: Path) -> str:
    return path.read_text(encoding="utf-8")


def _ids(paths):
    return [p.relative_to(REPO).as_posix() for p in paths]


@pytest.mark.parametrize("document", DOCUMENTS, ids=_ids(DOCUMENTS))
def test_every_path_a_document_names_exists(document):
    # a prose placeholder (<small test config>) names no path; <name> in a path stops the match
    text = re.sub(r"<[^<>\n]* [^<>\n]*>", "", _text(document))
    missing = []
    for match in REPO_PATH.finditer(text):
        path = match.group(1).rstrip(".")
        if any(c in path for c in "<>{}*") or path.startswith(("results/", "report/")):
            continue
        if not (REPO / path).exists():
            missing.append(path)
    for match in PACKAGE_PATH.finditer(text):
        path = match.group(1)
        if not (PACKAGE / path).exists() and not (REPO / path).exists():
            missing.append(path)
    assert missing == []


def _resolves(dotted: str) -> bool:
    """Whether ``dotted`` is an importable ikbench module or an attribute path of one."""
    parts = dotted.split(".")
    for cut in range(len(parts), 0, -1):
        try:
            target = importlib.import_module(".".join(parts[:cut]))
        except ImportError:
            continue
        try:
            for name in parts[cut:]:
                target = getattr(target, name)
        except AttributeError:
            return False
        return True
    return False


@pytest.mark.parametrize("document", DOCUMENTS, ids=_ids(DOCUMENTS))
def test_every_ikbench_name_a_document_uses_resolves(document):
    names = sorted(set(DOTTED.findall(_text(document))))
    assert [n for n in names if not _resolves(n)] == []


def _blocks(kind: str) -> list[tuple[str, str]]:
    """(document, text) of every fenced block of ``kind`` ("python" snippets, including the
    ``python - <<'EOF'`` heredocs of bash blocks; "bash" blocks)."""
    found = []
    for document in DOCUMENTS:
        name = document.relative_to(REPO).as_posix()
        for language, body in FENCE.findall(_text(document)):
            if kind == "python":
                if language == "python":
                    found.append((name, body))
                found += [(name, snippet) for snippet in HEREDOC.findall(body)]
            elif kind == "bash" and language == "bash":
                found.append((name, HEREDOC.sub("", body)))
    return found


def _environment() -> dict:
    return {**os.environ, "PATH": f"{BIN}{os.pathsep}{os.environ.get('PATH', '')}"}


def _run(argv, timeout=600, **kwargs):
    return subprocess.run(argv, cwd=REPO, capture_output=True, text=True, timeout=timeout,
                          env=_environment(), **kwargs)  # fmt: skip


PYTHON = _blocks("python")


@pytest.mark.parametrize("snippet", [s for _, s in PYTHON], ids=[d for d, _ in PYTHON])
def test_python_snippets_run(snippet):
    done = _run([sys.executable, "-"], input=snippet)
    assert done.returncode == 0, done.stderr[-2000:]


def _commands() -> list[str]:
    """Every command line of the bash blocks, comments cut, ``.venv/bin/`` dropped."""
    lines = []
    for _, body in _blocks("bash"):
        for line in body.splitlines():
            line = line.split(" #", 1)[0].strip()
            if line and not line.startswith("#"):
                lines.append(line.removeprefix(".venv/bin/"))
    return list(dict.fromkeys(lines))


SOLVE = [c for c in _commands() if c.startswith("ikbench solve ") and "--targets" not in c]
LISTINGS = [c for c in _commands() if c.startswith("ikbench solvers")]
SNAKEMAKE = [c for c in _commands() if c.startswith("snakemake") and "--profile" not in c]


def test_the_documents_show_commands():
    assert SOLVE and LISTINGS and SNAKEMAKE  # the selections below are not empty by accident


@pytest.mark.parametrize("command", SOLVE)
def test_solve_commands_run(command):
    done = _run([str(BIN / "ikbench"), *shlex.split(command)[1:]])
    assert done.returncode == 0, done.stderr[-2000:]
    assert "config:" in done.stdout or done.stdout.lstrip().startswith("{")


@pytest.mark.parametrize("command", LISTINGS)
def test_solver_listings_run(command):
    """``ikbench solvers [NAME]``: every solver named resolves; the listing names it."""
    argv = shlex.split(command)
    done = _run([str(BIN / "ikbench"), *argv[1:]])
    assert done.returncode == 0, done.stderr[-2000:]
    assert all(name in done.stdout for name in argv[2:])


@pytest.mark.parametrize("command", SNAKEMAKE)
def test_snakemake_commands_build_their_dag(command):
    """A dry run: the target exists and the DAG builds (nothing is run)."""
    argv = shlex.split(command)
    done = snakemake_runs.run(["-n", "--quiet", "rules", *argv[1:]], cwd=REPO,
                              env=_environment(), timeout=600)  # fmt: skip
    assert done.returncode == 0, done.stderr[-2000:]
