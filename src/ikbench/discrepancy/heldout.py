"""Effective-budget models fitted on the means and judged on what they were not fitted to.

A *family* cuts our best-so-far curves at one budget per group of cells: ``protocol`` (no cut,
k = 0), ``common`` (one budget, k = 1), ``per_solver`` (k = 5), ``per_cell`` (k = 15) and
``paper_times`` (budget = phi x the paper's seconds per run / our seconds per evaluation, one
machine-speed factor phi shared by all solvers, k = 1). Each group's budget is chosen on the
**means only**, by the weighted least squares of the log-ratios

    chi2 = sum_c (ln mean_c(budget) - ln paper_mean_c)^2 / v_c,
    v_c = cv_c^2 (1 / n_ours + 1 / n_paper) + (half unit / paper_mean_c)^2 / 3

(cv_c = the paper's std / mean: the sampling variance of ln mean at both run counts, plus the
variance of its printed rounding), which is a Gaussian log-likelihood, so AIC = chi2 + 2k and
BIC = chi2 + k ln(cells) compare the families (free parameters pay).

Held out, never used in the fit: the std (our interval, widened by the paper's sampling error
at its n and its rounding, must hold the paper's value), the best (posterior probability that
the minimum of n_paper of our runs is at least the paper's best, inside [alpha/2, 1 - alpha/2];
:mod:`~ikbench.discrepancy.order_stats`), the means at a pose left out of the fit
(leave-one-pose-out, for families whose groups span poses), and the rank statistics of
:mod:`~ikbench.discrepancy.rank_checks`. Intervals come from B bootstrap replicates
of the runs within each cell with the budgets refitted in every replicate
(:mod:`~ikbench.discrepancy.resampling`); replicate 0 is the sample itself.

Shapes: a cell is (values (n, T + 1), evaluations (T + 1,)) as in
:func:`ikbench.discrepancy.budget.padded_curves`; budgets are evaluation counts.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping
from dataclasses import dataclass

import numpy as np
import pandas as pd

from ikbench.discrepancy.cell_stats import HALF_UNIT, cell_statistics
from ikbench.discrepancy.resampling import bootstrap_counts, percentile_interval, replicate_moments

__all__ = [
    "HALF_UNIT",
    "Key",
    "Family",
    "Prepared",
    "prepare",
    "budget_grid",
    "budget_families",
    "iteration_at",
    "fit_family",
    "cut_runs",
    "family_row",
]

Key = tuple[str, str]


@dataclass(frozen=True)
class Family:
    """A budget model: ``group(key)`` names the group a cell's budget is shared in;
    ``candidates(key)`` are the budgets (evaluations, (J,)) the group chooses among, index j the
    same parameter value in every cell of a group. k = free parameters (groups with J > 1)."""

    name: str
    title: str
    group: Callable[[Key], str]
    candidates: Callable[[Key], np.ndarray]

    def k(self, keys) -> int:
        groups = {self.group(key) for key in keys}
        return 0 if len(self.candidates(next(iter(keys)))) == 1 else len(groups)


@dataclass(frozen=True)
class Prepared:
    """One cell with its bootstrap replicates: values (n, T + 1), evaluations (T + 1,), and the
    ln mean / ln std of every replicate (B, T + 1) (row 0 = the sample)."""

    values: np.ndarray
    evaluations: np.ndarray
    log_mean: np.ndarray
    log_std: np.ndarray

    @property
    def n(self) -> int:
        return self.values.shape[0]


def prepare(cells: Mapping[Key, tuple[np.ndarray, np.ndarray]], replicates: int,
            seed: int) -> dict[Key, Prepared]:  # fmt: skip
    """Bootstrap every cell with its own counts (an independent stream per cell, from seed)."""
    streams = np.random.SeedSequence(seed).spawn(len(cells))
    out = {}
    for stream, (key, (values, evaluations)) in zip(streams, sorted(cells.items()), strict=True):
        counts = bootstrap_counts(np.random.default_rng(stream), replicates, values.shape[0])
        mean, std = replicate_moments(counts, values)
        tiny = np.finfo(np.float64).tiny
        out[key] = Prepared(values, evaluations, np.log(np.maximum(mean, tiny)),
                            np.log(np.maximum(std, tiny)))  # fmt: skip
    return out


def iteration_at(evaluations: np.ndarray, budgets) -> np.ndarray:
    """Index of the last iteration whose evaluation count is <= each budget (0 below it)."""
    index = np.searchsorted(evaluations, np.asarray(budgets, dtype=np.float64), side="right") - 1
    return np.clip(index, 0, len(evaluations) - 1)


def budget_grid(cells: Mapping, points: int) -> np.ndarray:
    """``points`` log-spaced evaluation budgets from the smallest first count to the largest
    final count of the cells (both included)."""
    low = min(float(e[0]) for _, e in cells.values())
    high = max(float(e[-1]) for _, e in cells.values())
    return np.geomspace(max(low, 1.0), high, points)


def budget_families(
    cells: Mapping,
    grid: np.ndarray,
    paper_times: Mapping[Key, float] | None = None,
    seconds_per_evaluation: Mapping[str, float] | None = None,
) -> list[Family]:
    """The families of the module docstring; ``paper_times`` needs both timing mappings."""
    full = np.array([np.inf])
    families = [
        Family("protocol", "The protocol as printed (no cut)", lambda k: "all", lambda k: full),
        Family("common", "One budget for all solvers", lambda k: "all", lambda k: grid),
        Family("per_solver", "One budget per solver", lambda k: k[0], lambda k: grid),
        Family(
            "per_cell", "One budget per solver and pose", lambda k: f"{k[0]}/{k[1]}", lambda k: grid
        ),  # fmt: skip
    ]
    if paper_times and seconds_per_evaluation:
        rate = {key: paper_times[key] / seconds_per_evaluation[key[0]] for key in cells}
        phis = np.geomspace(grid[0] / max(rate.values()), grid[-1] / min(rate.values()), len(grid))
        families.append(Family(
            "paper_times", "Budget from the paper's run times (one machine-speed factor)",
            lambda k: "all", lambda k: phis * rate[k]))  # fmt: skip
    return families


def _variance(target: Mapping[str, float], n_ours: int, n_paper: int) -> float:
    cv = target["std"] / target["mean"]
    return cv**2 * (1 / n_ours + 1 / n_paper) + (HALF_UNIT / target["mean"]) ** 2 / 3


def _choose(prepared, targets, keys, index, n_paper) -> tuple[int, np.ndarray]:
    """(point choice j*, replicate choices (B,)) of one group: argmin over j of chi2."""
    loss = 0.0
    for key in keys:
        p, t = prepared[key], targets[key]
        r = p.log_mean[:, index[key]] - math.log(t["mean"])
        loss = loss + r * r / _variance(t, p.n, n_paper)
    choice = np.argmin(loss, axis=1)
    return int(choice[0]), choice


def fit_family(family: Family, prepared: Mapping[Key, Prepared],
               targets: Mapping[Key, Mapping[str, float]], n_paper: int,
               alpha: float) -> pd.DataFrame:  # fmt: skip
    """One row per cell of ``targets`` (keys in both): the fitted budget and every statistic.

    Columns: solver, pose, family, group, iteration, evaluations (at the point fit), mean, std,
    log_mean, log_std (ours / the paper's, at the point fit), chi2 (the cell's term),
    mean_low/high, std_low/high (widened intervals of ln ours), mean_inside, std_explained,
    p_best_low/high, best_consistent, explained (std and best: held out), lopo_log_mean
    (the mean predicted by a fit without the cell's pose; NaN when none exists), plus the
    replicate arrays in the frame's ``attrs`` ("abs_log_std": (B, cells) at the refitted budgets).
    """
    keys = sorted(k for k in targets if k in prepared)
    index = {k: iteration_at(prepared[k].evaluations, family.candidates(k)) for k in keys}
    groups: dict[str, list[Key]] = {}
    for key in keys:
        groups.setdefault(family.group(key), []).append(key)
    point, boot, lopo = {}, {}, {}
    for members in groups.values():
        j, jb = _choose(prepared, targets, members, index, n_paper)
        for key in members:
            point[key], boot[key] = index[key][j], index[key][jb]
        for pose in {p for _, p in members}:
            rest = [k for k in members if k[1] != pose]
            if len(index[members[0]]) == 1:
                rest = members  # no parameter: the prediction is the protocol itself
            if not rest:
                continue
            j_out, _ = _choose(prepared, targets, rest, index, n_paper)
            for key in members:
                if key[1] == pose:
                    lopo[key] = index[key][j_out]
    rows, abs_log_std = [], []
    for key in keys:
        p, t, i = prepared[key], targets[key], point[key]
        b = np.arange(p.log_mean.shape[0])
        row = {"solver": key[0], "pose": key[1], "family": family.name,
               "group": family.group(key), "iteration": int(i),
               "evaluations": int(p.evaluations[i]),
               "chi2": float((p.log_mean[0, i] - math.log(t["mean"])) ** 2
                             / _variance(t, p.n, n_paper)),
               **cell_statistics(p.log_mean[b, boot[key]], p.log_mean[:, i],
                                 p.log_std[b, boot[key]], p.log_std[:, i], p.values[:, i], t,
                                 n_paper, alpha)}  # fmt: skip
        abs_log_std.append(np.abs(p.log_std[b, boot[key]] - math.log(t["std"])))
        row["lopo_log_mean"] = (
            float(p.log_mean[0, lopo[key]] - math.log(t["mean"])) if key in lopo else math.nan
        )
        rows.append(row)
    table = pd.DataFrame.from_records(rows)
    table.attrs["abs_log_std"] = np.stack(abs_log_std, axis=1)
    table.attrs["k"] = family.k(keys)
    return table


def cut_runs(prepared: Mapping[Key, Prepared], cells: pd.DataFrame) -> pd.DataFrame:
    """The run table (solver, pose, run, f_pose, time_s = NaN) of the curves cut at each cell's
    fitted iteration (``cells`` from :func:`fit_family`)."""
    frames = []
    for row in cells.itertuples(index=False):
        column = prepared[(row.solver, row.pose)].values[:, row.iteration]
        frames.append(pd.DataFrame({"solver": row.solver, "pose": row.pose,
                                    "run": np.arange(len(column)), "f_pose": column,
                                    "time_s": np.nan}))  # fmt: skip
    return pd.concat(frames, ignore_index=True)


def family_row(cells: pd.DataFrame, baseline: pd.DataFrame | None, alpha: float) -> dict:
    """The held-out table's row of one fitted family (``cells`` from :func:`fit_family`):
    k, in-sample score (mean |ln| of the fitted means), chi2, AIC, BIC, leave-one-pose-out score,
    held-out std score with its bootstrap interval, the paired difference to ``baseline``'s
    held-out std score with its interval (replicates paired: same counts per cell), and counts
    of held-out agreement (std explained, best consistent, both)."""
    k, n_cells = int(cells.attrs["k"]), len(cells)
    chi2 = float(cells["chi2"].sum())
    replicates = cells.attrs["abs_log_std"].mean(axis=1)
    low, high = percentile_interval(replicates, alpha)
    row = {"k": k, "in_sample": float(cells["log_mean"].abs().mean()), "chi2": chi2,
           "aic": chi2 + 2 * k, "bic": chi2 + k * math.log(n_cells),
           "lopo": float(cells["lopo_log_mean"].abs().mean()),
           "lopo_cells": int(cells["lopo_log_mean"].notna().sum()),
           "heldout_std": float(replicates[0]), "heldout_std_low": float(low),
           "heldout_std_high": float(high),
           "std_explained": int(cells["std_explained"].sum()),
           "best_consistent": int(cells["best_consistent"].sum()),
           "explained": int(cells["explained"].sum()), "cells": n_cells}  # fmt: skip
    if baseline is not None:
        delta = replicates - baseline.attrs["abs_log_std"].mean(axis=1)
        d_low, d_high = percentile_interval(delta, alpha)
        row.update({"delta_std": float(delta[0]), "delta_std_low": float(d_low),
                    "delta_std_high": float(d_high)})  # fmt: skip
    return row
