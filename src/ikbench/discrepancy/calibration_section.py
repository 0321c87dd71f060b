"""The calibration part of "Why the numbers differ": Tables D3 and D4 and the rates every verdict
sentence quotes (the calibration job's results/discrepancy/calibration*.csv).

:func:`calibration_context` reads the rates per decision and family (or run variant), the
per-cell rates and the list of known-truth tables; :func:`rate` gives one decision's record as
the sentences quote it: true positives (count, trials, rate and interval), false positives
(the same) and whether the decision separates (its false-positive interval entirely below its
true-positive one). The run variants' "supported" trials are pooled over the variants (one
row, family "run variants").
"""

from __future__ import annotations

import math
import os
from pathlib import Path

import pandas as pd

from ikbench.paper.numbers import pose_label
from ikbench.rendering.table_model import KEY, Column, Table
from ikbench.rendering.table_output import to_html as table_html
from ikbench.rendering.table_output import to_latex as table_latex

__all__ = ["FILES", "VARIANTS", "calibration_context", "own_truths", "rate", "rendered"]

FILES = {"calibration": "calibration.csv", "calibration_cells": "calibration_cells.csv",
         "calibration_truths": "calibration_truths.csv",
         "calibration_trials": "calibration_trials.csv"}  # fmt: skip
VARIANTS = "run variants"
CELL_DECISIONS = (("std_explained", "std inside"), ("best_consistent", "best consistent"),
                  ("explained", "explained"))  # fmt: skip
FAMILY_DECISIONS = {"ceiling_consistent": "best consistent, below all our runs", "kept": "kept",
                    "lopo_better": "better at a left-out pose", "chosen": "chosen by AICc",
                    "supported": "supported"}  # fmt: skip


def _clean(value):
    return None if isinstance(value, float) and math.isnan(value) else value


def _pooled(trials: pd.DataFrame, alpha: float) -> pd.DataFrame:
    """The rates of "supported" pooled over the run variants (calibration.rates on them)."""
    from ikbench.discrepancy.calibration import rates

    supported = trials[trials["decision"] == "supported"].assign(family=VARIANTS)
    return rates(supported, alpha) if len(supported) else supported.iloc[:0]


def _records(rates: pd.DataFrame) -> dict[str, dict]:
    return {f"{r['decision']}/{r['family']}": {k: _clean(v) for k, v in r.items()}
            for r in rates.to_dict(orient="records")}  # fmt: skip


def own_truths(context: dict, variants) -> dict:
    """Of the run variants ``variants``, how many were replayed as a known truth (replayed) and
    in how many of those the variant came out supported (found)."""
    own = {v: context["own"][v] for v in variants if v in context["own"]}
    return {"replayed": len(own), "found": sum(own.values())}


def rate(context: dict, decision: str, family: str) -> dict | None:
    """One decision's calibration record (module docstring), None where it has no trials."""
    return context["rates"].get(f"{decision}/{family}")


def _cell_table(rates: dict, titles: dict) -> dict:
    """Table D3: true- and false-positive rates of the cell decisions per family."""
    records = []
    for family, title in titles.items():
        row = {"title": title}
        for decision, _ in CELL_DECISIONS:
            r = rates.get(f"{decision}/{family}") or {}
            for side in ("tp", "fp"):
                for end in ("rate", "low", "high"):
                    row[f"{decision}_{side}_{end}"] = r.get(f"{side}_{end}")
        records.append(row)
    columns = [Column("title", "family", KEY, wrap_em=12)]
    for decision, label in CELL_DECISIONS:
        for side, word in (("tp", "true +"), ("fp", "false +")):
            columns.append(Column(f"{decision}_{side}_rate", f"{label}: {word}", fmt="n2",
                                  interval=(f"{decision}_{side}_low",
                                            f"{decision}_{side}_high")))  # fmt: skip
    return rendered("D3", "Calibration of the cell decisions on tables of known truth: per "
                     "family, the share of cells with the decision positive among right truths "
                     "(true +) and among wrong mechanisms (false +), with exact 95 % intervals.",
                     records, columns,
                     notes=["Right: the truth is one the family contains (the protocol, a "
                            "smaller budget family; for the rescaled protocol, rescaled runs). "
                            "Wrong: another solver's runs, a variant's stop rule, a rescaling "
                            "for a budget, a cut for a rescaling. Trials share runs, so the "
                            "intervals are narrower than the truth."])  # fmt: skip


