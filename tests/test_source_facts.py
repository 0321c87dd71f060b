"""ikbench.pipeline.source_facts: a source file's behaviour digest, import statements and
declarations, memoised on disk by the SHA-256 of its bytes."""

from __future__ import annotations

import ast
import hashlib
import json
import os
from pathlib import Path

import pytest

from ikbench.pipeline import code_fingerprints as fp
from ikbench.pipeline import code_inputs as iksrc
from ikbench.pipeline import source_facts as sf
from ikbench.pipeline.rules import RULES
from ikbench.storage import content_memo

PACKAGE = Path(sf.__file__).resolve().parent.parent
SOURCE = '''"""Doc."""
import os, numpy.linalg
from . import sibling
from ..kinematics.pose import Pose as P, pose_error
TEMPLATES = ("page.html.j2", "part.html.j2")
DATA_FILES = ["not", "a", "tuple"]


def f():
    """More doc."""
    from ikbench.c import helper  # lazy

    return helper
'''


def _new_process(monkeypatch, memo: Path | str) -> None:
    """What a new process sees: no memo loaded yet, no file's facts remembered in memory."""
    monkeypatch.setenv(sf.MEMO_VARIABLE, str(memo))
    monkeypatch.setattr(content_memo, "_MEMOS", {})
    fp.forget_digests()


def _write_memos() -> None:
    for memo in content_memo._MEMOS.values():
        memo.write()


def test_the_facts_are_what_the_syntax_tree_says(tmp_path, monkeypatch):
    """Imports (level -1 for a plain import), literal-tuple declarations (None otherwise) and
    the digest of the tree's dump without docstrings, computed independently here."""
    _new_process(monkeypatch, "")
    path = tmp_path / "m.py"
    path.write_text(SOURCE)
    facts = sf.source_facts(path)
    assert facts.imports == (
        (-1, "", ("os", "numpy.linalg")),
        (1, "", ("sibling",)),
        (2, "kinematics.pose", ("Pose", "pose_error")),
        (0, "ikbench.c", ("helper",)),
    )
    assert facts.declarations == {"TEMPLATES": ("page.html.j2", "part.html.j2"),
                                  "DATA_FILES": None}  # fmt: skip
    bare = SOURCE.replace('"""Doc."""\n', "").replace('    """More doc."""\n', "")
    dumped = ast.dump(ast.parse(bare), include_attributes=False).encode()
    assert facts.behaviour == hashlib.sha256(dumped).hexdigest()
    assert sf.behaviour_digest(path) == facts.behaviour
    data = tmp_path / "values.yaml"
    data.write_bytes(b"a: 1\n")
    assert sf.behaviour_digest(data) == hashlib.sha256(b"a: 1\n").hexdigest()


def test_a_warm_memo_gives_every_jobs_code_unchanged_without_parsing(
    tmp_path, monkeypatch, request
):
    """Every rule's job_code is the same with no memo, a cold one and a warm one, and a new
    process with the warm memo parses no file at all."""
    jobs = [(job, ("PSO", "GA") if job in ("montecarlo", "tune") else ()) for job in RULES]
    _new_process(monkeypatch, "")
    without = {job: fp.job_code(job, solvers) for job, solvers in jobs}
    memo = tmp_path / "memo.json"
    _new_process(monkeypatch, memo)
    assert {job: fp.job_code(job, solvers) for job, solvers in jobs} == without
    _write_memos()
    stored = json.loads(memo.read_text())
    assert stored["version"] == sf._version()
    files = {Path(f) for job, solvers in jobs for f in iksrc.job_sources(job, solvers)}
    python = {hashlib.sha256(f.read_bytes()).hexdigest() for f in files if f.suffix == ".py"}
    assert set(stored["entries"]) == python
    _new_process(monkeypatch, memo)
    parsed = request.getfixturevalue("parsed_files")  # counting from here on
    assert {job: fp.job_code(job, solvers) for job, solvers in jobs} == without
    assert parsed == []


def test_an_edited_file_gets_its_own_facts_whatever_its_size_and_time(tmp_path, monkeypatch):
    """The memo is keyed by content: an edit of the same size with the old modification time
    restored still changes the digest, in this process and in the next."""
    memo = tmp_path / "memo.json"
    _new_process(monkeypatch, memo)
    path = tmp_path / "m.py"
    path.write_text("X = 1\n")
    before = os.stat(path)
    first = sf.behaviour_digest(path)
    _write_memos()
    path.write_text("X = 2\n")
    os.utime(path, ns=(before.st_atime_ns, before.st_mtime_ns))
    assert os.stat(path).st_size == before.st_size
    assert sf.behaviour_digest(path) != first
    _write_memos()
    _new_process(monkeypatch, memo)
    path.write_text("X = 1\n")
    assert sf.behaviour_digest(path) == first
    path.write_text("X = 2\n")
    assert sf.behaviour_digest(path) != first


