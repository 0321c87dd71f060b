"""Tables of known truth: our held-aside runs summarised as the paper prints its Tables 8/10/12
(mean, std and best of every cell to three decimals, at the paper's n), under a mechanism that
is known because it was planted.

Kinds (:data:`KINDS`), each from the held-aside runs' curves (values (n, T + 1) per cell):

* ``protocol``: the runs as they ended (no cut);
* ``common``, ``per_solver``, ``per_cell``: the runs cut at a planted budget shared by all
  cells, one per solver, one per cell (budgets log-uniform in the configured range);
* ``paper_times``: cut at phi x the paper's time per run / our seconds per evaluation (phi
  planted so that the median budget is log-uniform in the range);
* ``rescaled``: the runs as they ended, multiplied by a planted factor per solver
  (log-uniform in [1/4, 4]): the truth of the mean-matched baselines;
* ``wrong solver``: each cell summarises another solver's runs on its pose (solvers shifted
  cyclically), cut at a planted common budget: a mechanism no budget family contains;
* ``stop rule``: the runs replayed under a hypothesis' stop rule (:func:`stop_iterations`),
  for the hypotheses that change nothing else: the truth of that run variant, and a
  mechanism no fixed budget contains.

Every draw comes from one SeedSequence (the calibration's seed and the kind's index), so the
same config gives the same tables. Shapes: curves (n, T + 1), evaluations (T + 1,).
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field

import numpy as np

from ikbench.discrepancy.heldout import Key, iteration_at

__all__ = ["KINDS", "Truth", "printed", "stop_conditions", "stop_iterations", "known_truths"]

KINDS = ("protocol", "common", "per_solver", "per_cell", "paper_times", "rescaled",
         "wrong solver", "stop rule")  # fmt: skip
RESCALE_RANGE = (0.25, 4.0)


@dataclass(frozen=True)
class Truth:
    """One known-truth table: name (what was planted), kind (KINDS), table ((solver, pose) ->
    {mean, std, best}), variant (the run variant whose stop rule it replays, else None) and
    planted (cell -> the planted budget in evaluations, or factor, where there is one)."""

    name: str
    kind: str
    table: dict[Key, dict[str, float]]
    variant: str | None = None
    planted: dict[Key, float] = field(default_factory=dict)


def printed(column: np.ndarray) -> dict[str, float]:
    """A paper row as Tables 8/10/12 print it: mean, std (ddof 1) and best of ``column``, each
    rounded to three decimals."""
    column = np.asarray(column, dtype=np.float64)
    return {"mean": round(float(column.mean()), 3), "std": round(float(column.std(ddof=1)), 3),
            "best": round(float(column.min()), 3)}  # fmt: skip


def stop_conditions(fitness: np.ndarray, window: int,
                    tolerance: float = 0.0) -> tuple[np.ndarray, np.ndarray]:  # fmt: skip
    """Where the stop rule of :mod:`ikbench.solvers.base` holds on best-so-far fitness curves
    (n, T + 1), as two boolean (n, T + 1) arrays: ``stagnated`` (the last ``window`` iterations
    saw no strict improvement) and ``tolerated`` (tolerance > 0 and t >= window with
    best[t - window] - best[t] <= tolerance |best[t - window]|)."""
    fitness = np.asarray(fitness, dtype=np.float64)
    t = np.arange(fitness.shape[1])
    improved = np.zeros_like(fitness, dtype=bool)
    improved[:, 1:] = fitness[:, 1:] < fitness[:, :-1]
    last = np.maximum.accumulate(np.where(improved, t, 0), axis=1)
    stagnated = (t - last) >= window
    tolerated = np.zeros_like(stagnated)
    if tolerance > 0.0:
        before = np.full_like(fitness, np.nan)
        before[:, window:] = fitness[:, :-window]
        with np.errstate(invalid="ignore"):
            tolerated = (before - fitness) <= tolerance * np.abs(before)
    return stagnated, tolerated


def stop_iterations(fitness: np.ndarray, window: int, tolerance: float = 0.0) -> np.ndarray:
    """The iteration (n,) at which each run of the best-so-far fitness curves (n, T + 1) stops
    under the stop rule of :mod:`ikbench.solvers.base` with a window of ``window`` iterations:
    the first t (> 0) where :func:`stop_conditions` holds, else T. Exact for runs whose own
    stop rule could not have acted before (a longer window).
    """
    stagnated, tolerated = stop_conditions(fitness, window, tolerance)
    stop = stagnated | tolerated
    stop[:, 0] = False
    stop[:, -1] = True
    return np.argmax(stop, axis=1)


def _log_uniform(rng: np.random.Generator, low: float, high: float, size=None):
    return np.exp(rng.uniform(math.log(low), math.log(high), size=size))


def _cut(cells: Mapping, budgets: Mapping[Key, float]) -> dict[Key, dict[str, float]]:
    out = {}
    for key, budget in budgets.items():
        values, evaluations = cells[key]
        out[key] = printed(values[:, int(iteration_at(evaluations, budget))])
    return out


def _window(rule: Mapping, evaluations: np.ndarray) -> int:
    """A stop rule's window in iterations on a cell (evaluations: ceil(S / m))."""
    if rule.get("stagnation_unit", "iterations") == "evaluations":
        per_iteration = int(evaluations[1] - evaluations[0])
        return max(1, math.ceil(int(rule["stagnation"]) / per_iteration))
    return int(rule["stagnation"])


