"""Rule league_queries: the league's paired queries -> results/league/queries.parquet.

python -m ikbench.jobs.league_queries --spec JSON --out queries.parquet
"""

from __future__ import annotations

from ikbench.jobs.entry import parser, run_main
from ikbench.runs.atomic import write_frame
from ikbench.runs.league_queries import build_queries

__all__ = ["main"]


def main(argv=None) -> int:
    parse = parser("league_queries", __doc__)
    parse.add_argument("--out", required=True)
    return run_main("league_queries", parse, lambda a: write_frame(build_queries(a.spec), a.out),
                    argv)  # fmt: skip


if __name__ == "__main__":
    raise SystemExit(main())
