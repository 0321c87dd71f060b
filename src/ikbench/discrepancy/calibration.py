"""Known-truth calibration: every decision of "Why the numbers differ" run on tables whose truth
is known, giving its true- and false-positive rates with intervals.

The tables (:mod:`~ikbench.discrepancy.truths`) summarise held-aside runs of our own
protocol (another seed, the paper's n) as the paper prints them, under a planted mechanism.
Each is handed to exactly the code that judges the paper's real table (fits, held-out
statistics and :mod:`~ikbench.discrepancy.decisions`; our side is the same prepared
runs and bootstrap replicates as the section's), and every decision becomes a *trial*:

* per cell and family: ``explained``, ``std_explained``, ``best_consistent``, and
  ``ceiling_consistent`` (best consistent on the cells whose printed best lies below all our
  runs, the ceiling of a test without a tail model: the tail test's own rates); the truth is
  *right* for a family that contains it (:data:`CONTAINS`: a budget family contains the
  protocol and every smaller budget family; the mean-matched baselines contain the protocol
  and the rescaled runs) and *wrong* where no parameter of the family can produce it (another
  solver's runs, a stop rule, a rescaling for a budget family, a cut for a rescaling); a truth
  of a larger budget family is neither and is not counted;
* per family: ``kept`` and ``lopo_better`` (right: a contained truth other than the protocol;
  wrong: a wrong truth or the protocol) and ``chosen`` (the lowest AICc; right: the truth was
  planted in that family (rescaled runs in ``matched_solver``), wrong otherwise);
* per run variant: ``supported`` (right: the table replays that variant's own stop rule;
  wrong: the table is the protocol as printed, or replays a stop rule while the variant
  changes another part of the protocol; a variant changing the same part at another setting
  is not counted).

The true-positive rate of a decision is its share of positive trials among right ones, the
false-positive rate among wrong ones, each with its exact (Clopper-Pearson) interval
(:func:`exact_interval`). The trials are not independent (tables share the held-aside
runs, cells share our runs), so the intervals are narrower than the truth; a decision
*separates* only when its false-positive interval lies entirely below its true-positive one.
"""

from __future__ import annotations

import logging
from collections.abc import Mapping, Sequence

import numpy as np
import pandas as pd
from scipy import stats as sps

from ikbench.discrepancy import heldout, variants
from ikbench.discrepancy.budget import curve_cells, last_iterations
from ikbench.discrepancy.paired import BASELINE, MATCHED, resample_variants, score_variants
from ikbench.discrepancy.truths import Truth, known_truths
from ikbench.discrepancy.verdict_tables import (
    fitted_families,
    paper_targets,
    paper_times,
    seconds_per_evaluation,
    stage_families,
)
from ikbench.storage.atomic import write_csv
from ikbench.storage.parquet_read import read_parquet

__all__ = ["CONTAINS", "CELL_DECISIONS", "CEILING_DECISION", "FAMILY_DECISIONS",
           "truth_class", "family_trials", "variant_trials", "exact_interval", "rates",
           "cell_rates", "choices", "run"]  # fmt: skip

log = logging.getLogger(__name__)

CONTAINS = {
    "protocol": {"protocol"},
    "common": {"protocol", "common"},
    "per_solver": {"protocol", "common", "per_solver"},
    "per_cell": {"protocol", "common", "per_solver", "per_cell", "paper_times"},
    "paper_times": {"protocol", "paper_times"},
    "matched_solver": {"protocol", "rescaled"},
    "matched_cell": {"protocol", "rescaled"},
}
# the family a kind of truth was planted in (for "chosen")
PLANTED_IN = {**{k: k for k in ("protocol", "common", "per_solver", "per_cell", "paper_times")},
              "rescaled": "matched_solver"}  # fmt: skip
BUDGET_KINDS = frozenset({"common", "per_solver", "per_cell", "paper_times"})
SCALE_FAMILIES = frozenset({"matched_solver", "matched_cell"})
CELL_DECISIONS = ("explained", "std_explained", "best_consistent")  # every cell
CEILING_DECISION = "ceiling_consistent"  # best consistent, where it lies below all our runs
TRIAL_COLUMNS = ["truth", "kind", "family", "solver", "pose", "decision", "truth_class",
                 "positive"]  # fmt: skip
FAMILY_DECISIONS = ("kept", "lopo_better", "chosen")


def truth_class(kind: str, family: str) -> str | None:
    """The class of a truth of ``kind`` judged by ``family``: "right", "wrong" or None (not
    counted; module docstring)."""
    if kind in CONTAINS[family]:
        return "right"
    if kind in ("wrong solver", "stop rule"):
        return "wrong"
    if (family in SCALE_FAMILIES) == (kind in BUDGET_KINDS):  # a cut for a rescaling, or back
        return "wrong"
    return None


def _family_class(kind: str, family: str) -> str | None:
    """The class of a family-level decision (kept, lopo_better): the protocol is wrong."""
    if kind == "protocol":
        return "wrong"
    return truth_class(kind, family)


