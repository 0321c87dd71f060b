"""Rule league_gather: every league shard, checked complete -> results/league/runs.parquet.

python -m ikbench.jobs.league_gather --spec JSON --shards SHARD... --out runs.parquet
"""

from __future__ import annotations

from ikbench.jobs.entry import parser, run_main
from ikbench.runs.atomic import write_frame
from ikbench.runs.league_gather import gather

__all__ = ["main"]


def main(argv=None) -> int:
    parse = parser("league_gather", __doc__)
    parse.add_argument("--shards", nargs="+", required=True)
    parse.add_argument("--out", required=True)
    return run_main("league_gather", parse, lambda a: write_frame(gather(a.spec, a.shards), a.out),
                    argv)  # fmt: skip


if __name__ == "__main__":
    raise SystemExit(main())
