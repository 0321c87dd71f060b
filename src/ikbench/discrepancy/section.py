"""The report section "Why the numbers differ" (anchor ``why-differ``): the discrepancy stage's
outputs (results/discrepancy/) as the render context of templates/discrepancy.*.j2.

:func:`discrepancy_context` reads the held-out table of the budget families and the
mean-matched protocol (fitted on the means, judged on std, best and the rank statistics), its
per-cell table, the paired table of the run variants and the calibration on tables of known
truth (:mod:`~ikbench.discrepancy.calibration_section`), and derives what the verdict
sentences need. Every claim the sentences make comes from held-out outcomes, each count with
its calibrated true- and false-positive rates beside it; a fitted family is labelled "fitted"
wherever it appears. The section numbers its own tables and figure (Table D1 ..., Figure D1);
every table goes through the report's table renderer (D1 and D2 with wrapped label columns and
interval cells, on a landscape page in the PDF).

Sweep wording (issue 17, item 5): a variant that is not supported is "not supported at this
setting", unless it is one setting of a sweep that covers a range (at least
SWEEP_MIN_SETTINGS settings of that sweep beside the protocol's) with no supported setting:
then the mechanism is "rejected over the swept range" (:func:`variant_verdict`).
"""

from __future__ import annotations

import base64
import math
import os
from pathlib import Path

import numpy as np
import pandas as pd

from ikbench.discrepancy import calibration_section as calibration
from ikbench.discrepancy.calibration_section import rendered
from ikbench.discrepancy.combination import follows_rule, rule_choice
from ikbench.discrepancy.paired import MATCHED
from ikbench.discrepancy.verdict_tables import paper_times
from ikbench.paper.numbers import pose_label
from ikbench.rendering.table_model import KEY, Column

__all__ = ["FILES", "discrepancy_context", "variant_verdict", "verdict_records"]

FILES = {
    "heldout": "heldout.csv", "cells": "heldout_cells.csv", "paired": "paired.csv",
    "paired_cells": "paired_cells.csv", "png": "budget.png", "pdf": "budget.pdf",
    **calibration.FILES,
}  # fmt: skip
BASELINE = "protocol"
MATCHED_FAMILIES = ("matched_solver", "matched_cell")
SWEEP_MIN_SETTINGS = 2  # settings of one sweep (the protocol's aside) that cover a range
SUPPORTED = "supported"
NOT_SUPPORTED = "not supported at this setting"
REJECTED = "rejected over the swept range"
NO_SELF_DIFFERENCE = "the protocol has no paired difference to itself"


def _records(frame: pd.DataFrame) -> list[dict]:
    return [{k: (None if isinstance(v, float) and math.isnan(v) else v) for k, v in r.items()}
            for r in frame.to_dict(orient="records")]  # fmt: skip


def _solver_budgets(cells: pd.DataFrame) -> list[dict]:
    """Per solver: the budget fitted per solver (means only) beside the paper's mean time per
    run and the budget of the one-factor time family."""
    per_solver = cells[cells["family"] == "per_solver"].groupby("solver")["evaluations"].first()
    times = paper_times(sorted(cells["pose"].unique()))
    timed = cells[cells["family"] == "paper_times"].groupby("solver")["evaluations"].median()
    rows = []
    for solver, evaluations in per_solver.items():
        seconds = [t for (s, _), t in times.items() if s == solver]
        rows.append({"solver": solver, "evaluations": int(evaluations),
                     "paper_time_s": float(sum(seconds) / len(seconds)) if seconds else None,
                     "time_family": int(timed[solver]) if solver in timed else None})  # fmt: skip
    return rows


def _sweeps(variants: pd.DataFrame) -> list[dict]:
    """Per sweep of at least SWEEP_MIN_SETTINGS settings: its name, the titles of its settings
    and each one's paired difference with its interval (settings), those supported, the
    setting of the most negative paired difference (best, with its interval) and whether any
    is supported (rejected = none is; the protocol is a further setting of every sweep)."""
    out = []
    swept = (variants[variants["sweep"].astype(object).fillna("") != ""] if "sweep" in variants
             else variants[:0])  # fmt: skip
    for name, rows in swept.groupby("sweep", sort=True):
        if len(rows) < SWEEP_MIN_SETTINGS:
            continue
        best = rows.loc[rows["delta"].idxmin()]
        settings = _records(rows[["title", "delta", "delta_low", "delta_high"]])
        out.append({"name": name, "variants": list(rows["variant"]),
                    "titles": list(rows["title"]), "settings": settings,
                    "supported": list(rows.loc[rows["supported"].astype(bool), "title"]),
                    "best": str(best["title"]), "best_delta": float(best["delta"]),
                    "best_delta_low": float(best["delta_low"]),
                    "best_delta_high": float(best["delta_high"]),
                    "rejected": not rows["supported"].any()})  # fmt: skip
    return out


