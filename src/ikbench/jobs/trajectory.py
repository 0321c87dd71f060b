"""Rule trajectory: every run of the trajectory task (Table 18) for one solver.

python -m ikbench.jobs.trajectory --spec JSON [--tuned FILE] --out SOLVER.parquet
"""

from __future__ import annotations

import logging

from ikbench.jobs.entry import parser, run_main
from ikbench.runs.atomic import write_frame
from ikbench.runs.trajectory import run_trajectory

__all__ = ["main"]

log = logging.getLogger("ikbench.jobs.trajectory")


def _work(args) -> None:
    frame = run_trajectory(args.spec, args.tuned, progress=log.info)
    write_frame(frame.reset_index(drop=True), args.out)
    log.info("%d rows -> %s", len(frame), args.out)


def main(argv=None) -> int:
    parse = parser("trajectory", __doc__)
    parse.add_argument("--tuned", default=None, help="tuning result (hyperparameters 'tuned')")
    parse.add_argument("--out", required=True)
    return run_main("trajectory", parse, _work, argv)


if __name__ == "__main__":
    raise SystemExit(main())