def _memo_of(version: str, entry):
    return lambda key: json.dumps({"version": version, "entries": {key: entry}}).encode()


@pytest.mark.parametrize(
    "stored",
    [
        lambda key: b"\x00\xffnot json",
        lambda key: b'["a list"]',
        # written by other extraction code: its entry, well formed, is not used
        lambda key: _memo_of("other code", ["f" * 64, [], {}])(key),
        lambda key: _memo_of(sf._version(), ["0" * 64, [["x", "y"]], {}])(key),  # bad shape
    ],
    ids=["not json", "not a mapping", "other version", "damaged entry"],
)
def test_a_damaged_or_foreign_memo_is_ignored_and_rewritten(tmp_path, monkeypatch, stored):
    path = tmp_path / "m.py"
    path.write_text("X = 1\n")
    _new_process(monkeypatch, "")
    right = sf.source_facts(path)
    key = hashlib.sha256(path.read_bytes()).hexdigest()
    memo = tmp_path / "memo.json"
    memo.write_bytes(stored(key))
    _new_process(monkeypatch, memo)
    assert sf.source_facts(path) == right
    _write_memos()
    written = json.loads(memo.read_text())
    assert written["version"] == sf._version()
    assert sf.SourceFacts.decoded(written["entries"][key]) == right


def test_a_memo_too_large_is_not_read_and_an_unwritable_one_is_not_written(tmp_path, monkeypatch):
    path = tmp_path / "m.py"
    path.write_text("X = 1\n")
    key = hashlib.sha256(path.read_bytes()).hexdigest()
    wrong = {key: ["f" * 64, [], {}]}  # a planted entry: used only if the memo is read
    memo = tmp_path / "memo.json"
    memo.write_text(json.dumps({"version": sf._version(), "entries": wrong}))
    _new_process(monkeypatch, memo)
    assert sf.source_facts(path).behaviour == "f" * 64  # the memo is read...
    monkeypatch.setattr(sf, "MAX_MEMO_BYTES", memo.stat().st_size - 1)
    _new_process(monkeypatch, memo)
    assert sf.source_facts(path).behaviour != "f" * 64  # ...unless it is too large
    blocked = tmp_path / "a file" / "memo.json"  # its directory cannot be made
    (tmp_path / "a file").write_text("")
    _new_process(monkeypatch, blocked)
    assert sf.source_facts(path).behaviour != "f" * 64
    _write_memos()
    assert not blocked.exists()


def test_beyond_its_bound_a_written_memo_keeps_only_the_entries_used(tmp_path, monkeypatch):
    files = []
    for i in range(4):
        files.append(tmp_path / f"m{i}.py")
        files[-1].write_text(f"X = {i}\n")
    memo = tmp_path / "memo.json"
    _new_process(monkeypatch, memo)
    for path in files:
        sf.source_facts(path)
    _write_memos()
    assert len(json.loads(memo.read_text())["entries"]) == 4
    monkeypatch.setattr(sf, "MAX_ENTRIES", 4)
    _new_process(monkeypatch, memo)
    extra = tmp_path / "m4.py"
    extra.write_text("X = 4\n")
    sf.source_facts(files[0])
    sf.source_facts(extra)
    _write_memos()
    kept = set(json.loads(memo.read_text())["entries"])
    assert kept == {hashlib.sha256(p.read_bytes()).hexdigest() for p in (files[0], extra)}


def test_no_memo_when_the_variable_is_empty_and_a_syntax_error_names_the_file(
    tmp_path, monkeypatch
):
    _new_process(monkeypatch, "")
    assert sf.memo_path() is None
    monkeypatch.delenv(sf.MEMO_VARIABLE)
    assert sf.memo_path().parent == PACKAGE / "__pycache__"
    monkeypatch.setenv(sf.MEMO_VARIABLE, "")
    broken = tmp_path / "broken.py"
    broken.write_text("def f(:\n")
    with pytest.raises(SyntaxError) as error:
        sf.source_facts(broken)
    assert error.value.filename == str(broken)
    assert list(tmp_path.iterdir()) == [broken]
