"""Rule gather: all shards of a study -> {root}/runs.parquet and {root}/curves.parquet.

python -m ikbench.jobs.gather --spec JSON --runs SHARD... --curves SHARD... --out RUNS
    --curves-out CURVES
"""

from __future__ import annotations

from ikbench.jobs.entry import parser, run_main
from ikbench.runs.gather import gather

__all__ = ["main"]


def main(argv=None) -> int:
    parse = parser("gather", __doc__)
    parse.add_argument("--runs", nargs="*", default=[], help="shard run tables")
    parse.add_argument("--curves", nargs="*", default=[], help="shard curve tables")
    parse.add_argument("--out", required=True)
    parse.add_argument("--curves-out", required=True)

    def work(args) -> None:
        gather(args.spec, args.runs, args.curves, args.out, args.curves_out)

    return run_main("gather", parse, work, argv)


if __name__ == "__main__":
    raise SystemExit(main())
