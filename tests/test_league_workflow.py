"""End to end: `snakemake -c2 league --configfile config/test.yaml` in a temporary copy of the
workflow (the jobs import a copy of the package)."""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
from pathlib import Path

import pandas as pd
import pytest

pytestmark = pytest.mark.workflow

REPO = Path(__file__).resolve().parents[1]


def snakemake(workdir: Path, *args: str, env: dict) -> subprocess.CompletedProcess:
    command = [sys.executable, "-m", "snakemake", "-c2", *args, "--configfile", "config/test.yaml"]
    return subprocess.run(command, cwd=workdir, env=env, capture_output=True, text=True,
                          timeout=1200)  # fmt: skip


def test_league_target(tmp_path):
    pytest.importorskip("pytracik")
    shutil.copy(REPO / "Snakefile", tmp_path / "Snakefile")
    for folder in ("workflow", "config", "profiles"):
        shutil.copytree(REPO / folder, tmp_path / folder)
    src = tmp_path / "package"
    shutil.copytree(REPO / "src" / "ikbench", src / "ikbench", copy_function=shutil.copy2)
    env = {**os.environ, "PYTHONPATH": str(src)}
    done = snakemake(tmp_path, "league", env=env)
    assert done.returncode == 0, done.stderr[-3000:]
    runs = pd.read_parquet(tmp_path / "results" / "league" / "runs.parquet")
    # 1 paper pose + 4 workspace poses + 12 (peers) or 4 random queries
    counts = runs.groupby("solver").size().to_dict()
    assert counts == {"TRAC-IK": 17, "LSQ-LM-jit": 17, "LM-restarts": 17, "Analytic": 17,
                      "GWO": 9, "JADE+LM": 9}  # fmt: skip
    assert runs.loc[runs["solver"] == "Analytic", "success"].all()
    shards = sorted(p.name for p in (tmp_path / "results/league/shards/LSQ-LM-jit").iterdir())
    assert shards == [
        "0000.parquet",
        "0000.parquet.sha256",
        "0001.parquet",
        "0001.parquet.sha256",
    ]  # each with its digest (runs.digests)
    html = (tmp_path / "report" / "league.html").read_text()
    assert "Tiny IK-solver league" in html and "data:image/png;base64," in html
    again = snakemake(tmp_path, "league", "-n", env=env)
    assert again.returncode == 0 and "Nothing to be done" in again.stdout + again.stderr
