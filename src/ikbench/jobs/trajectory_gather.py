"""Rule trajectory_gather: the per-solver trajectory tables -> results/trajectory.parquet.

python -m ikbench.jobs.trajectory_gather --out results/trajectory.parquet PART...
"""

from __future__ import annotations

import logging
from collections.abc import Sequence

import pandas as pd

from ikbench.jobs.entry import parser, run_main
from ikbench.runs.atomic import write_frame
from ikbench.runs.parquet_read import read_parquet

__all__ = ["gather_trajectories", "main"]

log = logging.getLogger("ikbench.jobs.trajectory_gather")


def gather_trajectories(parts: Sequence[str]) -> pd.DataFrame:
    """The per-solver trajectory tables in one, sorted by (solver, run, waypoint_index)."""
    frame = pd.concat([read_parquet(p) for p in parts], ignore_index=True)
    frame = frame.sort_values(["solver", "run", "waypoint_index"], kind="stable")
    return frame.reset_index(drop=True)


def _work(args) -> None:
    frame = gather_trajectories(args.parts)
    write_frame(frame, args.out)
    log.info("%d rows -> %s", len(frame), args.out)


def main(argv=None) -> int:
    parse = parser("trajectory_gather", __doc__, spec=False)
    parse.add_argument("parts", nargs="+")
    parse.add_argument("--out", required=True)
    return run_main("trajectory_gather", parse, _work, argv)


if __name__ == "__main__":
    raise SystemExit(main())
