"""benchmarks/costs.py: the cost table's format (a dry run of the newcomer's session, and real
measurements of small commands), Snakemake's own CPU told apart from its children's, and the
statistics.alpha edit of the rerun step. Its speed is not tested."""

from __future__ import annotations

import json
import re
import subprocess
import sys
from pathlib import Path

import pytest
import yaml

REPO = Path(__file__).resolve().parents[1]
SCRIPT = REPO / "benchmarks" / "costs.py"
sys.path.insert(0, str(REPO / "benchmarks"))

import costs  # noqa: E402

HEADER = ("| step | command | wall s | CPU s | Snakemake CPU s | Snakemake share | exit | machine "
          "| load 1 min (start, end) | date (UTC) |")  # fmt: skip
NUMBER = r"\d+\.\d"
DATE = r"\d{4}-\d\d-\d\d \d\d:\d\d"
BURN = "import time\nt = time.process_time()\nwhile time.process_time() - t < {s}:\n    pass\n"


def run_costs(*args: str, cwd: Path = REPO) -> tuple[int, list[list[str]], str]:
    """(exit code, the table's rows as cells, stdout) of one run of the script."""
    proc = subprocess.run([sys.executable, str(SCRIPT), *args], cwd=cwd, capture_output=True,
                          text=True, timeout=300)  # fmt: skip
    lines = proc.stdout.splitlines()
    assert lines[0] == HEADER, proc.stdout + proc.stderr
    assert lines[1] == "|" + "---|" * 10
    rows = []
    for line in lines[2:]:
        if not line.startswith("| "):
            break
        cells = [c.strip() for c in line.strip().strip("|").split(" | ")]
        assert len(cells) == 10, line
        rows.append(cells)
    return proc.returncode, rows, proc.stdout


def test_a_dry_run_lists_the_newcomers_session_without_running_it(tmp_path):
    work = tmp_path / "work"
    code, rows, _ = run_costs("fresh", "--dry-run", "--dir", str(work))
    assert code == 0 and not work.exists()
    steps = [r[0] for r in rows]
    assert steps == ["clone", "make setup (fresh venv)", "make reproduce (cold caches)",
                     "rerun after statistics.alpha 0.05 -> 0.01", "make test"]  # fmt: skip
    commands = [r[1] for r in rows]
    assert commands[0].startswith("`git clone --quiet ") and "checkout --quiet HEAD" in commands[0]
    assert commands[1:] == ["`make setup`", "`make reproduce`", "`make reproduce`", "`make test`"]
    for row in rows:
        assert row[2:7] == ["—"] * 5 and row[8] == "—, —", row
        assert re.fullmatch(r"Linux \S+, \d+ cores, \d+ GB, .+, Python 3\.\d+\.\d+", row[7]), row
        assert re.fullmatch(DATE, row[9]), row
    # a trial on a tiny study copies its config first; --pytest-args narrows make test
    _, rows, _ = run_costs("fresh", "--dry-run", "--dir", str(work), "--configfile",
                           "config/test.yaml", "--pytest-args", "tests/test_angles.py")  # fmt: skip
    assert rows[1][0] == "tiny study" and rows[1][1].endswith(
        "config/test.yaml config/config.yaml`"
    )


def test_measured_rows_hold_numbers_and_snakemakes_own_cpu(tmp_path):
    """A process named snakemake that burns 0.6 s of CPU itself and 0.6 s in a child: the row
    gives ~1.2 s of CPU, ~0.6 s of it Snakemake's own (a 50 % share); a failing command's row
    has its exit code and the script exits 1."""
    fake = tmp_path / "snakemake"
    child = f"subprocess.run([sys.executable, '-c', {BURN.format(s=0.6)!r}], check=True)\n"
    fake.write_text(f"#!{sys.executable}\nimport subprocess, sys\n{BURN.format(s=0.6)}{child}")
    fake.chmod(0o755)
    out = tmp_path / "rows.json"
    code, rows, _ = run_costs("--json", str(out), "commands", str(fake), "false")
    assert code == 1 and len(rows) == 2
    label, command, wall, cpu, own, share, exit_code, host, load, date = rows[0]
    assert (label, command, exit_code) == ("command 1", f"`{fake}`", "0")
    assert all(re.fullmatch(NUMBER, v) for v in (wall, cpu, own)), rows[0]
    assert 1.0 <= float(cpu) <= 1.8 and 0.5 <= float(own) <= 0.9, rows[0]
    assert float(wall) >= float(own)
    assert re.fullmatch(r"\d+\.\d %", share) and 30 <= float(share[:-2]) <= 70
    assert re.fullmatch(r"\d+\.\d\d, \d+\.\d\d", load) and re.fullmatch(DATE, date)
    assert rows[1][4:7] == ["—", "—", "1"]  # no Snakemake process; exit code 1
    saved = json.loads(out.read_text())
    assert [r["step"] for r in saved] == ["command 1", "command 2"]
    assert saved[0]["snakemake_cpu_s"] == pytest.approx(float(own), abs=0.06)


