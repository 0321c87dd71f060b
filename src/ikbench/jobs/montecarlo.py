"""Rule montecarlo: one shard, runs [start, stop) of one solver on a block of poses.

python -m ikbench.jobs.montecarlo --spec JSON --poses {root}/poses.yaml [--tuned FILE]
    [--progress-every N] --out SHARD.parquet --curves SHARD.curves.parquet
"""

from __future__ import annotations

from ikbench.jobs.entry import parser, run_main
from ikbench.runs.montecarlo import montecarlo

__all__ = ["main"]


def main(argv=None) -> int:
    parse = parser("montecarlo", __doc__)
    parse.add_argument("--poses", required=True, help="pose-set file ({root}/poses.yaml)")
    parse.add_argument("--tuned", default=None, help="tuning result (hyperparameters 'tuned')")
    parse.add_argument("--progress-every", type=int, default=50, help="log a line every N runs")
    parse.add_argument("--out", required=True, help="run table of the shard")
    parse.add_argument("--curves", required=True, help="curve table of the shard")

    def work(args) -> None:
        montecarlo(args.spec, args.poses, args.out, args.curves, args.tuned, args.progress_every)

    return run_main("montecarlo", parse, work, argv)


if __name__ == "__main__":
    raise SystemExit(main())
