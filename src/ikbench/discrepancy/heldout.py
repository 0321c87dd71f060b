"""Effective-budget models fitted on the means and judged on what they were not fitted to.

A *family* cuts our best-so-far curves at one budget per group of cells: ``protocol`` (no cut,
k = 0), ``common`` (one budget, k = 1), ``per_solver`` (k = 5), ``per_cell`` (k = 15) and
``paper_times`` (budget = phi x the paper's seconds per run / our seconds per evaluation, one
machine-speed factor phi shared by all solvers, k = 1). Budgets are at iteration resolution:
a group chooses among every evaluation count at which one of its cells ends an iteration.
Two *mean-matched* baselines rescale the protocol's runs instead of cutting them (the obvious
alternative to a budget): ``matched_solver`` (one factor per solver, k = 5) and
``matched_cell`` (one factor per cell, k = 15: every mean matched exactly). Each group's
parameter is chosen on the **means only**, by the likelihood of
:mod:`~ikbench.discrepancy.likelihood` (the variance of each mean from our runs at
the cut, an overdispersion tau^2 estimated with the budgets; AICc compares the families).

Held out, never used in the fit: the std (our interval, widened by the paper's sampling error
at its n and its rounding, must hold the paper's value), the best (the two-sided tail test of
:mod:`~ikbench.discrepancy.tail`), the means at a pose left out of the fit
(leave-one-pose-out, with tau^2 and the budgets refitted without that pose, for families whose
groups span poses), and the rank statistics of
:mod:`~ikbench.discrepancy.rank_checks`. Intervals come from B bootstrap replicates
of the runs within each cell with the budgets refitted in every replicate
(:mod:`~ikbench.discrepancy.resampling`); replicate 0 is the sample itself, and every
family uses the same replicates, so differences between families are paired by run.

Shapes: a cell is (values (n, T + 1), evaluations (T + 1,)) as in
:func:`ikbench.discrepancy.budget.padded_curves`; budgets are evaluation counts.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from functools import cached_property

import numpy as np
import pandas as pd

from ikbench.discrepancy.cell_stats import HALF_UNIT, cell_statistics
from ikbench.discrepancy.likelihood import aicc, fit_dispersion, log_mean_variance, neg2_terms
from ikbench.discrepancy.resampling import bootstrap_counts, percentile_interval, replicate_moments
from ikbench.discrepancy.tail import Tail, fit_tail

__all__ = [
    "HALF_UNIT",
    "Key",
    "Family",
    "Prepared",
    "BASELINES",
    "prepare",
    "budget_candidates",
    "budget_families",
    "iteration_at",
    "fit_family",
    "cut_runs",
    "family_row",
]

Key = tuple[str, str]
# The rows every fitted family is compared with (paired): the protocol as printed, and the
# protocol rescaled to the paper's means per cell (for the std) and per solver (for the means
# at a left-out pose).
BASELINES = ("protocol", "matched_cell", "matched_solver")
# ln factors the mean-matched baselines choose among: 0.005 apart (0.5 %, a quarter of the
# sampling error of ln mean at cv 0.3 and 1000 runs a side), factors e^-5 .. e^5.
LOG_SCALES = np.arange(-5.0, 5.0 + 1e-9, 0.005)
# a group chooses among the factors within this margin (ln) of its members' own ln(paper's mean
# / our mean): ten times the sampling error of ln mean at cv 1 and 1000 runs a side
SCALE_MARGIN = 0.5
# machine-speed factors of paper_times: 0.5 % apart (finer than one iteration of 30
# evaluations below 6,000 evaluations)
PHI_STEP = 0.005


@dataclass(frozen=True)
class Family:
    """A model of the paper's runs: ``group(key)`` names the group a cell's parameter is shared
    in; ``candidates(key)`` are the values (J,) the group chooses among, index j the same
    parameter value in every cell of a group: budgets (evaluations), or for a ``scale`` family
    ln factors applied to the protocol's runs. k = free parameters (groups with J > 1)."""

    name: str
    title: str
    group: Callable[[Key], str]
    candidates: Callable[[Key], np.ndarray]
    scale: bool = False

    def k(self, keys) -> int:
        groups = {self.group(key) for key in keys}
        return 0 if len(self.candidates(next(iter(keys)))) == 1 else len(groups)

    def cuts(self, key: Key, cell: Prepared) -> tuple[np.ndarray, np.ndarray]:
        """(iteration index (J,), ln factor (J,)) of every candidate on one cell."""
        values = np.asarray(self.candidates(key), dtype=np.float64)
        if self.scale:
            return np.full(len(values), len(cell.evaluations) - 1), values
        return iteration_at(cell.evaluations, values), np.zeros(len(values))