def _cell_trials(base: dict, cells: pd.DataFrame) -> list[dict]:
    """The cell decisions' trials of one family on one truth (``base``: its columns)."""
    ceiling = cells[cells["best_below_all"].astype(bool)]
    sets = [(d, cells, d) for d in CELL_DECISIONS]
    sets.append((CEILING_DECISION, ceiling, "best_consistent"))
    return [{**base, "solver": s, "pose": p, "decision": decision, "positive": bool(v)}
            for decision, mine, column in sets
            for s, p, v in zip(mine["solver"], mine["pose"], mine[column],
                               strict=True)]  # fmt: skip


def family_trials(truths: Sequence[Truth], prepared: Mapping, families, n_paper: int,
                  alpha: float) -> pd.DataFrame:  # fmt: skip
    """One row per trial of the cell and family decisions on every truth: truth, kind,
    family, solver, pose (empty for a family decision), decision, truth_class, positive."""
    rows = []
    for truth in truths:
        targets = {k: v for k, v in truth.table.items() if k in prepared}
        summary, fitted = fitted_families(prepared, targets, families, n_paper, alpha)
        base = {"truth": truth.name, "kind": truth.kind}
        for family in families:
            cells = fitted[family.name]
            cls = truth_class(truth.kind, family.name)
            if cls is not None:
                rows += _cell_trials({**base, "family": family.name, "truth_class": cls}, cells)
            row = summary.loc[summary["family"] == family.name].iloc[0]
            cls = _family_class(truth.kind, family.name)
            for decision in ("kept", "lopo_better"):
                if cls is None or row["k"] == 0 or (decision == "lopo_better"
                                                    and not np.isfinite(row["lopo"])):  # fmt: skip
                    continue
                rows.append({**base, "family": family.name, "solver": "", "pose": "",
                             "decision": decision, "truth_class": cls,
                             "positive": bool(row[decision])})  # fmt: skip
            rows.append({**base, "family": family.name, "solver": "", "pose": "",
                         "decision": "chosen",
                         "truth_class": ("right" if PLANTED_IN.get(truth.kind) == family.name
                                         else "wrong"),
                         "positive": bool(row["chosen"])})  # fmt: skip
    return pd.DataFrame.from_records(rows)


def variant_trials(truths: Sequence[Truth], variants: Mapping[str, pd.DataFrame],
                   parts: Mapping[str, Sequence[str]], replicates: int, seed: int,
                   n_paper: int, alpha: float) -> pd.DataFrame:  # fmt: skip
    """The trials of "supported" (module docstring) on the protocol and stop-rule truths:
    variants (the paired table's inputs), parts (variant -> the parts of the protocol it
    changes). Same columns as :func:`family_trials` (family = the variant)."""
    rows, resampled = [], {}  # the same runs judged against every table: resampled once
    for truth in truths:
        if truth.kind not in ("protocol", "stop rule"):
            continue
        keys = tuple(sorted(truth.table))
        if keys not in resampled:
            resampled[keys] = resample_variants(variants, keys, replicates, seed)
        table, _ = score_variants(resampled[keys], truth.table, n_paper, alpha)
        truth_parts = set(parts.get(truth.variant, ())) if truth.variant else set()
        for row in table.itertuples(index=False):
            if row.variant in (BASELINE, MATCHED):
                continue
            if truth.variant == row.variant:
                cls = "right"
            elif truth.kind == "protocol" or not set(parts.get(row.variant, ())) & truth_parts:
                cls = "wrong"
            else:
                continue
            rows.append({"truth": truth.name, "kind": truth.kind, "family": row.variant,
                         "solver": "", "pose": "", "decision": "supported",
                         "truth_class": cls, "positive": bool(row.supported)})  # fmt: skip
    return pd.DataFrame.from_records(rows, columns=TRIAL_COLUMNS)


def exact_interval(positive, trials, alpha: float) -> tuple[np.ndarray, np.ndarray]:
    """The exact (Clopper-Pearson) interval of level 1 - alpha of positive / trials (arrays):
    the Beta quantiles ``scipy.stats.binomtest(...).proportion_ci(method="exact")`` solves for,
    taken from ``scipy.stats.beta`` in one vectorised call (binomtest costs ~10 ms a count)."""
    k, n = np.asarray(positive, dtype=np.float64), np.asarray(trials, dtype=np.float64)
    with np.errstate(invalid="ignore", divide="ignore"):
        low = np.where(k > 0, sps.beta.ppf(alpha / 2, k, n - k + 1), 0.0)
        high = np.where(k < n, sps.beta.ppf(1 - alpha / 2, k + 1, n - k), 1.0)
    empty = n == 0
    return np.where(empty, np.nan, low), np.where(empty, np.nan, high)