def variant_verdict(row, rejected: set[str]) -> str:
    """The verdict of one row of the paired table: "baseline" (the protocol and the
    mean-matched protocol), SUPPORTED, REJECTED (a setting of a sweep in ``rejected``, the
    sweeps covering a range with no supported setting) or NOT_SUPPORTED."""
    if row["variant"] in (BASELINE, MATCHED):
        return "baseline"
    if bool(row["supported"]):
        return SUPPORTED
    return REJECTED if (row.get("sweep") or "") in rejected else NOT_SUPPORTED


def verdict_records(paired: pd.DataFrame, sweeps: list[dict]) -> list[dict]:
    """The paired table's rows as records, each with its ``verdict`` (variant_verdict, the
    rejected sweeps taken from ``sweeps``, the output of _sweeps)."""
    rejected = {x["name"] for x in sweeps if x["rejected"]}
    return [{**r, "verdict": variant_verdict(r, rejected)} for r in _records(paired)]


def _split(text, sep: str) -> list[str]:
    return [x for x in str(text or "").split(sep) if x] if isinstance(text, str) else []


def _of(count, total) -> str:
    return f"{int(count)} / {int(total)}"


def _family_verdict(r: dict) -> str:
    if not r["fitted"]:
        return "baseline"
    words = ["kept (held out)" if r["kept"] else "not supported held out"]
    if r.get("lopo_better"):
        words.append("better at a left-out pose")
    if r.get("chosen"):
        words.append("AICc's choice")
    return "; ".join(words)


def _family_table(families: list[dict]) -> dict:
    """Table D1: the budget families and the mean-matched protocol, fitted on the means and
    judged held out."""
    records = [{**r, "label": r["title"] + (" (fitted)" if r["fitted"] else ""),
                "delta": r["delta_std"] if r["fitted"] else None,
                "delta_matched": r["delta_std_matched"] if r["fitted"] else None,
                "both": _of(r["explained"], r["cells"]),
                "t5": _of(r["normality_equal"], r["normality_compared"]),
                "order": _of(r["order_equal"], r["poses"]),
                "pairs": _of(r["wilcoxon_equal"], r["wilcoxon_pairs"]),
                "verdict": _family_verdict(r)}
               for r in families]  # fmt: skip
    return rendered(
        "D1", "Budget families and the protocol rescaled to the paper's means: fitted on the "
        "means (k parameters and the dispersion τ; −2 ln L of the means under our sampling "
        "variance, AICc; in-sample |ln| mean ratio), judged held out (|ln| mean ratio at a pose "
        "left out of the fit; the criterion, the |ln| std ratio, with its interval and its "
        "paired differences to the protocol and to the per-cell mean-matched protocol; cells "
        "whose std, best and both agree, and whose paper best lies below all our runs; Table 5 "
        "verdicts, Friedman orders and Holm-significant Wilcoxon pairs equal to the paper's).",
        records,
        [Column("label", "family", KEY, wrap_em=10),
         Column("k", "k", fmt="d"), Column("tau", "τ", fmt="n3"),
         Column("neg2ll", "−2 ln L", fmt="n1"), Column("aicc", "AICc", fmt="n1"),
         Column("in_sample", "in-sample (fitted)", fmt="n3"),
         Column("lopo", "left-out pose", fmt="n3", interval=("lopo_low", "lopo_high")),
         Column("heldout_std", "held-out std", fmt="n3",
                interval=("heldout_std_low", "heldout_std_high")),
         Column("delta", "Δ vs protocol", fmt="n3",
                interval=("delta_std_low", "delta_std_high")),
         Column("delta_matched", "Δ vs mean-matched", fmt="n3",
                interval=("delta_std_matched_low", "delta_std_matched_high")),
         Column("std_explained", "std", fmt="d"), Column("best_consistent", "best", fmt="d"),
         Column("both", "both"), Column("best_below_all", "best below all", fmt="d"),
         Column("t5", "Table 5"), Column("order", "order"),
         Column("pairs", "pairs"), Column("verdict", "verdict", wrap_em=6)],
        notes=["—: no value (a budget or factor per cell says nothing about a pose left out of "
               "its fit, and 16 parameters on 15 means leave AICc undefined; "
               f"{NO_SELF_DIFFERENCE})."])  # fmt: skip


