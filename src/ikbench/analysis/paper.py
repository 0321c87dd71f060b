"""The paper's numbers (package data ikbench/data/paper.yaml, copied from the shared reference).

The report never reads ../shared at run time: every paper value comes from this file.
"<1e-300" p-values are read as 0.0, the same underflow our own p-values show.
"""

from __future__ import annotations

from functools import lru_cache
from importlib import resources

import pandas as pd
import yaml

# Package data this module reads (a code input of every job that imports it).
DATA_FILES = ("paper.yaml",)

__all__ = ["load_paper", "paper_number", "paper_solvers", "paper_poses", "pose_label", "caption"]


@lru_cache(maxsize=1)
def load_paper() -> dict:
    """The parsed paper.yaml (cached; do not mutate)."""
    text = resources.files("ikbench").joinpath("data", DATA_FILES[0]).read_text(encoding="utf-8")
    return yaml.safe_load(text)


def paper_number(value) -> float:
    """A paper value as float: '<1e-300' -> 0.0 (underflow), None -> NaN."""
    if value is None:
        return float("nan")
    if isinstance(value, str):
        text = value.replace(" ", "")
        if text.startswith("<"):
            return 0.0
        return float(text)
    return float(value)


def paper_summary(pose: str) -> pd.DataFrame:
    """Tables 8/10/12 for one pose: a row per solver with the named columns of
    report.summary_columns (best, mean, std of f_pose; mean, std of time in s)."""
    paper = load_paper()
    keys = list(paper["report"]["summary_columns"])
    rows = paper["summary"].get(pose, {})
    records = [{"solver": s, **dict(zip(keys, v, strict=True))} for s, v in rows.items()]
    return pd.DataFrame(records, columns=["solver", *keys])


def paper_solvers() -> list[str]:
    """The paper's solver order (rows of Tables 5, 8-14)."""
    return list(load_paper()["report"]["solvers"])


def paper_poses() -> list[str]:
    """The paper's three pose names, in its order."""
    return list(load_paper()["report"]["poses"])


def pose_label(pose: str) -> str:
    """The paper's label of a pose ('Home configuration'), or the name with spaces."""
    return load_paper()["report"]["pose_labels"].get(pose, str(pose).replace("_", " "))


def caption(kind: str, number) -> str:
    """The paper's caption of table or figure `number` ('' if it has none)."""
    return load_paper()["captions"][f"{kind}s"].get(int(number), "")