def _planted(rng, low: float, high: float, keys, group) -> dict[Key, float]:
    """One budget per group of cells (``group(key)``), log-uniform in [low, high]."""
    groups = sorted({group(k) for k in keys})
    drawn = dict(zip(groups, _log_uniform(rng, low, high, len(groups)), strict=True))
    return {k: float(drawn[group(k)]) for k in keys}


def _budget_truths(cells, rng, low, high, tables, rates) -> list[Truth]:
    """The cut tables of the budget families (and of paper_times with ``rates``)."""
    keys, out = sorted(cells), []
    groups = {"common": lambda k: "all", "per_solver": lambda k: k[0], "per_cell": lambda k: k}
    names = {"common": "common budget", "per_solver": "per-solver budgets",
             "per_cell": "per-cell budgets"}  # fmt: skip
    for kind, group in groups.items():
        for r in range(tables):
            planted = _planted(rng[kind], low, high, keys, group)
            out.append(Truth(f"{names[kind]} {r + 1}", kind, _cut(cells, planted),
                             planted=planted))  # fmt: skip
    median = float(np.median([rates[k] for k in keys])) if rates else math.nan
    for r in range(tables if rates else 0):
        phi = float(_log_uniform(rng["paper_times"], low, high)) / median
        planted = {k: phi * rates[k] for k in keys}
        out.append(Truth(f"paper's times {r + 1}", "paper_times", _cut(cells, planted),
                         planted=planted))  # fmt: skip
    return out


def _wrong_truths(cells, rng, low, high, tables) -> list[Truth]:
    """The rescaled runs (one factor per solver) and other solvers' runs at a planted budget."""
    keys, out = sorted(cells), []
    solvers = sorted({s for s, _ in keys})
    for r in range(tables):
        planted = _planted(rng["rescaled"], *RESCALE_RANGE, keys, lambda k: k[0])
        table = {k: printed(cells[k][0][:, -1] * planted[k]) for k in keys}
        out.append(Truth(f"rescaled per solver {r + 1}", "rescaled", table, planted=planted))
    for r in range(tables if len(solvers) > 1 else 0):
        shift = r % (len(solvers) - 1) + 1
        other = {s: solvers[(i + shift) % len(solvers)] for i, s in enumerate(solvers)}
        budget = float(_log_uniform(rng["wrong solver"], low, high))
        table = {(s, p): printed(cells[(other[s], p)][0][:, int(iteration_at(
                     cells[(other[s], p)][1], budget))])
                 for s, p in keys if (other[s], p) in cells}  # fmt: skip
        out.append(Truth(f"another solver's runs {r + 1}", "wrong solver", table))
    return out


def known_truths(cells: Mapping[Key, tuple[np.ndarray, np.ndarray]],
                 fitness: Mapping[Key, np.ndarray], last: Mapping[Key, np.ndarray],
                 spec: Mapping, rates: Mapping[Key, float] | None = None
                 ) -> list[Truth]:  # fmt: skip
    """Every known-truth table of the module docstring from the held-aside ``cells`` (curves
    of f_pose and evaluations, padded), their best-so-far ``fitness`` curves (padded) and
    ``last`` (each run's own last iteration, (n,)). spec: tables (R per kind), budgets ([low,
    high] evaluations), seed, stop_rules (hypothesis -> stagnation, stagnation_unit,
    tolerance, solvers); ``rates``: cell -> budget per unit of phi (the paper's time per run /
    our seconds per evaluation; None: no paper_times tables). A stop rule that would stop a
    run after the run's own early stop (a window longer than the protocol's) cannot be
    replayed and gives no table."""
    keys = sorted(cells)
    low, high = (float(x) for x in spec["budgets"])
    tables = int(spec["tables"])
    streams = np.random.SeedSequence([int(spec["seed"]), 34]).spawn(len(KINDS))
    rng = {kind: np.random.default_rng(s) for kind, s in zip(KINDS, streams, strict=True)}
    truths = [Truth("protocol as printed", "protocol",
                    {k: printed(cells[k][0][:, -1]) for k in keys})]  # fmt: skip
    truths += _budget_truths(cells, rng, low, high, tables, rates)
    truths += _wrong_truths(cells, rng, low, high, tables)
    solvers = sorted({s for s, _ in keys})
    for name, rule in (spec.get("stop_rules") or {}).items():
        table = _replayed(cells, fitness, last, rule, solvers)
        if table is not None:
            truths.append(Truth(f"stop rule of {name}", "stop rule", table, variant=name))
    return truths


def _replayed(cells, fitness, last, rule, solvers) -> dict | None:
    """The table of the held-aside runs under a stop rule (None: not replayable)."""
    table = {}
    for key in sorted(cells):
        values, evaluations = cells[key]
        if key[0] not in rule.get("solvers", solvers):
            table[key] = printed(values[:, -1])
            continue
        stop = stop_iterations(fitness[key], _window(rule, evaluations),
                               float(rule.get("tolerance") or 0.0))  # fmt: skip
        own = np.asarray(last[key])
        if ((stop > own) & (own < values.shape[1] - 1)).any():  # after its own early stop
            return None
        table[key] = printed(values[np.arange(len(stop)), stop])
    return table