def _decision_table(rates: dict, titles: dict) -> dict:
    """Table D4: the tail test at the ceiling, the family decisions and "supported", one row
    each."""
    records = []
    for decision, label in FAMILY_DECISIONS.items():
        for family, title in {**titles, VARIANTS: "Run variants (pooled)"}.items():
            r = rates.get(f"{decision}/{family}")
            if not r:
                continue
            records.append({"decision": label, "title": title,
                            **{k: r.get(k) for k in ("tp_rate", "tp_low", "tp_high", "fp_rate",
                                                     "fp_low", "fp_high")},
                            "tp_n": f"{r['tp']} / {r['tp_trials']}",
                            "fp_n": f"{r['fp']} / {r['fp_trials']}",
                            "separates": "yes" if r["separates"] else "no"})  # fmt: skip
    return rendered(
        "D4", "Calibration of the tail test at the ceiling, of the family decisions and of the "
        "run variants' verdict on tables of known truth: positives among right truths (true +) "
        "and among wrong ones (false +).",
        records,
        [Column("decision", "decision", KEY, wrap_em=7), Column("title", "family", KEY,
                                                                 wrap_em=12),
         Column("tp_n", "true +"), Column("tp_rate", "rate", fmt="n2",
                                          interval=("tp_low", "tp_high")),
         Column("fp_n", "false +"), Column("fp_rate", "rate ", fmt="n2",
                                           interval=("fp_low", "fp_high")),
         Column("separates", "separates")],
        notes=["Best consistent, below all our runs: the tail test on the cells whose printed "
               "best lies below every run of ours at the family's cut (right and wrong as in "
               "Table D3; a wrong truth passed is a miss). "
               "Kept, better at a left-out pose: right when the family contains the planted "
               "truth (not the protocol), wrong for the protocol and the wrong mechanisms. "
               "Chosen: right when the truth was planted in that family. Supported: right when "
               "the table replays the variant's own stop rule, wrong for the protocol as printed "
               "and for a stop rule the variant does not change. Separates: the false-positive "
               "interval lies entirely below the true-positive one."],
        long_table=True)  # fmt: skip


def rendered(number: str, title: str, records: list[dict], columns: list[Column],
             **options) -> dict:  # fmt: skip
    """A table of the section through the report's table renderer: {"html", "latex"}.
    options: further Table fields (notes, long_table, missing_note: default False)."""
    keys = [k for c in columns for k in (c.key, *(c.interval or ()), c.detail) if k]
    frame = pd.DataFrame(records, columns=list(dict.fromkeys(keys)))
    table = Table(number, title, frame, columns, **{"missing_note": False, **options})
    return {"html": table_html(table), "latex": table_latex(table)}


def calibration_context(folder: str | os.PathLike, titles: dict, alpha: float) -> dict:
    """The calibration's context: rates ("decision/family" -> record, with the pooled
    "supported/run variants"), tables D3 and D4, own (run variant -> whether it came out
    supported on the replay of its own stop rule), the known-truth tables (count per kind,
    held-aside runs per cell) and, per family, the cells whose own "explained" rates separate
    (per_cell: family -> {separates: count, cells, right / wrong: the fewest right / wrong
    tables of a cell, not: the labels of the others})."""
    folder = Path(folder)
    rates = pd.read_csv(folder / FILES["calibration"])
    trials = pd.read_csv(folder / FILES["calibration_trials"], keep_default_na=False)
    truths = pd.read_csv(folder / FILES["calibration_truths"], keep_default_na=False)
    cells = pd.read_csv(folder / FILES["calibration_cells"])
    records = _records(pd.concat([rates, _pooled(trials, alpha)], ignore_index=True))
    explained = cells[cells["decision"] == "explained"]
    per_cell = {f: {"separates": int(rows["separates"].sum()), "cells": len(rows),
                    "right": int(rows["tp_trials"].min()), "wrong": int(rows["fp_trials"].min()),
                    "not": [f"{s} ({pose_label(p)})" for s, p, ok in
                            zip(rows["solver"], rows["pose"], rows["separates"], strict=True)
                            if not ok]}
                for f, rows in explained.groupby("family")}  # fmt: skip
    right = trials[(trials["decision"] == "supported") & (trials["truth_class"] == "right")]
    return {"rates": records, "cell_table": _cell_table(records, titles),
            "own": {str(v): bool(p) for v, p in zip(right["family"], right["positive"],
                                                    strict=True)},  # fmt: skip
            "decision_table": _decision_table(records, titles),
            "tables": len(truths), "kinds": truths["kind"].value_counts().to_dict(),
            "runs": int(truths["runs"].iloc[0]) if len(truths) else 0,
            "cells": int(explained[["solver", "pose"]].drop_duplicates().shape[0]),
            "per_cell": per_cell}  # fmt: skip
