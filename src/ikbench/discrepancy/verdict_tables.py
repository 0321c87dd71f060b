"""The stage's tables from its inputs: the held-out table of the budget families and its
per-cell table, and the paired table of the run variants (with rank checks per row).

:func:`heldout_tables` cuts the paper study's curves (families of
:mod:`~ikbench.discrepancy.heldout`) and takes the section's decisions on them
(:mod:`~ikbench.discrepancy.decisions`); :func:`fitted_families` is the same fit and
decisions on any table, which the calibration (:mod:`~ikbench.discrepancy.
calibration`) runs on tables of known truth. :func:`variant_tables` scores the run variants
(:mod:`~ikbench.discrepancy.paired`).
"""

from __future__ import annotations

import logging
from collections.abc import Mapping

import numpy as np
import pandas as pd

from ikbench.discrepancy import heldout, variants
from ikbench.discrepancy.budget import curve_cells
from ikbench.discrepancy.decisions import family_decisions
from ikbench.discrepancy.paired import MATCHED, paired_table
from ikbench.discrepancy.rank_checks import rank_checks
from ikbench.discrepancy.resampling import percentile_interval
from ikbench.paper.numbers import paper_summary
from ikbench.storage.atomic import write_csv
from ikbench.storage.parquet_read import read_parquet

__all__ = ["paper_targets", "paper_frame", "paper_times", "seconds_per_evaluation",
           "fitted_families", "heldout_tables", "stage_families", "band_table",
           "variant_tables", "run_heldout", "run_scores"]  # fmt: skip

log = logging.getLogger(__name__)


def paper_targets(poses) -> dict[tuple[str, str], dict[str, float]]:
    """(solver, pose) -> the paper's {mean, std, best} (Tables 8/10/12)."""
    out = {}
    for pose in poses:
        for row in paper_summary(pose).itertuples():
            out[(str(row.solver), str(pose))] = {"mean": float(row.mean), "std": float(row.std),
                                                 "best": float(row.best)}  # fmt: skip
    return out


def paper_frame(poses) -> pd.DataFrame:
    """paper_targets as rows solver, pose, mean, std, best."""
    return pd.DataFrame(
        [{"solver": s, "pose": p, **v} for (s, p), v in paper_targets(poses).items()]
    )


def paper_times(poses) -> dict[tuple[str, str], float]:
    """(solver, pose) -> the paper's mean time per run (s)."""
    return {(str(r.solver), str(p)): float(r.time_mean) for p in poses
            for r in paper_summary(p).itertuples()}  # fmt: skip


def seconds_per_evaluation(runs: pd.DataFrame) -> dict[str, float]:
    """Our median seconds per evaluation of each solver over its runs (all poses); {} when the
    runs have no finite times."""
    rate = runs["time_s"] / runs["evaluations"]
    ok = np.isfinite(rate) & (rate > 0)
    if not ok.any():
        return {}
    return {str(s): float(v) for s, v in rate[ok].groupby(runs.loc[ok, "solver"]).median().items()}


def fitted_families(prepared: Mapping, targets: Mapping, families, n_paper: int,
                    alpha: float) -> tuple[pd.DataFrame, dict[str, pd.DataFrame]]:  # fmt: skip
    """(summary, family -> cells) of every family fitted to one table ``targets``: the
    summary has one row per family (family, title, heldout.family_row against the
    baselines) with the section's decisions (decisions.family_decisions)."""
    fitted = {f.name: heldout.fit_family(f, prepared, targets, n_paper, alpha) for f in families}
    baselines = {name: fitted[name] for name in heldout.BASELINES if name in fitted}
    rows = [{"family": f.name, "title": f.title, **heldout.family_row(fitted[f.name], baselines,
                                                                       alpha)}
            for f in families]  # fmt: skip
    return family_decisions(pd.DataFrame.from_records(rows)), fitted


def heldout_tables(curves: pd.DataFrame, runs: pd.DataFrame, spec: Mapping
                   ) -> tuple[pd.DataFrame, pd.DataFrame, dict, list]:  # fmt: skip
    """(held-out table, cells, prepared cells, families) of the paper study's curves: every
    family fitted to the paper's Tables 8/10/12, with the rank checks of its cut runs.

    spec: best_of (the paper's runs per cell), alpha, zero_method, replicates, seed."""
    cells = curve_cells(curves)
    targets = paper_targets(sorted(curves["pose"].unique()))
    cells = {k: v for k, v in cells.items() if k in targets}
    prepared = heldout.prepare(cells, int(spec["replicates"]), int(spec["seed"]))
    families = stage_families(cells, runs)
    summary, fitted = fitted_families(prepared, targets, families, int(spec["best_of"]),
                                      float(spec["alpha"]))  # fmt: skip
    checks = [rank_checks(heldout.cut_runs(prepared, fitted[f.name]), float(spec["alpha"]),
                          spec["zero_method"]) for f in families]  # fmt: skip
    summary = pd.concat([summary, pd.DataFrame.from_records(checks)], axis=1)
    for table in fitted.values():
        table.attrs = {}
    return summary, pd.concat(fitted.values(), ignore_index=True), prepared, families


