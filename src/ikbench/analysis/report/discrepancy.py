"""The report section "Why the numbers differ" (anchor ``why-differ``): the discrepancy stage's
outputs (results/discrepancy/) as the render context of templates/discrepancy.*.j2.

:func:`discrepancy_context` reads the score table, the per-cell table, the matched budgets and
the conclusions under the best hypothesis, and derives what the verdict sentences need: the
best hypothesis, the cells each hypothesis explains, the cells none explains (with the closest
hypothesis), and whether the matched evaluation budgets follow the paper's times per run.
"""

from __future__ import annotations

import base64
import json
import math
import os
from pathlib import Path

import pandas as pd

from ikbench.analysis.paper import pose_label

__all__ = ["FILES", "discrepancy_context"]

FILES = {
    "scores": "scores.csv", "cells": "cells.csv", "budget_cells": "budget_cells.csv",
    "shared": "budget_shared.csv", "conclusions": "conclusions.json", "png": "budget.png",
    "pdf": "budget.pdf",
}  # fmt: skip
BASELINE = "protocol"


def _records(frame: pd.DataFrame) -> list[dict]:
    return [{k: (None if isinstance(v, float) and math.isnan(v) else v) for k, v in r.items()}
            for r in frame.to_dict(orient="records")]  # fmt: skip


def _unexplained(cells: pd.DataFrame, titles: dict) -> list[dict]:
    """Cells no hypothesis (the protocol excluded) explains, with the closest hypothesis."""
    rows = []
    tested = cells[cells["hypothesis"] != BASELINE]
    for (solver, pose), group in tested.groupby(["solver", "pose"], sort=True):
        if group["explained"].any():
            continue
        closest = group.sort_values("mismatch", kind="stable").iloc[0]
        rows.append({
            "solver": solver, "pose": pose, "label": pose_label(pose),
            "closest": str(closest["hypothesis"]), "closest_title": titles[closest["hypothesis"]],
            "mean": float(closest["mean"]), "std": float(closest["std"]),
            "paper_mean": float(math.exp(-closest["log_mean"]) * closest["mean"]),
            "paper_std": float(math.exp(-closest["log_std"]) * closest["std"]),
            "mismatch": float(closest["mismatch"]),
        })  # fmt: skip
    return rows


def _explained_by(cells: pd.DataFrame, titles: dict) -> list[dict]:
    """Per hypothesis (protocol excluded): the cells it explains, as 'SOLVER (pose)' labels."""
    out = []
    for name, group in cells[cells["hypothesis"] != BASELINE].groupby("hypothesis", sort=False):
        hits = group[group["explained"]]
        labels = [f"{s} ({pose_label(p)})" for s, p in zip(hits["solver"], hits["pose"],
                                                            strict=True)]  # fmt: skip
        out.append({"hypothesis": name, "title": titles[name], "cells": labels})
    return out


def _by_solver(cells: pd.DataFrame, budget_cells: pd.DataFrame, best: str) -> dict:
    """Solvers every cell of which the best hypothesis explains (with the range of their matched
    budgets), and solvers with a cell no hypothesis explains."""
    tested = cells[cells["hypothesis"] != BASELINE]
    any_explained = tested.groupby(["solver", "pose"])["explained"].any()
    by_best = tested[tested["hypothesis"] == best].groupby("solver")["explained"].all()
    matched = sorted(s for s, ok in by_best.items() if ok)
    unexplained = sorted({s for (s, _), ok in any_explained.items() if not ok})
    rows = budget_cells[budget_cells["solver"].isin(matched)]
    return {
        "matched": matched, "unexplained": unexplained,
        "iterations": [int(rows["iteration"].min()), int(rows["iteration"].max())] if matched
        else [], "evaluations": [int(rows["evaluations"].min()), int(rows["evaluations"].max())]
        if matched else [],
    }  # fmt: skip


