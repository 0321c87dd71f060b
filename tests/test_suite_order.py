"""The suite's own scheduling (tests/conftest.py): the end-to-end modules are collected first,
so that `make test`'s workers start them at once."""

from __future__ import annotations

from pathlib import Path
from types import SimpleNamespace

from conftest import LONG_MODULES, pytest_collection_modifyitems

TESTS = Path(__file__).resolve().parent


def test_every_long_module_is_a_test_file():
    assert len(set(LONG_MODULES)) == len(LONG_MODULES)
    assert all((TESTS / name).is_file() for name in LONG_MODULES)


def test_long_modules_come_first_and_every_file_keeps_its_order():
    def item(name: str, k: int):
        return SimpleNamespace(path=TESTS / name, k=k)

    names = ["test_angles.py", LONG_MODULES[1], "test_cli.py", LONG_MODULES[0], LONG_MODULES[1],
             "test_angles.py"]  # fmt: skip
    items = [item(name, k) for k, name in enumerate(names)]
    pytest_collection_modifyitems(None, items)
    assert [(i.path.name, i.k) for i in items] == [
        (LONG_MODULES[0], 3), (LONG_MODULES[1], 1), (LONG_MODULES[1], 4),
        ("test_angles.py", 0), ("test_cli.py", 2), ("test_angles.py", 5),
    ]  # fmt: skip


def test_only_one_of_the_workers_first_files_waits_for_the_shared_run():
    """make test's workers (CORES + 1) start with the first LONG_MODULES; one of those builds
    the session's shared workflow run (tests/shared_checkout.py), and no other waits for it or
    for its copy after `all` (a worker waiting on its lock is an idle core). The modules that
    read that copy come before those that need the whole run."""
    (cores,) = (line.split("?=")[1].split() for line in _makefile() if line.startswith("CORES "))
    workers = int(cores[0]) + 1
    texts = {name: (TESTS / name).read_text() for name in LONG_MODULES}
    users = [name for name in LONG_MODULES if "shared_run" in texts[name]]
    paper = [name for name in LONG_MODULES if "paper_complete" in texts[name]]
    assert users == ["test_workflow.py", "test_plugin_workflow.py", "test_league_workflow.py"]
    assert paper == ["test_workflow_reruns.py", "test_workflow_recovery.py"]
    assert len(set(users + paper) & set(LONG_MODULES[:workers])) == 1
    assert max(map(LONG_MODULES.index, paper)) < LONG_MODULES.index(users[1])


def _makefile() -> list[str]:
    return (TESTS.parent / "Makefile").read_text(encoding="utf-8").splitlines()


def _make_variable(name: str) -> list[str]:
    """The words of a `NAME := ...` line of the Makefile."""
    for line in _makefile():
        if line.startswith(f"{name} :="):
            return line.split(":=", 1)[1].split()
    raise AssertionError(f"Makefile has no {name} variable")


def test_make_tests_workers_take_the_files_in_collection_order(tmp_path):
    """With make test's xdist options (on one worker, where the order files are handed out is
    the order they run in), the files run in collection order whatever their number of tests
    (xdist's default reorder hands out the file with the most tests first)."""
    import subprocess
    import sys

    record = tmp_path / "started.txt"
    probe = ("def test_{i}():\n    with open({record!r}, 'a') as out:\n"
             "        out.write('{name}\\n')\n\n\n")  # fmt: skip
    files = (("test_first.py", 1), ("test_second.py", 6), ("test_third.py", 3))
    for name, tests in files:
        body = "".join(probe.format(i=i, record=str(record), name=name) for i in range(tests))
        (tmp_path / name).write_text(body)
    options = _make_variable("XDIST")
    assert "--dist" in options and "loadfile" in options and "-n" in options
    options[options.index("-n") + 1] = "1"
    proc = subprocess.run([sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider",
                           *options, *(name for name, _ in files)],
                          cwd=tmp_path, capture_output=True, text=True, timeout=120)  # fmt: skip
    assert proc.returncode == 0, proc.stdout[-2000:]
    order = list(dict.fromkeys(record.read_text().split()))
    assert order == [name for name, _ in files]
