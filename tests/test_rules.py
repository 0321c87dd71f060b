"""ikbench.pipeline: the rule table (every rule -> "module:function" and its spec builder), the
one calling convention (run_rule -> function(spec, inputs, outputs)), a job's log file, the
rules' specs."""

from __future__ import annotations

import logging
import re
import sys
from pathlib import Path
from types import SimpleNamespace

import pytest

from ikbench.pipeline import entry, rule_specs
from ikbench.pipeline.rules import RULES

WORKFLOW = Path(__file__).resolve().parents[1] / "workflow" / "rules"


class _Named(dict):
    """The part of Snakemake's Namedlist that run_rule reads (items())."""


def test_a_job_logs_into_its_log_file_with_the_traceback(tmp_path):
    log = tmp_path / "job.log"
    stdout = sys.stdout
    with pytest.raises(ValueError, match="broken input"):
        with entry.logged_to(str(log), "demo"):
            logging.getLogger("ikbench.demo").info("step one")
            print("printed")
            raise ValueError("broken input")
    text = log.read_text()
    assert "ikbench.demo INFO step one" in text and "printed" in text
    assert "Traceback" in text and "ValueError: broken input" in text
    assert sys.stdout is stdout
    with entry.logged_to(str(log), "demo"):  # truncated, then the wall time at the end
        pass
    (line,) = log.read_text().splitlines()
    assert re.search(r"ikbench\.pipeline\.demo INFO done in \d+\.\d s$", line)


def test_run_rule_calls_the_function_of_the_table_with_spec_files_and_progress(
    tmp_path, monkeypatch
):
    """run_rule decodes params.spec and passes no other params (params.code is only
    Snakemake's rerun trigger), keeps single paths as str, lists as lists and an empty input as
    None, calls the function the rule table names, and hands protocol.progress_every and the
    job's threads only to a function that takes them."""
    seen = {}

    def fake_run(spec, inputs, outputs, progress_every=0):
        seen.update(spec=spec, inputs=inputs, outputs=outputs, every=progress_every)

    module = SimpleNamespace(run=fake_run)
    monkeypatch.setattr(entry.importlib, "import_module",
                        lambda name: seen.setdefault("module", name) and module)  # fmt: skip
    smk = SimpleNamespace(
        rule="montecarlo",
        params=_Named(spec='{"a":1}', code="31 files sha256:0123"),
        input=_Named(poses="p.yaml", tuned=[], stats=["s1", "s2"]),
        output=_Named(runs="r.parquet", curves="c.parquet"),
        log=[str(tmp_path / "job.log")],
        config={"protocol": {"progress_every": 7}},
    )
    entry.run_rule(smk)
    assert seen == {"module": "ikbench.paper.montecarlo", "spec": {"a": 1},
                    "inputs": {"poses": "p.yaml", "tuned": None, "stats": ["s1", "s2"]},
                    "outputs": {"runs": "r.parquet", "curves": "c.parquet"},
                    "every": 7}  # fmt: skip
    # two rules, one function; no spec: an empty spec, no progress keyword
    calls = []
    module.run = lambda spec, inputs, outputs: calls.append((spec, inputs, outputs))
    seen.clear()
    smk.rule, smk.params = "report_pdf", _Named(code="4 files sha256:4567")
    smk.input, smk.output = _Named(tex="r.tex"), _Named(pdf="r.pdf")
    entry.run_rule(smk)
    assert seen["module"] == "ikbench.rendering.latex" and calls == [
        ({}, {"tex": "r.tex"}, {"pdf": "r.pdf"})
    ]
    # a function that takes threads gets the cores Snakemake gave the job (the compile job)
    module.run = lambda spec, inputs, outputs, threads=1: calls.append(threads)
    smk.rule, smk.params, smk.threads = "compile", _Named(), 2
    smk.input, smk.output = _Named(), _Named(flag="numba.txt")
    entry.run_rule(smk)
    assert calls[-1] == 2


def _workflow_rules() -> dict[str, str]:
    """rule name -> its body, for every rule of workflow/rules/*.smk."""
    found = {}
    for path in sorted(WORKFLOW.glob("*.smk")):
        text = path.read_text(encoding="utf-8")
        for m in re.finditer(r"^rule (\w+):\n(.*?)(?=^\S|\Z)", text, re.S | re.M):
            found[m.group(1)] = m.group(2)
    return found


def test_the_rule_table_names_exactly_the_workflows_job_rules_and_their_functions():
    """Every rule that runs a job (script: job.py) is in the table and no other; its function
    exists with the signature (spec, inputs, outputs); its spec builder exists and the rule
    passes params.spec exactly when it has one."""
    import importlib
    import inspect

    rules = _workflow_rules()
    job_rules = {name for name, body in rules.items() if "../scripts/job.py" in body}
    assert job_rules == set(RULES)
    for rule, entry_point in RULES.items():
        module, _, name = entry_point.job.partition(":")
        function = getattr(importlib.import_module(module), name)
        assert list(inspect.signature(function).parameters)[:3] == ["spec", "inputs", "outputs"]
        assert entry.job_function(rule) is function
        has_spec = f'spec=job_spec("{rule}")' in rules[rule]
        assert has_spec == (entry_point.spec is not None), rule
        if entry_point.spec is not None:
            assert entry_point.spec in rule_specs._BUILDERS, rule
    assert set(rule_specs._BUILDERS) == {r.spec for r in RULES.values()} - {None}


def test_an_unknown_rule_is_named():
    with pytest.raises(ValueError, match="rule 'nope' has no job spec"):
        rule_specs.job_spec({}, "nope")
    with pytest.raises(ValueError, match="rule 'nope' is not in the rule table"):
        entry.job_function("nope")


def test_building_the_dag_imports_no_table_statistics_or_plotting_library():
    """Every ikbench module the Snakefile and workflow/rules/*.smk import (read from their
    import lines) loads without pandas, pyarrow, scipy.stats, statsmodels or matplotlib: each
    Snakemake start (every dry run, every SLURM job) pays for what the DAG build imports."""
    import subprocess

    root = Path(__file__).resolve().parents[1]
    sources = [root / "Snakefile", *sorted((root / "workflow" / "rules").glob("*.smk"))]
    found = re.findall(r"^\s*from (ikbench[\w.]*) import (\w+)|^\s*import (ikbench[\w.]*)",
                       "\n".join(path.read_text() for path in sources), re.M)  # fmt: skip
    modules = sorted({f"{pkg}.{name}" if pkg else plain for pkg, name, plain in found})
    assert "ikbench.pipeline.checks" in modules and len(modules) > 10, modules
    heavy = ("pandas", "pyarrow", "scipy.stats", "statsmodels", "matplotlib")
    code = (f"import importlib, sys\nfor m in {modules!r}:\n"
            "    try: importlib.import_module(m)\n"
            "    except ModuleNotFoundError: importlib.import_module(m.rpartition('.')[0])\n"
            f"print(sorted(m for m in {heavy!r} if m in sys.modules))")  # fmt: skip
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "[]", out.stdout
