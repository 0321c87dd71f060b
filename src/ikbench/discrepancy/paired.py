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
from dataclasses import dataclass

import numpy as np
import pandas as pd

from ikbench.discrepancy.cell_stats import cell_statistics
from ikbench.discrepancy.resampling import bootstrap_counts, percentile_interval, replicate_moments
from ikbench.discrepancy.tail import Tail, fit_tail

__all__ = ["BASELINE", "MATCHED", "PairedCell", "resample_variants", "paired_table",
           "score_variants"]  # fmt: skip

BASELINE = "protocol"
MATCHED = "protocol_matched"


def _by_cell(frame: pd.DataFrame) -> dict[tuple[str, str], pd.Series]:
    """(solver, pose) -> the cell's f_pose indexed by run."""
    return {(str(s), str(p)): rows.set_index("run")["f_pose"]
            for (s, p), rows in frame.groupby(["solver", "pose"], sort=True)}  # fmt: skip


def _common_runs(cells: Mapping[str, Mapping]) -> dict[tuple[str, str], np.ndarray]:
    """Per (solver, pose) of the baseline: the sorted run indices every variant has there
    (``cells``: variant -> :func:`_by_cell` of its runs)."""
    out = {}
    for key, column in cells[BASELINE].items():
        runs = set(column.index)
        for own in cells.values():
            runs &= set(own[key].index) if key in own else set()
        if len(runs) < 2:
            raise ValueError(f"paired_table: fewer than 2 common runs in cell {key[0]}/{key[1]}")
        out[key] = np.array(sorted(runs))
    return out


@dataclass(frozen=True)
class PairedCell:
    """One cell's runs of every variant on the common run indices, resampled with one set of
    bootstrap counts: columns (variant -> f_pose (n,)), log_mean and log_std (variant -> ln
    mean / ln std of every replicate (B,), row 0 the sample) and tails (variant -> the
    lower-tail model of its column). Nothing here depends on the paper's table."""

    columns: dict[str, np.ndarray]
    log_mean: dict[str, np.ndarray]
    log_std: dict[str, np.ndarray]
    tails: dict[str, Tail]

    @property
    def n(self) -> int:
        return len(next(iter(self.columns.values())))


def resample_variants(variants: Mapping[str, pd.DataFrame], keys, replicates: int,
                      seed: int) -> dict[tuple[str, str], PairedCell]:  # fmt: skip
    """The PairedCell of every cell of ``keys`` (``variants`` must hold BASELINE): one
    independent stream of counts per cell (from seed, in sorted cell order)."""
    if BASELINE not in variants:
        raise ValueError(f"paired_table needs the baseline variant {BASELINE!r}")
    by_cell = {name: _by_cell(frame) for name, frame in variants.items()}
    keys = set(keys)
    runs = {k: r for k, r in _common_runs(by_cell).items() if k in keys}
    streams = np.random.SeedSequence(seed).spawn(len(runs))
    tiny = np.finfo(np.float64).tiny
    out = {}
    for stream, (key, indices) in zip(streams, runs.items(), strict=True):
        counts = bootstrap_counts(np.random.default_rng(stream), replicates, len(indices))
        columns, log_mean, log_std, tails = {}, {}, {}, {}
        for name, cells in by_cell.items():
            column = cells[key].loc[indices].to_numpy(dtype=np.float64)
            mean, std = replicate_moments(counts, column[:, None])
            columns[name], tails[name] = column, fit_tail(column)
            log_mean[name] = np.log(np.maximum(mean[:, 0], tiny))
            log_std[name] = np.log(np.maximum(std[:, 0], tiny))
        out[key] = PairedCell(columns, log_mean, log_std, tails)
    return out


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
) -> tuple[pd.DataFrame, pd.DataFrame]:
    """:func:`score_variants` of :func:`resample_variants` on the cells of ``targets``."""
    return score_variants(resample_variants(variants, targets, replicates, seed), targets,
                          n_paper, alpha)  # fmt: skip


def score_variants(
    resampled: Mapping[tuple[str, str], PairedCell],
    targets: Mapping[tuple[str, str], Mapping[str, float]],
    n_paper: int,
    alpha: float,
) -> tuple[pd.DataFrame, pd.DataFrame]:
    """(rows, cells) of every variant of ``resampled`` (from :func:`resample_variants`) and of
    MATCHED against the paper's table ``targets``: rows with n (runs per cell), score (std)
    and its interval, delta (score - the protocol's, paired) and delta_matched (- the
    mean-matched protocol's) with intervals, mean_score and delta_mean (to the protocol) with
    intervals, explained / std_explained / best_consistent / mean_inside / best_below_all
    counts, supported; cells with the cell_statistics of each variant and cell. Callers that
    judge the same runs against many tables resample once and score each table."""
    names = [*next(iter(resampled.values())).columns, MATCHED]
    std_scores = {name: 0.0 for name in names}
    mean_scores = {name: 0.0 for name in names}
    cells = []
    for key, cell in resampled.items():
        target = targets[key]
        target_mean, target_std = math.log(target["mean"]), math.log(target["std"])
        for name in names:
            own = BASELINE if name == MATCHED else name
            column, tail = cell.columns[own], cell.tails[own]
            log_mean, log_std = cell.log_mean[own], cell.log_std[own]
            if name == MATCHED:  # every replicate rescaled to the paper's mean
                shift = target_mean - log_mean
                column, tail = column * math.exp(shift[0]), tail.scaled(shift[0])
                log_mean, log_std = log_mean + shift, log_std + shift
            stats = cell_statistics(log_mean, log_mean, log_std, log_std, column, tail, target,
                                    n_paper, alpha)  # fmt: skip
            cells.append({"variant": name, "solver": key[0], "pose": key[1], "n": cell.n,
                          **stats})  # fmt: skip
            std_scores[name] = std_scores[name] + np.abs(log_std - target_std)
            mean_scores[name] = mean_scores[name] + np.abs(log_mean - target_mean)
    cells, rows, m = pd.DataFrame.from_records(cells), [], len(resampled)
    for name in names:
        score, mean_score = std_scores[name] / m, mean_scores[name] / m
        mine = cells[cells["variant"] == name]
        row = {"variant": name, "n": int(mine["n"].min()), **_interval(score, alpha, "score"),
               **_interval(score - std_scores[BASELINE] / m, alpha, "delta"),
               **_interval(score - std_scores[MATCHED] / m, alpha, "delta_matched"),
               **_interval(mean_score, alpha, "mean_score"),
               **_interval(mean_score - mean_scores[BASELINE] / m, alpha, "delta_mean"),
               **{c: int(mine[c].sum()) for c in ("explained", "mean_inside", "std_explained",
                                                  "best_consistent", "best_below_all")},
               "cells": len(mine)}  # fmt: skip
        row["supported"] = bool(name not in (BASELINE, MATCHED) and row["delta_high"] < 0
                                and row["delta_matched_high"] < 0)  # fmt: skip
        rows.append(row)
    return pd.DataFrame.from_records(rows), cells
