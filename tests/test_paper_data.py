"""The paper's numbers the package ships (ikbench/data/paper.yaml, read by the report) against an
independent, checked transcription kept with the tests (tests/data/paper_reference.yaml).

Every section of the transcription must be shipped with the same structure and the same values
(numbers exactly: both files spell the paper's decimals); the package's own ``report`` section,
which restates some of them in the project's terms, is checked against the transcription too.
"""

from __future__ import annotations

import math
from pathlib import Path

import pytest
import yaml

import paper_data
from ikbench.paper.numbers import load_paper

REFERENCE = Path(__file__).parent / "data" / "paper_reference.yaml"


@pytest.fixture(scope="module")
def reference() -> dict:
    with open(REFERENCE, encoding="utf-8") as fh:
        return yaml.safe_load(fh)


def differences(shipped, expected, where: str = "") -> list[str]:
    """Every leaf at which ``shipped`` differs from ``expected``, as 'path: shipped != expected'."""
    if isinstance(expected, dict):
        if not isinstance(shipped, dict):
            return [f"{where}: {shipped!r} is not a mapping"]
        out = [f"{where}.{key}: missing" for key in expected if key not in shipped]
        out += [
            f"{where}.{key}: not in the transcription" for key in shipped if key not in expected
        ]
        for key in expected:
            if key in shipped:
                out += differences(shipped[key], expected[key], f"{where}.{key}")
        return out
    if isinstance(expected, list):
        if not isinstance(shipped, list) or len(shipped) != len(expected):
            return [f"{where}: {shipped!r} != {expected!r}"]
        pairs = enumerate(zip(shipped, expected, strict=True))
        return [d for i, (s, e) in pairs for d in differences(s, e, f"{where}[{i}]")]
    if type(shipped) is not type(expected) or shipped != expected:
        return [f"{where}: {shipped!r} != {expected!r}"]
    return []


def test_differences_name_the_changed_number():
    shipped = {"summary": {"home": {"GWO": [0.063, 0.354, 0.13]}}, "extra": 1}
    expected = {"summary": {"home": {"GWO": [0.063, 0.354, 0.131]}}, "lm": {}}
    assert differences(shipped, expected) == [
        ".lm: missing",
        ".extra: not in the transcription",
        ".summary.home.GWO[2]: 0.13 != 0.131",
    ]
    assert differences({"n": 30.0}, {"n": 30}) == [".n: 30.0 != 30"]


def test_every_transcribed_section_is_shipped_unchanged(reference):
    shipped = load_paper()
    assert differences({key: shipped.get(key) for key in reference}, reference) == []


def test_shipped_sections_beyond_the_transcription_are_only_captions_and_report(reference):
    assert set(load_paper()) - set(reference) == {"captions", "report"}


def test_report_section_restates_the_transcription(reference):
    report = load_paper()["report"]
    assert report["solvers"] == list(reference["summary"]["home"])  # the tables' row order
    assert report["poses"] == list(reference["poses"])
    assert len(report["summary_columns"]) == len(reference["summary"]["home"]["GWO"])
    # "10/10 pairs significant": every pair of the five solvers
    assert report["wilcoxon_pairs_significant"] == math.comb(len(report["solvers"]), 2) == 10
    table3, ours = reference["hyperparameters"], report["hyperparameters_as_ours"]
    assert ours["PSO"] == table3["PSO"]
    assert table3["GWO"]["a"] == "linear 2 -> 0"
    assert ours["GWO"] == {"a_initial": 2.0, "a_final": 0.0}
    assert ours["GA"] == {"pc": table3["GA"]["pc"], "pm": table3["GA"]["pm"]}
    jade = table3["JADE"]
    assert ours["JADE"] == {"mu_F0": jade["F"], "mu_CR0": jade["Cr"], "p": jade["p"]}
    assert ours["ALO"] == {"elite_ratio": table3["ALO"]["elite_ratio"]}
    assert table3["ALO"]["random_walk_length"] == reference["protocol"]["max_iterations"]


def test_the_tests_own_paper_constants_match_the_transcription(reference):
    robot = reference["robot"]
    assert paper_data.UR3_DH["a"] == robot["a_m"]
    assert paper_data.UR3_DH["alpha"] == pytest.approx(robot["alpha_rad"], abs=1e-15)
    assert paper_data.UR3_DH["d"] == robot["d_m"]
    for pose, (p, R) in paper_data.TABLE4.items():
        assert (p, R) == (reference["poses"][pose]["p"], reference["poses"][pose]["R"])
    for pose, row in reference["lm"]["results"].items():
        assert paper_data.TABLE7_Q_DEG[pose] == row["q_deg"]
        assert paper_data.TABLE7_ITERATIONS[pose] == row["iterations"]
        assert paper_data.TABLE7_RESIDUAL[pose] == row["residual"]