@dataclass(frozen=True)
class Prepared:
    """One cell with its bootstrap replicates: values (n, T + 1), evaluations (T + 1,), and the
    ln mean / ln std of every replicate (B, T + 1) (row 0 = the sample); the lower-tail fits
    of its columns are memoised (:meth:`tail`)."""

    values: np.ndarray
    evaluations: np.ndarray
    log_mean: np.ndarray
    log_std: np.ndarray
    tails: dict = field(default_factory=dict, compare=False, repr=False)

    @property
    def n(self) -> int:
        return self.values.shape[0]

    @cached_property
    def fit_arrays(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(ln mean, squared coefficient of variation, 1 / mean^2) of every replicate and
        iteration (B, T + 1) in float32, what the fits' argmins read (half the memory
        traffic of float64; the reported statistics use the float64 arrays)."""
        return (self.log_mean.astype(np.float32),
                np.exp(2.0 * (self.log_std - self.log_mean)).astype(np.float32),
                np.exp(-2.0 * self.log_mean).astype(np.float32))  # fmt: skip

    def tail(self, iteration: int, log_scale: float = 0.0) -> Tail:
        """The lower-tail model of the runs at ``iteration`` scaled by e^log_scale."""
        if iteration not in self.tails:
            self.tails[iteration] = fit_tail(self.values[:, iteration])
        return self.tails[iteration].scaled(log_scale)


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


def budget_candidates(cells: Mapping, keys=None) -> np.ndarray:
    """Every evaluation count at which one of the cells ``keys`` (default: all) ends an
    iteration, sorted: the budgets at iteration resolution."""
    keys = sorted(cells) if keys is None else keys
    return np.unique(np.concatenate([np.asarray(cells[k][1], dtype=np.float64) for k in keys]))


def _grouped(cells: Mapping, group: Callable[[Key], str]) -> Callable[[Key], np.ndarray]:
    """candidates(key): the budgets at iteration resolution of the cells of key's group."""
    members: dict[str, list[Key]] = {}
    for key in sorted(cells):
        members.setdefault(group(key), []).append(key)
    budgets = {g: budget_candidates(cells, keys) for g, keys in members.items()}
    return lambda key: budgets[group(key)]


def budget_families(
    cells: Mapping,
    paper_times: Mapping[Key, float] | None = None,
    seconds_per_evaluation: Mapping[str, float] | None = None,
) -> list[Family]:
    """The families of the module docstring; ``paper_times`` needs both timing mappings."""
    full = np.array([np.inf])
    groups = {"common": lambda k: "all", "per_solver": lambda k: k[0],
              "per_cell": lambda k: f"{k[0]}/{k[1]}"}  # fmt: skip
    titles = {"common": "One budget for all solvers", "per_solver": "One budget per solver",
              "per_cell": "One budget per solver and pose"}  # fmt: skip
    families = [
        Family("protocol", "The protocol as printed (no cut)", lambda k: "all", lambda k: full),
        *(Family(name, titles[name], group, _grouped(cells, group))
          for name, group in groups.items()),
    ]  # fmt: skip
    if paper_times and seconds_per_evaluation:
        rate = {key: paper_times[key] / seconds_per_evaluation[key[0]] for key in cells}
        low = min(float(cells[k][1][0]) / rate[k] for k in cells)
        high = max(float(cells[k][1][-1]) / rate[k] for k in cells)
        phis = np.exp(np.arange(math.log(low), math.log(high) + PHI_STEP, PHI_STEP))
        families.append(Family(
            "paper_times", "Budget from the paper's run times (one machine-speed factor)",
            lambda k: "all", lambda k: phis * rate[k]))  # fmt: skip
    families += [
        Family("matched_solver", "The protocol rescaled to the paper's means, one factor per "
               "solver", groups["per_solver"], lambda k: LOG_SCALES, scale=True),
        Family("matched_cell", "The protocol rescaled to the paper's means, one factor per "
               "cell", groups["per_cell"], lambda k: LOG_SCALES, scale=True),
    ]  # fmt: skip
    return families