def _budget(shared: pd.DataFrame) -> dict:
    common = shared[shared["scope"] == "common"].iloc[0]
    solvers = shared[shared["scope"] != "common"]
    rows = _records(solvers)
    time_order = list(solvers.sort_values("time_ratio", kind="stable")["scope"])
    eval_order = list(solvers.sort_values("evaluation_ratio", kind="stable")["scope"])
    spread_time = float(solvers["time_ratio"].max())
    spread_eval = float(solvers["evaluation_ratio"].max() / solvers["evaluation_ratio"].min())
    return {"common": {"evaluations": int(common["evaluations"]),
                       "mismatch": float(common["mismatch"])},
            "solvers": rows, "fastest": str(solvers.loc[solvers["time_ratio"].idxmin(), "scope"]),
            "time_order": time_order, "evaluation_order": eval_order,
            "same_order": time_order == eval_order, "time_spread": spread_time,
            "evaluation_spread": spread_eval,
            "per_solver_mismatch": float(solvers["mismatch"].mean())}  # fmt: skip


def discrepancy_context(folder: str | os.PathLike | None, tex_dir: str | os.PathLike) -> dict:
    """The section's context, or {} without the stage (``folder`` None: no section then);
    FileNotFoundError naming the stage's files that are missing from a given folder."""
    if not folder:
        return {}
    folder = Path(folder)
    paths = {k: folder / v for k, v in FILES.items()}
    missing = [str(p) for p in paths.values() if not p.is_file()]
    if missing:
        raise FileNotFoundError(f"discrepancy stage output missing: {', '.join(missing)}")
    scores = pd.read_csv(paths["scores"], keep_default_na=False, na_values=[""])
    cells = pd.read_csv(paths["cells"])
    budget_cells = pd.read_csv(paths["budget_cells"])
    titles = dict(zip(scores["hypothesis"], scores["title"], strict=True))
    conclusions = json.loads(paths["conclusions"].read_text(encoding="utf-8"))
    tested = scores[scores["hypothesis"] != BASELINE]
    baseline = scores[scores["hypothesis"] == BASELINE].iloc[0]
    best = tested.iloc[0]
    poses = []
    for pose, entry in conclusions["poses"].items():
        objective = entry["objective"]
        normality_equal = sum(entry["normality"].get(s) == v
                              for s, v in entry["paper_normality"].items())  # fmt: skip
        poses.append({"pose": pose, "label": pose_label(pose), **entry,
                      "normality_equal": normality_equal,
                      "normality_total": len(entry["paper_normality"]),
                      "order": objective.get("order", []),
                      "paper_order": objective.get("paper_order", [])})  # fmt: skip
    return {
        "scores": _records(scores),
        "baseline": _records(scores[scores["hypothesis"] == BASELINE])[0],
        "best": _records(best.to_frame().T)[0],
        "improvement": float(baseline["score"] / best["score"]) if best["score"] > 0 else math.inf,
        "rejected": [t for t, r in zip(tested["title"], tested["rejected"], strict=True) if r],
        "kept": [t for t, r in zip(tested["title"], tested["rejected"], strict=True) if not r],
        "cells_total": int(baseline["cells"]),
        "explained_by": _explained_by(cells, titles),
        "unexplained": _unexplained(cells, titles),
        "solvers": _by_solver(cells, budget_cells, str(best["hypothesis"])),
        "min_runs": int(scores["runs_per_cell"].min()),
        "budget_cells": _records(budget_cells.assign(label=budget_cells["pose"].map(pose_label))),
        "budget": _budget(pd.read_csv(paths["shared"])),
        "conclusions": {
            **conclusions,
            "poses": poses,
            "title": titles.get(conclusions["hypothesis"], conclusions["hypothesis"]),
        },
        "png": base64.b64encode(paths["png"].read_bytes()).decode("ascii"),
        "pdf": os.path.relpath(paths["pdf"], tex_dir),
    }
