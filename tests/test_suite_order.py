"""The suite's own scheduling (tests/conftest.py): the end-to-end modules are collected first,
so that `make test`'s two workers start them at once."""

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
