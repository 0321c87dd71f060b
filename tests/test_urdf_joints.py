"""ikbench.kinematics.urdf_joints: yourdfpy's reading of a chain's joints, remembered by the
document's bytes: a memo hit gives the same chain without importing yourdfpy, other bytes are
read afresh, a damaged entry is overwritten, a refused document is never remembered."""

from __future__ import annotations

import json
import os
import subprocess
import sys

import numpy as np
import pytest

from ikbench.kinematics import urdf_joints, urdf_load
from ikbench.kinematics.chain import ChainError
from ikbench.storage import content_memo
from test_urdf_chain import SYNTHETIC


def _new_process(monkeypatch, memo) -> None:
    """What a new process sees: no memo read yet, no chain loaded yet."""
    monkeypatch.setenv(urdf_joints.MEMO_VARIABLE, str(memo))
    monkeypatch.setattr(content_memo, "_MEMOS", {})
    urdf_load._load.cache_clear()


def _written() -> None:
    for memo in content_memo._MEMOS.values():
        memo.write()


def _chain_fields(chain) -> list:
    return [chain.joint_names, chain.prismatic, chain.axes.tolist(), chain.origins.tolist(),
            chain.tip.tolist(), chain.lower.tolist(), chain.upper.tolist()]  # fmt: skip


def test_a_memo_hit_gives_the_same_chain_without_importing_yourdfpy(tmp_path, monkeypatch):
    urdf, memo = tmp_path / "arm.urdf", tmp_path / "memo.json"
    urdf.write_text(SYNTHETIC)
    _new_process(monkeypatch, "")
    fresh = urdf_load.load_urdf_chain(str(urdf), "world", "tool")
    _new_process(monkeypatch, memo)
    first = urdf_load.load_urdf_chain(str(urdf), "world", "tool")
    _written()
    entries = json.loads(memo.read_text())["entries"]
    assert len(entries) == 1
    (joints,) = entries.values()
    assert [j[:2] for j in joints] == [["mount", "fixed"], ["j1", "revolute"], ["spacer", "fixed"],
                                       ["j2", "prismatic"], ["j3", "continuous"],
                                       ["j4", "revolute"], ["j5", "revolute"],
                                       ["flange", "fixed"]]  # fmt: skip
    assert joints[1][2:] == [[0.0, 0.0, -1.0], -2.0, 2.0, None]  # axis, lower, upper, mimic
    code = (
        "import sys; from ikbench.kinematics.urdf_load import load_urdf_chain\n"
        f"c = load_urdf_chain({str(urdf)!r}, 'world', 'tool')\n"
        "print('yourdfpy' in sys.modules, c.axes.tolist(), c.lower.tolist(), c.upper.tolist())"
    )
    env = {**os.environ, "IKBENCH_URDF_MEMO": str(memo)}
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True, env=env).stdout.split(" ", 1)  # fmt: skip
    assert out[0] == "False"
    assert out[1].strip() == f"{fresh.axes.tolist()} {fresh.lower.tolist()} {fresh.upper.tolist()}"
    assert _chain_fields(first) == _chain_fields(fresh)


def test_other_bytes_are_read_afresh_and_a_damaged_entry_is_overwritten(tmp_path, monkeypatch):
    urdf, memo = tmp_path / "arm.urdf", tmp_path / "memo.json"
    urdf.write_text(SYNTHETIC)
    _new_process(monkeypatch, memo)
    urdf_load.load_urdf_chain(str(urdf), "world", "tool")
    _written()
    # another limit of j1: other bytes of the chain document, another key, the new limit
    urdf.write_text(SYNTHETIC.replace('lower="-2" upper="2"', 'lower="-1.5" upper="2"'))
    _new_process(monkeypatch, memo)
    edited = urdf_load.load_urdf_chain(str(urdf), "world", "tool")
    assert edited.lower[0] == -1.5
    _written()
    assert len(json.loads(memo.read_text())["entries"]) == 2
    # a damaged entry (wrong shape) is read afresh and overwritten
    stored = json.loads(memo.read_text())
    key = next(iter(stored["entries"]))
    stored["entries"][key] = [["j1", "revolute"]]
    memo.write_text(json.dumps(stored))
    _new_process(monkeypatch, memo)
    for text in (SYNTHETIC, SYNTHETIC.replace('lower="-2" upper="2"', 'lower="-1.5" upper="2"')):
        urdf.write_text(text)
        urdf_load._load.cache_clear()
        chain = urdf_load.load_urdf_chain(str(urdf), "world", "tool")
        np.testing.assert_array_equal(chain.lower[0], -2.0 if text == SYNTHETIC else -1.5)
    _written()
    assert all(len(v) == 8 for v in json.loads(memo.read_text())["entries"].values())


def test_a_refused_document_is_never_remembered(tmp_path, monkeypatch):
    urdf, memo = tmp_path / "arm.urdf", tmp_path / "memo.json"
    urdf.write_text(SYNTHETIC.replace('<axis xyz="0 0 -1"/>', '<axis xyz="0 zero -1"/>'))
    _new_process(monkeypatch, memo)
    for _ in range(2):
        with pytest.raises(ChainError, match="do not parse as URDF"):
            urdf_load.load_urdf_chain(str(urdf), "world", "tool")
    _written()
    assert not memo.exists()