class _Fit:
    """One family on one table: each cell's candidates and its -2 ln L terms."""

    def __init__(self, family, prepared, targets, keys, n_paper):
        self.prepared, self.targets, self.n_paper = prepared, targets, n_paper
        self.scaled = family.scale
        self.cuts = {k: family.cuts(k, prepared[k]) for k in keys}
        self.groups: dict[str, list[Key]] = {}
        for key in keys:
            self.groups.setdefault(family.group(key), []).append(key)
        if self.scaled:  # only the factors within SCALE_MARGIN of every member's own
            for cells in self.groups.values():
                own = [math.log(targets[k]["mean"]) - float(prepared[k].log_mean[0, -1])
                       for k in cells]  # fmt: skip
                shift = self.cuts[cells[0]][1]
                near = (shift >= min(own) - SCALE_MARGIN) & (shift <= max(own) + SCALE_MARGIN)
                for k in cells:
                    self.cuts[k] = (self.cuts[k][0][near], self.cuts[k][1][near])
        # memos: the leave-one-pose-out refits reuse every cell's (B, J) arrays
        self._residuals: dict[Key, tuple[np.ndarray, np.ndarray]] = {}
        self._loss: dict[tuple[Key, float], np.ndarray] = {}

    def residuals(self, key: Key) -> tuple[np.ndarray, np.ndarray]:
        """(residual, variance) of a cell's candidates in every replicate, (B, J), float32."""
        if key not in self._residuals:
            p, (index, shift) = self.prepared[key], self.cuts[key]
            log_mean, cv2, inverse_mean2 = (a[:, index] for a in p.fit_arrays)
            offset = (shift - math.log(self.targets[key]["mean"])).astype(np.float32)
            if self.scaled:
                inverse_mean2 = inverse_mean2 * np.exp(-2.0 * shift).astype(np.float32)
            variance = log_mean_variance(cv2, inverse_mean2, p.n, self.n_paper)
            self._residuals[key] = (log_mean + offset, variance)
        return self._residuals[key]

    def loss(self, key: Key, tau2: float) -> np.ndarray:
        """A cell's -2 ln L terms (B, J) at overdispersion tau2."""
        if (key, tau2) not in self._loss:
            self._loss[(key, tau2)] = neg2_terms(*self.residuals(key), tau2)
        return self._loss[(key, tau2)]

    def at(self, key: Key, index: int, shift: float) -> tuple[float, float]:
        """(residual, variance) of the sample at one cut, in float64 (what the table reports)."""
        p = self.prepared[key]
        log_mean = float(p.log_mean[0, index]) + shift
        cv2 = math.exp(2.0 * (float(p.log_std[0, index]) - float(p.log_mean[0, index])))
        variance = log_mean_variance(cv2, math.exp(-2.0 * log_mean), p.n, self.n_paper)
        return log_mean - math.log(self.targets[key]["mean"]), float(variance)

    def choose(self, members: dict[str, list[Key]]) -> tuple[float, dict[str, np.ndarray]]:
        """(tau^2, group -> chosen candidate per replicate (B,), row 0 the sample) of a fit
        on the cells ``members`` (group -> its cells)."""
        tau2 = fit_dispersion([[tuple(a[0] for a in self.residuals(k)) for k in cells]
                               for cells in members.values()])  # fmt: skip
        choice = {}
        for group, cells in members.items():
            choice[group] = np.argmin(sum(self.loss(k, tau2) for k in cells), axis=1)
        return tau2, choice


