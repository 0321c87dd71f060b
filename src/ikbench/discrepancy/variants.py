"""The runs each hypothesis is scored on, as run tables (columns study, solver, pose, run,
f_pose, evaluations: :data:`RUN_COLUMNS`, all a hypothesis' table must hold; a replayed one,
:mod:`ikbench.discrepancy.replay`, has no wall times).

* :func:`baseline_runs`: the paper study as run (the protocol as printed).
* :func:`hypothesis_runs`: a hypothesis' own runs, plus the paper study's runs 0 .. runs-1 of the
  solvers it does not run (it changes nothing for them; the runs stay paired by index).
"""

from __future__ import annotations

import pandas as pd

__all__ = ["RUN_COLUMNS", "baseline_runs", "hypothesis_runs"]

RUN_COLUMNS = ["study", "solver", "pose", "run", "f_pose", "evaluations"]


def baseline_runs(paper_runs: pd.DataFrame, name: str = "protocol") -> pd.DataFrame:
    out = paper_runs[RUN_COLUMNS[1:]].copy()
    out.insert(0, "study", name)
    return out.reset_index(drop=True)


def hypothesis_runs(own: pd.DataFrame, paper_runs: pd.DataFrame, name: str) -> pd.DataFrame:
    """The hypothesis' runs completed by the paper study's runs of the other solvers (the same
    run indices as the hypothesis' own runs)."""
    runs = sorted(own["run"].unique())
    others = paper_runs[~paper_runs["solver"].isin(own["solver"].unique())
                        & paper_runs["run"].isin(runs)]  # fmt: skip
    both = pd.concat([own[RUN_COLUMNS[1:]], others[RUN_COLUMNS[1:]]], ignore_index=True)
    both.insert(0, "study", name)
    return both.sort_values(["solver", "pose", "run"], kind="stable").reset_index(drop=True)