def _rates(trials: pd.DataFrame, by: list[str], alpha: float) -> pd.DataFrame:
    keys = trials[by].drop_duplicates().reset_index(drop=True)
    out = keys.copy()
    for cls, prefix in (("right", "tp"), ("wrong", "fp")):
        mine = trials[trials["truth_class"] == cls].groupby(by, sort=False)["positive"]
        counts = keys.merge(mine.agg(["sum", "size"]).reset_index(), on=by, how="left")
        positive = counts["sum"].fillna(0).astype(int).to_numpy()
        n = counts["size"].fillna(0).astype(int).to_numpy()
        low, high = exact_interval(positive, n, alpha)
        with np.errstate(invalid="ignore", divide="ignore"):
            rate = np.where(n > 0, positive / np.maximum(n, 1), np.nan)
        out[f"{prefix}_trials"], out[prefix] = n, positive
        out[f"{prefix}_rate"], out[f"{prefix}_low"], out[f"{prefix}_high"] = rate, low, high
    out["separates"] = out["fp_high"] < out["tp_low"]
    return out


def rates(trials: pd.DataFrame, alpha: float) -> pd.DataFrame:
    """Per decision and family (or variant): tp_trials, tp, tp_rate, tp_low, tp_high (the
    right trials and their positives), the same for fp (wrong trials), and separates (the
    false-positive interval entirely below the true-positive one)."""
    return _rates(trials, ["decision", "family"], alpha)


def cell_rates(trials: pd.DataFrame, alpha: float) -> pd.DataFrame:
    """rates() of the cell decisions per family and cell (solver, pose)."""
    cells = trials[trials["decision"].isin((*CELL_DECISIONS, CEILING_DECISION))]
    return _rates(cells, ["decision", "family", "solver", "pose"], alpha)


def choices(trials: pd.DataFrame) -> pd.DataFrame:
    """The criterion's choice on every truth: truth, kind, chosen family."""
    chosen = trials[(trials["decision"] == "chosen") & trials["positive"]]
    out = chosen[["truth", "kind", "family"]].rename(columns={"family": "chosen"})
    return out.reset_index(drop=True)


CURVE_COLUMNS = ["solver", "pose", "run", "best_f_pose", "best_fitness", "evaluations"]


def run(spec: Mapping, inputs: Mapping, outputs: Mapping) -> None:
    """Rule discrepancy_calibration: every decision of the stage run on tables of known truth
    (held-aside runs of the protocol), with its true- and false-positive rates. spec:
    ikbench.discrepancy.heldaside.calibration_spec; inputs: curves, runs (the paper study's),
    heldaside (the held-aside runs' curves), hypotheses (their run tables, in the order of
    spec["hypotheses"]); outputs: rates, cells, trials, truths (CSV)."""
    alpha, n_paper = float(spec["alpha"]), int(spec["best_of"])
    replicates, seed = int(spec["replicates"]), int(spec["seed"])
    curves = read_parquet(inputs["curves"], columns=CURVE_COLUMNS[:4] + ["evaluations"])
    runs = read_parquet(inputs["runs"])
    ours = curve_cells(curves)
    poses = sorted({p for _, p in ours})
    ours = {k: v for k, v in ours.items() if k in paper_targets(poses)}
    prepared = heldout.prepare(ours, replicates, seed)  # the section's replicates
    families = stage_families(ours, runs)
    aside = read_parquet(inputs["heldaside"], columns=CURVE_COLUMNS)
    cells = {k: v for k, v in curve_cells(aside).items() if k in ours}
    fitness = {k: v[0] for k, v in curve_cells(aside, "best_fitness").items()}
    speed = seconds_per_evaluation(runs)
    times = paper_times(poses)
    speeds = {k: times[k] / speed[k[0]] for k in cells} if speed else None
    truths = known_truths(cells, fitness, last_iterations(aside), spec, speeds)
    log.info("%d known-truth tables: %s", len(truths),
             pd.Series([t.kind for t in truths]).value_counts().to_dict())  # fmt: skip
    trials = family_trials(truths, prepared, families, n_paper, alpha)
    by_variant = {"protocol": variants.baseline_runs(runs)}
    for name, path in zip(spec["hypotheses"], inputs["hypotheses"], strict=True):
        own = read_parquet(path, columns=variants.RUN_COLUMNS[1:])
        by_variant[name] = variants.hypothesis_runs(own, runs, name)
    supported = variant_trials(truths, by_variant, spec["parts"], replicates, seed,
                                           n_paper, alpha)  # fmt: skip
    trials = pd.concat([trials, supported], ignore_index=True)
    table = rates(trials, alpha)
    write_csv(table, outputs["rates"])
    write_csv(cell_rates(trials, alpha), outputs["cells"])
    write_csv(trials, outputs["trials"])
    held = min(v[0].shape[0] for v in cells.values())
    write_csv(pd.DataFrame([{"truth": t.name, "kind": t.kind, "variant": t.variant or "",
                             "runs": held} for t in truths]), outputs["truths"])  # fmt: skip
    log.info("calibration:\n%s", table[["decision", "family", "tp", "tp_trials", "fp",
                                        "fp_trials", "separates"]].to_string())  # fmt: skip
