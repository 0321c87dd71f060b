"""Variants with no free parameter (run as their own studies), scored on the same runs and paired.

Every row is scored on the same run indices per cell: those every variant has (the protocol's
1000 runs are restricted to the variants' 0 .. runs-1). Runs are resampled within a cell with
one set of bootstrap counts shared by all rows, so a row's difference to the protocol is paired
by run: a variant that changes no run has a difference of exactly 0 in every replicate.

A row's score is the mean over cells of (|ln mean ratio| + |ln std ratio|) / 2; nothing is
fitted, so every statistic is held out. A cell is explained when mean and std are inside our
widened intervals and the best is consistent (:mod:`~ikbench.discrepancy.cell_stats`).
A variant is *supported* when its paired score difference to the protocol has an interval
entirely below 0; otherwise it is "not supported at this setting" (one setting is no sweep).
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np
import pandas as pd

from ikbench.discrepancy.cell_stats import cell_statistics
from ikbench.discrepancy.resampling import bootstrap_counts, percentile_interval, replicate_moments

__all__ = ["BASELINE", "common_runs", "paired_table"]

BASELINE = "protocol"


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


def paired_table(
    variants: Mapping[str, pd.DataFrame],
    targets: Mapping[tuple[str, str], Mapping[str, float]],
    replicates: int,
    seed: int,
    n_paper: int,
    alpha: float,
) -> tuple[pd.DataFrame, pd.DataFrame]:
    """(rows, cells) of every variant (``variants`` must hold BASELINE): rows with n (runs per
    cell), score and its interval, delta (score - the protocol's, paired) and its interval,
    explained / std_explained / best_consistent / mean_inside counts, supported; cells with the
    cell_statistics of each variant and cell."""
    if BASELINE not in variants:
        raise ValueError(f"paired_table needs the baseline variant {BASELINE!r}")
    runs = {k: r for k, r in common_runs(variants).items() if k in targets}
    streams = np.random.SeedSequence(seed).spawn(len(runs))
    scores = {name: 0.0 for name in variants}
    cells = []
    for stream, (key, indices) in zip(streams, runs.items(), strict=True):
        counts = bootstrap_counts(np.random.default_rng(stream), replicates, len(indices))
        target = targets[key]
        for name, frame in variants.items():
            column = _column(frame, key, indices)
            mean, std = replicate_moments(counts, column[:, None])
            tiny = np.finfo(np.float64).tiny
            log_mean = np.log(np.maximum(mean[:, 0], tiny))
            log_std = np.log(np.maximum(std[:, 0], tiny))
            stats = cell_statistics(log_mean, log_mean, log_std, log_std, column, target,
                                    n_paper, alpha)  # fmt: skip
            cells.append({"variant": name, "solver": key[0], "pose": key[1], "n": len(indices),
                          **stats})  # fmt: skip
            scores[name] = scores[name] + 0.5 * (
                np.abs(log_mean - np.log(target["mean"])) + np.abs(log_std - np.log(target["std"]))
            )
    cells = pd.DataFrame.from_records(cells)
    rows = []
    for name in variants:
        replicate = scores[name] / len(runs)
        delta = replicate - scores[BASELINE] / len(runs)
        low, high = percentile_interval(replicate, alpha)
        d_low, d_high = percentile_interval(delta, alpha)
        mine = cells[cells["variant"] == name]
        rows.append({"variant": name, "n": int(mine["n"].min()), "score": float(replicate[0]),
                     "score_low": float(low), "score_high": float(high),
                     "delta": float(delta[0]), "delta_low": float(d_low),
                     "delta_high": float(d_high),
                     **{c: int(mine[c].sum()) for c in ("explained", "mean_inside",
                                                        "std_explained", "best_consistent")},
                     "cells": len(mine),
                     "supported": bool(name != BASELINE and d_high < 0)})  # fmt: skip
    return pd.DataFrame.from_records(rows), cells
