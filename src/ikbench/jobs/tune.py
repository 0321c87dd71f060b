"""Rule tune: the wrapper PSO (Table 3) of one solver -> tuned hyperparameters and the trace.

python -m ikbench.jobs.tune --spec JSON --out SOLVER.yaml --trace SOLVER.trace.csv
"""

from __future__ import annotations

import logging

from ikbench.jobs.entry import parser, run_main
from ikbench.runs.tuning import tune, write_tuning

__all__ = ["main"]

log = logging.getLogger("ikbench.jobs.tune")


def _work(args) -> None:
    document, trace = tune(args.spec, progress=log.info)
    write_tuning(document, trace, args.out, args.trace)
    log.info("tuned %s: %s (mean f_pose %.6g, paper values %.6g)", document["solver"],
             document["tuned"], document["objective_tuned"],
             document["objective_paper"])  # fmt: skip


def main(argv=None) -> int:
    parse = parser("tune", __doc__)
    parse.add_argument("--out", required=True, help="tuned hyperparameters (YAML)")
    parse.add_argument("--trace", required=True, help="every candidate evaluated (CSV)")
    return run_main("tune", parse, _work, argv)


if __name__ == "__main__":
    raise SystemExit(main())
