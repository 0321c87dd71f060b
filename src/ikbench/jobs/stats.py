"""Rule stats: a study's statistics -> {root}/stats/<name>.{csv,parquet}.

python -m ikbench.jobs.stats --runs RUNS --outdir DIR --alpha A --zero-method Z
    --success-mm MM --success-deg DEG
"""

from __future__ import annotations

import logging
import os
from pathlib import Path

from ikbench.analysis.stats import compute_all, summary, write_all
from ikbench.jobs.entry import parser, run_main
from ikbench.runs.parquet_read import read_parquet

__all__ = ["stats_job", "main"]

log = logging.getLogger("ikbench.jobs.stats")


def stats_job(runs: str | os.PathLike, outdir: str | os.PathLike, alpha: float, zero_method: str,
              success_mm: float, success_deg: float) -> list[Path]:  # fmt: skip
    """<outdir>/<name>.{csv,parquet} from one study's run table: compute_all (alpha,
    zero_method) plus the summary with the success thresholds (mm, deg)."""
    table = read_parquet(runs)
    results = compute_all(table, alpha=alpha, zero_method=zero_method)
    results["summary"] = summary(table, success_mm=success_mm, success_deg=success_deg)
    paths = write_all(results, outdir)
    log.info("stats of %d runs -> %d files in %s", len(table), len(paths), outdir)
    return paths


def main(argv=None) -> int:
    parse = parser("stats", __doc__, spec=False)
    parse.add_argument("--runs", required=True)
    parse.add_argument("--outdir", required=True)
    parse.add_argument("--alpha", type=float, required=True)
    parse.add_argument("--zero-method", required=True)
    parse.add_argument("--success-mm", type=float, required=True)
    parse.add_argument("--success-deg", type=float, required=True)

    def work(args) -> None:
        stats_job(args.runs, args.outdir, args.alpha, args.zero_method, args.success_mm,
                  args.success_deg)  # fmt: skip

    return run_main("stats", parse, work, argv)


if __name__ == "__main__":
    raise SystemExit(main())
