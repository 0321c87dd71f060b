"""tests/snakemake_runs.py: a forked Snakemake run sees what a fresh ``python -m snakemake``
would (working directory, environment, import path, exit code, output), and its timeout kills
it."""

from __future__ import annotations

import re
import subprocess
import sys
import time

import pytest

import snakemake_runs

SNAKEFILE = """
import os, sys
import probe_module
print("CWD", os.getcwd())
print("PROBE", os.environ.get("IKBENCH_PROBE"))
print("MODULE", probe_module.__file__)
print("PATH", sys.path[:2])

rule all:
    output: "done.txt"
    shell: "echo $IKBENCH_PROBE > {output}"

rule slow:
    output: "slow.txt"
    shell: "sleep 20 && touch {output}"

rule fails:
    output: "never.txt"
    shell: "exit 3"
"""


@pytest.fixture
def workflow(tmp_path):
    (tmp_path / "Snakefile").write_text(SNAKEFILE, encoding="utf-8")
    modules = tmp_path / "modules"
    modules.mkdir()
    (modules / "probe_module.py").write_text("", encoding="utf-8")
    env = {"PATH": "/usr/bin:/bin", "IKBENCH_PROBE": "fork-probe", "PYTHONPATH": str(modules),
           "HOME": str(tmp_path)}  # fmt: skip
    return tmp_path, env


def _fresh(args, cwd, env) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "snakemake", *args], cwd=cwd, env=env,
                          capture_output=True, text=True, timeout=120)  # fmt: skip


def _lines(text: str, key: str) -> list[str]:
    return [line for line in text.splitlines() if line.startswith(key + " ")]


def test_a_run_sees_its_own_directory_environment_and_path(workflow):
    root, env = workflow
    done = snakemake_runs.run(["-c1", "--quiet", "all"], cwd=root, env=env, timeout=120)
    assert done.returncode == 0, done.stdout + done.stderr
    assert _lines(done.stdout, "CWD") == [f"CWD {root}"]
    assert _lines(done.stdout, "PROBE") == ["PROBE fork-probe"]
    assert _lines(done.stdout, "MODULE") == [f"MODULE {root / 'modules' / 'probe_module.py'}"]
    assert _lines(done.stdout, "PATH") == [f"PATH {[str(root), str(root / 'modules')]}"]
    assert (root / "done.txt").read_text().strip() == "fork-probe"  # the job's environment
    assert done.args == [sys.executable, "-m", "snakemake", "-c1", "--quiet", "all"]


def test_a_run_prints_and_exits_as_a_fresh_interpreter_does(workflow):
    root, env = workflow
    for args in (["-n", "all"], ["-n", "no_such_target"], ["-c1", "fails"]):
        forked = snakemake_runs.run(args, cwd=root, env=env, timeout=120)
        fresh = _fresh(args, root, env)
        assert forked.returncode == fresh.returncode, (args, forked.stderr, fresh.stderr)
        assert forked.returncode == (0 if args[1] == "all" else 1)

        def stable(text: str) -> str:  # the dates, ids and log names of one run
            text = re.sub(r"\d{4}-\d\d-\d\d[T ][\d:.]+", "<date>", text)
            text = re.sub(r"\[\w{3} \w{3} [ \d]\d [\d:]+ \d{4}\]", "<date>", text)
            text = re.sub(r"\d+:\d\d:\d\d\.\d+", "<duration>", text)
            return re.sub(r"Workflow ID: \S+", "<id>", text)

        assert stable(forked.stdout) == stable(fresh.stdout), args
        assert stable(forked.stderr) == stable(fresh.stderr), args
    assert f"Run directory: {root}" in forked.stdout + forked.stderr


def test_a_run_past_its_timeout_is_killed(workflow):
    root, env = workflow
    started = time.monotonic()
    with pytest.raises(subprocess.TimeoutExpired):
        snakemake_runs.run(["-c1", "slow"], cwd=root, env=env, timeout=3)
    assert time.monotonic() - started < 30
    # the server goes on: the next run is served
    done = snakemake_runs.run(["-n", "all"], cwd=root, env=env, timeout=120)
    assert done.returncode == 0


def test_the_opt_out_runs_a_fresh_interpreter(workflow, monkeypatch):
    root, env = workflow
    monkeypatch.setenv(snakemake_runs.OPT_OUT, "subprocess")
    done = snakemake_runs.run(["-n", "all"], cwd=root, env=env, timeout=120)
    assert done.returncode == 0 and _lines(done.stdout, "PROBE") == ["PROBE fork-probe"]