def _variant_table(paired: list[dict]) -> dict:
    """Table D2: the run variants (verdict_records) beside the protocol and the mean-matched
    protocol on the same run indices, paired; the baselines have no paired difference to
    themselves ("—", as in D1)."""
    records = [{**r, "all": _of(r["explained"], r["cells"]),
                "t5": (_of(r["normality_equal"], r["normality_compared"])
                       if r.get("normality_compared") else None),
                **({"delta": None, "delta_low": None, "delta_high": None}
                   if r["variant"] == BASELINE else {}),
                **({"delta_matched": None, "delta_matched_low": None, "delta_matched_high": None,
                    "mean_score": None, "mean_score_low": None, "mean_score_high": None}
                   if r["variant"] == MATCHED else {})}
               for r in paired]  # fmt: skip
    return rendered(
        "D2", "Run variants beside the protocol and the mean-matched protocol on the same run "
        "indices: the criterion (mean over cells of |ln std ratio|) with its interval and its "
        "paired differences, the held-out mean score (|ln mean ratio|), cells whose mean, std, "
        "best and all three agree, Table 5 verdicts equal to the paper's.", records,
        [Column("title", "variant", KEY, wrap_em=17, detail="where"),
         Column("n", "runs per cell", fmt="d"),
         Column("score", "held-out std", fmt="n3", interval=("score_low", "score_high")),
         Column("delta", "Δ vs protocol", fmt="n3", interval=("delta_low", "delta_high")),
         Column("delta_matched", "Δ vs mean-matched", fmt="n3",
                interval=("delta_matched_low", "delta_matched_high")),
         Column("mean_score", "held-out mean", fmt="n3",
                interval=("mean_score_low", "mean_score_high")),
         Column("mean_inside", "mean", fmt="d"), Column("std_explained", "std", fmt="d"),
         Column("best_consistent", "best", fmt="d"), Column("all", "all three"),
         Column("t5", "Table 5"), Column("verdict", "verdict", wrap_em=6.5)],
        notes=[f"—: no value ({NO_SELF_DIFFERENCE}; the mean-matched protocol's means are "
               "fitted, and rescaling changes no normality verdict)."],
        long_table=True)  # fmt: skip


def _budget_table(budgets: list[dict]) -> dict:
    """Table D4: the budgets fitted per solver beside the paper's time per run."""
    return rendered("D5", "Budgets (evaluations) fitted per solver on the means (fitted), "
                     "beside the paper's mean time per run and the budgets of one machine-speed "
                     "factor on the paper's times (fitted, k = 1).", budgets,
                     [Column("solver", "solver", KEY),
                      Column("evaluations", "per solver (fitted)", fmt="d"),
                      Column("paper_time_s", "paper's time per run (s)", fmt="n3"),
                      Column("time_family", "from the paper's times (fitted)",
                             fmt="d")])  # fmt: skip


def _combinations(variants: pd.DataFrame) -> dict:
    """The rule's choice among the single variants (combination.rule_choice, by title) and
    every configured combination with whether it follows that choice and its best single (the
    lowest paired difference among those it combines)."""
    if "combines" not in variants:
        return {"choice": [], "rows": []}
    parts = {v: _split(p, "; ") for v, p in zip(variants["variant"], variants["parts"],
                                                  strict=True)}  # fmt: skip
    combines = {v: _split(c, " + ") for v, c in zip(variants["variant"], variants["combines"],
                                                     strict=True) if _split(c, " + ")}  # fmt: skip
    choice = rule_choice(variants, parts, combines)
    titles = dict(zip(variants["variant"], variants["title"], strict=True))
    delta = dict(zip(variants["variant"], variants["delta"], strict=True))
    rows = []
    for r in _records(variants[variants["variant"].isin(list(combines))]):
        singles = [n for n in combines[r["variant"]] if n in delta]
        best = min(singles, key=delta.get) if singles else None
        rows.append({**r, "follows": follows_rule(combines[r["variant"]], choice),
                     "of": [titles.get(n, n) for n in combines[r["variant"]]],
                     "best_single": titles.get(best, best) if best else None,
                     "best_single_delta": delta[best] if best else None})  # fmt: skip
    return {"choice": [titles[n] for n in choice], "rows": rows}


