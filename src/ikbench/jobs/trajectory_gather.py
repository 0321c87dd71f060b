"""Rule trajectory_gather: the per-solver trajectory tables -> results/trajectory.parquet."""

from __future__ import annotations

import logging
from collections.abc import Mapping, Sequence

import pandas as pd

from ikbench.storage.atomic import write_frame
from ikbench.storage.parquet_read import read_parquet

__all__ = ["gather_trajectories", "run"]

log = logging.getLogger("ikbench.jobs.trajectory_gather")


def gather_trajectories(parts: Sequence[str]) -> pd.DataFrame:
    """The per-solver trajectory tables in one, sorted by (solver, run, waypoint_index)."""
    frame = pd.concat([read_parquet(p) for p in parts], ignore_index=True)
    frame = frame.sort_values(["solver", "run", "waypoint_index"], kind="stable")
    return frame.reset_index(drop=True)


def run(spec: Mapping, inputs: Mapping, outputs: Mapping) -> None:
    """inputs["parts"]: the per-solver tables; outputs["trajectory"]."""
    frame = gather_trajectories(inputs["parts"])
    write_frame(frame, outputs["trajectory"])
    log.info("%d rows -> %s", len(frame), outputs["trajectory"])
