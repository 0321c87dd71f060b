"""Variants with no free parameter (run as their own studies), scored on the same runs and paired.

Every row is scored on the same run indices per cell: those every variant has (the protocol's
1000 runs are restricted to the variants' 0 .. runs-1). Runs are resampled within a cell with
one set of bootstrap counts shared by all rows, so a row's difference to the protocol is paired
by run: a variant that changes no run has a difference of exactly 0 in every replicate.

A row's score is the stage's one criterion, the held-out std score: the mean over cells of
|ln(our std / the paper's std)| (the budget families of
:mod:`~ikbench.discrepancy.heldout` are scored the same way). Nothing of a variant is
fitted, so its mean is held out too: its mean score (mean |ln mean ratio|) is reported beside
it. Besides the protocol, every variant is compared with the *mean-matched protocol*: the
protocol's runs of each cell rescaled by the paper's mean / our mean (refitted in every
replicate), the obvious alternative that matches every mean and keeps our shape. A cell is
explained when its std is inside our widened interval and its best passes the two-sided tail
test (:mod:`~ikbench.discrepancy.cell_stats`). A variant is *supported* when its
paired score difference to the protocol and to the mean-matched protocol both have intervals
entirely below 0; otherwise it is "not supported at this setting" (one setting is no sweep).
"""

from __future__ import annotations

import math
from collections.abc import Mapping

import numpy as np
import pandas as pd

from ikbench.discrepancy.cell_stats import cell_statistics
from ikbench.discrepancy.resampling import bootstrap_counts, percentile_interval, replicate_moments
from ikbench.discrepancy.tail import fit_tail

__all__ = ["BASELINE", "MATCHED", "common_runs", "paired_table"]

BASELINE = "protocol"
MATCHED = "protocol_matched"


def common_runs(variants: Mapping[str, pd.DataFrame]) -> dict[tuple[str, str], np.ndarray]:
    """Per (solver, pose) of the baseline: the sorted run indices every variant has there."""
    cells = {}
    for (solver, pose), rows in variants[BASELINE].groupby(["solver", "pose"], sort=True):
        runs = set(rows["run"])
        for frame in variants.values():
            runs &= set(frame.loc[(frame["solver"] == solver) & (frame["pose"] == pose), "run"])
        if len(runs) < 2:
            raise ValueError(f"paired_table: fewer than 2 common runs in cell {solver}/{pose}")
        cells[(str(solver), str(pose))] = np.array(sorted(runs))
    return cells


def _column(frame: pd.DataFrame, key, runs: np.ndarray) -> np.ndarray:
    rows = frame[(frame["solver"] == key[0]) & (frame["pose"] == key[1])]
    return rows.set_index("run").loc[runs, "f_pose"].to_numpy(dtype=np.float64)


def _interval(replicates: np.ndarray, alpha: float, name: str) -> dict:
    low, high = percentile_interval(replicates, alpha)
    return {name: float(replicates[0]), f"{name}_low": float(low), f"{name}_high": float(high)}


def paired_table(
    variants: Mapping[str, pd.DataFrame],
    targets: Mapping[tuple[str, str], Mapping[str, float]],
    replicates: int,
    seed: int,
    n_paper: int,
    alpha: float,
    tails: dict | None = None,
) -> tuple[pd.DataFrame, pd.DataFrame]:
    """(rows, cells) of every variant (``variants`` must hold BASELINE) and of MATCHED: rows
    with n (runs per cell), score (std) and its interval, delta (score - the protocol's,
    paired) and delta_matched (- the mean-matched protocol's) with intervals, mean_score and
    delta_mean (to the protocol) with intervals, explained / std_explained / best_consistent /
    mean_inside / best_below_all counts, supported; cells with the cell_statistics of each
    variant and cell. ``tails``: a memo of lower-tail fits by (variant, solver, pose), for
    callers that score the same runs against many tables."""
    if BASELINE not in variants:
        raise ValueError(f"paired_table needs the baseline variant {BASELINE!r}")
    tails = {} if tails is None else tails
    runs = {k: r for k, r in common_runs(variants).items() if k in targets}
    streams = np.random.SeedSequence(seed).spawn(len(runs))
    names = [*variants, MATCHED]
    std_scores = {name: 0.0 for name in names}
    mean_scores = {name: 0.0 for name in names}
    cells = []
    tiny = np.finfo(np.float64).tiny
    for stream, (key, indices) in zip(streams, runs.items(), strict=True):
        counts = bootstrap_counts(np.random.default_rng(stream), replicates, len(indices))
        target = targets[key]
        target_mean, target_std = math.log(target["mean"]), math.log(target["std"])
        for name in names:
            frame = variants[BASELINE if name == MATCHED else name]
            column = _column(frame, key, indices)
            mean, std = replicate_moments(counts, column[:, None])
            log_mean = np.log(np.maximum(mean[:, 0], tiny))
            log_std = np.log(np.maximum(std[:, 0], tiny))
            memo = (BASELINE if name == MATCHED else name, *key)
            if memo not in tails:
                tails[memo] = fit_tail(column)
            tail, shift = tails[memo], np.zeros_like(log_mean)
            if name == MATCHED:  # every replicate rescaled to the paper's mean
                shift = target_mean - log_mean
                column = column * math.exp(shift[0])
                tail = tail.scaled(shift[0])
            log_mean, log_std = log_mean + shift, log_std + shift
            stats = cell_statistics(log_mean, log_mean, log_std, log_std, column, tail, target,
                                    n_paper, alpha)  # fmt: skip
            cells.append({"variant": name, "solver": key[0], "pose": key[1], "n": len(indices),
                          **stats})  # fmt: skip
            std_scores[name] = std_scores[name] + np.abs(log_std - target_std)
            mean_scores[name] = mean_scores[name] + np.abs(log_mean - target_mean)
    cells = pd.DataFrame.from_records(cells)
    rows = []
    for name in names:
        score, mean_score = std_scores[name] / len(runs), mean_scores[name] / len(runs)
        mine = cells[cells["variant"] == name]
        row = {"variant": name, "n": int(mine["n"].min()), **_interval(score, alpha, "score"),
               **_interval(score - std_scores[BASELINE] / len(runs), alpha, "delta"),
               **_interval(score - std_scores[MATCHED] / len(runs), alpha, "delta_matched"),
               **_interval(mean_score, alpha, "mean_score"),
               **_interval(mean_score - mean_scores[BASELINE] / len(runs), alpha, "delta_mean"),
               **{c: int(mine[c].sum()) for c in ("explained", "mean_inside", "std_explained",
                                                  "best_consistent", "best_below_all")},
               "cells": len(mine)}  # fmt: skip
        row["supported"] = bool(name not in (BASELINE, MATCHED) and row["delta_high"] < 0
                                and row["delta_matched_high"] < 0)  # fmt: skip
        rows.append(row)
    return pd.DataFrame.from_records(rows), cells
