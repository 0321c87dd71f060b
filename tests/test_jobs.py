"""ikbench.jobs: the entry points' shared parts (spec argument, a script job's log file)."""

from __future__ import annotations

import logging
import re
import sys

import pytest

from ikbench.jobs import entry


def test_a_script_job_logs_into_its_log_file_with_the_traceback(tmp_path):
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


def test_spec_must_be_a_json_object():
    parse = entry.parser("demo", None)
    assert parse.parse_args(["--spec", '{"a": 1}']).spec == {"a": 1}
    with pytest.raises(SystemExit):
        parse.parse_args(["--spec", "[1, 2]"])


def test_optional_file():
    assert entry.optional_file([]) is None and entry.optional_file(["a.parquet"]) == "a.parquet"
    assert entry.optional_file("b.parquet") == "b.parquet"
    with pytest.raises(ValueError, match=r"expected at most one file, got \['a', 'b'\]"):
        entry.optional_file(["a", "b"])
