"""ikbench.jobs: the one calling convention (run_rule / run_job -> jobs.<rule>.run(spec,
inputs, outputs)), a job's log file, the rules' specs."""

from __future__ import annotations

import logging
import re
import sys
from types import SimpleNamespace

import pytest

from ikbench.jobs import entry
from ikbench.setup import rule_spec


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
    assert re.search(r"ikbench\.jobs\.demo INFO done in \d+\.\d s$", line)


def test_run_rule_passes_spec_named_files_and_progress_to_the_rule_module(tmp_path, monkeypatch):
    """run_rule decodes params.spec, passes no other params (params.code is only Snakemake's
    rerun trigger), keeps single paths as str and lists as lists, and hands
    protocol.progress_every and the job's threads only to a run() that takes them."""
    seen = {}

    def fake_run(spec, inputs, outputs, progress_every=0):
        seen.update(spec=spec, inputs=inputs, outputs=outputs, every=progress_every)

    module = SimpleNamespace(run=fake_run)
    monkeypatch.setattr(entry.importlib, "import_module",
                        lambda name: seen.setdefault("module", name) and module)  # fmt: skip
    smk = SimpleNamespace(
        rule="montecarlo",
        params=_Named(spec='{"a":1}', code="31 files sha256:0123"),
        input=_Named(poses="p.yaml", tuned=[]),
        output=_Named(runs="r.parquet", curves="c.parquet"),
        log=[str(tmp_path / "job.log")],
        config={"protocol": {"progress_every": 7}},
    )
    entry.run_rule(smk)
    assert seen == {"module": "ikbench.jobs.montecarlo", "spec": {"a": 1},
                    "inputs": {"poses": "p.yaml", "tuned": []},
                    "outputs": {"runs": "r.parquet", "curves": "c.parquet"},
                    "every": 7}  # fmt: skip
    # a shared job (params.job) and no spec: an empty spec, no progress keyword
    calls = []
    module.run = lambda spec, inputs, outputs: calls.append((spec, inputs, outputs))
    smk.rule, smk.params = "report_pdf", _Named(job="pdf", code="4 files sha256:4567")
    smk.input, smk.output = _Named(tex="r.tex"), _Named(pdf="r.pdf")
    entry.run_rule(smk)
    assert seen["module"] == "ikbench.jobs.montecarlo" and calls == [
        ({}, {"tex": "r.tex"}, {"pdf": "r.pdf"})
    ]
    # a run() that takes threads gets the cores Snakemake gave the job (the compile job)
    module.run = lambda spec, inputs, outputs, threads=1: calls.append(threads)
    smk.rule, smk.params, smk.threads = "compile", _Named(), 2
    smk.input, smk.output = _Named(), _Named(flag="numba.txt")
    entry.run_rule(smk)
    assert calls[-1] == 2


def test_every_rule_with_a_spec_has_a_job_module_with_run():
    import importlib
    import inspect

    for rule in rule_spec.rules_with_spec():
        params = list(inspect.signature(importlib.import_module(f"ikbench.jobs.{rule}").run)
                      .parameters)  # fmt: skip
        assert params[:3] == ["spec", "inputs", "outputs"], rule


def test_job_spec_names_an_unknown_rule():
    with pytest.raises(ValueError, match="rule 'nope' has no job spec"):
        rule_spec.job_spec({}, "nope")


def test_optional_file():
    assert entry.optional_file([]) is None and entry.optional_file(["a.parquet"]) == "a.parquet"
    assert entry.optional_file("b.parquet") == "b.parquet"
    with pytest.raises(ValueError, match=r"expected at most one file, got \['a', 'b'\]"):
        entry.optional_file(["a", "b"])
