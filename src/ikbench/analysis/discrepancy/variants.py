"""The runs each hypothesis is scored on, as run tables (columns study, solver, pose, run,
f_pose, time_s, evaluations).

* :func:`baseline_runs`: the paper study as run (the protocol as printed).
* :func:`hypothesis_runs`: a hypothesis' own runs, plus the paper study's runs 0 .. runs-1 of the
  solvers it does not run (it changes nothing for them; the runs stay paired by index).
* :func:`truncated_runs`: the paper study's runs cut at an evaluation budget per solver (the
  effective-budget hypotheses): f_pose is the best-so-far after the last iteration within the
  budget, evaluations the count used there; time_s is unknown (NaN) for a cut run.
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np
import pandas as pd

__all__ = ["RUN_COLUMNS", "baseline_runs", "hypothesis_runs", "truncated_runs"]

RUN_COLUMNS = ["study", "solver", "pose", "run", "f_pose", "time_s", "evaluations"]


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


def truncated_runs(curves: pd.DataFrame, budgets: Mapping[str, int], name: str) -> pd.DataFrame:
    """The paper study's curves cut at ``budgets[solver]`` evaluations (module docstring)."""
    records = []
    for row in curves[curves["solver"].isin(list(budgets))].itertuples(index=False):
        evaluations = np.asarray(row.evaluations, dtype=np.int64)
        k = max(0, int(np.searchsorted(evaluations, budgets[row.solver], side="right")) - 1)
        records.append(
            (
                name,
                row.solver,
                row.pose,
                int(row.run),
                float(row.best_f_pose[k]),
                np.nan,
                int(evaluations[k]),
            )  # fmt: skip
        )
    return pd.DataFrame.from_records(records, columns=RUN_COLUMNS)