def fit_family(family: Family, prepared: Mapping[Key, Prepared],
               targets: Mapping[Key, Mapping[str, float]], n_paper: int,
               alpha: float) -> pd.DataFrame:  # fmt: skip
    """One row per cell of ``targets`` (keys in both): the fitted parameter and every statistic.

    Columns: solver, pose, family, group, iteration, evaluations, log_scale (at the point fit),
    mean, std, log_mean, log_std (ours / the paper's, at the point fit), chi2 (the cell's
    r^2 / (v + tau^2)), neg2ll (its -2 ln L term), mean_low/high, std_low/high (widened
    intervals of ln ours), mean_inside, std_explained, the best test's columns
    (:func:`ikbench.discrepancy.tail.best_test`), explained (std and best: held out),
    lopo_log_mean (the mean predicted by a fit without the cell's pose; NaN when none exists).
    The frame's ``attrs``: k, tau2, overdispersion (sum r^2 / v / (cells - k)) and the
    replicate arrays "abs_log_std" and "abs_lopo" ((B, cells), at the refitted parameters).
    """
    keys = sorted(k for k in targets if k in prepared)
    fit = _Fit(family, prepared, targets, keys, n_paper)
    tau2, choice = fit.choose(fit.groups)
    boot = {k: choice[g] for g, cells in fit.groups.items() for k in cells}
    lopo: dict[Key, np.ndarray] = {}
    spans = any(len({p for _, p in cells}) > 1 for cells in fit.groups.values())
    single = len(fit.cuts[keys[0]][0]) == 1
    for pose in sorted({p for _, p in keys}) if (spans or single) else ():
        rest = {g: [k for k in cells if k[1] != pose] for g, cells in fit.groups.items()}
        rest = {g: cells for g, cells in rest.items() if cells}
        _, out = fit.choose(rest if not single else fit.groups)
        lopo.update({k: out[g] for g, cells in fit.groups.items() for k in cells
                     if k[1] == pose and g in out})  # fmt: skip
    rows, abs_log_std, abs_lopo, pearson = [], [], [], 0.0
    for key in keys:
        p, t = prepared[key], targets[key]
        index, shift = fit.cuts[key]
        jb = boot[key]
        i, s = int(index[jb[0]]), float(shift[jb[0]])
        b = np.arange(p.log_mean.shape[0])
        r, v = fit.at(key, i, s)
        pearson += r * r / v
        log_std_boot = p.log_std[b, index[jb]] + shift[jb]
        row = {"solver": key[0], "pose": key[1], "family": family.name,
               "group": family.group(key), "iteration": i,
               "evaluations": int(p.evaluations[i]), "log_scale": s,
               "chi2": r * r / (v + tau2), "neg2ll": float(neg2_terms(r, v, tau2)),
               **cell_statistics(p.log_mean[b, index[jb]] + shift[jb], p.log_mean[:, i] + s,
                                 log_std_boot, p.log_std[:, i] + s, p.values[:, i] * math.exp(s),
                                 p.tail(i, s), t, n_paper, alpha)}  # fmt: skip
        abs_log_std.append(np.abs(log_std_boot - math.log(t["std"])))
        if key in lopo:
            j_out = lopo[key]
            predicted = p.log_mean[b, index[j_out]] + shift[j_out] - math.log(t["mean"])
            row["lopo_log_mean"] = float(predicted[0])
            abs_lopo.append(np.abs(predicted))
        else:
            row["lopo_log_mean"] = math.nan
            abs_lopo.append(np.full(len(b), np.nan))
        rows.append(row)
    table = pd.DataFrame.from_records(rows)
    k = family.k(keys)
    table.attrs.update({"k": k, "tau2": tau2,
                        "overdispersion": pearson / (len(keys) - k) if len(keys) > k else math.nan,
                        "abs_log_std": np.stack(abs_log_std, axis=1),
                        "abs_lopo": np.stack(abs_lopo, axis=1)})  # fmt: skip
    return table


