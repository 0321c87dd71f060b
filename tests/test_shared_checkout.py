"""The shared run's copy after `all` (tests/shared_checkout.py, paper_run): read when published,
waited for while a build holds the lock, built here when nobody builds it, and a failed build
is an error at once. On a fake session directory, no workflow run."""

from __future__ import annotations

import os
import subprocess
import sys
import textwrap
import time
from pathlib import Path
from types import SimpleNamespace

import pytest

import shared_checkout


@pytest.fixture
def factory(tmp_path, monkeypatch):
    """A stand-in for an xdist worker's tmp_path_factory, its session directory made."""
    monkeypatch.setenv("PYTEST_XDIST_WORKER", "gw0")
    fake = SimpleNamespace(getbasetemp=lambda: tmp_path / "popen-gw0")
    shared_checkout.session_directory(fake).mkdir(parents=True)
    return fake


@pytest.fixture
def session(factory) -> Path:
    return shared_checkout.session_directory(factory)


def test_a_published_copy_is_returned_at_once(factory, session, monkeypatch):
    (session / "paper.done").touch()
    monkeypatch.setattr(shared_checkout, "shared_run", lambda factory: pytest.fail("built"))
    assert shared_checkout.paper_run(factory) == session / "paper" / "ikbench"


def test_a_failed_build_is_an_error_naming_its_message(factory, session, monkeypatch):
    (session / "base.failed").write_text("AssertionError: step all failed")
    with pytest.raises(AssertionError, match="step all failed"):
        shared_checkout.paper_run(factory)


def test_it_waits_while_another_process_builds(factory, session, monkeypatch):
    """A child holds base.lock, publishes the copy after 1 s and lets go: paper_run waits for
    it (and builds nothing)."""
    holder = textwrap.dedent(f"""
        import fcntl, os, time
        with open({str(session / "base.lock")!r}, "a") as handle:
            fcntl.flock(handle.fileno(), fcntl.LOCK_EX)
            open({str(session / "held")!r}, "w").close()
            time.sleep(1.0)
            os.makedirs({str(session / "paper" / "ikbench")!r})
            open({str(session / "paper.done")!r}, "w").close()
    """)
    child = subprocess.Popen([sys.executable, "-c", holder])
    try:
        deadline = time.monotonic() + 60
        while not (session / "held").exists() and time.monotonic() < deadline:
            time.sleep(0.02)
        monkeypatch.setattr(shared_checkout, "shared_run", lambda factory: pytest.fail("built"))
        started = time.monotonic()
        assert shared_checkout.paper_run(factory, poll_s=0.05).is_dir()
        assert time.monotonic() - started > 0.2
    finally:
        child.wait(timeout=60)


def test_it_builds_the_shared_run_when_nobody_does(factory, session, monkeypatch):
    built = []

    def build(factory):
        built.append(os.getpid())
        (session / "paper.done").touch()

    monkeypatch.setattr(shared_checkout, "shared_run", build)
    assert shared_checkout.paper_run(factory) == session / "paper" / "ikbench"
    assert built == [os.getpid()]


def test_a_build_without_its_copy_is_an_error(factory, session, monkeypatch):
    monkeypatch.setattr(shared_checkout, "shared_run", lambda factory: None)
    with pytest.raises(AssertionError, match="without its paper copy"):
        shared_checkout.paper_run(factory)
