"""Rule league_shard: one solver on one range of the league's queries.

python -m ikbench.jobs.league_shard --spec JSON --queries queries.parquet
    [--progress-every N] --out shard.parquet
"""

from __future__ import annotations

from ikbench.jobs.entry import parser, run_main
from ikbench.runs.atomic import write_frame
from ikbench.runs.league_shard import solve_queries
from ikbench.runs.parquet_read import read_parquet

__all__ = ["main"]


def main(argv=None) -> int:
    parse = parser("league_shard", __doc__)
    parse.add_argument("--queries", required=True)
    parse.add_argument("--progress-every", type=int, default=0)
    parse.add_argument("--out", required=True)

    def work(args) -> None:
        queries = read_parquet(args.queries)
        write_frame(solve_queries(args.spec, queries, args.progress_every), args.out)

    return run_main("league_shard", parse, work, argv)


if __name__ == "__main__":
    raise SystemExit(main())
