"""A stop-rule hypothesis' runs replayed from the paper study's best-so-far curves, instead of
run again (:mod:`ikbench.discrepancy.replayable` says which hypotheses qualify).

Run i of a solver on pose p is the paper study's run i until the hypothesis' stop rule stops it:
the iteration t at which it stops is :func:`ikbench.discrepancy.truths.stop_iterations` on the
paper run's ``best_fitness`` curve, and the stopped run's result is that curve's state after
iteration t. So every column of the table below is the Monte Carlo's, bit for bit:

* ``f_pose``, ``fitness``: ``best_f_pose[t]`` and ``best_fitness[t]`` (the best-so-far's);
* ``evaluations``: ``evaluations[t]`` (N + t m), ``iterations``: t;
* ``stop_reason``: "stagnation" when the last ``window`` iterations saw no strict improvement,
  else "tolerance", else "max_iterations" (the order :mod:`ikbench.solvers.base` tests them in).

The columns a run's curves do not hold (its joint vector ``q`` at t and what is measured on it:
position_mm, rotation_deg, mse, sigma_min, branch, distances) and its wall times are not
written: the stage's consumers read only :data:`ikbench.discrepancy.variants.RUN_COLUMNS`. A
run that the rule would stop after the paper run's own stop (its curve ends before) is an
error: its replay would not be exact.
"""

from __future__ import annotations

import logging
from collections.abc import Mapping

import numpy as np
import pandas as pd
import pyarrow as pa
import pyarrow.compute as pc

from ikbench.discrepancy.truths import stop_conditions, stop_iterations
from ikbench.solvers.base import stall_window
from ikbench.storage import records
from ikbench.storage.parquet_read import read_arrow

__all__ = ["COLUMNS", "SCHEMA", "replayed_cell", "replayed_runs", "run"]

log = logging.getLogger(__name__)

COLUMNS = ["study", "solver", "pose", "run", "f_pose", "fitness", "evaluations", "iterations",
           "stop_reason"]  # fmt: skip
SCHEMA = pa.schema([records.RUNS_SCHEMA.field(name) for name in COLUMNS])
CURVE_COLUMNS = ["solver", "pose", "run", "best_fitness", "best_f_pose", "evaluations"]


def _padded(curves: list, length: int) -> np.ndarray:
    """Curves (each (own + 1,)) as (n, length), each extended with its last value."""
    out = np.empty((len(curves), length))
    for r, curve in enumerate(curves):
        out[r, : len(curve)] = curve
        out[r, len(curve) :] = curve[-1]
    return out


def replayed_cell(rows: pd.DataFrame, spec: Mapping, where: str) -> pd.DataFrame:
    """The replayed runs of one (solver, pose) cell: ``rows`` its paper curves (CURVE_COLUMNS,
    one row per run, in run order), spec as :func:`run`'s; the table's columns but study.
    ValueError naming ``where`` and the run if a stop would fall after the paper run's own."""
    t_max = int(spec["max_iterations"])
    fitness = _padded(list(rows["best_fitness"]), t_max + 1)
    f_pose = _padded(list(rows["best_f_pose"]), t_max + 1)
    own = np.array([len(c) - 1 for c in rows["best_fitness"]])
    longest = max(rows["evaluations"], key=len)
    per_iteration = int(longest[1] - longest[0]) if len(longest) > 1 else 1
    window = stall_window(spec["stagnation"], spec["stagnation_unit"], t_max, per_iteration)
    tolerance = float(spec["tolerance"])
    stop = stop_iterations(fitness, window, tolerance)
    late = np.flatnonzero(stop > own)
    if late.size:
        r = late[0]
        raise ValueError(f"{where}: run {int(rows['run'].iloc[r])} would stop at iteration "
                         f"{int(stop[r])}, after the paper run's own stop at {int(own[r])}: "
                         "its stop rule cannot be replayed from the paper's curves")  # fmt: skip
    index = np.arange(len(stop))
    stagnated, tolerated = stop_conditions(fitness, window, tolerance)
    reason = np.where(stagnated[index, stop], "stagnation",
                      np.where(tolerated[index, stop], "tolerance", "max_iterations"))  # fmt: skip
    return pd.DataFrame({
        "solver": rows["solver"].to_numpy(), "pose": rows["pose"].to_numpy(),
        "run": rows["run"].to_numpy(), "f_pose": f_pose[index, stop],
        "fitness": fitness[index, stop],
        "evaluations": [int(e[s]) for e, s in zip(rows["evaluations"], stop, strict=True)],
        "iterations": stop.astype(np.int32), "stop_reason": reason,
    })  # fmt: skip


def replayed_runs(curves: pd.DataFrame, spec: Mapping) -> pd.DataFrame:
    """The hypothesis' run table (COLUMNS) from the paper study's curves: spec's solvers x
    poses x runs 0 .. runs-1, each present once (ValueError naming the study otherwise)."""
    mine = curves[curves["solver"].isin(spec["solvers"]) & (curves["run"] < int(spec["runs"]))]
    keys = pd.MultiIndex.from_frame(mine[["solver", "pose", "run"]])
    runs = range(int(spec["runs"]))
    expected = pd.MultiIndex.from_product([spec["solvers"], spec["poses"], runs])
    if keys.has_duplicates or len(expected.difference(keys)) or len(keys.difference(expected)):
        raise ValueError(f"{spec['study']}: the paper study's curves do not hold each of its "
                         f"{len(expected)} (solver, pose, run) exactly once")  # fmt: skip
    cells = [replayed_cell(rows.sort_values("run"), spec, f"{spec['study']} {solver}/{pose}")
             for (solver, pose), rows in mine.groupby(["solver", "pose"], sort=True)]  # fmt: skip
    out = pd.concat(cells, ignore_index=True)
    out.insert(0, "study", spec["study"])
    return out.sort_values(list(records.KEY_COLUMNS), kind="stable").reset_index(drop=True)


def run(spec: Mapping, inputs: Mapping, outputs: Mapping) -> None:
    """Rule discrepancy_replay: one stop-rule hypothesis' run table from the paper study's
    curves. spec: ikbench.discrepancy.replayable.replay_spec (study, solvers, poses, runs,
    max_iterations, stagnation, stagnation_unit, tolerance); inputs: curves (the paper
    study's); outputs: runs (SCHEMA)."""
    table = read_arrow(inputs["curves"], columns=CURVE_COLUMNS)
    wanted = pc.and_(pc.is_in(table["solver"], pa.array(spec["solvers"])),
                     pc.less(table["run"], int(spec["runs"])))  # fmt: skip
    replayed = replayed_runs(table.filter(wanted).to_pandas(), spec)
    records.write_table(replayed, outputs["runs"], SCHEMA)
    log.info("%s: %d runs replayed, stop reasons %s", spec["study"], len(replayed),
             replayed["stop_reason"].value_counts().to_dict())  # fmt: skip