def stage_families(cells: Mapping, runs: pd.DataFrame) -> list:
    """The stage's families on these cells (heldout.budget_families at iteration resolution,
    with the paper's times and our seconds per evaluation)."""
    poses = sorted({p for _, p in cells})
    return heldout.budget_families(cells, paper_times(poses), seconds_per_evaluation(runs))


def band_table(prepared: Mapping, alpha: float) -> pd.DataFrame:
    """Per cell and iteration: evaluations, our mean and std with bootstrap percentile
    intervals at that fixed budget (the figure's bands)."""
    frames = []
    for (solver, pose), p in prepared.items():
        frame = {"solver": solver, "pose": pose, "evaluations": p.evaluations}
        for stat in ("mean", "std"):
            logs = getattr(p, f"log_{stat}")
            low, high = percentile_interval(logs, alpha)
            frame.update({stat: np.exp(logs[0]), f"{stat}_low": np.exp(low),
                          f"{stat}_high": np.exp(high)})  # fmt: skip
        frames.append(pd.DataFrame(frame))
    return pd.concat(frames, ignore_index=True)


def variant_tables(variants: Mapping[str, pd.DataFrame], spec: Mapping
                   ) -> tuple[pd.DataFrame, pd.DataFrame]:  # fmt: skip
    """(rows, cells) of the paired table (paired.paired_table), each row with the rank checks
    of its runs restricted to the common run indices (none for the mean-matched protocol)."""
    poses = sorted(variants["protocol"]["pose"].unique())
    alpha = float(spec["alpha"])
    rows, cells = paired_table(variants, paper_targets(poses), int(spec["replicates"]),
                               int(spec["seed"]), int(spec["best_of"]), alpha)  # fmt: skip
    n = int(rows["n"].min())
    checks = [rank_checks(variants[v][variants[v]["run"] < n], alpha, spec["zero_method"])
              if v in variants else {} for v in rows["variant"]]  # fmt: skip
    return pd.concat([rows, pd.DataFrame.from_records(checks)], axis=1), cells


def run_heldout(spec: Mapping, inputs: Mapping, outputs: Mapping) -> None:
    """Rule discrepancy_heldout: the budget families and the mean-matched protocol fitted on
    the paper study's curves (means only) and judged held out, their per-cell table, and the
    bootstrap bands of the figure. spec: ikbench.discrepancy.hypotheses.heldout_spec; inputs:
    curves, runs (the paper study's); outputs: heldout, cells, bands (CSV)."""
    curves = read_parquet(inputs["curves"], columns=["solver", "pose", "run", "best_f_pose",
                                                        "evaluations"])  # fmt: skip
    runs = read_parquet(inputs["runs"], columns=["solver", "pose", "run", "time_s",
                                                    "evaluations"])  # fmt: skip
    summary, cells, prepared, _ = heldout_tables(curves, runs, spec)
    write_csv(summary, outputs["heldout"])
    write_csv(cells, outputs["cells"])
    write_csv(band_table(prepared, float(spec["alpha"])), outputs["bands"])
    log.info("held-out table:\n%s", summary[["family", "k", "neg2ll", "aicc", "in_sample",
                                             "lopo", "heldout_std", "explained", "kept",
                                             "chosen"]])  # fmt: skip


def run_scores(spec: Mapping, inputs: Mapping, outputs: Mapping) -> None:
    """Rule discrepancy_score: the run variants of config key discrepancy.hypotheses scored
    beside the protocol on the same run indices, paired, with their per-cell table. spec:
    ikbench.discrepancy.hypotheses.stage_spec (``hypotheses``: their names in the order of
    inputs["hypotheses"], plus titles, where, sweeps, parts and combines keyed by name);
    inputs: runs (the paper study's), hypotheses (their run tables); outputs: scores, cells."""
    hypotheses = dict(zip(spec["hypotheses"], inputs["hypotheses"] or [], strict=True))
    paper_runs = read_parquet(inputs["runs"])
    by_variant = {"protocol": variants.baseline_runs(paper_runs)}
    for name, path in hypotheses.items():
        own = read_parquet(path, columns=variants.RUN_COLUMNS[1:])
        by_variant[name] = variants.hypothesis_runs(own, paper_runs, name)
    rows, cells = variant_tables(by_variant, spec)
    titles = {"protocol": "The protocol as printed",
              MATCHED: "The protocol rescaled to the paper's means (one factor per cell, fitted)",
              **spec.get("titles", {})}  # fmt: skip
    rows.insert(1, "title", rows["variant"].map(titles).fillna(rows["variant"]))
    for column, key in (("where", "where"), ("sweep", "sweeps")):
        rows[column] = rows["variant"].map(lambda v, key=key: spec.get(key, {}).get(v, ""))
    rows["parts"] = rows["variant"].map(lambda v: "; ".join(spec.get("parts", {}).get(v, [])))
    rows["combines"] = rows["variant"].map(
        lambda v: " + ".join(spec.get("combines", {}).get(v, []))
    )
    write_csv(rows, outputs["scores"])
    write_csv(cells, outputs["cells"])
    log.info("paired table:\n%s", rows[["variant", "n", "score", "delta", "delta_high",
                                        "delta_matched_high", "explained",
                                        "supported"]])  # fmt: skip