def cut_runs(prepared: Mapping[Key, Prepared], cells: pd.DataFrame) -> pd.DataFrame:
    """The run table (solver, pose, run, f_pose, time_s = NaN) of the curves cut at each cell's
    fitted iteration and scaled by its fitted factor (``cells`` from :func:`fit_family`)."""
    frames = []
    for row in cells.itertuples(index=False):
        column = prepared[(row.solver, row.pose)].values[:, row.iteration]
        frames.append(pd.DataFrame({"solver": row.solver, "pose": row.pose,
                                    "run": np.arange(len(column)),
                                    "f_pose": column * math.exp(row.log_scale),
                                    "time_s": np.nan}))  # fmt: skip
    return pd.concat(frames, ignore_index=True)


def _paired(mine: np.ndarray, theirs: np.ndarray, alpha: float) -> tuple[float, float, float]:
    """(point, low, high) of the paired difference of two score replicates (B,) (NaN if
    either is undefined)."""
    delta = mine - theirs
    if not np.isfinite(delta).all():
        return math.nan, math.nan, math.nan
    low, high = percentile_interval(delta, alpha)
    return float(delta[0]), float(low), float(high)


def _score(replicates: np.ndarray) -> np.ndarray:
    """Mean over cells of a (B, cells) array of |ln ratios|; NaN where a cell has none."""
    return replicates.mean(axis=1) if replicates.size else np.full(replicates.shape[0], np.nan)


def family_row(cells: pd.DataFrame, baselines: Mapping[str, pd.DataFrame], alpha: float) -> dict:
    """The held-out table's row of one fitted family (``cells`` from :func:`fit_family`):
    k, parameters (k + 1: tau^2), in-sample score (mean |ln| of the fitted means), -2 ln L,
    tau, overdispersion, AICc, leave-one-pose-out score with its bootstrap interval, held-out
    std score with its interval, the paired differences (replicates paired: same counts per
    cell) of the std score to the protocol (delta_std) and to the per-cell mean-matched
    protocol (delta_std_matched) and of the left-out-pose score to the protocol (delta_lopo)
    and to the per-solver mean-matched protocol (delta_lopo_matched), each with its interval
    (NaN for a missing baseline), and counts of held-out agreement (std explained, best
    consistent, both; the best below all our runs)."""
    k, n_cells = int(cells.attrs["k"]), len(cells)
    neg2ll = float(cells["neg2ll"].sum())
    std = _score(cells.attrs["abs_log_std"])
    lopo = _score(cells.attrs["abs_lopo"])
    low, high = percentile_interval(std, alpha)
    lopo_low, lopo_high = (percentile_interval(lopo, alpha) if np.isfinite(lopo).all()
                           else (math.nan, math.nan))  # fmt: skip
    row = {"k": k, "parameters": k + 1, "in_sample": float(cells["log_mean"].abs().mean()),
           "neg2ll": neg2ll, "tau": math.sqrt(cells.attrs["tau2"]),
           "overdispersion": float(cells.attrs["overdispersion"]),
           "aicc": aicc(neg2ll, k + 1, n_cells),
           "lopo": float(lopo[0]), "lopo_low": float(lopo_low), "lopo_high": float(lopo_high),
           "lopo_cells": int(cells["lopo_log_mean"].notna().sum()),
           "heldout_std": float(std[0]), "heldout_std_low": float(low),
           "heldout_std_high": float(high),
           "std_explained": int(cells["std_explained"].sum()),
           "best_consistent": int(cells["best_consistent"].sum()),
           "best_below_all": int(cells["best_below_all"].sum()),
           "explained": int(cells["explained"].sum()), "cells": n_cells}  # fmt: skip
    for column, base, attr in (("delta_std", "protocol", "abs_log_std"),
                               ("delta_std_matched", "matched_cell", "abs_log_std"),
                               ("delta_lopo", "protocol", "abs_lopo"),
                               ("delta_lopo_matched", "matched_solver", "abs_lopo")):  # fmt: skip
        other = baselines.get(base)
        mine = std if attr == "abs_log_std" else lopo
        theirs = (_score(other.attrs[attr]) if other is not None
                  else np.full_like(mine, np.nan))  # fmt: skip
        point, d_low, d_high = _paired(mine, theirs, alpha)
        row.update({column: point, f"{column}_low": d_low, f"{column}_high": d_high})
    return row