def test_the_rerun_step_changes_statistics_alpha_alone(tmp_path):
    config = tmp_path / "config.yaml"
    config.write_text((REPO / "config" / "config.yaml").read_text())
    before = yaml.safe_load(config.read_text())
    costs.set_alpha(config, "0.01")
    after = yaml.safe_load(config.read_text())
    assert after["statistics"]["alpha"] == 0.01 and before["statistics"]["alpha"] == 0.05
    after["statistics"]["alpha"] = 0.05
    assert after == before
    assert config.read_text().count("\n") == (REPO / "config" / "config.yaml").read_text().count(
        "\n"
    )  # comments kept: a one-line text edit
    (tmp_path / "none.yaml").write_text("statistics:\n  zero_method: wilcox\nalpha: 1\n")
    with pytest.raises(ValueError, match="none.yaml: no statistics.alpha line to change"):
        costs.set_alpha(tmp_path / "none.yaml", "0.01")


def test_the_session_reruns_with_the_new_alpha_and_tests_the_committed_one(tmp_path, monkeypatch):
    """The rerun step sees statistics.alpha 0.01; make test runs on the committed 0.05 (the
    tests read config/config.yaml)."""
    import dataclasses
    import shutil

    seen = {}

    def fake_step(step, log, host):
        if step.label == "clone":
            (step.cwd / "ikbench" / "config").mkdir(parents=True)
            shutil.copy(REPO / "config" / "config.yaml", step.cwd / "ikbench" / "config")
        else:
            config = yaml.safe_load((step.cwd / "config" / "config.yaml").read_text())
            seen[step.label] = config["statistics"]["alpha"]
        return dataclasses.replace(costs.planned(step, host), exit=0)

    monkeypatch.setattr(costs, "run_step", fake_step)
    args = costs.parse_args(["fresh", "--dir", str(tmp_path / "work")])
    costs.run_fresh(args)
    assert seen == {"make setup (fresh venv)": 0.05, "make reproduce (cold caches)": 0.05,
                    "rerun after statistics.alpha 0.05 -> 0.01": 0.01,
                    "make test": 0.05}  # fmt: skip


def test_snakemake_command_lines_are_recognised():
    from process_cpu import is_snakemake

    assert is_snakemake(["/x/.venv/bin/python3", "/x/.venv/bin/snakemake", "-c2"])
    assert is_snakemake(["snakemake", "-n"]) and is_snakemake(["python", "-m", "snakemake"])
    assert not is_snakemake(["python", "/tmp/.snakemake/scripts/tmpab.job.py"])
    assert not is_snakemake(["make", "reproduce"]) and not is_snakemake([])


def test_the_workflow_summary_gives_medians_and_shares_per_ref():
    def row(step, wall, cpu, own):
        return costs.Result(step, "snakemake -c2", wall, cpu, own, 0, "m", 1.0, 1.0, "d")

    results = [row("HEAD round 1", 60.0, 100.0, 10.0), row("old round 1", 80.0, 120.0, 30.0),
               row("old round 2", 70.0, 110.0, 26.0), row("HEAD round 2", 50.0, 90.0, 8.0),
               row("old round 3", 90.0, 130.0, 40.0)]  # fmt: skip
    lines = costs.summary(results).splitlines()
    assert lines[0].startswith("| ref | rounds | median wall s |")
    assert lines[2] == "| HEAD | 2 | 55.0 | 95.0 | 9.0 | 9.5 % |"
    assert lines[3] == "| old | 3 | 80.0 | 120.0 | 30.0 | 25.0 % |"


def test_the_fresh_environment_empties_pip_and_uv_caches_unless_warm(tmp_path, monkeypatch):
    """Cold: no pip or uv cache and the user caches inside the work directory; --warm-pip:
    the caller's pip and uv caches kept (uv's under XDG_CACHE_HOME), the rest still inside,
    even where the caller's environment turned those caches off."""
    monkeypatch.setenv("XDG_CACHE_HOME", "/elsewhere/cache")
    monkeypatch.delenv("UV_CACHE_DIR", raising=False)
    monkeypatch.setenv("NUMBA_CACHE_DIR", "/elsewhere/numba")
    for switch in ("UV_NO_CACHE", "PIP_NO_CACHE_DIR"):  # as inside `costs.py fresh`'s make test
        monkeypatch.setenv(switch, "1")
    cold = costs.fresh_environment(tmp_path, warm_pip=False)
    assert cold["PIP_NO_CACHE_DIR"] == cold["UV_NO_CACHE"] == "1"
    assert cold["XDG_CACHE_HOME"] == str(tmp_path / "cache") and "NUMBA_CACHE_DIR" not in cold
    warm = costs.fresh_environment(tmp_path, warm_pip=True)
    assert "UV_NO_CACHE" not in warm and "PIP_NO_CACHE_DIR" not in warm
    assert warm["UV_CACHE_DIR"] == "/elsewhere/cache/uv"
    assert warm["XDG_CACHE_HOME"] == str(tmp_path / "cache")
