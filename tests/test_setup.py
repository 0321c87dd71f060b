"""make setup's venv (the Makefile): every library module is compiled to bytecode at install
time, and uv, which installs them, is pinned like every other package."""

from __future__ import annotations

import importlib.util
import re
import sysconfig
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]


def test_every_installed_library_module_has_its_bytecode():
    """uv installs with --compile-bytecode (pip compiles by default): where
    PYTHONDONTWRITEBYTECODE is set nothing is compiled later, and without it every process would
    compile its imports again (docs/costs.md, "Setting up"). Without the flag only the modules
    some process imported have a .pyc (6 % of them, measured)."""
    site = Path(sysconfig.get_paths()["purelib"])
    sources = list(site.rglob("*.py"))
    compiled = sum(Path(importlib.util.cache_from_source(str(p))).is_file() for p in sources)
    assert len(sources) > 1000, site
    assert compiled / len(sources) >= 0.95, f"{compiled} of {len(sources)} modules compiled"


def test_the_installer_is_pinned_in_constraints():
    text = (REPO / "constraints.txt").read_text(encoding="utf-8")
    assert re.search(r"^uv==\d+\.\d+\.\d+$", text, re.M)
    recipe = (REPO / "Makefile").read_text(encoding="utf-8")
    assert "pip install --quiet -c constraints.txt uv" in recipe
    assert re.search(r"uv pip install .*--compile-bytecode -c constraints.txt", recipe)