def _ceiling(cells: pd.DataFrame) -> dict:
    """Per family: the cells whose paper best lies below all our runs at the cut (the ceiling
    of a best test without a tail model), and how many of those the tail test finds too low."""
    out = {}
    for family, rows in cells.groupby("family", sort=False):
        below = rows[rows["best_below_all"].astype(bool)]
        out[family] = {"below": len(below), "too_low": int(below["best_too_low"].sum()),
                       "cells": [f"{s} ({pose_label(p)})" for s, p in
                                 zip(below["solver"], below["pose"], strict=True)]}  # fmt: skip
    return out


def discrepancy_context(folder: str | os.PathLike | None, tex_dir: str | os.PathLike,
                        alpha: float = 0.05) -> dict:  # fmt: skip
    """The section's context, or {} without the stage (``folder`` None: no section then);
    FileNotFoundError naming the stage's files that are missing from a given folder."""
    if not folder:
        return {}
    folder = Path(folder)
    paths = {k: folder / v for k, v in FILES.items()}
    missing = [str(p) for p in paths.values() if not p.is_file()]
    if missing:
        raise FileNotFoundError(f"discrepancy stage output missing: {', '.join(missing)}")
    heldout = pd.read_csv(paths["heldout"])
    cells = pd.read_csv(paths["cells"])
    paired = pd.read_csv(paths["paired"], keep_default_na=False, na_values=[""])
    heldout["fitted"] = heldout["k"] > 0
    by_family = {r["family"]: r for r in _records(heldout)}
    fitted = heldout[heldout["fitted"]]
    variants = paired[~paired["variant"].isin([BASELINE, MATCHED])]
    unexplained = cells[(cells["family"] == BASELINE) & ~cells["explained"]]
    budgets = _solver_budgets(cells)
    sweeps = _sweeps(variants)
    rows = verdict_records(paired, sweeps)
    titles = dict(zip(heldout["family"], heldout["title"], strict=True))
    chosen = heldout[heldout["chosen"].astype(bool)]
    kept = fitted[fitted["kept"].astype(bool)]
    ceiling = _ceiling(cells)
    cal = calibration.calibration_context(folder, titles, alpha)
    return {
        "families": _records(heldout),
        "family_table": _family_table(_records(heldout)),
        "variant_table": _variant_table(rows),
        "protocol": by_family[BASELINE],
        "matched": {name: by_family[name] for name in MATCHED_FAMILIES if name in by_family},
        "kept": _records(kept),
        "not_kept": _records(fitted[~fitted["kept"] & ~fitted["family"].isin(MATCHED_FAMILIES)]),
        "chosen": _records(chosen)[0] if len(chosen) else None,
        "lopo": _records(fitted[np.isfinite(fitted["lopo"])]),
        "ceiling": [
            {**by_family[f], **ceiling[f]}
            for f in dict.fromkeys([BASELINE, *kept["family"], *chosen["family"]])
            if f in ceiling
        ],
        "calibration": cal,
        "paired": rows,
        "paired_protocol": _records(paired[paired["variant"] == BASELINE])[0],
        "paired_matched": next(iter(_records(paired[paired["variant"] == MATCHED])), None),
        "supported": [r for r in rows if r["verdict"] == SUPPORTED],
        "not_supported": [r for r in rows if r["verdict"] == NOT_SUPPORTED],
        "sweeps": [{**x, **calibration.own_truths(cal, x["variants"])} for x in sweeps],
        "combinations": _combinations(variants),
        "unexplained": [
            f"{s} ({pose_label(p)})"
            for s, p in zip(unexplained["solver"], unexplained["pose"], strict=True)
        ],  # fmt: skip
        "solver_budgets": budgets,
        "budget_table": _budget_table(budgets),
        "cells_total": int(by_family[BASELINE]["cells"]),
        "alpha": alpha,
        "png": base64.b64encode(paths["png"].read_bytes()).decode("ascii"),
        "pdf": os.path.relpath(paths["pdf"], tex_dir),
    }
